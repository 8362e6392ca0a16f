#!/usr/bin/env python3
"""Runs `meshcoarsen info FILE` on every case of the bad-input corpus (made by
make_bad_inputs.py into WORK_DIR) and checks that each is refused cleanly:
exit code exactly 3, the file name and the position (":LINE:" or "byte N")
in the message where one is meaningful, no sanitizer report, nothing on
stdout. Then checks that `convert` refuses an unknown output extension
(exit 2) and that a failed convert leaves no output and does not touch an
existing one. Prints one line per case and "N passed, M failed".

usage: check_bad_inputs.py MESHCOARSEN_EXE WORK_DIR
"""
import os
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import make_bad_inputs  # noqa: E402

SANITIZER_WORDS = ("AddressSanitizer", "LeakSanitizer", "UndefinedBehaviorSanitizer",
                   "runtime error", "Segmentation fault")
results = []


def record(name, problems):
    results.append(not problems)
    print(("PASS " if not problems else "FAIL ") + name + ("" if not problems else ": " + "; ".join(problems)))


def run(exe, args, cwd):
    try:
        return subprocess.run([exe] + args, cwd=cwd, capture_output=True, timeout=60,
                              stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        return None


def check_info(exe, work, name, where):
    p = run(exe, ["info", name], work)
    if p is None:
        return ["timed out after 60 s"]
    err = p.stderr.decode("utf-8", "replace")
    problems = []
    if p.returncode != 3:
        problems.append(f"exit {p.returncode}, want 3")
    for word in SANITIZER_WORDS:
        if word in err:
            problems.append(f"'{word}' on stderr")
    if p.stdout:
        problems.append(f"{len(p.stdout)} bytes on stdout")
    if name not in err:
        problems.append("stderr does not name the file")
    elif where is not None:
        kind, want = (where, None) if isinstance(where, str) else where
        pattern = re.escape(name) + (r":(\d+): " if kind == "line" else r": byte (\d+): ")
        m = re.search(pattern, err)
        if not m:
            problems.append(f"no {'NAME:LINE:' if kind == 'line' else 'NAME: byte N:'} position")
        elif want is not None and int(m.group(1)) != want:
            problems.append(f"{kind} {m.group(1)}, want {want}")
    else:
        m = re.search(re.escape(name) + r"\S*: \S", err)
        if not m:
            problems.append("no reason after the file name")
    if problems:
        problems.append("stderr: " + err.strip().replace("\n", " | ")[:300])
    return problems


def check_convert(exe, work):
    good = os.path.join(work, "good.ply")
    with open(good, "wb") as f:
        f.write(make_bad_inputs.ply_ascii())
    bad = "ply-ascii-index-out-of-range.ply"
    out_dir = os.path.join(work, "convert")
    shutil.rmtree(out_dir, ignore_errors=True)
    os.makedirs(out_dir)

    def leftovers():
        return sorted(n for n in os.listdir(out_dir) if ".tmp" in n)

    # sanity: the good file converts
    p = run(exe, ["convert", good, os.path.join(out_dir, "ok.ply")], work)
    problems = [] if p and p.returncode == 0 else [f"exit {p and p.returncode}, want 0"]
    if not os.path.isfile(os.path.join(out_dir, "ok.ply")):
        problems.append("ok.ply not written")
    record("convert good.ply ok.ply: exit 0", problems)

    p = run(exe, ["convert", good, os.path.join(out_dir, "out.xyz")], work)
    problems = [] if p and p.returncode == 2 else [f"exit {p and p.returncode}, want 2"]
    if os.path.exists(os.path.join(out_dir, "out.xyz")):
        problems.append("out.xyz was created")
    if p and p.stdout:
        problems.append("output on stdout")
    record("convert good.ply out.xyz: exit 2, nothing written", problems)

    out = os.path.join(out_dir, "out.ply")
    p = run(exe, ["convert", bad, out], work)
    problems = [] if p and p.returncode == 3 else [f"exit {p and p.returncode}, want 3"]
    if os.path.exists(out):
        problems.append("out.ply was created")
    if leftovers():
        problems.append(f"temporary files left: {leftovers()}")
    if p and bad not in p.stderr.decode("utf-8", "replace"):
        problems.append("stderr does not name the input")
    record("convert BAD.ply out.ply: exit 3, no out.ply", problems)

    before = b"an existing file that a failed convert must not change\n"
    with open(out, "wb") as f:
        f.write(before)
    problems = []
    for case in (bad, "ply-binle-trunc-face-index.ply", "gz-trunc-data.ply.gz", "dir.ply",
                 "missing.ply", "ply-empty.ply"):
        p = run(exe, ["convert", case, out], work)
        if not p or p.returncode != 3:
            problems.append(f"{case}: exit {p and p.returncode}, want 3")
        with open(out, "rb") as f:
            if f.read() != before:
                problems.append(f"{case}: out.ply changed")
                with open(out, "wb") as g:
                    g.write(before)
    if leftovers():
        problems.append(f"temporary files left: {leftovers()}")
    record("convert BAD out.ply over an existing out.ply: exit 3, unchanged", problems)


def main():
    if len(sys.argv) != 3:
        print("usage: check_bad_inputs.py MESHCOARSEN_EXE WORK_DIR")
        return 2
    exe, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    shutil.rmtree(work, ignore_errors=True)
    cases = make_bad_inputs.write(work)
    for name, data, where in cases:
        if data is None:  # a directory with a mesh's name
            os.makedirs(os.path.join(work, name), exist_ok=True)
        record(f"info {name}", check_info(exe, work, name, where))
    check_convert(exe, work)
    passed, failed = results.count(True), results.count(False)
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
