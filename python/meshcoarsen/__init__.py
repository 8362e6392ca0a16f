"""meshcoarsen: a uniform triangle mesh of exactly n vertices from a dense,
irregular one, by discrete constrained centroidal Voronoi tessellation of its
faces (the C library libmeshcoarsen, through cffi).

    import meshcoarsen
    vertices, faces = meshcoarsen.read("scan.ply")
    v, f, report = meshcoarsen.coarsen(vertices, faces, 2000)
    meshcoarsen.write("scan_2000.ply", v, f)
    print(meshcoarsen.compare((vertices, faces), (v, f))["q_mean"])

Arrays in: any (N, 3) real array of vertices and (M, 3) integer array of
faces, of any dtype and memory layout. Arrays out: float64 vertices and
int32 faces. Reports are the program's JSON objects as dictionaries
(docs/json.md). Bad arrays raise ValueError naming what and where; files
that cannot be read raise OSError or ValueError with the file, the line or
byte offset and what was wrong.
"""

import json
import numbers
import os
import sys
import threading
import time

import numpy as np

from . import _options
from ._binding import constants, ffi, json_version, lib, version
from ._batch import batch

__version__ = version
__all__ = [
    "MeshcoarsenError",
    "batch",
    "coarsen",
    "coarsen_options",
    "compare",
    "demo",
    "from_meshio",
    "info",
    "read",
    "render",
    "to_meshio",
    "write",
    "json_version",
]


class MeshcoarsenError(RuntimeError):
    """The library could not reach what it guarantees (a bug: please report
    it with the input)."""


def _result_name(r):
    return ffi.string(lib.mco_result_name(r)).decode()


def _raise_for(r, message):
    if r == lib.MCO_ERROR_OUT_OF_MEMORY:
        raise MemoryError(message)
    if r in (lib.MCO_ERROR_OPEN, lib.MCO_ERROR_READ, lib.MCO_ERROR_WRITE):
        raise OSError(message)
    if r == lib.MCO_ERROR_CANCELLED:
        raise KeyboardInterrupt(message)
    if r == lib.MCO_ERROR_INTERNAL:
        raise MeshcoarsenError(message)
    raise ValueError(message)


def _file_error(r, error):
    buf = ffi.new("char[]", 1600)
    lib.mco_error_format(error, buf, len(buf))
    _raise_for(r, ffi.string(buf).decode("utf-8", "replace"))


def _path(path):
    if not isinstance(path, (str, bytes, os.PathLike)):
        raise TypeError("a path (str, bytes or os.PathLike) is needed, not %s" % type(path).__name__)
    return os.fsencode(path)


def _unsigned(value, name):
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or not 0 <= value < 2**64:
        raise ValueError("%s must be a whole number from 0 to 2^64 - 1, not %r" % (name, value))
    return int(value)


# ---- arrays <-> the library's meshes ----


class _Mesh:
    """An mco_mesh over numpy arrays (kept alive with it)."""

    def __init__(self, vertices, faces, what="mesh"):
        v = np.asarray(vertices)
        f = np.asarray(faces)
        if v.ndim != 2 or v.shape[1] != 3:
            raise ValueError("%s: vertices must be an (N, 3) array, not of shape %s" % (what, v.shape))
        if f.ndim != 2 or f.shape[1] != 3:
            raise ValueError("%s: faces must be an (M, 3) array, not of shape %s" % (what, f.shape))
        if v.dtype == np.bool_ or not (np.issubdtype(v.dtype, np.integer) or np.issubdtype(v.dtype, np.floating)):
            raise ValueError("%s: vertices must be real numbers, not %s" % (what, v.dtype))
        if f.dtype == np.bool_ or not np.issubdtype(f.dtype, np.integer):
            raise ValueError("%s: faces must be integers, not %s" % (what, f.dtype))
        if len(v) == 0 or len(f) == 0:
            raise ValueError("%s: %s" % (what, "no vertices" if len(v) == 0 else "no faces"))
        if len(v) >= 0xFFFFFFFF or len(f) >= 0xFFFFFFFF:
            raise ValueError("%s: more than 2^32 - 2 vertices or faces" % what)
        v = np.ascontiguousarray(v, dtype=np.float64)
        bad = ~np.isfinite(v)
        if bad.any():
            row, col = np.argwhere(bad)[0]
            raise ValueError(
                "%s: vertex %d has a coordinate that is not finite (%s in column %d)"
                % (what, row, v[row, col], col)
            )
        low, high = f.min(), f.max()
        if low < 0 or high >= len(v):
            wrong = np.argwhere((f < 0) | (f >= len(v)))[0]
            raise ValueError(
                "%s: face %d refers to vertex %d, but the vertices are 0 to %d"
                % (what, wrong[0], f[wrong[0], wrong[1]], len(v) - 1)
            )
        f = np.ascontiguousarray(f, dtype=np.uint32)
        self.vertices, self.faces = v, f
        self.c = ffi.new("mco_mesh *")
        self.c.vertex_count = len(v)
        self.c.face_count = len(f)
        self.c.positions = ffi.cast("double *", ffi.from_buffer(v))
        self.c.indices = ffi.cast("uint32_t *", ffi.from_buffer(f))


def _folder_writable(path):
    """OSError now, not after a run, when the folder of `path` is missing
    or cannot be written."""
    folder = os.path.dirname(path) or b"."
    if not os.access(folder, os.W_OK | os.X_OK):
        raise OSError(
            "%s: cannot write: %s (in folder %s)"
            % (os.fsdecode(path), "no such folder" if not os.path.isdir(folder) else "not writable",
               os.fsdecode(folder))
        )


def _arrays(mesh):
    """Copies of a library-owned mesh's arrays; frees the mesh."""
    try:
        nv, nf = mesh.vertex_count, mesh.face_count
        v = np.frombuffer(ffi.buffer(mesh.positions, 8 * 3 * nv), dtype=np.float64).reshape(nv, 3).copy()
        f = np.frombuffer(ffi.buffer(mesh.indices, 4 * 3 * nf), dtype=np.uint32).reshape(nf, 3)
        f = f.astype(np.int32 if nv < 2**31 else np.int64)
        return v, f
    finally:
        lib.mco_mesh_free(mesh)


def _as_mesh(source, what):
    """A _Mesh from a (vertices, faces) pair or a file."""
    if isinstance(source, (str, bytes, os.PathLike)):
        return _Mesh(*read(source), what=what)
    try:
        vertices, faces = source
    except (TypeError, ValueError):
        raise TypeError("%s: a (vertices, faces) pair or a path is needed" % what) from None
    return _Mesh(vertices, faces, what=what)


def _take_string(pointer):
    if pointer == ffi.NULL:
        raise MemoryError("out of memory")
    try:
        return ffi.string(pointer).decode("utf-8")
    finally:
        lib.mco_free(pointer)


# ---- files ----


def read(path):
    """The mesh in `path` (PLY, OBJ, OFF or STL, each possibly .gz) as
    (vertices float64 (N, 3), faces int32 (M, 3)), polygons as fans."""
    mesh = ffi.new("mco_mesh *")
    error = ffi.new("mco_error *")
    r = lib.mco_read(_path(path), mesh, error)
    if r != lib.MCO_OK:
        _file_error(r, error)
    return _arrays(mesh)


def write(path, vertices, faces, ascii=False):
    """Writes the mesh to `path` in the format of its extension (.ply, .obj,
    .off, .stl, each possibly .gz), through a temporary file renamed into
    place: a failure leaves no partial file and never damages an old one."""
    m = _Mesh(vertices, faces)
    options = ffi.new("mco_write_options *")
    options.ascii = 1 if ascii else 0
    error = ffi.new("mco_error *")
    r = lib.mco_write(_path(path), m.c, options, error)
    if r != lib.MCO_OK:
        _file_error(r, error)


def demo(resolution=constants["MCO_DEFAULT_DEMO_RESOLUTION"], seed=0):
    """The built-in test surface: closed, genus 2, triangulated like a scan
    (about 8.7 resolution^2 faces; resolution 16 to 800)."""
    low, high = constants["MCO_MIN_DEMO_RESOLUTION"], constants["MCO_MAX_DEMO_RESOLUTION"]
    if not isinstance(resolution, numbers.Integral) or not low <= resolution <= high:
        raise ValueError("resolution must be a whole number from %d to %d, not %r" % (low, high, resolution))
    options = ffi.new("mco_demo_options *")
    options.resolution = int(resolution)
    options.seed = _unsigned(seed, "seed")
    mesh = ffi.new("mco_mesh *")
    r = lib.mco_demo_mesh(options, mesh)
    if r != lib.MCO_OK:
        _raise_for(r, "demo: %s" % ffi.string(lib.mco_result_string(r)).decode())
    return _arrays(mesh)


# ---- reports ----


def info(source, weld_tolerance=None):
    """Statistics of a mesh as read and after clean-up, its components and
    what the clean-up did: the dict of `meshcoarsen info --json`. `source`
    is a path or a (vertices, faces) pair; weld_tolerance is coarsen's
    (None: the library's default, bit-identical positions only)."""
    scratch = ffi.new("mco_coarsen_options *")
    _options.set_options(scratch, {"weld_tolerance": weld_tolerance})
    clean = ffi.addressof(scratch, "clean")
    seconds = ffi.new("mco_info_seconds *")
    path = ffi.NULL
    if isinstance(source, (str, bytes, os.PathLike)):
        start = time.monotonic()
        m = _Mesh(*read(source))
        seconds.read = time.monotonic() - start
        path = _path(source)
    else:
        m = _as_mesh(source, "info")
    as_read = ffi.new("mco_mesh_stats *")
    start = time.monotonic()
    r = lib.mco_mesh_stats_compute(m.c, as_read)
    seconds.stats = time.monotonic() - start
    cleaned = ffi.new("mco_mesh *")
    report = ffi.new("mco_clean_report *")
    start = time.monotonic()
    if r == lib.MCO_OK:
        r = lib.mco_clean(m.c, clean, cleaned, report)
        lib.mco_mesh_free(cleaned)
    seconds.clean = time.monotonic() - start
    try:
        if r not in (lib.MCO_OK, lib.MCO_ERROR_EMPTY):  # an empty result is described as such
            _raise_for(r, "info: %s" % ffi.string(lib.mco_result_string(r)).decode())
        return json.loads(_take_string(lib.mco_info_json(path, as_read, report, clean, seconds)))
    finally:
        lib.mco_clean_report_free(report)


def compare(reference, mesh, samples=constants["MCO_DEFAULT_COMPARE_SAMPLES"],
            seed=constants["MCO_DEFAULT_COMPARE_SEED"]):
    """Quality of `mesh` (Q, angles, valence, self-intersections), two-sided
    Hausdorff and RMS distances to `reference` in % of its diagonal, and the
    topology of both: the dict of `meshcoarsen compare --json`. Each is a
    (vertices, faces) pair or a path. samples: points a side (the library's
    MCO_DEFAULT_COMPARE_SAMPLES unless given, as the program's)."""
    low, high = constants["MCO_MIN_COMPARE_SAMPLES"], constants["MCO_MAX_COMPARE_SAMPLES"]
    if isinstance(samples, bool) or not isinstance(samples, numbers.Integral) or not low <= samples <= high:
        raise ValueError("samples must be a whole number from %d to %d, not %r" % (low, high, samples))
    a, b = _as_mesh(reference, "reference"), _as_mesh(mesh, "mesh")
    result = ffi.new("mco_compare_result *")
    start = time.monotonic()
    r = lib.mco_compare(a.c, b.c, int(samples), _unsigned(seed, "seed"), result)
    seconds = time.monotonic() - start
    if r != lib.MCO_OK:
        _raise_for(r, "compare: %s" % ffi.string(lib.mco_result_string(r)).decode())
    names = [_path(x) if isinstance(x, (str, bytes, os.PathLike)) else ffi.NULL for x in (reference, mesh)]
    return json.loads(_take_string(lib.mco_compare_json(result, a.c, b.c, names[0], names[1], seconds)))


# ---- coarsening ----


def coarsen_options():
    """The options coarsen() takes by keyword, as the library's table gives
    them (the program's coarsen options, `meshcoarsen --help`): one dict
    each with its "keyword" (min_handle), the program's "flag"
    (--min-handle), "kind" ("seed", "count", "real" or "choice"), "help",
    "default", and "min", "max" and "min_meaning" or "choices"."""
    return [dict(entry) for entry in _options.KEYWORDS.values()]


class _Bar:
    """progress=True: a tqdm bar where tqdm is installed, else one line on
    stderr written again in place (nothing where stderr is not a terminal)."""

    def __init__(self):
        try:
            from tqdm import tqdm
        except ImportError:
            tqdm = None
        self.tqdm = tqdm(total=100, unit="%", bar_format="{desc} {percentage:3.0f}%|{bar}| "
                         "{elapsed}<{remaining}") if tqdm else None
        self.terminal = sys.stderr.isatty()
        self.start = time.monotonic()

    def __call__(self, stage, done):
        if self.tqdm is not None:
            self.tqdm.set_description_str("meshcoarsen: %-9s" % stage, refresh=False)
            self.tqdm.update(100 * done - self.tqdm.n)
        elif self.terminal:
            spent = time.monotonic() - self.start
            left = " about %.0f s left" % (spent * (1 - done) / done) if 0.05 <= done < 1 else ""
            sys.stderr.write("\rmeshcoarsen: %-9s %3d%%  %.0f s%-22s" % (stage, 100 * done, spent, left))
            sys.stderr.flush()

    def close(self):
        if self.tqdm is not None:
            self.tqdm.close()
        elif self.terminal:
            sys.stderr.write("\n")


def coarsen(vertices, faces, n, *, clusters=None, report=None, return_map=False, progress=None,
            **options):
    """A mesh of exactly n vertices, manifold, oriented like the input:
    (vertices float64 (n, 3), faces int32 (M, 3), report dict).

    n: an int is the vertex count; a float in (0, 1] a share of the cleaned
    input's vertices. The options are the program's (`meshcoarsen coarsen
    --help`), by its long names with _ for -, from the library's table
    (coarsen_options()); only those given reach the library, which checks
    them and fills in its defaults (None: not given). A name it does not
    know or a value out of range raises ValueError with its message:

    {options}

    clusters (a .ply path: the clustered input with each face's cluster),
    report (an .html path: the page of `coarsen --report`; both folders are
    checked before the run). The report is the dict of `coarsen --json`
    (docs/json.md), with file names None. With return_map=True it also has
    "face_vertex": a numpy int32 array of len(faces), for each input face
    the output vertex whose cluster holds it (to pool per-face features
    onto the coarse vertices), -1 where the face has none (a degenerate
    face, or one of a component dropped for the vertex budget); the mesh
    is the same as without it. A vertex count out of range raises
    ValueError with the range; Ctrl-C cancels (KeyboardInterrupt). The
    interpreter's lock is released while it runs.

    progress: a callable progress(stage, done), called on this thread as
    the run goes with the stage's name and the share of the run done (0 to
    1, only forward, 1 at the end); an exception it raises cancels the run
    and is raised here. progress=True shows a tqdm bar (where tqdm is
    installed; else a line on stderr, where it is a terminal)."""
    m = _Mesh(vertices, faces, what="coarsen")
    o = ffi.new("mco_coarsen_options *")
    if isinstance(n, str) or isinstance(n, bool) or not isinstance(n, numbers.Real):
        raise ValueError("n must be a vertex count (int) or a share in (0, 1] (float), not %r" % (n,))
    n_text = _options.n_text(n)
    _options.set_option(o, "n", n_text)
    _options.set_options(o, options)
    if clusters is not None:
        clusters = _path(clusters)
        if lib.mco_format_from_path(clusters, ffi.NULL) != lib.MCO_FORMAT_PLY:
            raise ValueError("clusters writes a .ply file, not %r" % (os.fsdecode(clusters),))
        _folder_writable(clusters)
        o.keep_clusters = 1
    if report is not None:
        report = _path(report)
        if not report.lower().endswith((b".html", b".htm")):
            raise ValueError("report writes an .html page, not %r" % (os.fsdecode(report),))
        _folder_writable(report)
        o.keep_clusters = 1
    page = report
    o.keep_face_vertex = 1 if return_map else 0

    cancel = threading.Event()
    latest = {}  # the run's last report, for this thread's progress()

    @ffi.callback("int(void *, const char *, double)")
    def on_progress(user, stage, done):
        latest["now"] = (ffi.string(stage).decode(), done)
        return 1 if cancel.is_set() else 0

    if progress is False:
        progress = None
    bar = _Bar() if progress is True else None
    if bar is not None:
        progress = bar
    elif progress is not None and not callable(progress):
        raise ValueError("progress is a callable progress(stage, done) or True, not %r" % (progress,))
    told = [None]

    def tell():
        now = latest.get("now")
        if progress is None or now is None or now == told[0]:
            return
        told[0] = now
        progress(now[0], now[1])

    o.progress = on_progress
    output = ffi.new("mco_mesh *")
    report = ffi.new("mco_coarsen_report *")
    outcome = {}
    finished = threading.Event()

    def run():
        try:
            start = time.monotonic()
            outcome["result"] = lib.mco_coarsen(m.c, o, output, report)
            outcome["seconds"] = time.monotonic() - start
        finally:
            finished.set()

    # the run goes on in a thread of its own, so that this one can take
    # Ctrl-C (KeyboardInterrupt) at any moment and cancel it; the arrays and
    # structs it uses live until it has returned, whatever arrives meanwhile
    # (its end is told by an event of its own: a join interrupted by Ctrl-C
    # may later return before the thread has ended)
    worker = threading.Thread(target=run, name="meshcoarsen", daemon=True)
    try:
        worker.start()
        while not finished.wait(0.05):
            tell()
        tell()
    except BaseException:
        cancel.set()
        while worker.ident is not None and not finished.is_set():
            try:
                finished.wait(0.05)
            except KeyboardInterrupt:
                pass  # a second Ctrl-C: still waiting for the cancelled run
        lib.mco_coarsen_report_free(report)
        if outcome.get("result") == lib.MCO_OK:
            lib.mco_mesh_free(output)
        raise
    finally:
        if bar is not None:
            bar.close()
    r = outcome["result"]
    try:
        if r != lib.MCO_OK:
            if r == lib.MCO_ERROR_RANGE:
                raise ValueError(
                    "n=%s is out of range: this mesh takes %d to %d vertices"
                    % (n_text, report.n_min, report.n_max)
                )
            stage = ffi.string(report.stage).decode() if report.stage != ffi.NULL else "coarsen"
            _raise_for(r, "coarsen: %s (stage %s)" % (ffi.string(lib.mco_result_string(r)).decode(), stage))
        if clusters is not None:
            options = ffi.new("mco_write_options *")
            options.face_labels = report.face_cluster
            error = ffi.new("mco_error *")
            w = lib.mco_write(clusters, ffi.addressof(report, "clusters"), options, error)
            if w != lib.MCO_OK:
                lib.mco_mesh_free(output)
                _file_error(w, error)
        extras = ffi.new("mco_coarsen_json_extras *")
        keep = ffi.new("char[]", n_text.encode())
        extras.n_text = keep
        extras.seconds_total = outcome["seconds"]
        text = lib.mco_coarsen_json(report, o, output, extras)
        if text == ffi.NULL:
            lib.mco_mesh_free(output)
            raise MemoryError("out of memory")
        report_dict = json.loads(_take_string(text))
        if page is not None:
            error = ffi.new("mco_error *")
            w = lib.mco_write_report_html(page, m.c, output, report, o, extras, error)
            if w != lib.MCO_OK:
                lib.mco_mesh_free(output)
                _file_error(w, error)
        if return_map:
            count = report.face_vertex_count
            face_vertex = np.empty(count, dtype=np.int32)
            if count:
                ffi.memmove(ffi.from_buffer(face_vertex), report.face_vertex, 4 * count)
            report_dict["face_vertex"] = face_vertex  # 0xffffffff reads as -1
        v, f = _arrays(output)
        return v, f, report_dict
    finally:
        lib.mco_coarsen_report_free(report)


if coarsen.__doc__:  # the options' lines from the library's table (none under python -OO)
    coarsen.__doc__ = coarsen.__doc__.replace(
        "{options}", "\n    ".join(_options.describe(entry) for entry in _options.KEYWORDS.values()))


# ---- pictures ----


def render(path, *meshes, labels=None,
           size=(constants["MCO_DEFAULT_RENDER_WIDTH"], constants["MCO_DEFAULT_RENDER_HEIGHT"]), edges=True):
    """Draws the meshes (each a (vertices, faces) pair or a path) side by
    side into the PNG `path`, flat-shaded at one scale, as `meshcoarsen
    render` does; `size` is each view's (width, height), 16 to 8192 pixels;
    `labels` (one per mesh, None or a label per face, such as the clusters)
    colours the faces by label."""
    if not meshes or len(meshes) > constants["MCO_MAX_RENDER_MESHES"]:
        raise ValueError("render: 1 to %d meshes, not %d" % (constants["MCO_MAX_RENDER_MESHES"], len(meshes)))
    views = [_as_mesh(m, "render") for m in meshes]
    try:
        width, height = size
    except (TypeError, ValueError):
        raise ValueError("render: size must be (width, height), not %r" % (size,)) from None
    for value in (width, height):
        low, high = constants["MCO_MIN_RENDER_SIZE"], constants["MCO_MAX_RENDER_SIZE"]
        if isinstance(value, bool) or not isinstance(value, numbers.Integral) or not low <= value <= high:
            raise ValueError("render: size must be whole pixels from %d to %d (of each view), not %r"
                             % (low, high, size))
    options = ffi.new("mco_render_options *")
    options.width, options.height, options.no_edges = int(width), int(height), 0 if edges else 1
    pointers = ffi.new("mco_mesh *[]", [v.c for v in views])
    kept, label_pointers = [], ffi.new("uint32_t *[]", len(views))
    for i, view in enumerate(views):
        if labels is None or labels[i] is None:
            continue
        face_labels = np.ascontiguousarray(labels[i], dtype=np.uint32)
        if face_labels.shape != (len(view.faces),):
            raise ValueError("render: labels of mesh %d must be one per face (%d), not of shape %s"
                             % (i, len(view.faces), face_labels.shape))
        kept.append(face_labels)
        label_pointers[i] = ffi.cast("uint32_t *", ffi.from_buffer(face_labels))
    error = ffi.new("mco_error *")
    r = lib.mco_render_png(_path(path), pointers, label_pointers, len(views), options, error)
    if r != lib.MCO_OK:
        _file_error(r, error)


# ---- meshio ----


def to_meshio(vertices, faces):
    """A meshio.Mesh of the triangles (meshio writes every format it knows)."""
    import meshio

    m = _Mesh(vertices, faces)
    return meshio.Mesh(m.vertices.copy(), [("triangle", m.faces.astype(np.int64))])


def from_meshio(mesh):
    """(vertices, faces) of a meshio.Mesh: its triangles, and its quads and
    polygons as fans (other cells are left out); ValueError when it has no
    surface cell."""
    vertices = np.asarray(mesh.points, dtype=np.float64)
    if vertices.ndim != 2 or vertices.shape[1] not in (2, 3):
        raise ValueError("from_meshio: points must be (N, 3), not of shape %s" % (vertices.shape,))
    if vertices.shape[1] == 2:
        vertices = np.hstack([vertices, np.zeros((len(vertices), 1))])
    blocks = []
    for block in mesh.cells:
        data = np.asarray(block.data)
        if block.type == "triangle" or block.type == "quad" or block.type.startswith("polygon"):
            if data.ndim != 2 or data.shape[1] < 3:
                continue
            for k in range(1, data.shape[1] - 1):  # fans
                blocks.append(np.stack([data[:, 0], data[:, k], data[:, k + 1]], axis=1))
    if not blocks:
        raise ValueError("from_meshio: the mesh has no triangles, quads or polygons")
    if len(vertices) > np.iinfo(np.int32).max:
        raise ValueError("from_meshio: %d points, more than int32 faces can index" % len(vertices))
    faces = np.concatenate(blocks).astype(np.int64)
    if faces.size and (faces.min() < 0 or faces.max() >= len(vertices)):
        bad = int(np.argmax((faces < 0).any(axis=1) | (faces >= len(vertices)).any(axis=1)))
        raise ValueError("from_meshio: triangle %d refers to a vertex outside 0 to %d"
                         % (bad, len(vertices) - 1))
    return vertices, faces.astype(np.int32)
