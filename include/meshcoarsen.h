/*
 * meshcoarsen: coarsen a dense, irregular triangle mesh into a uniform mesh
 * with exactly n vertices by discrete constrained centroidal Voronoi
 * tessellation (CCVT) of its faces.
 *
 * This is the one public header of the library. Everything the library can do
 * is declared and documented here; the rest of src/ is private.
 *
 * Conventions (after meshoptimizer, zstd and cgltf):
 * - Every public name starts with mco_ (types, functions) or MCO_ (macros).
 * - Functions that can fail return an mco_result; MCO_OK (0) is success.
 *   mco_result_string() names a result. Functions that read files also fill
 *   an optional, caller-owned mco_error with the file, the line or byte
 *   offset and what was wrong.
 * - Option structs are valid when zero-initialised; 0 means "the default" for
 *   every field, and each field documents its range.
 * - What a function allocates, the matching _free releases; _free(NULL) and
 *   freeing a zeroed struct are no-ops.
 * - The library never prints and never exits.
 * - Indices are 32-bit: a mesh holds fewer than 2^32 - 1 vertices and faces.
 * - Threads: every function may run at the same time as any other, on any
 *   number of threads, on different data. The library keeps no state
 *   between calls (no static buffers: errors go to the caller's mco_error)
 *   but two things made once for the whole process and never changed
 *   after: the C locale its number parsing uses (made at the first parse)
 *   and the counters of the tests' allocation-failure hook (atomic). It
 *   changes nothing process-wide (no locale, umask, signal handler,
 *   environment or working folder) but in mco_tune_allocator, which exists
 *   to tune the process's allocator and is best called before other
 *   threads allocate. What a call only reads (a const argument: an input
 *   mesh, options, a report being formatted) may be shared by calls
 *   running at once; what a call writes (an output mesh or report, a mesh
 *   it takes over, a file) must not be used by another call meanwhile; two
 *   calls writing one path at once leave one of their files, whole. The
 *   progress callback runs on the thread that called mco_coarsen. On large
 *   meshes some functions work on threads of their own (as a `threads`
 *   option says, else on the machine's cores, at most
 *   MCO_DEFAULT_THREADS_CAP), all ended before they return; results never
 *   depend on them. tests/test_threads.c checks this, also under
 *   ThreadSanitizer.
 */
#ifndef MESHCOARSEN_H
#define MESHCOARSEN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Marks the library's public functions: the shared library exports these
   and nothing else. */
#if defined(__GNUC__)
#define MCO_API __attribute__((visibility("default")))
#else
#define MCO_API
#endif

#define MCO_VERSION_MAJOR 0
#define MCO_VERSION_MINOR 1
#define MCO_VERSION_PATCH 0
#define MCO_VERSION_STRING "0.1.0"

/* Version of the library actually linked, as "MAJOR.MINOR.PATCH". */
MCO_API const char *mco_version(void);

/* Seconds on a monotonic clock: the clock every seconds figure of the
   reports is read from, for a program's own timings beside them. */
MCO_API double mco_seconds(void);

/* ------------------------------------------------------------------------ */
/* Results and errors                                                        */
/* ------------------------------------------------------------------------ */

typedef enum mco_result {
  MCO_OK = 0,
  MCO_ERROR_INVALID_ARGUMENT, /* a caller's argument or option is out of range */
  MCO_ERROR_UNKNOWN_FORMAT,   /* the file name's extension names no supported format */
  MCO_ERROR_OPEN,             /* the file cannot be opened (missing, a directory, no permission) */
  MCO_ERROR_READ,             /* an I/O error while reading */
  MCO_ERROR_PARSE,            /* the content is malformed, truncated or inconsistent */
  MCO_ERROR_OUT_OF_MEMORY,    /* an allocation failed */
  MCO_ERROR_WRITE,            /* the output could not be written or renamed into place */
  MCO_ERROR_EMPTY,            /* no face is left (after reading or clean-up) */
  MCO_ERROR_TOO_LARGE,        /* more than 2^32 - 2 vertices or faces */
  MCO_ERROR_RANGE,     /* the vertex count asked for is below the minimum or above the limit */
  MCO_ERROR_CANCELLED, /* the progress callback asked to stop */
  MCO_ERROR_INTERNAL,  /* a step could not reach what it guarantees (a bug: please report) */
  MCO_RESULT_COUNT
} mco_result;

/* A short, constant, lowercase description of a result ("parse error", ...). */
MCO_API const char *mco_result_string(mco_result result);
/* The result's name as in this header ("MCO_ERROR_RANGE"), for reports. */
MCO_API const char *mco_result_name(mco_result result);

/* Details of a failure, filled by the functions that take one (optional). */
typedef struct mco_error {
  mco_result code;
  char file[512];    /* the file involved, or "" */
  int64_t line;      /* 1-based line for text formats, 0 when not known */
  int64_t offset;    /* byte offset (in the decompressed stream for .gz), -1 when not known */
  char message[512]; /* what was wrong, in plain words */
} mco_error;

/* Formats `error` as "file:line: message", "file: byte N: message" or
   "file: message" into buf (always NUL-terminated when size > 0).
   Returns the length the full text would have, as snprintf does. */
MCO_API int mco_error_format(const mco_error *error, char *buf, size_t size);

/* ------------------------------------------------------------------------ */
/* Meshes                                                                    */
/* ------------------------------------------------------------------------ */

/* An indexed triangle mesh. The mesh owns both arrays (free with
   mco_mesh_free). Positions are kept in double precision whatever the file
   had; writers store float when every coordinate is exactly a float. */
typedef struct mco_mesh {
  uint32_t vertex_count;
  uint32_t face_count;
  double *positions; /* 3 * vertex_count: x, y, z of each vertex */
  uint32_t *indices; /* 3 * face_count: the vertices of each triangle, counter-clockwise */
} mco_mesh;

/* Allocates a mesh of the given size with uninitialised arrays. */
MCO_API mco_result mco_mesh_alloc(mco_mesh *mesh, uint32_t vertex_count, uint32_t face_count);

/* Releases the arrays of `mesh` and zeroes it. */
MCO_API void mco_mesh_free(mco_mesh *mesh);

/* ------------------------------------------------------------------------ */
/* Files                                                                     */
/* ------------------------------------------------------------------------ */

typedef enum mco_format {
  MCO_FORMAT_UNKNOWN = 0,
  MCO_FORMAT_PLY,
  MCO_FORMAT_OBJ,
  MCO_FORMAT_OFF,
  MCO_FORMAT_STL
} mco_format;

/* The format named by a path's extension, case-insensitively, after removing
   a trailing ".gz" (and then *gzipped is set to 1, when gzipped is not NULL). */
MCO_API mco_format mco_format_from_path(const char *path, int *gzipped);

/* Lowercase name of a format ("ply", "obj", "off", "stl", "unknown"). */
MCO_API const char *mco_format_name(mco_format format);

/* Reads a triangle mesh from `path`: PLY (ascii, binary little and big
   endian, faces or triangle strips), OBJ, OFF, STL (ascii or binary, told by
   content and size); any of them may be gzip-compressed (".gz"). Polygons are
   triangulated as fans. Every value read is validated: indices in range,
   finite coordinates, counts that agree with the data. On failure `mesh` is
   left zeroed and `error` (optional) says where and what. */
MCO_API mco_result mco_read(const char *path, mco_mesh *mesh, mco_error *error);

/* Reads a mesh of a known format from memory. `gzipped` non-zero means the
   bytes are a gzip stream. `name` is used in error messages (may be NULL). */
MCO_API mco_result mco_read_memory(const void *data, size_t size, mco_format format, int gzipped,
                                   const char *name, mco_mesh *mesh, mco_error *error);

/* Reads the integer face property `name` of a PLY file (gzip-compressed or
   not), such as the `cluster` that mco_write's face_labels and
   `meshcoarsen coarsen --clusters` write: *values gets one value per
   triangle of the mesh mco_read gives for the same file (a polygon's value
   repeated for each triangle of its fan), *count their number (that mesh's
   face_count); release *values with mco_free. A file without it (a PLY file
   whose face element has no such property, or has it as a list or of a real
   type; any OBJ, OFF or STL file) fails with MCO_ERROR_PARSE and an error
   naming the file and the property, as does a value outside 0..2^32 - 1;
   every other failure is mco_read's. On failure *values is NULL. */
MCO_API mco_result mco_read_face_property(const char *path, const char *name, uint32_t **values,
                                          uint32_t *count, mco_error *error);

typedef struct mco_write_options {
  mco_format format;           /* 0: from the path's extension */
  int ascii;                   /* PLY only: 0 binary little-endian (default), 1 ascii */
  int gzip;                    /* 0: from the path (".gz" compresses), 1: compress, -1: never */
  const uint32_t *face_labels; /* PLY only, optional: a label per face, written as the face
                                  property `cluster` (uint) with a colour per label (uchar
                                  red, green, blue) */
} mco_write_options;

/* Writes `mesh` to `path`: PLY, OBJ, OFF or binary STL. The data goes to a
   temporary file in the same folder, renamed onto `path` only when complete,
   so a failure never leaves a partial file nor damages an existing one.
   Text formats write each coordinate with the fewest digits that read back
   to exactly the same value. `options` may be NULL. */
MCO_API mco_result mco_write(const char *path, const mco_mesh *mesh,
                             const mco_write_options *options, mco_error *error);

/* Writes `mesh` into memory, the bytes mco_write would put in a file of
   options->format (required: there is no path to tell it; gzip is refused
   with MCO_ERROR_INVALID_ARGUMENT). On success *data holds the bytes
   (release with mco_free) and *size their number; on failure *data is
   NULL. */
MCO_API mco_result mco_write_memory(const mco_mesh *mesh, const mco_write_options *options,
                                    void **data, size_t *size, mco_error *error);

/* ------------------------------------------------------------------------ */
/* Statistics of a mesh as it is                                             */
/* ------------------------------------------------------------------------ */

/* Counts on a mesh as it is, with the definitions of the project's mesh
   manifest: edges are undirected vertex pairs (a, b), a != b, taken from the
   consecutive corners of every face (degenerate and duplicate faces
   included); an edge used once is a boundary edge, three or more times a
   non-manifold edge. */
typedef struct mco_mesh_stats {
  uint32_t vertices;               /* vertices stored */
  uint32_t faces;                  /* faces stored */
  uint32_t referenced_vertices;    /* vertices used by at least one face */
  uint32_t components;             /* groups of faces joined through shared vertices */
  uint32_t edge_components;        /* groups of faces joined through manifold edges */
  uint64_t edges;                  /* distinct undirected edges */
  uint64_t boundary_edges;         /* edges used once */
  uint32_t boundary_loops;         /* connected pieces of the graph of boundary edges */
  uint64_t nonmanifold_edges;      /* edges used three or more times */
  uint32_t nonmanifold_vertices;   /* vertices whose faces form more than one fan */
  uint32_t duplicate_positions;    /* vertices whose position equals an earlier vertex's */
  uint32_t degenerate_faces;       /* faces with a repeated index */
  uint32_t duplicate_faces;        /* faces with the same index set as an earlier face */
  uint32_t zero_area_faces;        /* faces with three distinct indices and zero area */
  int64_t euler_characteristic;    /* referenced_vertices - edges + faces */
  double bbox_min[3], bbox_max[3]; /* of the referenced vertices (zeros when none) */
  double area;                     /* total area of the faces */
} mco_mesh_stats;

/* Computes the statistics of `mesh` as it is (on the machine's cores, at
   most 8; the result does not depend on their number). */
MCO_API mco_result mco_mesh_stats_compute(const mco_mesh *mesh, mco_mesh_stats *stats);

/* ------------------------------------------------------------------------ */
/* Clean-up                                                                  */
/* ------------------------------------------------------------------------ */

/* The largest weld tolerance, the most threads a call may ask for, and the
   most it gets when it asks for 0 (the machine's cores, up to this). */
#define MCO_MAX_WELD_TOLERANCE 0.1
#define MCO_MAX_THREADS 64
#define MCO_DEFAULT_THREADS_CAP 8

typedef struct mco_clean_options {
  /* Also weld vertices closer than this fraction of the bounding-box
     diagonal. 0 (default): weld bit-identical positions only (-0 equals +0).
     Range [0, MCO_MAX_WELD_TOLERANCE]. */
  double weld_tolerance;
  /* Threads for the edge and fan walks. 0 (default): the machine's cores, at
     most MCO_DEFAULT_THREADS_CAP; 1: the calling thread only; at most
     MCO_MAX_THREADS. The result does not depend on it. */
  int threads;
} mco_clean_options;

/* One edge-connected component of a mesh (faces joined through edges that
   two faces use in opposite directions). */
typedef struct mco_component {
  uint32_t faces;
  uint32_t vertices;
  uint64_t edges;
  uint64_t boundary_edges;
  uint32_t boundary_loops;
  int64_t euler_characteristic; /* vertices - edges + faces */
  int32_t genus;                /* (2 - boundary_loops - euler_characteristic) / 2 */
  double area;
} mco_component;

/* What clean-up did (counts refer to the input) and what it made. */
typedef struct mco_clean_report {
  uint32_t welded_vertices;       /* referenced vertices merged into another one */
  uint32_t unreferenced_vertices; /* vertices used by no face, dropped */
  uint32_t degenerate_faces;      /* faces with a repeated index after welding, dropped */
  uint32_t duplicate_faces;       /* repeats of a face (either orientation), dropped */
  uint32_t zero_area_faces;       /* zero-area faces with distinct indices, kept */
  uint64_t nonmanifold_edges;     /* edges of three or more faces, cut */
  uint32_t nonmanifold_vertices;  /* vertices with more than one fan, split */
  uint32_t vertex_copies;         /* vertices added by those splits */
  uint32_t flipped_faces;         /* faces reversed to orient their component */
  uint64_t orientation_cuts;      /* edges cut because no consistent orientation exists */
  mco_mesh_stats result;          /* statistics of the cleaned mesh */
  mco_component *components;      /* its edge-connected components */
  uint32_t component_count;
} mco_clean_report;

/* Releases report->components and zeroes the report. */
MCO_API void mco_clean_report_free(mco_clean_report *report);

/* Makes a mesh the algorithms can trust: welds positions, drops faces with a
   repeated index and duplicate faces (keeping the first), keeps zero-area
   faces, drops unreferenced vertices, orients every edge-connected component
   consistently (breadth-first from its first face) and splits every vertex
   whose faces form several fans into one vertex per fan. In the result every
   edge has one or two faces, every vertex one fan; vertices keep the input's
   order (copies made by splits come last). `options` and `report` may be
   NULL; a report is released with mco_clean_report_free. MCO_ERROR_EMPTY
   when no face is left; MCO_ERROR_INVALID_ARGUMENT for an index out of
   range or a coordinate that is not finite (the readers never give one). */
MCO_API mco_result mco_clean(const mco_mesh *input, const mco_clean_options *options,
                             mco_mesh *output, mco_clean_report *report);

/* mco_clean in place: the mesh is replaced by its cleaned version, which
   reuses its arrays (no second copy of the mesh is ever held, so the peak
   memory is lower). MCO_ERROR_INVALID_ARGUMENT (a refusal of the mesh or
   the options) leaves the mesh untouched; on any other failure it is
   released (an empty mesh). */
MCO_API mco_result mco_clean_in_place(mco_mesh *mesh, const mco_clean_options *options,
                                      mco_clean_report *report);

/* ------------------------------------------------------------------------ */
/* Components                                                                */
/* ------------------------------------------------------------------------ */

/* Splits a cleaned mesh (see mco_clean) into its edge-connected components,
   ordered by their lowest face index. *components is allocated (release with
   mco_free) and *count set. */
MCO_API mco_result mco_mesh_components(const mco_mesh *mesh, mco_component **components,
                                       uint32_t *count);

/* Releases memory the library returned through a plain pointer. */
MCO_API void mco_free(void *pointer);

/* ------------------------------------------------------------------------ */
/* Coarsening                                                                */
/* ------------------------------------------------------------------------ */

/* How the clusters start (docs/method.md section 4). */
typedef enum mco_init {
  MCO_INIT_DEFAULT = 0,
  MCO_INIT_GROW,        /* regions grown from seeds spread by area (seeded) */
  MCO_INIT_HIERARCHICAL /* hierarchical face clustering, Ward's cost (no seed) */
} mco_init;

/* Where each cluster's vertex goes (docs/method.md section 7). */
typedef enum mco_placement {
  MCO_PLACE_DEFAULT = 0,
  MCO_PLACE_VERTEX,  /* the input vertex nearest the cluster's centroid (the paper) */
  MCO_PLACE_SURFACE, /* the point of the input surface nearest the centroid */
  MCO_PLACE_QEM      /* the point minimising the cluster's face quadrics (as ACVD) */
} mco_placement;

/* How n is shared over the input's parts, its edge-connected components
   (docs/method.md section 2). */
typedef enum mco_budget {
  MCO_BUDGET_DEFAULT = 0,
  MCO_BUDGET_SHAPE, /* as close to the input as n allows: a part is kept where dropping it would
                       move the surface more than the others lose by its vertices */
  MCO_BUDGET_AREA   /* every part whose minimum fits, largest first, shares by area */
} mco_budget;

/* Called between stages and passes, and within the long steps, with the
   stage's name ("clean", "budget", "refine", "init", "minimise", "adapt",
   "repair", "collapse", "place", "optimize", in that order: the repairs'
   later rounds, after the first collapses, report as "collapse") and the
   share of the run done, in [0, 1]: it only moves forward, each stage's
   part from what it takes of runs on scans and large meshes and its steps'
   work done inside it, and 1 at the end. Returning nonzero cancels the run
   (MCO_ERROR_CANCELLED, no output). */
typedef int (*mco_progress_callback)(void *user, const char *stage, double done);

/* The defaults of the coarsening options, what 0 means in each field of
   mco_coarsen_options below, and their ranges (the option table,
   mco_coarsen_option_at, gives them with their meanings; max_passes is not
   in it: the program and the Python package take it as it is). */

/* The angle in degrees above which an input edge is sharp, unless asked
   otherwise. */
#define MCO_DEFAULT_SHARP_ANGLE 40
#define MCO_MAX_SHARP_ANGLE 180

/* The rounds of optimisation of the coarse mesh unless asked otherwise. */
#define MCO_DEFAULT_OPTIMIZE_ROUNDS 3
#define MCO_MAX_OPTIMIZE_ROUNDS 100

/* The rounds of relaxation of the placed vertices unless asked otherwise. */
#define MCO_DEFAULT_RELAX_ROUNDS 1
#define MCO_MAX_RELAX_ROUNDS 100

/* Faces per cluster, s, unless asked otherwise. */
#define MCO_DEFAULT_FACES_PER_CLUSTER 8.0
#define MCO_MIN_FACES_PER_CLUSTER 1.0
#define MCO_MAX_FACES_PER_CLUSTER 1000.0

/* The handles cut before clustering, in cluster diameters, unless asked
   otherwise. */
#define MCO_DEFAULT_MIN_HANDLE 1.0
#define MCO_MAX_MIN_HANDLE 100.0

/* The largest ratio of sizes of neighbouring triangles unless asked
   otherwise: uniform. */
#define MCO_DEFAULT_ADAPT 1.0
#define MCO_MAX_ADAPT 10.0

/* The passes of the minimisation at most, unless asked otherwise. */
#define MCO_DEFAULT_MAX_PASSES 200

typedef struct mco_coarsen_options {
  uint32_t n;               /* vertices wanted; 0: use `share` */
  double share;             /* with n == 0: this share (0, 1] of the cleaned input's referenced
                               vertices, rounded half up */
  uint64_t seed;            /* for MCO_INIT_GROW's seeds */
  mco_init init;            /* 0: the default (MCO_INIT_HIERARCHICAL) */
  mco_placement placement;  /* 0: the default (MCO_PLACE_SURFACE) */
  int relax_rounds;         /* rounds of relaxation of the placed vertices (surface and QEM
                               placement): each vertex off the input boundary moves a quarter
                               of the way to the mean of its neighbours, then to the nearest
                               point of its own cluster's faces; 0: the default
                               (MCO_DEFAULT_RELAX_ROUNDS), negative: none; at most
                               MCO_MAX_RELAX_ROUNDS */
  int optimize_rounds;      /* rounds of optimisation of the coarse mesh at fixed n, after
                               placement (docs/method.md section 7): valence flips, then
                               tangential relaxation of every vertex towards the mean of its
                               neighbours and projection onto the input; 0: the default
                               (MCO_DEFAULT_OPTIMIZE_ROUNDS), negative: none (the dual as
                               placed); at most MCO_MAX_OPTIMIZE_ROUNDS; none with
                               MCO_PLACE_VERTEX */
  double faces_per_cluster; /* s: faces are split until none has more than 1/s of its
                               component's area per cluster; 0: the default
                               (MCO_DEFAULT_FACES_PER_CLUSTER); else
                               MCO_MIN_FACES_PER_CLUSTER to MCO_MAX_FACES_PER_CLUSTER */
  uint32_t max_passes;      /* of the minimisation; 0: MCO_DEFAULT_MAX_PASSES */
  double min_handle;        /* handles around which a disk of a perimeter of this many
                               cluster diameters D = 2 sqrt(A_c / (pi n_c)) closes (tubes less
                               than about min_handle D / pi around) are cut before clustering
                               and capped; 0: the default (MCO_DEFAULT_MIN_HANDLE); negative:
                               none (every handle and component kept while the vertex budget
                               allows); at most MCO_MAX_MIN_HANDLE */
  mco_clean_options clean;  /* for the input's clean-up */
  mco_progress_callback progress; /* optional */
  void *progress_user;
  int keep_clusters;    /* 1: report->clusters gets the refined input and each face's cluster */
  int keep_face_vertex; /* 1: report->face_vertex gets the output vertex of each input face */
  double adapt;         /* G >= 1: cluster sizes follow the curvature, the largest ratio of
                           sizes between neighbouring triangles about G (docs/method.md
                           section 8); 0 or 1: uniform (the default); at most
                           MCO_MAX_ADAPT */
  double sharp_angle;   /* an input edge whose faces' normals differ by more than this many
                           degrees is sharp: the clusters cross such edges rather than end on
                           them, and the vertices of the clusters that hold them go onto them
                           (docs/method.md section 7); 0: the default
                           (MCO_DEFAULT_SHARP_ANGLE), negative: none; at most
                           MCO_MAX_SHARP_ANGLE */
  mco_budget budget;    /* 0: the default (MCO_BUDGET_SHAPE) */
} mco_coarsen_options;

/* The kind of value a coarsening option takes (mco_coarsen_option_info). */
typedef enum mco_option_kind {
  MCO_OPTION_VERTICES = 0, /* n: a vertex count from min to max, or a share "P%" (0 < P <= 100)
                              of the cleaned input's vertices */
  MCO_OPTION_SEED,         /* a whole number from 0 to 2^64 - 1 */
  MCO_OPTION_COUNT,        /* a whole number from min to max */
  MCO_OPTION_REAL,         /* a finite number from min to max */
  MCO_OPTION_CHOICE        /* one of the names in `choices` */
} mco_option_kind;

/* One option of the coarsening: its name, the values it takes, its
   default and what it does, as the program, the Python package and the
   batch take it from the library's table (after Geogram's declare_arg). */
typedef struct mco_coarsen_option_info {
  const char *name; /* as the program spells it after "--" ("-" for the one letter of
                       "n"): "min-handle"; the Python package's keyword has "_" for "-" */
  mco_option_kind kind;
  const char *value_name;     /* the value in the program's help: "X" of "--min-handle X" */
  const char *what;           /* what the value is, as the messages say it: "a number of
                                 cluster diameters" */
  double min, max;            /* COUNT, REAL: the values taken; VERTICES: the counts taken;
                                 else 0 */
  const char *min_meaning;    /* what the minimum means ("keep every handle"), or NULL */
  double default_value;       /* COUNT, REAL, SEED: the value used unless it is given (what 0
                                 means in mco_coarsen_options); VERTICES: 0 (n is required);
                                 CHOICE: 0 (the default is choices[0]) */
  const char *const *choices; /* CHOICE: the names taken, the default first, then NULL;
                                 else NULL */
  const char *help;           /* what it does: a sentence for the program's help */
} mco_coarsen_option_info;

/* The number of options in the library's table of the coarsening options:
   the fields of mco_coarsen_options a user sets (n or share, seed, init,
   placement, relax_rounds, optimize_rounds, min_handle, adapt,
   sharp_angle, faces_per_cluster, clean.threads, clean.weld_tolerance). */
MCO_API uint32_t mco_coarsen_option_count(void);

/* The option at `index` of the table (in the order of the program's help),
   from 0 to mco_coarsen_option_count() - 1; NULL past the end. The
   entries are constant and live as long as the library. */
MCO_API const mco_coarsen_option_info *mco_coarsen_option_at(uint32_t index);

/* The option called `name`: its program spelling ("min-handle") or the
   Python package's ("min_handle"), leading dashes ignored ("--min-handle",
   "-n"); NULL when there is none. */
MCO_API const mco_coarsen_option_info *mco_coarsen_option_find(const char *name);

/* Sets the option called `name` (as for mco_coarsen_option_find) of
   `options` from `value`, the text the program takes after it, checked
   against the option's kind and range: "1.5", "5%", "qem". A given
   minimum that means none (--relax 0, --min-handle 0, --sharp 0,
   --optimize 0) is stored as -1, since 0 there is the default.
   options: the options to set (only that option's field changes, and
   only on success).
   name: the option, as above.
   value: its text; NULL says none was given (a flag at the end of a
     command line).
   message: on failure, what was wrong, naming the option as `name` spells
     it, what it takes and the value given ("--relax takes a whole number
     of rounds from 0 (none) to 100, not '101'"; "unknown option 'colour'
     (known: ...)"); always NUL-terminated when size > 0; may be NULL.
   size: the bytes of `message`.
   Returns MCO_OK, or MCO_ERROR_INVALID_ARGUMENT for an unknown name or a
   value it does not take. */
MCO_API mco_result mco_coarsen_option_parse(mco_coarsen_options *options, const char *name,
                                            const char *value, char *message, size_t size);

/* A change of topology the coarsening made, and where. */
typedef enum mco_topology_change_kind {
  MCO_CHANGE_HOLE_CLOSED,        /* a boundary loop shorter than 2 D closed by a fan */
  MCO_CHANGE_HANDLE_CUT,         /* a handle shorter than --min-handle cut before clustering */
  MCO_CHANGE_COMPONENT_DROPPED,  /* a component too small for the vertex budget */
  MCO_CHANGE_HOLE_CLOSED_COARSE, /* on the coarse mesh, where no collapse was left */
  MCO_CHANGE_HANDLE_CUT_COARSE,
  MCO_CHANGE_NECK_CUT_COARSE,
  MCO_CHANGE_HOLE_OPENED_COARSE, /* the last component, closed, opened for n = 3 */
  MCO_CHANGE_KIND_COUNT
} mco_topology_change_kind;

typedef struct mco_topology_change {
  mco_topology_change_kind kind;
  double point[3];    /* a point of the input (or of the coarse mesh) where it happened */
  uint32_t component; /* the edge-connected component of the cleaned input (an index into
                         report.clean.components); 0xffffffff where none is known */
} mco_topology_change;

/* The change's name in reports: "hole_closed", "handle_cut", ... */
MCO_API const char *mco_topology_change_name(mco_topology_change_kind kind);

typedef struct mco_coarsen_report {
  mco_clean_report clean;   /* the input's clean-up (its `result`: the cleaned input) */
  uint32_t n;               /* vertices made */
  uint32_t n_asked;         /* the n asked for (a share turned into a count); also on failure */
  uint32_t n_min, n_max;    /* the range of n for this input (also on failure, once known) */
  const char *stage;        /* the stage running when the coarsening stopped: "clean",
                               "budget", "refine", "init", "minimise", "adapt", "repair",
                               "collapse", "place", "optimize" (a static string; NULL before
                               the first) */
  uint32_t components_kept; /* edge-connected components of the cleaned input coarsened */
  uint32_t components_at_minimum; /* of those, kept with their minimum (4 vertices when closed,
                                     3 with boundary) */
  uint32_t *dropped;              /* indices (into clean.components) of the components dropped */
  uint32_t dropped_count;
  uint32_t refined_faces; /* faces clustered, after refinement */
  uint32_t refine_rounds;
  double faces_per_cluster;            /* s as used */
  double energy_initial, energy_final; /* F after the initial clustering and at the end */
  double *energy_per_pass;             /* F after each minimisation pass (`passes` values) */
  uint32_t passes;
  uint64_t moves;             /* faces moved by the minimisation */
  uint32_t repair_rounds;     /* rounds of the repairs of docs/method.md section 6 */
  uint32_t clusters_added;    /* clusters split in two by them */
  uint64_t repair_moves;      /* faces moved by the minimisation after the splits */
  double energy_repaired;     /* F after the repairs and the minimisation that follows them */
  uint32_t collapses;         /* edge collapses back to n vertices (link condition kept) */
  uint32_t collapses_folding; /* of these, collapses that turn a triangle over (taken only
                                 where no other was left) */
  uint32_t edge_splits;       /* edges split where a dropped component left fewer than n */
  uint32_t angle_flips;       /* edges of triangles with an angle below 30 degrees flipped */
  uint32_t holes_closed, handles_cut, components_dropped; /* topology changes */
  uint32_t output_components; /* edge-connected components of the output */
  uint32_t loops_capped;      /* input boundary loops closed before clustering (shorter than 2 D) */
  uint32_t handles_cut_before;  /* handles too thin for the clusters, cut before clustering */
  uint32_t necks_cut;           /* parts cut off (and closed) where no collapse was left */
  uint32_t handles_cut_coarse;  /* handles cut on the coarse mesh where no collapse was left */
  uint32_t holes_closed_coarse; /* holes of three edges closed there */
  uint32_t holes_opened_coarse; /* a closed mesh opened by one triangle (n = 3) */
  /* seconds per stage (of the run that gave the output) */
  double seconds_clean, seconds_refine, seconds_init, seconds_minimise, seconds_repair,
      seconds_dual, seconds_place;
  double seconds_collapse;
  uint32_t relax_rounds;    /* rounds of relaxation run (0 with MCO_PLACE_VERTEX) */
  uint32_t optimize_rounds; /* rounds of optimisation run */
  uint32_t optimize_flips;  /* edges flipped by them */
  uint32_t optimize_moves;  /* vertices moved by them: an edge collapsed, one split elsewhere */
  double seconds_optimize;
  double min_handle;      /* as used, in cluster diameters (0: none cut) */
  double adapt;           /* as used (1: uniform) */
  double sharp_angle;     /* as used (0: none looked for) */
  uint64_t sharp_edges;   /* sharp edges of the working mesh, in chains long enough */
  uint32_t sharp_corners; /* their corners */
  uint32_t vertices_on_corners, vertices_on_sharp_edges; /* output vertices placed on them */
  mco_topology_change *changes; /* every change of topology, in the order made */
  uint32_t change_count;
  /* with keep_clusters: the mesh that was clustered and each face's cluster */
  mco_mesh clusters;
  uint32_t *face_cluster;
  /* with keep_face_vertex: for each face of the input as given (in the order
     of input->indices, before clean-up), the output vertex whose cluster
     holds it (face_vertex_count = the input's face_count). A face the
     clean-up dropped as a repeat maps like the face it repeats; a face
     split by refinement maps like its piece of largest area (the lowest
     on a tie); a face of a ring cut out around a thin handle like the
     nearest face left beside the ring. 0xffffffff where the face has no
     vertex: degenerate (a repeated index after welding) or in a component
     dropped for the vertex budget. An output vertex may hold no face: one
     made by an edge split or a cut of the coarse mesh, or one whose cluster
     holds only caps of holes and lesser pieces of faces larger than the
     clusters. */
  uint32_t *face_vertex;
  uint32_t face_vertex_count;
} mco_coarsen_report;

/* Releases what a report holds and zeroes it. */
MCO_API void mco_coarsen_report_free(mco_coarsen_report *report);

/* The range of n for a mesh: n_min is the minimum of its component of
   largest area (4 when closed, 3 with boundary), n_max twice its
   referenced vertices, both after clean-up (as mco_coarsen does it). */
MCO_API mco_result mco_coarsen_range(const mco_mesh *input, const mco_clean_options *clean,
                                     uint32_t *n_min, uint32_t *n_max);

/* Coarsens `input` to exactly n vertices by clustering its faces
   (docs/method.md): every vertex used by a face, no non-manifold edge
   or vertex, no degenerate or duplicate face, every component oriented like
   the input, no two vertices at one position, none farther from the input
   than one cluster diameter. It does not refuse: MCO_ERROR_RANGE when n is
   below n_min or above n_max, MCO_ERROR_INVALID_ARGUMENT for a mesh that
   mco_clean refuses or options out of range, MCO_ERROR_EMPTY when nothing is left after
   clean-up, MCO_ERROR_OUT_OF_MEMORY, MCO_ERROR_CANCELLED, and
   MCO_ERROR_INTERNAL only for a bug (report->stage says where). Every change
   of topology it makes is in report->changes. `report` may be NULL;
   release it with mco_coarsen_report_free. The result depends only on the
   input and the options (not on threads). */
MCO_API mco_result mco_coarsen(const mco_mesh *input, const mco_coarsen_options *options,
                               mco_mesh *output, mco_coarsen_report *report);
/* mco_coarsen on a mesh it takes over: `input` is freed (left empty) as
   soon as its cleaned copy is made, so that the peak of memory holds one
   copy of the mesh fewer. The result is the same. */
MCO_API mco_result mco_coarsen_consume(mco_mesh *input, const mco_coarsen_options *options,
                                       mco_mesh *output, mco_coarsen_report *report);

/* Tunes the C library's allocator (glibc's malloc) for big coarsenings,
   for the whole process and every library in it: freed blocks below 4 MiB
   are kept in the heap for the next stage (on virtual machines a page
   touched for the first time costs far more than reused memory), up to
   1 GiB free at its top, while arrays of 4 MiB and more get mappings of
   their own, returned to the system when freed (kept in the heap, they
   fragment it: measured on the dragon, the peak grows by a sixth, 139
   against 156 to 181 MiB, for 4% more time). The program calls it at its
   start, the Python package when it loads the library; a program of its
   own calls it before the threads that allocate start, if it wants the
   same peak. Returns 1 when the allocator was tuned, 0 where the C
   library has no such tuning (the allocator is left as it is). */
MCO_API int mco_tune_allocator(void);

/* ------------------------------------------------------------------------ */
/* Measures (docs/method.md section 9)                                        */
/* ------------------------------------------------------------------------ */

#define MCO_ANGLE_BINS 6
#define MCO_VALENCE_BINS 8

/* The points sampled on each side by mco_compare unless asked otherwise
   (the program's compare, the report page of mco_write_report_html and
   the Python package's compare), the range of counts the program and the
   package take, and the seed they sample from. */
#define MCO_DEFAULT_COMPARE_SAMPLES 200000
#define MCO_MIN_COMPARE_SAMPLES 1000
#define MCO_MAX_COMPARE_SAMPLES 100000000
#define MCO_DEFAULT_COMPARE_SEED 1

typedef struct mco_compare_result {
  /* of the mesh's triangles: Q = 6 / sqrt(3) * area / (half-perimeter * longest edge) */
  double q_min, q_mean;
  double min_angle_min, min_angle_mean; /* each triangle's smallest angle, degrees */
  double pct_angle_below_30;            /* % of triangles with an angle below 30 degrees */
  uint64_t interior_vertices;           /* one closed fan, off any boundary */
  double pct_valence6_interior, pct_valence5to7_interior;
  /* distances in % of the reference's bounding-box diagonal */
  double hausdorff_pct; /* two-sided: the larger of the two below */
  double hausdorff_mesh_to_reference_pct, hausdorff_reference_to_mesh_pct;
  double rms_pct; /* over the samples of both sides */
  double diagonal;
  uint32_t samples_per_side;   /* spread by area, besides every vertex */
  uint64_t self_intersections; /* pairs of the mesh's triangles, without a shared vertex,
                                  that cross */
  /* triangles by their smallest angle: [0, 10), [10, 20), ... [50, 60] degrees */
  uint64_t angle_histogram[MCO_ANGLE_BINS];
  /* interior vertices by valence: 3 or less, 4, 5, ... 9, 10 or more */
  uint64_t valence_histogram[MCO_VALENCE_BINS];
} mco_compare_result;

/* Measures `mesh` against `reference`: quality, valence and
   self-intersections of `mesh`, distances between the two surfaces (each
   sampled with `samples` points chosen uniformly by area from `seed`, plus
   all its vertices, with exact closest points). */
MCO_API mco_result mco_compare(const mco_mesh *reference, const mco_mesh *mesh, uint32_t samples,
                               uint64_t seed, mco_compare_result *result);

/* The distance from each of `count` points (x, y, z each, in `points`) to
   the surface of `surface` (its nearest point on any triangle, exact,
   through the bounding-volume hierarchy of mco_compare) into distances[i],
   in the mesh's units. MCO_ERROR_EMPTY when the surface has no face,
   MCO_ERROR_INVALID_ARGUMENT for an index out of range or a point that is
   not finite. */
MCO_API mco_result mco_point_distances(const mco_mesh *surface, const double *points, size_t count,
                                       double *distances);

/* Each triangle's quality Q = 6 / sqrt(3) * area / (half-perimeter *
   longest edge) and smallest angle in degrees (as mco_compare measures
   them) into q[f] and min_angle[f] (either may be NULL), for the
   face_count faces of `mesh`; and the valence of each vertex off any
   boundary with one closed fan into valence[v] (0 for the others, as
   mco_compare's interior vertices; may be NULL). */
MCO_API mco_result mco_mesh_quality(const mco_mesh *mesh, double *q, double *min_angle,
                                    uint32_t *valence);

/* ------------------------------------------------------------------------ */
/* Pictures                                                                  */
/* ------------------------------------------------------------------------ */

/* A view's size by default and its limits, in pixels, and the most meshes
   one picture holds. */
#define MCO_DEFAULT_RENDER_WIDTH 800
#define MCO_DEFAULT_RENDER_HEIGHT 600
#define MCO_MIN_RENDER_SIZE 16
#define MCO_MAX_RENDER_SIZE 8192
#define MCO_MAX_RENDER_MESHES 16

typedef struct mco_render_options {
  uint32_t width, height;             /* of each mesh's view, pixels; 0: the defaults above;
                                         MCO_MIN_RENDER_SIZE to MCO_MAX_RENDER_SIZE, and 2^26
                                         pixels in all */
  int no_edges;                       /* 1: faces only; 0: the edges drawn dark over them */
  const uint8_t *const *face_colours; /* NULL, or per mesh NULL or 3 bytes (red, green,
                                         blue) per face: its colour before shading, in
                                         place of its label's */
  const double *frame; /* NULL: the camera is fitted to the meshes; else a box (6 values:
                          the low x, y, z, then the high) it is fitted to, so that
                          pictures made apart share one view */
} mco_render_options;

/* Draws `count` meshes side by side into one PNG at `path` (written like
   mco_write: whole or not at all): flat-shaded, seen from the same
   three-quarter view, the camera fitted to all of them together so that
   their sizes compare. face_labels (NULL, or per mesh NULL or a label per
   face) colours the faces by label (a cluster colouring). `options` may be
   NULL. */
MCO_API mco_result mco_render_png(const char *path, const mco_mesh *const *meshes,
                                  const uint32_t *const *face_labels, uint32_t count,
                                  const mco_render_options *options, mco_error *error);

/* The picture of mco_render_png in memory: *png gets the bytes of the PNG
   file (release with mco_free), *size their count. */
MCO_API mco_result mco_render_png_memory(const mco_mesh *const *meshes,
                                         const uint32_t *const *face_labels, uint32_t count,
                                         const mco_render_options *options, uint8_t **png,
                                         size_t *size, mco_error *error);

/* ------------------------------------------------------------------------ */
/* Reports as JSON (the program's --json output; docs/json.md, key by key)   */
/* ------------------------------------------------------------------------ */

/* The version of the JSON reports' layout, their "json_version" key: it
   grows when a key changes meaning or goes away (new keys may appear
   without it). */
#define MCO_JSON_VERSION 1

/* What a coarsening report says beyond the library's report. */
typedef struct mco_coarsen_json_extras {
  const char *input_path, *output_path; /* "file", "output_file"; NULL: null */
  const mco_mesh_stats *input_stats;    /* "input": the mesh as read; NULL: the cleaned
                                           input's statistics stand in */
  const char *n_text;                   /* "options.n" as asked ("2000", "5%"); NULL: the
                                           count made */
  double seconds_read, seconds_write;   /* "seconds.read", "seconds.write" */
  double seconds_total;                 /* "seconds.total"; 0: read + the stages + write */
} mco_coarsen_json_extras;

/* One JSON object (no newline) describing a successful coarsening: its
   input, output (the statistics of `output`), options as used, clustering,
   repairs, changes of topology and seconds per stage. `extras` may be
   NULL. NULL when out of memory; release with mco_free. */
MCO_API char *mco_coarsen_json(const mco_coarsen_report *report, const mco_coarsen_options *options,
                               const mco_mesh *output, const mco_coarsen_json_extras *extras);

/* One JSON object (no newline) describing a coarsening that failed: what
   the program's `coarsen --json` prints then (docs/json.md).
   path: the input, its "file" (NULL: null).
   result: what failed, its "error.code" (mco_result_name: "MCO_ERROR_RANGE").
   exit_code: the program's exit code for it, "error.exit_code".
   stage: where it stopped, "error.stage" ("read", "write", a stage of
     mco_coarsen_report.stage; NULL: "coarsen").
   message: what went wrong in plain words, "error.message".
   report: the run's report, or NULL; when its range of n is known
     (n_max not 0) the object ends with "n_asked", "n_min" and "n_max".
   Returns the text, or NULL when out of memory; release with mco_free. */
MCO_API char *mco_coarsen_failure_json(const char *path, mco_result result, int exit_code,
                                       const char *stage, const char *message,
                                       const mco_coarsen_report *report);

/* How long each step of a mesh's description took, seconds. */
typedef struct mco_info_seconds {
  double read, stats, clean;
} mco_info_seconds;

/* One JSON object describing a mesh (the program's `info --json`): its
   statistics as read (`as_read`, from mco_mesh_stats_compute), and what
   its clean-up did and made (`clean`, from mco_clean or
   mco_clean_in_place with `options`, which may be NULL). `path` (may be
   NULL) names the file and its format; `seconds` may be NULL. NULL when
   out of memory; release with mco_free. */
MCO_API char *mco_info_json(const char *path, const mco_mesh_stats *as_read,
                            const mco_clean_report *clean, const mco_clean_options *options,
                            const mco_info_seconds *seconds);

/* One JSON object with the measures of mco_compare and the topology of
   both meshes (the program's `compare --json`); the paths may be NULL.
   NULL when out of memory; release with mco_free. */
MCO_API char *mco_compare_json(const mco_compare_result *result, const mco_mesh *reference,
                               const mco_mesh *mesh, const char *reference_path,
                               const char *mesh_path, double seconds);

/* ------------------------------------------------------------------------ */
/* A coarsening's report as a web page                                       */
/* ------------------------------------------------------------------------ */

/* Writes to `path` (like mco_write: whole or not at all) one self-contained
   HTML page (no script, nothing fetched: the pictures are PNG data URIs,
   the charts inline SVG) about a coarsening of `input` (the mesh as read)
   into `output`: the title (the input's file name and n); pictures of the
   input, of the clusters (report->clusters coloured by
   report->face_cluster: the run needs options.keep_clusters) and of the
   output, in one view; the output coloured by each triangle's distance to
   the input (the largest of 7 points on it: centroid, edge midpoints and
   the points halfway from the centroid to the corners; exact closest
   points), with a legend in % of the input's bounding-box diagonal;
   histograms of the output triangles' smallest angle and Q and of the
   valence of its interior vertices; the table of mco_compare
   (MCO_DEFAULT_COMPARE_SAMPLES a side, seed MCO_DEFAULT_COMPARE_SEED: the
   figures of `meshcoarsen compare IN OUT`);
   and the run's figures (n, seconds per stage, passes, energies, repairs,
   changes of topology). `extras` (may be NULL) names the files and gives
   the seconds of reading and writing, as for mco_coarsen_json.
   MCO_ERROR_INVALID_ARGUMENT without the clusters. */
MCO_API mco_result mco_write_report_html(const char *path, const mco_mesh *input,
                                         const mco_mesh *output, const mco_coarsen_report *report,
                                         const mco_coarsen_options *options,
                                         const mco_coarsen_json_extras *extras, mco_error *error);

/* ------------------------------------------------------------------------ */
/* Built-in test surface                                                     */
/* ------------------------------------------------------------------------ */

/* The demo surface's resolution by default, and its range. */
#define MCO_DEFAULT_DEMO_RESOLUTION 160
#define MCO_MIN_DEMO_RESOLUTION 16
#define MCO_MAX_DEMO_RESOLUTION 800

typedef struct mco_demo_options {
  uint32_t resolution; /* grid cells along the long axis; 0: MCO_DEFAULT_DEMO_RESOLUTION; from
                          MCO_MIN_DEMO_RESOLUTION to MCO_MAX_DEMO_RESOLUTION (coarser grids
                          lose the genus) */
  uint64_t seed;       /* jitter of the sampling grid; any value */
} mco_demo_options;

/* Makes the built-in default mesh: a closed genus-2 surface with bumps,
   triangulated like a scan (marching tetrahedra over a jittered grid whose
   spacing varies sevenfold), so its triangles vary strongly in size and
   shape. About 8.7 * resolution^2 faces (222,000 at the default). `options`
   may be NULL. */
MCO_API mco_result mco_demo_mesh(const mco_demo_options *options, mco_mesh *mesh);

#ifdef __cplusplus
}
#endif

#endif /* MESHCOARSEN_H */
