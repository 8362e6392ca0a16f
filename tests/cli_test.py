#!/usr/bin/env python3
"""Tests of the meshcoarsen program as a user runs it: help and version,
exit codes, `info --json` printing exactly one JSON object (and nothing
else) on stdout, `convert` between every format and back, gzip output, the
built-in demo mesh, and that failed runs leave no output file behind."""
import gzip, json, os, subprocess, sys, tempfile

exe = sys.argv[1]
shared = sys.argv[2]
passed = failed = 0


def run(*args):
    return subprocess.run([exe, *args], capture_output=True, text=True)


def check(name, cond, detail=""):
    global passed, failed
    if cond:
        passed += 1
        print(f"ok {name}")
    else:
        failed += 1
        print(f"FAIL {name} {detail}")


def info(path, *extra):
    p = run("info", path, "--json", *extra)
    return p.returncode, (json.loads(p.stdout) if p.returncode == 0 else None), p


with tempfile.TemporaryDirectory() as tmp:
    p = run("--help")
    check("help exits 0 and documents the exit codes", p.returncode == 0 and "exit codes" in p.stdout)
    p = run("--version")
    check("version", p.returncode == 0 and p.stdout.startswith("meshcoarsen "))
    check("no arguments is a usage error", run().returncode == 2)
    check("unknown command is a usage error", run("frobnicate").returncode == 2)
    check("unknown option is a usage error", run("info", "--bogus", "x.ply").returncode == 2)
    check("bad tolerance is a usage error", run("info", "x.ply", "--weld-tolerance", "abc").returncode == 2)

    missing = os.path.join(tmp, "missing.ply")
    p = run("info", missing)
    check("missing input exits 3 and names the file", p.returncode == 3 and "missing.ply" in p.stderr, p.stderr)
    odd = os.path.join(tmp, "mesh.xyz")
    open(odd, "w").write("1 2 3\n")
    p = run("info", odd)
    check("unknown input extension exits 3", p.returncode == 3 and "mesh.xyz" in p.stderr, p.stderr)

    demo = os.path.join(tmp, "demo.ply")
    p = run("demo", demo, "--resolution", "40")
    check("demo writes a file", p.returncode == 0 and os.path.getsize(demo) > 1000, p.stderr)
    code, d, p = info(demo)
    ok = code == 0 and d["boundary_edges"] == 0 and d["nonmanifold_edges"] == 0 and d["components"] == 1
    ok = ok and d["clean"]["genus"] == 2 and d["euler_characteristic"] == -2
    check("demo mesh is one closed manifold of genus 2", ok, p.stderr)
    check("info --json prints only one JSON object", code == 0 and p.stdout.strip().count("\n") == 0)
    for key in ("vertices", "faces", "referenced_vertices", "components", "boundary_edges", "boundary_loops",
                "nonmanifold_edges", "nonmanifold_vertices", "duplicate_positions", "degenerate_faces",
                "duplicate_faces", "euler_characteristic", "zero_area_faces"):
        check(f"json has {key} before and after clean-up", code == 0 and key in d and key in d["clean"])
    p = run("demo", os.path.join(tmp, "d.xyz"))
    check("demo to an unknown extension is a usage error", p.returncode == 2)

    bunny = os.path.join(shared, "meshes", "bunny_lowpoly.ply")
    if not os.path.exists(bunny):
        check("shared meshes present", False, bunny)
    else:
        code, ref, _ = info(bunny)
        for ext in ("ply", "obj", "off", "stl", "ply.gz", "OBJ", "off.gz", "STL"):
            out = os.path.join(tmp, "b." + ext)
            p = run("convert", bunny, out)
            code2, d, _ = info(out)
            ok = p.returncode == 0 and code2 == 0
            ok = ok and all(d["clean"][k] == ref["clean"][k]
                            for k in ("vertices", "faces", "edges", "boundary_loops", "euler_characteristic"))
            check(f"convert to .{ext} and back keeps the cleaned mesh", ok, p.stderr)
        with gzip.open(os.path.join(tmp, "b.ply.gz"), "rb") as g:
            check(".gz output is gzip", g.read(3) == b"ply")
        out = os.path.join(tmp, "a.ply")
        p = run("convert", bunny, out, "--ascii")
        check("--ascii writes ascii PLY", p.returncode == 0 and b"format ascii" in open(out, "rb").read(200))
        p = run("convert", bunny, os.path.join(tmp, "x.unknown"))
        check("unknown output extension exits 2", p.returncode == 2 and not os.path.exists(os.path.join(tmp, "x.unknown")))
        p = run("convert", bunny, os.path.join(tmp, "no", "such", "dir.ply"))
        check("unwritable output exits 4", p.returncode == 4, p.stderr)
        # a failed conversion keeps an existing output as it was
        target = os.path.join(tmp, "keep.ply")
        open(target, "wb").write(b"precious")
        bad = os.path.join(tmp, "bad.ply")
        open(bad, "wb").write(b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n")
        p = run("convert", bad, target)
        check("failed convert exits 3", p.returncode == 3, p.stderr)
        check("failed convert keeps the existing file", open(target, "rb").read() == b"precious")
        leftovers = [f for f in os.listdir(tmp) if ".tmp-" in f]
        check("no temporary files are left behind", not leftovers, str(leftovers))
        # --clean writes a manifest mesh
        out = os.path.join(tmp, "clean.ply")
        spider = os.path.join(shared, "meshes", "spider_dirty.ply")
        p = run("convert", spider, out, "--clean")
        code3, d, _ = info(out)
        ok = p.returncode == 0 and code3 == 0 and d["nonmanifold_edges"] == 0 and d["degenerate_faces"] == 0
        ok = ok and d["duplicate_faces"] == 0 and d["nonmanifold_vertices"] == 0
        check("convert --clean writes a clean mesh", ok)
        # text mode
        p = run("info", bunny)
        check("info text mode", p.returncode == 0 and "after clean-up" in p.stdout and "genus" in p.stdout)

print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
