"""Tests of the Python package: results against the program's (same bytes),
arrays of any dtype and layout, bad arrays and files, reports, meshio,
Ctrl-C, the interpreter's lock and worker processes.

Run by ctest (PYTHONPATH: the build's staged package; MESHCOARSEN_PROGRAM:
the build's program; MCO_DATA_DIR: the folder of the real meshes that
scripts/meshes.py assembles, by default build/data of the repository) or, on an installed
system, with `python3 -m pytest tests/python`."""

import _thread
import io
import json
import multiprocessing
import os
import shutil
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import meshcoarsen as mc

DATA = os.environ.get("MCO_DATA_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "build", "data"))
MESHES = os.path.join(DATA, "meshes")
PROGRAM = os.environ.get("MESHCOARSEN_PROGRAM") or shutil.which("meshcoarsen")


def mesh_path(name):
    path = os.path.join(MESHES, name + ".ply")
    assert os.path.isfile(path), "missing real mesh %s (scripts/meshes.py assembles them)" % path
    return path


@pytest.fixture(scope="module")
def bunny():
    return mc.read(mesh_path("bunny"))


@pytest.fixture(scope="module")
def small():
    return mc.demo(resolution=24, seed=3)


def run_program(*args):
    assert PROGRAM, "the meshcoarsen program is needed (MESHCOARSEN_PROGRAM or PATH)"
    out = subprocess.run([PROGRAM, *args], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return out


@pytest.mark.parametrize("n, text", [(2000, "2000"), (0.05, "5%"), (37, "37")])
def test_same_bytes_as_the_program(tmp_path, bunny, n, text):
    v, f, report = mc.coarsen(*bunny, n, threads=1)
    mine, theirs = tmp_path / "python.ply", tmp_path / "program.ply"
    mc.write(mine, v, f)
    run_program("coarsen", mesh_path("bunny"), str(theirs), "-n", text, "--threads", "1", "-q")
    assert mine.read_bytes() == theirs.read_bytes()
    assert report["json_version"] == mc.json_version == 1
    assert report["n"] == len(v) and report["options"]["n"] == text
    assert report["output"]["faces"] == len(f)
    assert v.dtype == np.float64 and f.dtype == np.int32


def test_options_reach_the_library(tmp_path, bunny):
    v, f, report = mc.coarsen(*bunny, 500, seed=7, init="grow", place="qem", relax=0, min_handle=0, faces_per_cluster=4,
                              adapt=1.5, sharp=60)
    o = report["options"]
    assert (o["seed"], o["init"], o["place"], o["relax"], o["min_handle"], o["faces_per_cluster"], o["adapt"],
            o["sharp"]) == (7, "grow", "qem", 0, 0, 4, 1.5, 60)
    mine, theirs = tmp_path / "python.ply", tmp_path / "program.ply"
    mc.write(mine, v, f)
    run_program("coarsen", mesh_path("bunny"), str(theirs), "-n", "500", "--seed", "7", "--init", "grow",
                "--place", "qem", "--relax", "0", "--min-handle", "0", "--faces-per-cluster", "4", "--adapt", "1.5",
                "--sharp", "60", "-q")
    assert mine.read_bytes() == theirs.read_bytes()


def test_any_dtype_and_layout(small):
    v, f = small
    want = mc.coarsen(v, f, 60)
    variants = [
        (np.asfortranarray(v), f.astype(np.int64)),
        (v.copy(), f.astype(np.uint32)),
        (np.repeat(v, 2, axis=0)[::2], np.asfortranarray(f.astype(np.int16))),
        (v.tolist(), f.tolist()),
    ]
    for vv, ff in variants:
        got = mc.coarsen(vv, ff, 60)
        assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1])
    # float32 input is read as its float64 values
    v32 = v.astype(np.float32)
    a = mc.coarsen(v32, f, 60)
    b = mc.coarsen(v32.astype(np.float64), f, 60)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])


def test_exactly_n_and_manifold(small):
    for n in (4, 10, 100, 0.5):
        v, f, report = mc.coarsen(*small, n)
        if isinstance(n, int):
            assert len(v) == n
        s = mc.info((v, f))
        assert s["referenced_vertices"] == len(v) == report["n"]
        assert s["nonmanifold_edges"] == 0 and s["nonmanifold_vertices"] == 0
        assert s["boundary_edges"] == 0
        changes = report["topology_changes"]["where"]
        if n in (100, 0.5):
            assert not changes
        if not changes:  # at 4 and 10 vertices the handles may have to go, each reported
            assert s["clean"]["genus"] == 2
        else:
            assert s["clean"]["genus"] < 2


@pytest.mark.parametrize(
    "vertices, faces, words",
    [
        (np.zeros((4, 2)), [[0, 1, 2]], "(N, 3)"),
        (np.zeros((4, 3)), [[0, 1]], "(M, 3)"),
        (np.zeros((4, 3)), np.zeros((1, 3)), "integers"),
        ([[0, 0, 0], [1, 0, 0], [0, np.nan, 0]], [[0, 1, 2]], "vertex 2"),
        ([[0, 0, 0], [1, 0, np.inf], [0, 1, 0]], [[0, 1, 2]], "vertex 1"),
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2], [0, 1, 3]], "face 1 refers to vertex 3"),
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, -1, 2]], "face 0 refers to vertex -1"),
        (np.zeros((0, 3)), np.zeros((0, 3), dtype=int), "no vertices"),
        ([["a", "b", "c"]], [[0, 0, 0]], "real numbers"),
    ],
)
def test_bad_arrays_raise_value_error(vertices, faces, words):
    for call in (lambda: mc.coarsen(vertices, faces, 4), lambda: mc.info((vertices, faces)),
                 lambda: mc.write("/tmp/never_written.ply", vertices, faces)):
        with pytest.raises(ValueError, match=words.replace("(", r"\(").replace(")", r"\)")):
            call()


def test_n_out_of_range(small):
    v, f = small
    with pytest.raises(ValueError, match=r"out of range: this mesh takes 4 to \d+ vertices"):
        mc.coarsen(v, f, 3)
    with pytest.raises(ValueError, match="out of range"):
        mc.coarsen(v, f, 10**9)
    for bad in (0, -5, 1.5, 0.0, True, "10", None):
        with pytest.raises(ValueError):
            mc.coarsen(v, f, bad)
    # the library's parser's messages, as the program's -n gives them
    with pytest.raises(ValueError, match="'0'"):
        mc.coarsen(v, f, 0)
    with pytest.raises(ValueError, match="'150%'"):
        mc.coarsen(v, f, 1.5)
    for option, value in [("init", "k-means"), ("place", "top"), ("relax", 101), ("threads", -1),
                          ("min_handle", -1), ("faces_per_cluster", 0.5), ("adapt", 0.9), ("adapt", 11), ("sharp", -1), ("sharp", 200), ("weld_tolerance", 1), ("seed", -1)]:
        with pytest.raises(ValueError, match=option):
            mc.coarsen(v, f, 10, **{option: value})


def test_options_are_the_librarys(small):
    v, f = small
    # the library's messages: the option as spelled here, what it takes, the value given
    for options, message in [
        (dict(relax=101), "relax takes a whole number of rounds from 0 (none) to 100, not '101'"),
        (dict(min_handle=-1.5), "min_handle takes a number of cluster diameters from 0 (keep every handle) to 100, "
                                "not '-1.5'"),
        (dict(place="top"), "place takes surface, qem or vertex, not 'top'"),
        (dict(adapt=True), "adapt takes the largest ratio of sizes between neighbouring triangles, from 1 (uniform) "
                           "to 10, not 'True'"),
        (dict(threads=1.5), "threads takes a whole number from 0 (all cores) to 64, not '1.5'"),
        (dict(colour="red"), "unknown option 'colour' (known: n, seed, init, place, relax, optimize, min_handle, "
                             "adapt, sharp, faces_per_cluster, budget, threads, weld_tolerance)"),
    ]:
        with pytest.raises(ValueError) as raised:
            mc.coarsen(v, f, 10, **options)
        assert str(raised.value) == message
    # no defaults of the package's own: the table's, given or not (None: not given)
    table = {entry["keyword"]: entry for entry in mc.coarsen_options()}
    assert [entry["flag"] for entry in table.values()][:3] == ["--seed", "--init", "--place"]
    assert (table["relax"]["default"], table["optimize"]["default"], table["min_handle"]["default"],
            table["faces_per_cluster"]["default"], table["sharp"]["default"], table["init"]["default"]) == \
        (1, 3, 1.0, 8.0, 40.0, "hfc")
    plain = mc.coarsen(v, f, 50)
    given = mc.coarsen(v, f, 50, sharp=None, optimize=None,
                       **{k: e["default"] for k, e in table.items() if k not in ("sharp", "optimize")})
    assert np.array_equal(plain[0], given[0]) and np.array_equal(plain[1], given[1])
    assert plain[2]["options"] == given[2]["options"]
    o = plain[2]["options"]
    assert (o["relax"], o["optimize"], o["min_handle"], o["faces_per_cluster"], o["adapt"], o["sharp"], o["init"],
            o["place"]) == (1, 3, 1, 8, 1, 40, "hfc", "surface")
    with pytest.raises(ValueError, match="weld_tolerance takes a number from 0 to 0.1, not '1'"):
        mc.info((v, f), weld_tolerance=1)
    # compare's samples: the header's constant, as the program's
    import inspect
    assert inspect.signature(mc.compare).parameters["samples"].default == \
        mc._binding.constants["MCO_DEFAULT_COMPARE_SAMPLES"] == 200000
    # the allocator is tuned when the library is loaded (glibc)
    assert mc.lib.mco_tune_allocator() == 1


def test_options_every_value_as_the_program(tmp_path, bunny):
    # a real given as the shortest text of its double reaches the library exactly
    v, f, report = mc.coarsen(*bunny, 300, min_handle=0.1 + 0.2, adapt=np.float64(1.25), sharp=np.int64(35))
    assert report["options"]["min_handle"] == 0.1 + 0.2
    mine, theirs = tmp_path / "python.ply", tmp_path / "program.ply"
    mc.write(mine, v, f)
    run_program("coarsen", mesh_path("bunny"), str(theirs), "-n", "300", "--min-handle", repr(0.1 + 0.2),
                "--adapt", "1.25", "--sharp", "35", "-q")
    assert mine.read_bytes() == theirs.read_bytes()


def test_file_errors_name_the_file_and_place(tmp_path):
    missing = tmp_path / "missing.ply"
    with pytest.raises(OSError, match="missing.ply"):
        mc.read(missing)
    broken = tmp_path / "broken.obj"
    broken.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
    with pytest.raises(ValueError, match=r"broken.obj:4: "):
        mc.read(broken)
    truncated = tmp_path / "truncated.ply"
    truncated.write_bytes(b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                          b"property float y\nproperty float z\nelement face 1\n"
                          b"property list uchar int vertex_indices\nend_header\n" + b"\0" * 20)
    with pytest.raises(ValueError, match=r"truncated.ply: byte \d+"):
        mc.read(truncated)
    with pytest.raises(ValueError, match="format"):
        mc.write(tmp_path / "x.xyz", [[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    assert not (tmp_path / "x.xyz").exists()
    with pytest.raises(OSError):
        mc.write(tmp_path / "no_such_folder" / "x.ply", [[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])


def test_read_write_round_trip(tmp_path, small):
    v, f = small
    for name in ("a.ply", "a.obj", "a.off", "a.stl", "a.ply.gz"):
        mc.write(tmp_path / name, v, f)
        v2, f2 = mc.read(tmp_path / name)
        if name == "a.stl":  # no shared vertices in STL: welded by position on read
            assert len(f2) == len(f)
            continue
        assert np.array_equal(v2, v) and np.array_equal(f2, f)


def test_info_and_compare_are_the_programs_objects(tmp_path, bunny):
    path = mesh_path("bunny")
    a = mc.info(path)
    b = __import__("json").loads(run_program("info", path, "--json").stdout)
    for d in (a, b):
        d.pop("seconds")
    assert a == b
    v, f, _ = mc.coarsen(*bunny, 300)
    c = mc.compare(bunny, (v, f), samples=5000)
    assert c["json_version"] == 1 and c["reference_file"] is None
    assert 0.5 < c["q_mean"] <= 1 and c["hausdorff_pct"] > 0
    assert c["topology"]["mesh"]["referenced_vertices"] == 300
    assert len(c["angle_histogram"]) == 6 and sum(c["angle_histogram"]) == len(f)
    assert len(c["valence_histogram"]) == 8 and sum(c["valence_histogram"]) == c["interior_vertices"]
    assert c["valence_histogram"][3] == round(c["pct_valence6_interior"] * c["interior_vertices"] / 100)


def test_meshio_round_trip(tmp_path, small):
    import meshio  # python3-meshio, installed by scripts/setup.sh
    v, f = small
    m = mc.to_meshio(v, f)
    m.write(tmp_path / "m.vtk")
    v2, f2 = mc.from_meshio(meshio.read(tmp_path / "m.vtk"))
    assert np.array_equal(v2, v) and np.array_equal(f2, f) and f2.dtype == np.int32  # as read() gives
    with pytest.raises(ValueError, match="outside 0 to"):
        mc.from_meshio(meshio.Mesh(v, [("triangle", f + len(v))]))
    quads = meshio.Mesh(np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0.0]]), [("quad", np.array([[0, 1, 2, 3]]))])
    assert mc.from_meshio(quads)[1].tolist() == [[0, 1, 2], [0, 2, 3]]
    with pytest.raises(ValueError):
        mc.from_meshio(meshio.Mesh(np.zeros((2, 3)), [("line", np.array([[0, 1]]))]))


def test_ctrl_c_cancels():
    # Python's own Ctrl-C handler, as in an interactive interpreter (a
    # process started in the background inherits SIGINT ignored)
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        ctrl_c_cancels()
    finally:
        signal.signal(signal.SIGINT, previous)


def ctrl_c_cancels():
    v, f = mc.demo(resolution=300)
    # Ctrl-C pressed every 0.1 s from the start, however fast this machine
    # runs, until the run has stopped
    stop = threading.Event()

    def press():
        while not stop.wait(0.1):
            _thread.interrupt_main()

    presser = threading.Thread(target=press)
    start = time.monotonic()
    raised = False
    try:
        presser.start()
        try:
            mc.coarsen(v, f, 20000)
        except KeyboardInterrupt:
            raised = True
            elapsed = time.monotonic() - start
        finally:
            stop.set()
            presser.join()
    except KeyboardInterrupt:
        pass  # a press that landed after the run had stopped
    try:
        presser.join()
        time.sleep(0.2)
    except KeyboardInterrupt:
        pass
    assert raised
    assert elapsed < 5
    # Ctrl-C twice: one KeyboardInterrupt from the run, after it has stopped
    # (the second lands in the run's wait, or here when the run was quicker)
    timers = [threading.Timer(t, _thread.interrupt_main) for t in (0.3, 0.31)]
    for t in timers:
        t.start()
    raised = 0
    try:
        try:
            mc.coarsen(v, f, 20000)
        except KeyboardInterrupt:
            raised += 1
        for t in timers:
            t.join()
        time.sleep(0.2)
    except KeyboardInterrupt:
        pass
    assert raised == 1
    assert len(mc.coarsen(*mc.demo(resolution=24), 20)[0]) == 20  # usable afterwards


STAGE_ORDER = ["clean", "budget", "refine", "init", "minimise", "adapt", "repair", "collapse", "place",
               "optimize"]


def test_progress_callable(bunny):
    """progress(stage, done) on this thread: shares only forward, in [0, 1],
    ending at 1, stages in the library's order (it sees the run's latest
    report as it polls: how many depends on the machine's speed); the same
    mesh as without it."""
    seen = []
    caller = threading.get_ident()

    def progress(stage, done):
        assert threading.get_ident() == caller
        seen.append((stage, done))

    v, f, _ = mc.coarsen(*bunny, 2000, progress=progress)
    v0, f0, _ = mc.coarsen(*bunny, 2000)
    assert np.array_equal(v, v0) and np.array_equal(f, f0)
    shares = [done for _, done in seen]
    assert shares == sorted(shares) and 0 <= shares[0] and shares[-1] == 1.0
    stages = [stage for stage, _ in seen]
    order = [STAGE_ORDER.index(stage) for stage in stages]
    assert order == sorted(order), stages
    assert len(seen) >= 2, seen


def test_progress_exception_cancels(bunny):
    """An exception raised by progress cancels the run and comes out."""

    class Stop(Exception):
        pass

    def progress(stage, done):
        if stage == "init":
            raise Stop(stage)

    with pytest.raises(Stop):
        mc.coarsen(*bunny, 2000, progress=progress)
    with pytest.raises(ValueError, match="progress"):
        mc.coarsen(*bunny, 2000, progress="yes")


def test_progress_bar(bunny, capsys):
    """progress=True: a tqdm bar on stderr (tqdm is installed for the
    tests: Debian's python3-tqdm), at 100% at the end."""
    import tqdm  # noqa: F401  (missing: this test fails, it does not skip)
    mc.coarsen(*bunny, 2000, progress=True)
    err = capsys.readouterr().err
    assert "meshcoarsen" in err and "100%" in err, err[-400:]


def test_lock_released_while_it_runs():
    v, f = mc.demo(resolution=160)
    done = threading.Event()
    outcome = []
    worker = threading.Thread(target=lambda: (outcome.append(mc.coarsen(v, f, 2000)), done.set()))
    gaps, last = [], time.monotonic()
    start = last
    worker.start()
    while not done.is_set():
        now = time.monotonic()
        gaps.append(now - last)
        last = now
    worker.join()
    assert len(outcome[0][0]) == 2000
    # with the lock held through the library's call, this thread would stand
    # still for whole steps of it (the longest is about half the run)
    duration = time.monotonic() - start
    assert duration > 0.3 and max(gaps) < 0.25 * duration, (duration, max(gaps))


def coarsen_in_worker(n):
    import meshcoarsen

    v, f = meshcoarsen.demo(resolution=24)
    return len(meshcoarsen.coarsen(v, f, n)[0])


def test_worker_processes():
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        assert pool.map(coarsen_in_worker, [10, 20, 30]) == [10, 20, 30]


def test_clusters_file(tmp_path, small):
    v, f, report = mc.coarsen(*small, 50, clusters=tmp_path / "c.ply")
    cv, cf = mc.read(tmp_path / "c.ply")
    assert len(cf) == report["refined_faces"] >= len(f)
    with pytest.raises(ValueError, match="ply"):
        mc.coarsen(*small, 50, clusters=tmp_path / "c.obj")
    with pytest.raises(OSError, match="no such folder"):  # before the run, not after it
        mc.coarsen(*small, 50, clusters=tmp_path / "missing" / "c.ply")


def test_report_page(tmp_path, small):
    v, f, report = mc.coarsen(*small, 50, report=tmp_path / "r.html")
    page = (tmp_path / "r.html").read_text()
    # self-contained: the pictures embedded, nothing fetched
    assert page.count("data:image/png;base64,") >= 3 and "http://" not in page and "https://" not in page
    assert page.count("<svg") >= 3  # the histograms of angles, Q and valence
    with pytest.raises(OSError, match="no such folder"):
        mc.coarsen(*small, 50, report=tmp_path / "missing" / "r.html")
    with pytest.raises(ValueError, match="html"):
        mc.coarsen(*small, 50, report=tmp_path / "r.ply")
    assert not (tmp_path / "missing").exists()


def test_return_map(small):
    v, f, report = mc.coarsen(*small, 50)
    assert "face_vertex" not in report
    mv, mf, mapped = mc.coarsen(*small, 50, return_map=True)
    assert np.array_equal(v, mv) and np.array_equal(f, mf)
    fv = mapped["face_vertex"]
    assert isinstance(fv, np.ndarray) and fv.dtype == np.int32 and fv.shape == (len(small[1]),)
    assert fv.min() >= -1 and fv.max() < 50
    assert (fv == -1).sum() == 0  # a clean, closed mesh: every face has a vertex
    # each face near its vertex: within a few cluster diameters
    cv, cf = small
    a, b, c = cv[cf[:, 0]], cv[cf[:, 1]], cv[cf[:, 2]]
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1).sum()
    d = 2 * np.sqrt(area / (np.pi * 50))
    assert np.linalg.norm((a + b + c) / 3 - mv[fv], axis=1).max() < 3.5 * d
    # a degenerate face and a small far component dropped at n = 4: -1
    faces = np.vstack([cf, [[cf[0, 0], cf[0, 0], cf[0, 1]]], cf[:20] + len(cv)])
    verts = np.vstack([cv, cv * 0.001 + 100])
    _, _, dirty = mc.coarsen(verts, faces, 5, return_map=True)
    fv = dirty["face_vertex"]
    assert fv.dtype == np.int32 and len(fv) == len(faces)
    assert fv[len(cf)] == -1 and (fv[len(cf) + 1 :] == -1).all() and (fv[: len(cf)] >= 0).all()


@pytest.fixture(scope="module")
def batch_inputs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("inputs")
    shutil.copyfile(mesh_path("bunny"), folder / "bunny.ply")
    shutil.copyfile(mesh_path("eight"), folder / "eight.ply")
    v, f = mc.demo(resolution=40)
    mc.write(folder / "demo.obj", v, f)
    (folder / "broken.ply").write_text("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n")
    return [str(folder / name) for name in ("bunny.ply", "broken.ply", "eight.ply", "demo.obj")]


def check_batch_lines(lines, inputs, outdir):
    by_name = {os.path.basename(line["input"]): line for line in lines}
    assert [line["input"] for line in lines] == inputs
    assert by_name["broken.ply"]["status"] == "error" and "broken.ply:3:" in by_name["broken.ply"]["error"]
    for name in ("bunny.ply", "eight.ply", "demo.obj"):
        line = by_name[name]
        assert line["status"] == "ok", line
        v, f = mc.read(os.path.join(outdir, name))  # the input's format, under its name
        assert len(v) == line["n"] and len(f) == line["faces"]
    assert not os.path.exists(os.path.join(outdir, "broken.ply"))


def test_batch_program_and_function(tmp_path, batch_inputs):
    outdir = tmp_path / "out"
    run = subprocess.run([PROGRAM, "batch", *batch_inputs, "-o", str(outdir), "-n", "5%", "--jobs", "2"],
                         capture_output=True, text=True)
    assert run.returncode == 1, run.stderr  # one bad file
    assert "2 failed" not in run.stderr and "1 failed" in run.stderr
    log = [json.loads(text) for text in (outdir / "batch.jsonl").read_text().splitlines()]
    assert len(log) == 4
    check_batch_lines(sorted(log, key=lambda line: batch_inputs.index(line["input"])), batch_inputs, str(outdir))
    # resumable: the done files are skipped, the bad one tried again
    lines = mc.batch(batch_inputs, outdir, 0.05)
    assert [line["status"] for line in lines] == ["skipped", "error", "skipped", "skipped"]
    good = [p for p in batch_inputs if "broken" not in p]
    again = subprocess.run([PROGRAM, "batch", *good, "-o", str(outdir), "-n", "5%", "-q"], capture_output=True, text=True)
    assert again.returncode == 0 and again.stderr == ""


def test_batch_progress_per_file_and_overall(tmp_path, batch_inputs):
    seen, ended = {}, []
    lock = threading.Lock()

    def file_progress(path, done, stage):
        with lock:
            seen.setdefault(path, []).append((done, stage))

    lines = mc.batch(batch_inputs, tmp_path / "out", 0.05, jobs=2, file_progress=file_progress,
                     progress=lambda done, total, line: ended.append((done, total, line["input"])))
    good = [p for p in batch_inputs if "broken" not in p]
    assert [line["status"] == "ok" for line in lines] == ["broken" not in p for p in batch_inputs]
    for path in good:  # each file's own shares, only forward, to 1
        shares = [done for done, _ in seen[path]]
        assert len(shares) > 5 and shares == sorted(shares) and shares[-1] == 1.0, shares
        assert {stage for _, stage in seen[path]} >= {"clean", "init", "optimize"}
    assert "broken.ply" not in " ".join(seen)  # it fails before its coarsening starts
    assert sorted(done for done, _, _ in ended) == [1, 2, 3, 4] and {t for _, t, _ in ended} == {4}
    # the terminal's line: overall share, files done, the running files' own
    out = io.StringIO()
    bar = mc._batch._Bar(2, out)
    bar.file("a.ply", 0.5, "init")
    bar.ended(1, 2, {"input": "b.ply"})
    assert " 75% 1/2 done  a.ply 50%" in out.getvalue(), out.getvalue()
    bar.ended(2, 2, {"input": "a.ply"})
    assert out.getvalue().split("\r")[-1].startswith("meshcoarsen batch [" + "#" * 24 + "] 100% 2/2 done")
    # what file_progress raises comes out of batch; no file starts after it
    def raising(path, done, stage):
        if done > 0.2:
            raise OSError("the terminal is gone")

    with pytest.raises(OSError, match="the terminal is gone"):
        mc.batch(good, tmp_path / "raised", 0.05, jobs=1, file_progress=raising)
    log = (tmp_path / "raised" / "batch.jsonl").read_text().splitlines()
    assert log == [], log  # the first file stopped, the others never started
    # a timeout still stops a run whose progress is read
    big = mesh_path("dragon")
    slow = mc.batch([big], tmp_path / "slow", 20000, timeout=0.5, file_progress=lambda *a: None)
    assert slow[0]["status"] == "timeout"


def test_batch_redoes_what_other_options_made(tmp_path, batch_inputs):
    good = [p for p in batch_inputs if "broken" not in p]
    outdir = tmp_path / "out"
    first = mc.batch(good, outdir, 100)
    assert [line["status"] for line in first] == ["ok"] * 3
    assert [line["status"] for line in mc.batch(good, outdir, 100, threads=1)] == ["skipped"] * 3
    # another n, or another option: made again, not taken for done
    again = mc.batch(good, outdir, 200)
    assert [line["status"] for line in again] == ["ok"] * 3 and all(line["n"] == 200 for line in again)
    assert len(mc.read(outdir / "bunny.ply")[0]) == 200
    assert [line["status"] for line in mc.batch(good, outdir, 200, seed=3)] == ["ok"] * 3


def test_batch_never_replaces_its_inputs(tmp_path):
    folder = tmp_path / "same"
    folder.mkdir()
    shutil.copyfile(mesh_path("eight"), folder / "eight.ply")
    before = (folder / "eight.ply").read_bytes()
    run = subprocess.run([PROGRAM, "batch", str(folder / "eight.ply"), "-o", str(folder), "-n", "100", "-q"],
                         capture_output=True, text=True)
    assert run.returncode == 1
    line = json.loads((folder / "batch.jsonl").read_text().splitlines()[-1])
    assert line["status"] == "error" and "replace the input" in line["error"]
    assert (folder / "eight.ply").read_bytes() == before


def test_batch_relative_paths_reach_workers_whole(tmp_path, batch_inputs, monkeypatch):
    monkeypatch.chdir(os.path.dirname(batch_inputs[0]))
    seen = []
    lines = mc.batch(["eight.ply"], os.path.relpath(tmp_path / "rel", os.getcwd()), 100,
                     progress=lambda done, total, line: seen.append(line))
    assert lines[0]["status"] == "ok" and lines[0]["input"] == "eight.ply"
    assert os.path.isabs(lines[0]["output"]) and os.path.exists(lines[0]["output"])
    # the same name in another folder is another file: not taken for done
    other = tmp_path / "elsewhere"
    other.mkdir()
    shutil.copyfile(mesh_path("bunny"), other / "eight.ply")
    monkeypatch.chdir(other)
    again = mc.batch(["eight.ply"], tmp_path / "rel", 100)
    assert again[0]["status"] == "ok" and again[0]["input_path"] == str(other / "eight.ply")


def test_batch_timeout(tmp_path):
    big = tmp_path / "big.ply"
    mc.write(big, *mc.demo(resolution=300))
    start = time.monotonic()
    lines = mc.batch([big], tmp_path / "out", 20000, timeout=0.5)
    assert lines[0]["status"] == "timeout" and time.monotonic() - start < 10
    assert not (tmp_path / "out" / "big.ply").exists()
    with pytest.raises(ValueError, match="unknown option"):
        mc.batch([big], tmp_path / "out", 10, colour="red")
    # the options checked by the library before any file is run, with its message
    with pytest.raises(ValueError, match=r"^relax takes a whole number of rounds from 0 \(none\) to 100, not '101'$"):
        mc.batch([big], tmp_path / "never", 10, relax=101)
    assert not (tmp_path / "never").exists()
    with pytest.raises(ValueError, match="'0'"):  # n too, before any file
        mc.batch([big], tmp_path / "never", 0)
    assert not (tmp_path / "never").exists()
    run = subprocess.run([PROGRAM, "batch", str(big), "-o", str(tmp_path / "never"), "-n", "10", "--sharp", "200"],
                         capture_output=True, text=True)
    assert run.returncode == 2 and "--sharp takes an angle in degrees from 0 (none) to 180, not '200'" in run.stderr
    assert not (tmp_path / "never").exists()
    usage = subprocess.run([sys.executable, "-m", "meshcoarsen", "batch", "--help"], capture_output=True,
                           text=True).stdout
    assert all("[%s %s]" % (e["flag"], e["value_name"]) in usage for e in mc.coarsen_options())


def test_batch_on_a_dask_cluster(tmp_path, batch_inputs):
    import distributed  # python3-distributed, installed by scripts/setup.sh
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            lines = mc.batch(batch_inputs, tmp_path / "out", 0.05, client=client)
    check_batch_lines(lines, batch_inputs, str(tmp_path / "out"))


def test_render(tmp_path, small):
    v, f = small
    coarse = mc.coarsen(v, f, 100)
    mc.render(tmp_path / "a.png", (v, f), coarse[:2], labels=[None, np.arange(len(coarse[1]))], size=(200, 150))
    data = (tmp_path / "a.png").read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[16:24] == (400).to_bytes(4, "big") + (150).to_bytes(4, "big")
    program = tmp_path / "b.png"
    mc.write(tmp_path / "v.ply", v, f)
    mc.write(tmp_path / "c.ply", *coarse[:2])
    run_program("render", str(tmp_path / "v.ply"), str(program), "--compare", str(tmp_path / "c.ply"),
                "--size", "200x150", "-q")
    mc.render(tmp_path / "c.png", tmp_path / "v.ply", tmp_path / "c.ply", size=(200, 150))
    assert (tmp_path / "c.png").read_bytes() == program.read_bytes()
    with pytest.raises(ValueError, match="one per face"):
        mc.render(tmp_path / "d.png", (v, f), labels=[np.arange(3)])
    for size in ((4, 4), (-5, 100), (0, 0), (200.5, 100), (200,)):
        with pytest.raises(ValueError, match="16 to 8192|width, height"):
            mc.render(tmp_path / "d.png", (v, f), size=size)
    assert not (tmp_path / "d.png").exists()
