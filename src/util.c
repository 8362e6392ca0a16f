/*
 * Shared helpers: result strings and error records, overflow-checked
 * allocation, growable arrays, a text cursor that counts lines, correctly
 * rounded number parsing (Clinger's fast path, else strtod_l in the C locale)
 * and shortest round-trip number formatting, the polygon builder the readers
 * share, union-find, a binary heap, a stable radix sort of 64-bit keys, and
 * the vertex -> corner incidence built by counting sort.
 */
#define _GNU_SOURCE
#include "internal.h"

#include <locale.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

const char *mco_version(void) { return MCO_VERSION_STRING; }

/* each result's name and its text */
static const char *const result_names[MCO_RESULT_COUNT][2] = {
    {"MCO_OK", "success"},
    {"MCO_ERROR_INVALID_ARGUMENT", "invalid argument"},
    {"MCO_ERROR_UNKNOWN_FORMAT", "unknown format"},
    {"MCO_ERROR_OPEN", "cannot open file"},
    {"MCO_ERROR_READ", "read error"},
    {"MCO_ERROR_PARSE", "invalid data"},
    {"MCO_ERROR_OUT_OF_MEMORY", "out of memory"},
    {"MCO_ERROR_WRITE", "write error"},
    {"MCO_ERROR_EMPTY", "empty mesh"},
    {"MCO_ERROR_TOO_LARGE", "mesh too large"},
    {"MCO_ERROR_RANGE", "vertex count out of range"},
    {"MCO_ERROR_CANCELLED", "cancelled"},
    {"MCO_ERROR_INTERNAL", "internal error"}};

const char *mco_result_string(mco_result result) {
  return (unsigned)result < MCO_RESULT_COUNT ? result_names[result][1] : "unknown result";
}

const char *mco_result_name(mco_result result) {
  return (unsigned)result < MCO_RESULT_COUNT ? result_names[result][0] : "MCO_ERROR_UNKNOWN";
}

void mco_error_clear(mco_error *error, const char *file) {
  if (!error) return;
  memset(error, 0, sizeof *error);
  error->offset = -1;
  if (file) snprintf(error->file, sizeof error->file, "%s", file);
}

mco_result mco_fail(mco_error *error, mco_result code, const char *file, int64_t line,
                    int64_t offset, const char *format, ...) {
  if (!error) return code;
  error->code = code;
  if (file) snprintf(error->file, sizeof error->file, "%s", file);
  error->line = line;
  error->offset = offset;
  va_list args;
  va_start(args, format);
  vsnprintf(error->message, sizeof error->message, format, args);
  va_end(args);
  return code;
}

int mco_error_format(const mco_error *error, char *buf, size_t size) {
  if (!error) return snprintf(buf, size, "unknown error");
  const char *file = error->file[0] ? error->file : "<input>";
  const char *message = error->message[0] ? error->message : mco_result_string(error->code);
  if (error->line > 0)
    return snprintf(buf, size, "%s:%lld: %s", file, (long long)error->line, message);
  if (error->offset >= 0)
    return snprintf(buf, size, "%s: byte %lld: %s", file, (long long)error->offset, message);
  return snprintf(buf, size, "%s: %s", file, message);
}

/* ---- allocation ---- */

/* Large arrays ask for transparent huge pages: on virtual machines the first
   touch of each 4 KiB page costs microseconds, and the pipeline's arrays are
   touched once, in order. Only a hint: nothing depends on it. */
static void advise_huge(void *p, size_t bytes) {
#ifdef MADV_HUGEPAGE
  const size_t huge = (size_t)2 << 20;
  if (!p || bytes < huge) return;
  uintptr_t begin = ((uintptr_t)p + huge - 1) & ~(uintptr_t)(huge - 1);
  uintptr_t end = ((uintptr_t)p + bytes) & ~(uintptr_t)(huge - 1);
  if (end > begin) (void)madvise((void *)begin, end - begin, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

/* Allocations counted, and the k-th from the start made to fail (tests). */
static uint64_t allocations_made = 0, allocation_to_fail = 0;

void mco_alloc_failure_after(uint64_t k) {
  __atomic_store_n(&allocations_made, 0, __ATOMIC_SEQ_CST);
  __atomic_store_n(&allocation_to_fail, k, __ATOMIC_SEQ_CST);
}

uint64_t mco_alloc_count(void) { return __atomic_load_n(&allocations_made, __ATOMIC_SEQ_CST); }

static int allocation_fails(void) {
  uint64_t made = __atomic_add_fetch(&allocations_made, 1, __ATOMIC_SEQ_CST);
  return made == __atomic_load_n(&allocation_to_fail, __ATOMIC_SEQ_CST);
}

void *mco_alloc_array(size_t count, size_t size) {
  if (allocation_fails()) return NULL;
  if (size && count > SIZE_MAX / size) return NULL;
  size_t bytes = count * size;
  const size_t huge = (size_t)2 << 20;
  if (bytes >= huge) {
    /* start on a huge-page boundary, so that every whole 2 MiB of the array
       can be one huge page (no padding: the tail keeps small pages) */
    void *p = NULL;
    if (posix_memalign(&p, huge, bytes) != 0) return NULL;
    advise_huge(p, bytes);
    return p;
  }
  return malloc(bytes ? bytes : 1);
}

void *mco_calloc_array(size_t count, size_t size) {
  void *p = mco_alloc_array(count, size);
  if (p) memset(p, 0, count * size);
  return p;
}

void *mco_realloc_array(void *p, size_t count, size_t size) {
  if (!p) return mco_alloc_array(count, size); /* a first reservation: huge-page aligned too */
  if (allocation_fails()) return NULL;
  if (size && count > SIZE_MAX / size) return NULL;
  size_t bytes = count * size;
  void *q = realloc(p, bytes ? bytes : 1);
  advise_huge(q, bytes);
  return q;
}

void mco_free(void *pointer) { free(pointer); }

/* ---- changes of topology ---- */

const char *mco_topology_change_name(mco_topology_change_kind kind) {
  static const char *const names[MCO_CHANGE_KIND_COUNT] = {
      "hole_closed",       "handle_cut",      "component_dropped", "hole_closed_coarse",
      "handle_cut_coarse", "neck_cut_coarse", "hole_opened_coarse"};
  return (unsigned)kind < MCO_CHANGE_KIND_COUNT ? names[kind] : "unknown";
}

int mco_change_add(mco_change_list *list, mco_topology_change_kind kind, const double *point,
                   uint32_t component) {
  if (list->count == list->capacity) {
    uint32_t grown = list->capacity ? 2 * list->capacity : 16;
    mco_topology_change *p =
        (mco_topology_change *)mco_realloc_array(list->items, grown, sizeof *p);
    if (!p) return 0;
    list->items = p;
    list->capacity = grown;
  }
  mco_topology_change *c = &list->items[list->count++];
  c->kind = kind;
  memcpy(c->point, point, sizeof c->point);
  c->component = component;
  return 1;
}

/* ---- a binary min-heap ---- */

static int heap_less(const mco_heap_item *x, const mco_heap_item *y) {
  if (x->key != y->key) return x->key < y->key;
  if (x->a != y->a) return x->a < y->a;
  return x->b < y->b; /* deterministic ties */
}

int mco_heap_reserve(mco_heap *h, size_t capacity) {
  if (capacity <= h->capacity) return 1;
  mco_heap_item *p = (mco_heap_item *)mco_realloc_array(h->items, capacity, sizeof(mco_heap_item));
  if (!p) return 0;
  h->items = p;
  h->capacity = capacity;
  return 1;
}

int mco_heap_push(mco_heap *h, mco_heap_item item) {
  if (h->size == h->capacity && !mco_heap_reserve(h, h->capacity ? 2 * h->capacity : 1024))
    return 0;
  size_t i = h->size++;
  while (i > 0) {
    size_t parent = (i - 1) / 2;
    if (!heap_less(&item, &h->items[parent])) break;
    h->items[i] = h->items[parent];
    i = parent;
  }
  h->items[i] = item;
  return 1;
}

mco_heap_item mco_heap_pop(mco_heap *h) {
  mco_heap_item top = h->items[0], last = h->items[--h->size];
  size_t i = 0;
  for (;;) {
    size_t child = 2 * i + 1;
    if (child >= h->size) break;
    if (child + 1 < h->size && heap_less(&h->items[child + 1], &h->items[child])) ++child;
    if (!heap_less(&h->items[child], &last)) break;
    h->items[i] = h->items[child];
    i = child;
  }
  if (h->size) h->items[i] = last;
  return top;
}

#define MCO_VEC_IMPL(NAME, TYPE)                                             \
  int NAME##_reserve(NAME *v, size_t capacity) {                             \
    if (capacity <= v->capacity) return 1;                                   \
    TYPE *data = (TYPE *)mco_realloc_array(v->data, capacity, sizeof(TYPE)); \
    if (!data) return 0;                                                     \
    v->data = data;                                                          \
    v->capacity = capacity;                                                  \
    return 1;                                                                \
  }                                                                          \
  int NAME##_grow(NAME *v, size_t extra) {                                   \
    if (v->size + extra <= v->capacity) return 1;                            \
    size_t want = v->capacity < 1024 ? 1024 : v->capacity + v->capacity / 2; \
    if (want < v->size + extra) want = v->size + extra;                      \
    return NAME##_reserve(v, want);                                          \
  }
MCO_VEC_IMPL(mco_vec_u32, uint32_t)
MCO_VEC_IMPL(mco_vec_f64, double)

/* ---- meshes ---- */

mco_result mco_mesh_alloc(mco_mesh *mesh, uint32_t vertex_count, uint32_t face_count) {
  if (!mesh) return MCO_ERROR_INVALID_ARGUMENT;
  memset(mesh, 0, sizeof *mesh);
  if (vertex_count > MCO_MAX_ELEMENTS || face_count > MCO_MAX_ELEMENTS) return MCO_ERROR_TOO_LARGE;
  mesh->positions = (double *)mco_alloc_array((size_t)vertex_count * 3, sizeof(double));
  mesh->indices = (uint32_t *)mco_alloc_array((size_t)face_count * 3, sizeof(uint32_t));
  if (!mesh->positions || !mesh->indices) {
    mco_mesh_free(mesh);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  mesh->vertex_count = vertex_count;
  mesh->face_count = face_count;
  return MCO_OK;
}

void mco_mesh_free(mco_mesh *mesh) {
  if (!mesh) return;
  free(mesh->positions);
  free(mesh->indices);
  memset(mesh, 0, sizeof *mesh);
}

int mco_positions_are_float(const mco_mesh *mesh) {
  size_t n = (size_t)mesh->vertex_count * 3;
  for (size_t i = 0; i < n; ++i) {
    double x = mesh->positions[i];
    if ((double)(float)x != x) return 0;
  }
  return 1;
}

/* ---- numbers ---- */

static pthread_once_t c_locale_once = PTHREAD_ONCE_INIT;
static locale_t c_locale;
static void c_locale_init(void) { c_locale = newlocale(LC_ALL_MASK, "C", (locale_t)0); }
static locale_t get_c_locale(void) {
  pthread_once(&c_locale_once, c_locale_init);
  return c_locale;
}

static int is_delimiter(const char *p, const char *end) {
  if (p >= end) return 1;
  char c = *p;
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v' || c == '/' ||
         c == '#' || c == '\0';
}

static int starts_word(const char *p, const char *end, const char *word) {
  size_t n = strlen(word);
  if ((size_t)(end - p) < n) return 0;
  for (size_t i = 0; i < n; ++i)
    if ((p[i] | 0x20) != word[i]) return 0;
  return 1;
}

const char *mco_parse_real(const char *p, const char *end, int as_float, double *out) {
  static const double pow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                   1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                   1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  const char *start = p;
  int negative = 0;
  if (p < end && (*p == '-' || *p == '+')) negative = *p++ == '-';
  if (p < end && (*p == 'n' || *p == 'N' || *p == 'i' || *p == 'I')) {
    size_t len = 0;
    double v = 0;
    if (starts_word(p, end, "nan"))
      len = 3, v = NAN;
    else if (starts_word(p, end, "infinity"))
      len = 8, v = INFINITY;
    else if (starts_word(p, end, "inf"))
      len = 3, v = INFINITY;
    if (!len || !is_delimiter(p + len, end)) return NULL;
    *out = negative ? -v : v;
    return p + len;
  }
  uint64_t mantissa = 0;
  int digits = 0, any = 0, exp10 = 0, overflow = 0;
  while (p < end && *p >= '0' && *p <= '9') {
    any = 1;
    if (digits < 19) {
      mantissa = mantissa * 10 + (uint64_t)(*p - '0');
      if (mantissa) ++digits;
    } else {
      ++exp10;
      if (*p != '0') overflow = 1;
    }
    ++p;
  }
  if (p < end && *p == '.') {
    ++p;
    while (p < end && *p >= '0' && *p <= '9') {
      any = 1;
      if (digits < 19) {
        mantissa = mantissa * 10 + (uint64_t)(*p - '0');
        if (mantissa) ++digits;
        --exp10;
      } else if (*p != '0') {
        overflow = 1;
      }
      ++p;
    }
  }
  if (!any) return NULL;
  if (p < end && (*p == 'e' || *p == 'E')) {
    const char *q = p + 1;
    int eneg = 0;
    if (q < end && (*q == '-' || *q == '+')) eneg = *q++ == '-';
    if (q >= end || *q < '0' || *q > '9') return NULL;
    int e = 0;
    while (q < end && *q >= '0' && *q <= '9') {
      if (e < 100000) e = e * 10 + (*q - '0');
      ++q;
    }
    exp10 += eneg ? -e : e;
    p = q;
  }
  if (!is_delimiter(p, end)) return NULL;
  if (!overflow) {
    if (mantissa == 0) {
      *out = negative ? -0.0 : 0.0;
      return p;
    }
    if (!as_float && mantissa <= (1ull << 53) && exp10 >= -22 && exp10 <= 22) {
      double v = (double)mantissa;
      v = exp10 < 0 ? v / pow10[-exp10] : v * pow10[exp10];
      *out = negative ? -v : v;
      return p;
    }
    if (as_float && mantissa <= (1ull << 24) && exp10 >= -10 && exp10 <= 10) {
      float v = (float)mantissa;
      v = exp10 < 0 ? v / (float)pow10[-exp10] : v * (float)pow10[exp10];
      *out = negative ? -(double)v : (double)v;
      return p;
    }
  }
  /* slow path: the C library's correctly rounded conversion */
  char buf[512];
  size_t len = (size_t)(p - start);
  if (len >= sizeof buf) return NULL;
  memcpy(buf, start, len);
  buf[len] = '\0';
  if (as_float)
    *out = (double)strtof_l(buf, NULL, get_c_locale());
  else
    *out = strtod_l(buf, NULL, get_c_locale());
  return p;
}

const char *mco_parse_integer(const char *p, const char *end, int64_t *out) {
  int negative = 0;
  if (p < end && (*p == '-' || *p == '+')) negative = *p++ == '-';
  if (p >= end || *p < '0' || *p > '9') return NULL;
  const int64_t limit = (int64_t)1 << 62;
  int64_t v = 0;
  while (p < end && *p >= '0' && *p <= '9') {
    int digit = *p - '0';
    v = v > (limit - digit) / 10 ? limit : v * 10 + digit; /* saturate without overflowing */
    ++p;
  }
  *out = negative ? -v : v;
  return p;
}

int mco_format_real(char *buf, double value, int as_float) {
  locale_t old = uselocale(get_c_locale());
  int len = 0;
  if (value == 0) {
    len = snprintf(buf, 32, signbit(value) ? "-0" : "0");
  } else {
    for (int precision = as_float ? 6 : 15; precision <= (as_float ? 9 : 17); ++precision) {
      len = snprintf(buf, 32, "%.*g", precision, value);
      double back = as_float ? (double)strtof(buf, NULL) : strtod(buf, NULL);
      if (back == value) break;
    }
  }
  uselocale(old);
  return len;
}

/* ---- text cursor ---- */

void mco_text_init(mco_text *t, const void *data, size_t size, const char *name, mco_error *error) {
  t->begin = t->p = (const char *)data;
  t->end = t->begin + size;
  t->line = 1;
  t->name = name;
  t->error = error;
}

void mco_text_skip_blanks(mco_text *t) {
  while (t->p < t->end &&
         (*t->p == ' ' || *t->p == '\t' || *t->p == '\r' || *t->p == '\f' || *t->p == '\v'))
    ++t->p;
}

void mco_text_skip_space(mco_text *t) {
  for (;;) {
    mco_text_skip_blanks(t);
    if (t->p < t->end && *t->p == '\n') {
      ++t->p;
      ++t->line;
      continue;
    }
    return;
  }
}

void mco_text_next_line(mco_text *t) {
  const char *nl = (const char *)memchr(t->p, '\n', (size_t)(t->end - t->p));
  if (nl) {
    t->p = nl + 1;
    ++t->line;
  } else {
    t->p = t->end;
  }
}

int mco_text_at_line_end(const mco_text *t) {
  return t->p >= t->end || *t->p == '\n' || *t->p == '#';
}

int64_t mco_text_offset(const mco_text *t) { return (int64_t)(t->p - t->begin); }

mco_result mco_text_fail(mco_text *t, const char *format, ...) {
  if (!t->error) return MCO_ERROR_PARSE;
  char message[400];
  va_list args;
  va_start(args, format);
  vsnprintf(message, sizeof message, format, args);
  va_end(args);
  return mco_fail(t->error, MCO_ERROR_PARSE, t->name, t->line, mco_text_offset(t), "%s", message);
}

static void describe_token(const mco_text *t, char *buf, size_t size) {
  if (t->p >= t->end) {
    snprintf(buf, size, "end of file");
    return;
  }
  if (*t->p == '\n' || *t->p == '#') {
    snprintf(buf, size, "end of line");
    return;
  }
  size_t n = 0;
  const char *q = t->p;
  while (q < t->end && n < 24 && *q != ' ' && *q != '\t' && *q != '\r' && *q != '\n') {
    unsigned char c = (unsigned char)*q++;
    buf[n++] = (c >= 32 && c < 127) ? (char)c : '?';
  }
  buf[n] = '\0';
  if (n == 0) snprintf(buf, size, "a blank");
}

mco_result mco_text_real(mco_text *t, int as_float, double *out, const char *what) {
  mco_text_skip_blanks(t);
  const char *q = mco_parse_real(t->p, t->end, as_float, out);
  char token[32];
  if (!q) {
    describe_token(t, token, sizeof token);
    return mco_text_fail(t, "expected %s, found '%s'", what, token);
  }
  if (!isfinite(*out)) {
    describe_token(t, token, sizeof token);
    return mco_text_fail(t, "%s is not a finite number: '%s'", what, token);
  }
  t->p = q;
  return MCO_OK;
}

mco_result mco_text_integer(mco_text *t, int64_t *out, const char *what) {
  mco_text_skip_blanks(t);
  const char *q = mco_parse_integer(t->p, t->end, out);
  if (!q || !(q >= t->end || *q == ' ' || *q == '\t' || *q == '\r' || *q == '\n' || *q == '/' ||
              *q == '#' || *q == '\f' || *q == '\v')) {
    char token[32];
    describe_token(t, token, sizeof token);
    return mco_text_fail(t, "expected %s, found '%s'", what, token);
  }
  t->p = q;
  return MCO_OK;
}

/* ---- builder ---- */

void mco_builder_free(mco_builder *b) {
  free(b->positions.data);
  free(b->indices.data);
  free(b->polygon.data);
  memset(b, 0, sizeof *b);
}

int mco_builder_emit_polygon(mco_builder *b) {
  size_t n = b->polygon.size;
  if (n < 3) return 1;
  if (!mco_vec_u32_grow(&b->indices, 3 * (n - 2))) return 0;
  const uint32_t *p = b->polygon.data;
  uint32_t *out = b->indices.data + b->indices.size;
  for (size_t i = 1; i + 1 < n; ++i) {
    *out++ = p[0];
    *out++ = p[i];
    *out++ = p[i + 1];
  }
  b->indices.size += 3 * (n - 2);
  return 1;
}

mco_result mco_builder_finish(mco_builder *b, mco_mesh *mesh, const char *name, mco_error *error) {
  size_t vertices = b->positions.size / 3, faces = b->indices.size / 3;
  if (vertices > MCO_MAX_ELEMENTS || faces > MCO_MAX_ELEMENTS) {
    mco_builder_free(b);
    return mco_fail(error, MCO_ERROR_TOO_LARGE, name, 0, -1,
                    "%zu vertices and %zu faces exceed the limit of 2^32 - 2", vertices, faces);
  }
  for (size_t i = 0; !b->indices_checked && i < b->indices.size; ++i) {
    if (b->indices.data[i] >= vertices) {
      uint32_t bad = b->indices.data[i];
      mco_builder_free(b);
      return mco_fail(error, MCO_ERROR_PARSE, name, 0, -1,
                      "face %zu uses vertex %u, but the file has only %zu vertices", i / 3, bad,
                      vertices);
    }
  }
  memset(mesh, 0, sizeof *mesh);
  mesh->vertex_count = (uint32_t)vertices;
  mesh->face_count = (uint32_t)faces;
  mesh->positions = b->positions.data ? b->positions.data : (double *)malloc(sizeof(double));
  mesh->indices = b->indices.data ? b->indices.data : (uint32_t *)malloc(sizeof(uint32_t));
  b->positions.data = NULL;
  b->indices.data = NULL;
  mco_builder_free(b);
  if (!mesh->positions || !mesh->indices) {
    mco_mesh_free(mesh);
    return mco_fail(error, MCO_ERROR_OUT_OF_MEMORY, name, 0, -1, "out of memory");
  }
  return MCO_OK;
}

/* ---- threads ---- */

typedef struct parallel_task {
  void (*fn)(void *ctx, int part, int parts);
  void *ctx;
  int part, parts;
} parallel_task;

static void *parallel_main(void *arg) {
  parallel_task *t = (parallel_task *)arg;
  t->fn(t->ctx, t->part, t->parts);
  return NULL;
}

void mco_parallel(int parts, void (*fn)(void *ctx, int part, int parts), void *ctx) {
  if (parts > 64) parts = 64;
  if (parts <= 1) {
    fn(ctx, 0, 1);
    return;
  }
  pthread_t threads[64];
  parallel_task tasks[64];
  int started[64];
  for (int i = 0; i < parts; ++i) {
    tasks[i].fn = fn, tasks[i].ctx = ctx, tasks[i].part = i, tasks[i].parts = parts;
    started[i] = i > 0 && pthread_create(&threads[i], NULL, parallel_main, &tasks[i]) == 0;
  }
  for (int i = 0; i < parts; ++i)
    if (!started[i]) fn(ctx, i, parts); /* this thread's part, or one no thread could take */
  for (int i = 1; i < parts; ++i)
    if (started[i]) pthread_join(threads[i], NULL);
}

int mco_compare_u64(const void *a, const void *b) {
  uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
  return x < y ? -1 : x > y;
}

int mco_compare_u32(const void *a, const void *b) {
  uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
  return x < y ? -1 : x > y;
}

uint64_t mco_morton_code(const double point[3], const double lo[3], double extent) {
  double scale = extent > 0 ? 1023.0 / extent : 0;
  uint64_t code = 0;
  for (int k = 0; k < 3; ++k) {
    double x = (point[k] - lo[k]) * scale;
    uint64_t v = x > 0 ? (uint64_t)(x < 1023.0 ? x : 1023.0) : 0;
    for (int bit = 0; bit < 10; ++bit) code |= ((v >> bit) & 1u) << (3 * bit + k);
  }
  return code;
}

int mco_radix_sort(uint64_t *records, size_t n, size_t words, size_t key) {
  if (n < 2) return 1;
  uint64_t *scratch = (uint64_t *)mco_alloc_array(n * words, sizeof(uint64_t));
  if (!scratch) return 0;
  uint64_t any = 0, all = ~(uint64_t)0;
  for (size_t i = 0; i < n; ++i) any |= records[i * words + key], all &= records[i * words + key];
  uint64_t *from = records, *to = scratch;
  for (unsigned shift = 0; shift < 64; shift += 8) {
    if ((((any ^ all) >> shift) & 0xff) == 0) continue; /* the same byte in every key */
    size_t start[256] = {0};
    for (size_t i = 0; i < n; ++i) start[(from[i * words + key] >> shift) & 0xff]++;
    size_t sum = 0;
    for (int b = 0; b < 256; ++b) {
      size_t c = start[b];
      start[b] = sum;
      sum += c;
    }
    for (size_t i = 0; i < n; ++i) {
      size_t at = start[(from[i * words + key] >> shift) & 0xff]++;
      memcpy(to + at * words, from + i * words, words * sizeof(uint64_t));
    }
    uint64_t *t = from;
    from = to, to = t;
  }
  if (from != records) memcpy(records, from, n * words * sizeof(uint64_t));
  free(scratch);
  return 1;
}

void mco_group_items(const uint32_t *group, uint32_t count, uint32_t groups, uint32_t *start,
                     uint32_t *items) {
  for (uint32_t i = 0; i < count; ++i)
    if (group[i] < groups) ++start[group[i] + 1];
  for (uint32_t g = 0; g < groups; ++g) start[g + 1] += start[g];
  for (uint32_t i = 0; i < count; ++i)
    if (group[i] < groups) items[start[group[i]]++] = i;
  for (uint32_t g = groups; g > 0; --g) start[g] = start[g - 1];
  start[0] = 0;
}

/* ---- union-find ---- */

uint32_t mco_uf_find(uint32_t *parent, uint32_t x) {
  uint32_t root = x;
  while (parent[root] != root) root = parent[root];
  while (parent[x] != root) {
    uint32_t next = parent[x];
    parent[x] = root;
    x = next;
  }
  return root;
}

void mco_uf_union(uint32_t *parent, uint32_t a, uint32_t b) {
  a = mco_uf_find(parent, a);
  b = mco_uf_find(parent, b);
  if (a < b)
    parent[b] = a;
  else if (b < a)
    parent[a] = b;
}

/* ---- incidence ---- */

/* The counting sort in parts: part t counts and places the corners of its
   own range of faces; ranges are in face order, so the result is the same
   for any number of parts. */
typedef struct incidence_job {
  const mco_mesh *mesh;
  mco_incidence *inc;
  uint32_t *counts; /* parts * (vertex_count + 1): per part, then cursors */
  int phase;
} incidence_job;

static void incidence_part(void *ctx, int part, int parts) {
  incidence_job *job = (incidence_job *)ctx;
  size_t corners = (size_t)job->mesh->face_count * 3;
  size_t begin = corners / 3 * (size_t)part / (size_t)parts * 3,
         end = corners / 3 * (size_t)(part + 1) / (size_t)parts * 3;
  const uint32_t *idx = job->mesh->indices;
  uint32_t *cursor = job->counts + (size_t)part * ((size_t)job->mesh->vertex_count + 1);
  if (job->phase == 0) {
    for (size_t c = begin; c < end; ++c) cursor[idx[c]]++;
  } else if (!job->inc->ends) {
    for (size_t c = begin; c < end; ++c) job->inc->corners[cursor[idx[c]]++] = (uint32_t)c;
  } else {
    uint32_t *out = job->inc->corners, *ends = job->inc->ends;
    for (size_t c = begin; c < end; c += 3) {
      uint32_t a = idx[c], b = idx[c + 1], d = idx[c + 2];
      size_t pa = cursor[a]++, pb = cursor[b]++, pd = cursor[d]++;
      out[pa] = (uint32_t)c, ends[2 * pa] = b, ends[2 * pa + 1] = d;
      out[pb] = (uint32_t)c + 1, ends[2 * pb] = d, ends[2 * pb + 1] = a;
      out[pd] = (uint32_t)c + 2, ends[2 * pd] = a, ends[2 * pd + 1] = b;
    }
  }
}

mco_result mco_incidence_build_parts(const mco_mesh *mesh, mco_incidence *inc, int parts,
                                     int with_ends) {
  size_t corners = (size_t)mesh->face_count * 3;
  if (parts < 1 || mesh->face_count < 100000) parts = 1;
  size_t stride = (size_t)mesh->vertex_count + 1;
  inc->offsets = (uint32_t *)mco_alloc_array(stride, sizeof(uint32_t));
  inc->corners = (uint32_t *)mco_alloc_array(corners + 1, sizeof(uint32_t));
  inc->ends = with_ends ? (uint32_t *)mco_alloc_array(2 * corners + 1, sizeof(uint32_t)) : NULL;
  uint32_t *counts = (uint32_t *)mco_calloc_array(stride * (size_t)parts, sizeof(uint32_t));
  if (!inc->offsets || !inc->corners || (with_ends && !inc->ends) || !counts) {
    free(counts);
    mco_incidence_free(inc);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  incidence_job job = {mesh, inc, counts, 0};
  mco_parallel(parts, incidence_part, &job);
  /* offsets, and each part's cursor: after the earlier parts' corners of v */
  uint32_t total = 0;
  for (uint32_t v = 0; v < mesh->vertex_count; ++v) {
    inc->offsets[v] = total;
    for (int p = 0; p < parts; ++p) {
      uint32_t n = counts[(size_t)p * stride + v];
      counts[(size_t)p * stride + v] = total;
      total += n;
    }
  }
  inc->offsets[mesh->vertex_count] = total;
  job.phase = 1;
  mco_parallel(parts, incidence_part, &job);
  free(counts);
  return MCO_OK;
}

uint32_t mco_incidence_longest(const mco_incidence *inc, uint32_t begin, uint32_t end) {
  uint32_t longest = 0;
  for (uint32_t v = begin; v < end; ++v) {
    uint32_t n = inc->offsets[v + 1] - inc->offsets[v];
    longest = n > longest ? n : longest;
  }
  return longest;
}

mco_result mco_incidence_build(const mco_mesh *mesh, mco_incidence *inc) {
  return mco_incidence_build_parts(mesh, inc, 1, 0);
}

void mco_incidence_free(mco_incidence *inc) {
  free(inc->offsets);
  free(inc->corners);
  free(inc->ends);
  inc->offsets = inc->corners = inc->ends = NULL;
}

/* Coordinates far from 1 overflow or underflow the squares and fourth
   powers of lengths the clustering sums (areas, energies): inputs whose
   largest coordinate or extent lies outside 2^-40 .. 2^40 are worked on
   scaled by a power of two (exact), chosen to bring the extent near 1,
   and the output is scaled back; 0 for every other input. */
int mco_working_scale(const mco_mesh *m) {
  /* over the vertices the faces use (a stray unused vertex far away is the
     clean-up's to drop, not a reason to shrink the mesh) */
  double most = 0, low[3] = {INFINITY, INFINITY, INFINITY},
         high[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t i = 0; m->indices && i < 3 * (size_t)m->face_count; ++i) {
    uint32_t v = m->indices[i];
    if (v >= m->vertex_count) continue; /* the clean-up's to refuse */
    for (int k = 0; k < 3; ++k) {
      double x = m->positions[3 * (size_t)v + (size_t)k];
      if (!isfinite(x)) continue;
      if (fabs(x) > most) most = fabs(x);
      if (x < low[k]) low[k] = x;
      if (x > high[k]) high[k] = x;
    }
  }
  double extent = 0;
  for (int k = 0; k < 3; ++k)
    if (high[k] - low[k] > extent) extent = high[k] - low[k];
  const double limit = 1099511627776.0; /* 2^40 */
  if (!(most > 0) || (most <= limit && extent >= 1 / limit && extent <= limit)) return 0;
  int scale = -ilogb(extent > 0 && isfinite(extent) ? extent : most);
  while (scale > -1000 && ldexp(most, scale) > limit * limit) --scale;
  return scale;
}

void mco_scale_positions(double *x, size_t count, int scale) {
  for (size_t i = 0; i < count; ++i) x[i] = ldexp(x[i], scale);
}
