#!/usr/bin/env python3
"""Tests of the meshcoarsen program as a user runs it: help and version,
exit codes, `info --json` printing exactly one JSON object (and nothing
else) on stdout, `convert` between every format and back, gzip output, the
built-in demo mesh, that failed runs leave no output file behind, and
`coarsen` / `compare`: exact n, the JSON keys (also of a failure), exit codes 2
and 5, determinism, `-n P%`, `--clusters`."""
import gzip, json, os, subprocess, sys, tempfile

from checks import check, finish

exe = sys.argv[1]
data_dir = sys.argv[2]


def run(*args):
    return subprocess.run([exe, *args], capture_output=True, text=True)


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

    bunny = os.path.join(data_dir, "meshes", "bunny_lowpoly.ply")
    if not os.path.exists(bunny):
        check("real meshes present", False, bunny)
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
        spider = os.path.join(data_dir, "meshes", "spider_dirty.ply")
        p = run("convert", spider, out, "--clean")
        code3, d, _ = info(out)
        ok = p.returncode == 0 and code3 == 0 and d["nonmanifold_edges"] == 0 and d["degenerate_faces"] == 0
        ok = ok and d["duplicate_faces"] == 0 and d["nonmanifold_vertices"] == 0
        check("convert --clean writes a clean mesh", ok)
        # text mode
        p = run("info", bunny)
        check("info text mode", p.returncode == 0 and "after clean-up" in p.stdout and "genus" in p.stdout)

    # coarsen and compare, on the demo mesh
    coarse = os.path.join(tmp, "coarse.ply")
    p = run("coarsen", demo, coarse, "-n", "200", "--json")
    d = json.loads(p.stdout) if p.returncode == 0 else None
    ok = d is not None and d["n"] == 200 and d["output"]["vertices"] == 200
    ok = ok and d["output"]["nonmanifold_edges"] == 0 and d["output"]["referenced_vertices"] == 200
    check("coarsen -n 200 writes 200 vertices, manifold", ok, p.stderr)
    keys = ("input", "output", "n", "options", "energy_initial", "energy_final", "energy_per_pass",
            "passes", "moves", "seconds", "topology_changes")
    ok = d is not None and all(k in d for k in keys)
    ok = ok and all(k in d["seconds"] for k in ("read", "clean", "refine", "init", "minimise", "repair",
                                                  "dual", "place", "write", "total"))
    ok = ok and all(k in d["topology_changes"] for k in ("holes_closed", "handles_cut", "components_dropped"))
    ok = ok and d["options"]["place"] == "surface" and d["options"]["init"] == "hfc" and d["options"]["relax"] == 1
    ok = ok and d["options"]["min_handle"] == 1
    check("coarsen --json has every key, defaults named", ok)
    d0_default = d
    ok = d is not None and all(b < a for a, b in zip(d["energy_per_pass"], d["energy_per_pass"][1:-1]))
    check("coarsen energy falls at every pass that moves", ok)
    again = os.path.join(tmp, "again.ply")
    p = run("coarsen", demo, again, "-n", "200")
    check("coarsen twice gives the same bytes", p.returncode == 0 and open(coarse, "rb").read() == open(again, "rb").read())
    p = run("coarsen", demo, again, "-n", "200", "--relax", "0", "--json")
    d0 = json.loads(p.stdout) if p.returncode == 0 else None
    check("coarsen --relax 0", d0 is not None and d0["options"]["relax"] == 0 and d0["output"]["vertices"] == 200)
    check("coarsen --relax 101 is a usage error", run("coarsen", demo, again, "-n", "200", "--relax", "101").returncode == 2)
    check("coarsen --place bogus is a usage error", run("coarsen", demo, again, "-n", "200", "--place", "x").returncode == 2)
    below = os.path.join(tmp, "below.ply")
    p = run("coarsen", demo, below, "-n", "3")
    check("coarsen below the minimum exits 5, writes nothing", p.returncode == 5 and not os.path.exists(below), p.stderr)
    check("coarsen out of range says the range", "-n 3 is out of range: this mesh takes 4 to" in p.stderr, p.stderr)
    p = run("coarsen", demo, below, "-n", "3", "--json")
    try:
        e = json.loads(p.stdout)
    except ValueError:
        e = None
    ok = e is not None and e["error"]["code"] == "MCO_ERROR_RANGE" and e["error"]["exit_code"] == 5
    ok = ok and e["n_min"] == 4 and e["n_asked"] == 3 and "out of range" in e["error"]["message"]
    ok = ok and e["error"]["stage"] == "budget" and p.returncode == 5
    check("coarsen --json out of range prints one error object", ok, p.stdout + p.stderr)
    p = run("coarsen", os.path.join(tmp, "missing.ply"), below, "-n", "30", "--json")
    try:
        e = json.loads(p.stdout)
    except ValueError:
        e = None
    ok = e is not None and e["error"]["code"] == "MCO_ERROR_OPEN" and e["error"]["exit_code"] == 3
    ok = ok and e["error"]["stage"] == "read" and "missing.ply" in e["error"]["message"] and p.returncode == 3
    check("coarsen --json of a missing file prints one error object", ok, p.stdout + p.stderr)
    p = run("coarsen", demo, again, "-n", "200", "--min-handle", "0", "--json")
    d0 = json.loads(p.stdout) if p.returncode == 0 else None
    ok = d0 is not None and d0["options"]["min_handle"] == 0 and d0["output"]["vertices"] == 200
    ok = ok and d0["topology_changes"]["handles_cut_before_clustering"] == 0
    check("coarsen --min-handle 0 cuts nothing before clustering", ok, p.stderr)
    check("coarsen --min-handle -1 is a usage error",
          run("coarsen", demo, again, "-n", "200", "--min-handle", "-1").returncode == 2)
    p = run("coarsen", demo, again, "-n", "200", "--adapt", "2", "--json")
    d2 = json.loads(p.stdout) if p.returncode == 0 else None
    ok = d2 is not None and d2["options"]["adapt"] == 2 and d2["output"]["vertices"] == 200
    check("coarsen --adapt 2: exactly n, the option in the JSON", ok, p.stderr)
    for bad in ("0.5", "11", "x"):
        check("coarsen --adapt %s is a usage error" % bad,
              run("coarsen", demo, again, "-n", "200", "--adapt", bad).returncode == 2)
    p = run("coarsen", demo, again, "-n", "200", "--sharp", "0", "--json")
    d3 = json.loads(p.stdout) if p.returncode == 0 else None
    ok = d3 is not None and d3["options"]["sharp"] == 0 and d3["sharp"]["edges"] == 0
    ok = ok and d0 is not None and d0["options"]["sharp"] == 40 and d3["output"]["vertices"] == 200
    check("coarsen --sharp 0 looks for no sharp edges (40 degrees by default)", ok, p.stderr)
    for bad in ("-1", "181", "x"):
        check("coarsen --sharp %s is a usage error" % bad,
              run("coarsen", demo, again, "-n", "200", "--sharp", bad).returncode == 2)
    # the options come from the library's table: each bad value is a usage
    # error that names the option, what it takes and the value given
    for args, message in [
        (("--relax", "101"), "--relax takes a whole number of rounds from 0 (none) to 100, not '101'"),
        (("--optimize", "-1"), "--optimize takes a whole number of rounds from 0 (the dual as placed) to 100, not '-1'"),
        (("--min-handle", "nan"), "--min-handle takes a number of cluster diameters from 0 (keep every handle) to 100, not 'nan'"),
        (("--faces-per-cluster", "0.5"), "--faces-per-cluster takes a number from 1 to 1000, not '0.5'"),
        (("--threads", "65"), "--threads takes a whole number from 0 (all cores) to 64, not '65'"),
        (("--weld-tolerance", "0.2"), "--weld-tolerance takes a number from 0 to 0.1, not '0.2'"),
        (("--seed", "-1"), "--seed takes a whole number from 0 to 2^64 - 1, not '-1'"),
        (("--init", "k-means"), "--init takes hfc or grow, not 'k-means'"),
        (("--place", "top"), "--place takes surface, qem or vertex, not 'top'"),
        (("--relax",), "--relax takes a whole number of rounds from 0 (none) to 100\n"),
    ]:
        p = run("coarsen", demo, again, "-n", "200", *args)
        check("coarsen %s: exit 2, the table's message" % " ".join(args),
              p.returncode == 2 and message in p.stderr, p.stderr)
    for n, message in [("0", "-n takes a positive whole number or a share like 5%, not '0'"),
                       ("101%", "-n: '101%' is not a share in (0%, 100%]")]:
        p = run("coarsen", demo, again, "-n", n)
        check("coarsen -n %s is a usage error" % n, p.returncode == 2 and message in p.stderr, p.stderr)
    p = run("coarsen", demo, again, "-n", "200", "--min_handle", "1")
    check("coarsen takes the program's spelling only (--min-handle, not --min_handle)",
          p.returncode == 2 and "unknown option '--min_handle'" in p.stderr, p.stderr)
    p = run("info", demo, "--weld-tolerance", "abc")
    check("info --weld-tolerance is coarsen's", p.returncode == 2 and "not 'abc'" in p.stderr, p.stderr)
    # the help lists every option of the table with its default
    p = run("--help")
    for text in ("-n N|P%", "--seed S", "--init hfc|grow", "--place surface|qem|vertex", "--relax R",
                 "--optimize R", "--min-handle X", "--adapt G", "--sharp DEG", "--faces-per-cluster S",
                 "--threads T", "--weld-tolerance T", "default hfc", "default surface"):
        check("help lists %s" % text, text in p.stdout)
    helped = " ".join(p.stdout.split())
    for text in ("0 (none) to 100, default 1", "0 (the dual as placed) to 100, default 3",
                 "0 (keep every handle) to 100, default 1", "1 (uniform) to 10, default 1",
                 "0 (none) to 180, default 40", "1 to 1000, default 8"):
        check("help says %s" % text, text in helped)
    # the defaults of the table are the run's: given or not, the same bytes and options
    p = run("coarsen", demo, again, "-n", "200", "--relax", "1", "--optimize", "3", "--min-handle", "1",
            "--adapt", "1", "--sharp", "40", "--faces-per-cluster", "8", "--init", "hfc", "--place", "surface",
            "--json")
    dd = json.loads(p.stdout) if p.returncode == 0 else None
    check("coarsen with the defaults given: the bytes and the options of none given",
          dd is not None and dd["options"] == d0_default["options"]
          and open(again, "rb").read() == open(coarse, "rb").read(), p.stderr)
    code, di, _ = info(demo)
    p = run("coarsen", demo, below, "-n", "10%", "--json")
    d = json.loads(p.stdout) if p.returncode == 0 else None
    want = int(0.1 * di["clean"]["referenced_vertices"] + 0.5)
    check("coarsen -n 10% is 10% of the cleaned vertices", d is not None and d["output"]["vertices"] == want)
    clusters = os.path.join(tmp, "clusters.ply")
    p = run("coarsen", demo, again, "-n", "200", "--clusters", clusters)
    ok = p.returncode == 0 and os.path.exists(clusters) and b"property uint cluster" in open(clusters, "rb").read(600)
    check("coarsen --clusters writes a per-face cluster", ok, p.stderr)
    p = run("compare", demo, coarse, "--json")
    c = json.loads(p.stdout) if p.returncode == 0 else None
    keys = ("q_min", "q_mean", "min_angle_min", "min_angle_mean", "pct_angle_below_30",
            "pct_valence6_interior", "pct_valence5to7_interior", "hausdorff_pct", "rms_pct", "self_intersections")
    ok = c is not None and all(k in c for k in keys) and 0 < c["q_mean"] <= 1 and c["hausdorff_pct"] > 0
    check("compare --json has every measure", ok, p.stderr)
    p = run("compare", demo, demo, "--json")
    c = json.loads(p.stdout) if p.returncode == 0 else None
    check("compare of a mesh with itself: distance 0 (to rounding)", c is not None and c["hausdorff_pct"] < 1e-9)

    # render: a PNG of the right size, both views drawn, edges on the coarse one
    import struct
    import zlib

    def png_pixels(path):
        data = open(path, "rb").read()
        assert data[:8] == b"\x89PNG\r\n\x1a\n"
        at, idat, width, height = 8, b"", 0, 0
        while at < len(data):
            size, kind = struct.unpack(">I4s", data[at:at + 8])
            body = data[at + 8:at + 8 + size]
            assert zlib.crc32(kind + body) == struct.unpack(">I", data[at + 8 + size:at + 12 + size])[0]
            if kind == b"IHDR":
                width, height = struct.unpack(">II", body[:8])
            elif kind == b"IDAT":
                idat += body
            at += 12 + size
        raw = zlib.decompress(idat)
        rows = [raw[y * (3 * width + 1) + 1:(y + 1) * (3 * width + 1)] for y in range(height)]
        return width, height, rows

    picture = os.path.join(tmp, "pair.png")
    p = run("render", demo, picture, "--compare", coarse, "--size", "300x200")
    ok = p.returncode == 0
    if ok:
        width, height, rows = png_pixels(picture)
        halves = [[0, 0], [0, 0]]  # drawn pixels, dark (edge) pixels
        for row in rows:
            for x in range(width):
                r, g, b = row[3 * x:3 * x + 3]
                half = halves[x >= width // 2]
                half[0] += (r, g, b) != (255, 255, 255)
                half[1] += r + g + b < 200
        ok = (width, height) == (600, 200) and all(h[0] > 0.05 * 300 * 200 for h in halves)
        ok = ok and halves[1][1] > 100 and halves[0][1] < halves[1][1]
    check("render --compare draws both meshes side by side, edges where they show", ok, p.stderr)
    missing_png = os.path.join(tmp, "never.png")
    p = run("render", os.path.join(tmp, "missing.ply"), missing_png)
    check("render of a missing file: exit 3, nothing written",
          p.returncode == 3 and "missing.ply" in p.stderr and not os.path.exists(missing_png), p.stderr)
    p = run("render", demo, os.path.join(tmp, "no_such_dir", "x.png"))
    check("render into a missing folder: exit 4", p.returncode == 4, p.stderr)
    check("render to a .jpg is a usage error", run("render", demo, os.path.join(tmp, "x.jpg")).returncode == 2)
    check("render --size 8x8 is a usage error", run("render", demo, picture, "--size", "8x8").returncode == 2)

    # progress: one line on a terminal, written again in place (stage, share
    # only forward to 100%, the time spent, an estimate of what is left),
    # nothing where stderr is not a terminal
    import pty, re
    igea = os.path.join(data_dir, "meshes", "igea.ply")  # half a second: long enough for an estimate
    out_ply = os.path.join(tmp, "progress.ply")
    leader, follower = pty.openpty()
    proc = subprocess.Popen([exe, "coarsen", igea, out_ply, "-n", "5000"], stdout=subprocess.DEVNULL,
                            stderr=follower)
    os.close(follower)
    chunks = []
    while True:
        try:
            chunk = os.read(leader, 4096)
        except OSError:  # the pty's other side closed
            break
        if not chunk:
            break
        chunks.append(chunk)
    proc.wait()
    os.close(leader)
    screen = b"".join(chunks).decode("utf-8", "replace")
    lines = [x for x in re.split(r"[\r\n]", screen) if x.startswith("meshcoarsen: ") and "%" in x]
    shares = [int(re.match(r"meshcoarsen: \S+ +(\d+)%", x).group(1)) for x in lines]
    check("progress on a terminal: one line redrawn, shares only forward to 100%, time spent and left",
          proc.returncode == 0 and len(lines) >= 5 and shares == sorted(shares) and shares[-1] == 100
          and all(re.search(r"\d+:\d\d", x) for x in lines) and any("left" in x for x in lines)
          and screen.count("\n") <= 3, screen[-600:])
    p = run("coarsen", igea, out_ply, "-n", "5000")
    check("no progress where stderr is not a terminal", p.returncode == 0 and "%" not in p.stderr, p.stderr)

finish()
