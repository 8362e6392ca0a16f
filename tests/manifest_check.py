#!/usr/bin/env python3
"""Checks `meshcoarsen info --json` on every mesh of DATA_DIR/meshes (the
real meshes, assembled by scripts/meshes.py) against the figures of its
MANIFEST.md (as read, before clean-up). Fails loudly when the meshes are
missing."""
import json, os, re, subprocess, sys

def main():
    exe, data_dir = sys.argv[1], sys.argv[2]
    meshes = os.path.join(data_dir, "meshes")
    manifest = os.path.join(meshes, "MANIFEST.md")
    if not os.path.isfile(manifest):
        print(f"FAIL: {manifest} is missing: the real-mesh tests need the meshes of scripts/meshes.py")
        return 1
    rows = []
    for line in open(manifest, encoding="utf-8"):
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 13 and cells[0] not in ("name",) and not cells[0].startswith("-"):
            rows.append(cells)
    if len(rows) < 10:
        print(f"FAIL: only {len(rows)} rows parsed from {manifest}")
        return 1
    passed = failed = 0
    for cells in rows:
        name = cells[0]
        path = os.path.join(meshes, name + ".ply")
        def pair(s):
            m = re.match(r"(-?\d+)\s*\((-?\d+)\)", s)
            return int(m.group(1)), int(m.group(2))
        v, vref = pair(cells[3])
        be, loops = pair(cells[6])
        want = {
            "vertices": v, "referenced_vertices": vref, "faces": int(cells[4]),
            "components": int(cells[5]), "boundary_edges": be, "boundary_loops": loops,
            "nonmanifold_edges": int(cells[7]), "duplicate_positions": int(cells[9]),
            "degenerate_faces": int(cells[10]), "duplicate_faces": int(cells[11]),
            "euler_characteristic": int(cells[12]),
        }
        if cells[8] != "-":
            want["nonmanifold_vertices"] = int(cells[8])
        p = subprocess.run([exe, "info", path, "--json"], capture_output=True, text=True)
        if p.returncode != 0:
            print(f"FAIL {name}: exit {p.returncode}: {p.stderr.strip()}")
            failed += 1
            continue
        got = json.loads(p.stdout)
        bad = [f"{k}: got {got.get(k)} want {w}" for k, w in want.items() if got.get(k) != w]
        c = got["clean"]
        for k in ("nonmanifold_edges", "nonmanifold_vertices", "degenerate_faces", "duplicate_faces"):
            if c[k] != 0:
                bad.append(f"clean {k} = {c[k]}, want 0")
        if bad:
            print(f"FAIL {name}: " + "; ".join(bad))
            failed += 1
        else:
            print(f"ok {name}")
            passed += 1
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0

if __name__ == "__main__":
    sys.exit(main())
