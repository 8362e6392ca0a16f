"""The package on four threads at once: compare() and coarsen(...,
report=PATH.html) from four `threading` threads, released together, each on
one of four real meshes, give what the same calls give made one after the
other: the arrays bit for bit, the report and compare dicts equal but for
their seconds, and the report pages the same bytes but for their seconds.
(The library releases the interpreter's lock while it runs, so the four run
in C at the same time; tests/test_threads.c does the same in C, also under
ThreadSanitizer.) Run like test_python.py (MCO_DATA_DIR: the real meshes; a
missing one fails)."""

import os
import re
import threading

import pytest

import meshcoarsen as mc

DATA = os.environ.get("MCO_DATA_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "build", "data"))
MESHES = ("bunny", "fandisk", "cheese", "armadillo_26k")
COARSE_N, N, SAMPLES = 200, 500, 20000


def mesh_path(name):
    path = os.path.join(DATA, "meshes", name + ".ply")
    assert os.path.isfile(path), "missing real mesh %s (scripts/meshes.py assembles them)" % path
    return path


def without_seconds(value):
    """The dict (or list) with every "seconds" key taken out, at any depth."""
    if isinstance(value, dict):
        return {k: without_seconds(v) for k, v in value.items() if k != "seconds"}
    if isinstance(value, list):
        return [without_seconds(v) for v in value]
    return value


def page_without_seconds(page):
    page = re.sub(rb"<tr><th>seconds</th><td>.*?</td></tr>", b"", page)
    return re.sub(rb'<div class="key"><b>[0-9.]+ s</b>to coarsen</div>', b"", page)


@pytest.fixture(scope="module")
def subjects():
    out = []
    for name in MESHES:
        v, f = mc.read(mesh_path(name))
        cv, cf, _ = mc.coarsen(v, f, COARSE_N)
        out.append((name, v, f, cv, cf))
    return out


def job(subject, page_path):
    name, v, f, cv, cf = subject
    measures = mc.compare((v, f), (cv, cf), samples=SAMPLES)
    ov, of, report = mc.coarsen(v, f, N, report=page_path)
    with open(page_path, "rb") as page:
        html = page.read()
    os.remove(page_path)
    return measures, ov, of, report, html


def test_four_threads_give_what_one_gives(tmp_path, subjects):
    alone = [job(s, str(tmp_path / ("alone-%d.html" % i))) for i, s in enumerate(subjects)]

    barrier = threading.Barrier(len(subjects))
    results, errors = [None] * len(subjects), []

    def run(i):
        try:
            barrier.wait()
            results[i] = job(subjects[i], str(tmp_path / ("thread-%d.html" % i)))
        except BaseException as e:  # reported below, in the test's thread
            errors.append((i, e))

    threads = [threading.Thread(target=run, args=(i,), name="test-%d" % i) for i in range(len(subjects))]
    for t in threads:
        t.start()
    for t in threads:
        t.join(600)
    assert not any(t.is_alive() for t in threads), "a thread did not end in 10 minutes"
    assert not errors, errors

    for (name, *_), mine, theirs in zip(subjects, results, alone):
        measures, ov, of, report, html = mine
        e_measures, e_ov, e_of, e_report, e_html = theirs
        assert ov.dtype == e_ov.dtype and ov.shape == e_ov.shape and ov.tobytes() == e_ov.tobytes(), name
        assert of.dtype == e_of.dtype and of.shape == e_of.shape and of.tobytes() == e_of.tobytes(), name
        assert len(ov) == N, name
        assert "seconds" in report and "seconds" in measures
        assert without_seconds(report) == without_seconds(e_report), name
        assert without_seconds(measures) == without_seconds(e_measures), name
        assert b"<tr><th>seconds</th>" in html
        assert page_without_seconds(html) == page_without_seconds(e_html), name
