/*
 * PLY reader and writer (Turk's polygon file format): ascii, binary little-
 * and big-endian. Vertex x, y, z of any numeric type among other properties,
 * which are skipped; faces as a `vertex_indices` or `vertex_index` list of
 * any integer type, polygons fan-triangulated; the `tristrips` element
 * (strips separated by -1, 0xffffffff in a uint list); every other element
 * skipped; after the last element only blanks may follow. Every count is
 * checked against the bytes that remain before anything is sized from it.
 * On request, an integer face property (meshcoarsen's `cluster`) is kept,
 * one value per triangle.
 */
#include "io/io.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef enum ply_type {
  PLY_NONE = 0,
  PLY_I8,
  PLY_U8,
  PLY_I16,
  PLY_U16,
  PLY_I32,
  PLY_U32,
  PLY_F32,
  PLY_F64
} ply_type;

static const int ply_size[] = {0, 1, 1, 2, 2, 4, 4, 4, 8};

enum { ROLE_NONE = 0, ROLE_X, ROLE_Y, ROLE_Z, ROLE_INDICES, ROLE_LABEL };
enum { ELEMENT_OTHER = 0, ELEMENT_VERTEX, ELEMENT_FACE, ELEMENT_STRIPS };
enum { PLY_ASCII = 0, PLY_LE, PLY_BE };

typedef struct ply_property {
  ply_type type;       /* value type (of the items, for a list) */
  ply_type count_type; /* PLY_NONE for a scalar */
  int role;
} ply_property;

typedef struct ply_element {
  char name[64];
  uint64_t count;
  int kind;
  ply_property *props;
  size_t prop_count;
  int64_t line;
} ply_element;

typedef struct ply_reader {
  const uint8_t *data;
  size_t size, pos;
  const char *name;
  mco_error *error;
  int encoding;
  ply_element *elements;
  size_t element_count;
  mco_text text; /* ascii body */
  uint64_t vertex_count;
  mco_builder builder;
  const char *label_name; /* a face property to keep, per triangle (NULL: none) */
  int have_label;         /* the face element has it */
  uint32_t label;         /* its value in the current face record */
  mco_vec_u32 labels;     /* one per triangle emitted */
} ply_reader;

static ply_type parse_type(const char *s) {
  static const struct {
    const char *name;
    ply_type type;
  } names[] = {{"char", PLY_I8},   {"int8", PLY_I8},     {"uchar", PLY_U8},   {"uint8", PLY_U8},
               {"short", PLY_I16}, {"int16", PLY_I16},   {"ushort", PLY_U16}, {"uint16", PLY_U16},
               {"int", PLY_I32},   {"int32", PLY_I32},   {"uint", PLY_U32},   {"uint32", PLY_U32},
               {"float", PLY_F32}, {"float32", PLY_F32}, {"double", PLY_F64}, {"float64", PLY_F64}};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i)
    if (strcmp(s, names[i].name) == 0) return names[i].type;
  return PLY_NONE;
}

static int is_integer_type(ply_type t) { return t >= PLY_I8 && t <= PLY_U32; }

static mco_result fail_at(ply_reader *r, int64_t line, size_t offset, const char *format, ...)
    MCO_PRINTF(4, 5);
static mco_result fail_at(ply_reader *r, int64_t line, size_t offset, const char *format, ...) {
  char message[400];
  va_list args;
  va_start(args, format);
  vsnprintf(message, sizeof message, format, args);
  va_end(args);
  return mco_fail(r->error, MCO_ERROR_PARSE, r->name, line, (int64_t)offset, "%s", message);
}

static mco_result out_of_memory(ply_reader *r) {
  return mco_fail(r->error, MCO_ERROR_OUT_OF_MEMORY, r->name, 0, -1, "out of memory");
}

static void free_reader(ply_reader *r) {
  for (size_t i = 0; i < r->element_count; ++i) free(r->elements[i].props);
  free(r->elements);
  mco_builder_free(&r->builder);
  free(r->labels.data);
}

/* Splits a header line into at most 8 words (in place, in `line`). */
static int split_words(char *line, char **words, int max) {
  int n = 0;
  char *p = line;
  while (*p && n < max) {
    while (*p == ' ' || *p == '\t') ++p;
    if (!*p) break;
    words[n++] = p;
    while (*p && *p != ' ' && *p != '\t') ++p;
    if (*p) *p++ = '\0';
  }
  return n;
}

/* The next header line into line[] (NUL-terminated, without CR LF); its
   number into *line_no and its offset into *start. */
static mco_result next_header_line(ply_reader *r, int64_t *line_no, size_t *start,
                                   char line[1024]) {
  *start = r->pos;
  if (*start >= r->size) return fail_at(r, *line_no + 1, *start, "header has no end_header line");
  const uint8_t *nl = (const uint8_t *)memchr(r->data + *start, '\n', r->size - *start);
  size_t end = nl ? (size_t)(nl - r->data) : r->size;
  r->pos = nl ? end + 1 : r->size;
  ++*line_no;
  size_t len = end - *start;
  if (len && r->data[*start + len - 1] == '\r') --len;
  if (len >= 1024) return fail_at(r, *line_no, *start, "header line is too long");
  memcpy(line, r->data + *start, len);
  line[len] = '\0';
  if (memchr(line, '\0', len)) return fail_at(r, *line_no, *start, "header contains a NUL byte");
  return MCO_OK;
}

/* "format ENCODING VERSION" */
static mco_result parse_format(ply_reader *r, char **words, int n, int64_t line_no, size_t start) {
  if (n < 3) return fail_at(r, line_no, start, "format line needs an encoding and a version");
  if (strcmp(words[1], "ascii") == 0)
    r->encoding = PLY_ASCII;
  else if (strcmp(words[1], "binary_little_endian") == 0)
    r->encoding = PLY_LE;
  else if (strcmp(words[1], "binary_big_endian") == 0)
    r->encoding = PLY_BE;
  else
    return fail_at(r, line_no, start, "unknown encoding '%s'", words[1]);
  if (strcmp(words[2], "1.0") != 0 && strcmp(words[2], "1") != 0)
    return fail_at(r, line_no, start, "unsupported PLY version '%s'", words[2]);
  return MCO_OK;
}

/* "element NAME COUNT": a new element (vertex, face and tristrips once). */
static mco_result parse_element(ply_reader *r, char **words, int n, int64_t line_no, size_t start) {
  if (n != 3) return fail_at(r, line_no, start, "element line needs a name and a count");
  int64_t count = 0;
  const char *q = mco_parse_integer(words[2], words[2] + strlen(words[2]), &count);
  if (!q || *q || count < 0)
    return fail_at(r, line_no, start, "element count '%s' is not a non-negative integer", words[2]);
  if (r->element_count >= 256) return fail_at(r, line_no, start, "too many elements");
  ply_element *grown =
      (ply_element *)mco_realloc_array(r->elements, r->element_count + 1, sizeof(ply_element));
  if (!grown) return out_of_memory(r);
  r->elements = grown;
  ply_element *e = &r->elements[r->element_count++];
  memset(e, 0, sizeof *e);
  snprintf(e->name, sizeof e->name, "%s", words[1]);
  e->count = (uint64_t)count;
  e->line = line_no;
  e->kind = strcmp(words[1], "vertex") == 0      ? ELEMENT_VERTEX
            : strcmp(words[1], "face") == 0      ? ELEMENT_FACE
            : strcmp(words[1], "tristrips") == 0 ? ELEMENT_STRIPS
                                                 : ELEMENT_OTHER;
  for (size_t i = 0; i + 1 < r->element_count; ++i)
    if (e->kind != ELEMENT_OTHER && r->elements[i].kind == e->kind)
      return fail_at(r, line_no, start, "second '%s' element", e->name);
  return MCO_OK;
}

/* The role of property `name` of type p in element e: a coordinate, the
   vertex indices, the face label asked for, or none. */
static mco_result property_role(ply_reader *r, const ply_element *e, ply_property *p,
                                const char *name, char **words, int64_t line_no, size_t start) {
  if (e->kind == ELEMENT_VERTEX && !p->count_type) {
    if (strcmp(name, "x") == 0)
      p->role = ROLE_X;
    else if (strcmp(name, "y") == 0)
      p->role = ROLE_Y;
    else if (strcmp(name, "z") == 0)
      p->role = ROLE_Z;
  }
  if ((e->kind == ELEMENT_FACE || e->kind == ELEMENT_STRIPS) && p->count_type &&
      (strcmp(name, "vertex_indices") == 0 || strcmp(name, "vertex_index") == 0)) {
    if (!is_integer_type(p->type))
      return fail_at(r, line_no, start, "vertex index type '%s' is not an integer type", words[3]);
    p->role = ROLE_INDICES;
  }
  if (e->kind == ELEMENT_FACE && r->label_name && strcmp(name, r->label_name) == 0) {
    if (p->count_type || !is_integer_type(p->type))
      return fail_at(r, line_no, start, "face property '%s' is not a scalar of an integer type",
                     name);
    p->role = ROLE_LABEL;
    r->have_label = 1;
  }
  return MCO_OK;
}

/* "property TYPE NAME" or "property list COUNT_TYPE TYPE NAME", of the
   last element. */
static mco_result parse_property(ply_reader *r, char **words, int n, int64_t line_no,
                                 size_t start) {
  if (r->element_count == 0) return fail_at(r, line_no, start, "property before any element");
  ply_element *e = &r->elements[r->element_count - 1];
  ply_property p;
  memset(&p, 0, sizeof p);
  const char *name;
  if (n >= 2 && strcmp(words[1], "list") == 0) {
    if (n != 5) return fail_at(r, line_no, start, "list property needs two types and a name");
    p.count_type = parse_type(words[2]);
    p.type = parse_type(words[3]);
    name = words[4];
    if (!is_integer_type(p.count_type))
      return fail_at(r, line_no, start, "list count type '%s' is not an integer type", words[2]);
    if (p.type == PLY_NONE) return fail_at(r, line_no, start, "unknown type '%s'", words[3]);
  } else {
    if (n != 3) return fail_at(r, line_no, start, "property line needs a type and a name");
    p.type = parse_type(words[1]);
    name = words[2];
    if (p.type == PLY_NONE) return fail_at(r, line_no, start, "unknown type '%s'", words[1]);
  }
  mco_result res = property_role(r, e, &p, name, words, line_no, start);
  if (res != MCO_OK) return res;
  for (size_t i = 0; i < e->prop_count; ++i)
    if (p.role && e->props[i].role == p.role)
      return fail_at(r, line_no, start, "property '%s' appears twice", name);
  if (e->prop_count >= 1024) return fail_at(r, line_no, start, "too many properties");
  ply_property *grown =
      (ply_property *)mco_realloc_array(e->props, e->prop_count + 1, sizeof(ply_property));
  if (!grown) return out_of_memory(r);
  e->props = grown;
  e->props[e->prop_count++] = p;
  return MCO_OK;
}

/* What the whole header must hold: a vertex element with x, y and z (of
   at most 2^32 - 2 vertices), faces and strips with their indices, the
   face label asked for. */
static mco_result check_elements(ply_reader *r) {
  if (r->label_name && !r->have_label)
    return mco_fail(r->error, MCO_ERROR_PARSE, r->name, 0, -1, "has no integer face property '%s'",
                    r->label_name);
  for (size_t i = 0; i < r->element_count; ++i) {
    ply_element *e = &r->elements[i];
    int roles = 0;
    for (size_t k = 0; k < e->prop_count; ++k) roles |= 1 << e->props[k].role;
    if (e->kind == ELEMENT_VERTEX) {
      if ((roles & 14) != 14)
        return fail_at(r, e->line, 0, "vertex element lacks an x, y or z property");
      r->vertex_count = e->count;
      if (e->count > MCO_MAX_ELEMENTS)
        return mco_fail(r->error, MCO_ERROR_TOO_LARGE, r->name, e->line, -1,
                        "%llu vertices exceed the limit of 2^32 - 2", (unsigned long long)e->count);
    }
    if ((e->kind == ELEMENT_FACE || e->kind == ELEMENT_STRIPS) && !(roles & (1 << ROLE_INDICES)))
      return fail_at(r, e->line, 0, "%s element has no vertex_indices list", e->name);
  }
  return MCO_OK;
}

/* The header, line by line up to end_header. */
static mco_result parse_header(ply_reader *r) {
  int64_t line_no = 0;
  int have_format = 0;
  char line[1024];
  for (;;) {
    size_t start = 0;
    mco_result res = next_header_line(r, &line_no, &start, line);
    if (res != MCO_OK) return res;
    if (line_no == 1) {
      if (strcmp(line, "ply") != 0)
        return fail_at(r, 1, 0, "not a PLY file (first line is not 'ply')");
      continue;
    }
    char *words[8];
    int n = split_words(line, words, 8);
    if (n == 0 || strcmp(words[0], "comment") == 0 || strcmp(words[0], "obj_info") == 0) continue;
    if (strcmp(words[0], "end_header") == 0) break;
    if (strcmp(words[0], "format") == 0)
      res = parse_format(r, words, n, line_no, start), have_format = 1;
    else if (strcmp(words[0], "element") == 0)
      res = parse_element(r, words, n, line_no, start);
    else if (strcmp(words[0], "property") == 0)
      res = parse_property(r, words, n, line_no, start);
    else
      res = fail_at(r, line_no, start, "unknown header keyword '%s'", words[0]);
    if (res != MCO_OK) return res;
  }
  if (!have_format) return fail_at(r, line_no, r->pos, "header has no format line");
  return check_elements(r);
}

/* ---- binary body ---- */

static inline uint64_t load_bits(const uint8_t *p, int size, int swap) {
  uint64_t v = 0;
  if (swap) { /* the file's byte order is not the host's */
    uint8_t bytes[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (int i = 0; i < size; ++i) bytes[i] = p[size - 1 - i];
    memcpy(&v, bytes, 8);
    return size == 8 ? v : v & ((1ull << (8 * size)) - 1);
  }
  /* fixed-size copies, so that the compiler turns each into one load */
  switch (size) {
    case 1: return p[0];
    case 2: {
      uint16_t x;
      memcpy(&x, p, 2);
      return x;
    }
    case 4: {
      uint32_t x;
      memcpy(&x, p, 4);
      return x;
    }
    default: memcpy(&v, p, 8); return v;
  }
}

static int host_is_little_endian(void) {
  const uint16_t one = 1;
  uint8_t first;
  memcpy(&first, &one, 1);
  return first == 1;
}

static inline double binary_real(const uint8_t *p, ply_type t, int swap) {
  uint64_t bits = load_bits(p, ply_size[t], swap);
  switch (t) {
    case PLY_I8: return (double)(int8_t)bits;
    case PLY_U8: return (double)(uint8_t)bits;
    case PLY_I16: return (double)(int16_t)bits;
    case PLY_U16: return (double)(uint16_t)bits;
    case PLY_I32: return (double)(int32_t)bits;
    case PLY_U32: return (double)(uint32_t)bits;
    case PLY_F32: {
      uint32_t b = (uint32_t)bits;
      float f;
      memcpy(&f, &b, 4);
      return (double)f;
    }
    default: {
      double d;
      memcpy(&d, &bits, 8);
      return d;
    }
  }
}

static inline int64_t binary_integer(const uint8_t *p, ply_type t, int swap) {
  uint64_t bits = load_bits(p, ply_size[t], swap);
  switch (t) {
    case PLY_I8: return (int8_t)bits;
    case PLY_U8: return (uint8_t)bits;
    case PLY_I16: return (int16_t)bits;
    case PLY_U16: return (uint16_t)bits;
    case PLY_I32: return (int32_t)bits;
    default: return (uint32_t)bits;
  }
}

static size_t min_record_bytes(const ply_element *e, int ascii) {
  size_t n = 0;
  for (size_t k = 0; k < e->prop_count; ++k)
    n += ascii
             ? 2
             : (size_t)ply_size[e->props[k].count_type ? e->props[k].count_type : e->props[k].type];
  return n;
}

static mco_result check_room(ply_reader *r, const ply_element *e, size_t remaining, size_t offset) {
  size_t per = min_record_bytes(e, r->encoding == PLY_ASCII);
  if (per && e->count > remaining / per)
    return fail_at(
        r, r->encoding == PLY_ASCII ? r->text.line : 0, offset,
        "element '%s' declares %llu records of at least %zu bytes, but only %zu bytes remain",
        e->name, (unsigned long long)e->count, per, remaining);
  return MCO_OK;
}

/* Validates one index and appends it to the polygon scratch list. */
static mco_result take_index(ply_reader *r, int64_t index, uint64_t record, const ply_element *e,
                             int64_t line, size_t offset) {
  if (index < 0 || (uint64_t)index >= r->vertex_count)
    return fail_at(r, line, offset, "%s %llu uses vertex index %lld, outside 0..%lld", e->name,
                   (unsigned long long)record, (long long)index, (long long)r->vertex_count - 1);
  if (!mco_vec_u32_grow(&r->builder.polygon, 1)) return out_of_memory(r);
  r->builder.polygon.data[r->builder.polygon.size++] = (uint32_t)index;
  return MCO_OK;
}

/* Keeps the value of the face property asked for in the current record. */
static mco_result take_label(ply_reader *r, int64_t value, uint64_t record, int64_t line,
                             size_t offset) {
  if (value < 0 || value > 0xffffffffll)
    return fail_at(r, line, offset, "face %llu has %s %lld, outside 0..4294967295",
                   (unsigned long long)record, r->label_name, (long long)value);
  r->label = (uint32_t)value;
  return MCO_OK;
}

/* Emits the triangles of one strip held in builder.polygon (no -1 inside). */
static int emit_strip(mco_builder *b, const uint32_t *s, size_t n) {
  if (n < 3) return 1;
  if (!mco_vec_u32_grow(&b->indices, 3 * (n - 2))) return 0;
  for (size_t i = 0; i + 2 < n; ++i) {
    uint32_t a = s[i], c = s[i + 2], m = s[i + 1];
    if (a == m || m == c || a == c) continue; /* the strip's own stitching triangles */
    uint32_t *out = b->indices.data + b->indices.size;
    if (i & 1) {
      out[0] = m, out[1] = a, out[2] = c;
    } else {
      out[0] = a, out[1] = m, out[2] = c;
    }
    b->indices.size += 3;
  }
  return 1;
}

static mco_result finish_record(ply_reader *r, const ply_element *e, uint64_t record, int64_t line,
                                size_t offset) {
  mco_builder *b = &r->builder;
  if (e->kind == ELEMENT_FACE) {
    if (b->polygon.size < 3)
      return fail_at(r, line, offset, "face %llu has %zu vertices (at least 3 needed)",
                     (unsigned long long)record, b->polygon.size);
    if (!mco_builder_emit_polygon(b)) return out_of_memory(r);
    if (r->label_name) { /* the record's value for each triangle of its fan */
      size_t triangles = b->polygon.size - 2;
      if (!mco_vec_u32_grow(&r->labels, triangles)) return out_of_memory(r);
      for (size_t i = 0; i < triangles; ++i) r->labels.data[r->labels.size++] = r->label;
    }
  }
  b->polygon.size = 0;
  return MCO_OK;
}

typedef struct strip_scratch {
  int64_t *data;
  size_t capacity;
} strip_scratch;

/* Room for a strip of `count` values in the scratch (NULL: out of memory). */
static int64_t *strip_room(strip_scratch *strip, size_t count) {
  if (!strip->data || count > strip->capacity) {
    size_t capacity = count > strip->capacity ? count : 1;
    int64_t *grown = (int64_t *)mco_realloc_array(strip->data, capacity, sizeof(int64_t));
    if (!grown) return NULL;
    strip->data = grown, strip->capacity = capacity;
  }
  return strip->data;
}

/* Appends a vertex at xyz to the builder (room reserved by the caller). */
static void append_vertex(mco_builder *b, const double xyz[3]) {
  double *out = b->positions.data + b->positions.size;
  out[0] = xyz[0], out[1] = xyz[1], out[2] = xyz[2];
  b->positions.size += 3;
}

static mco_result read_strip_list(ply_reader *r, const ply_element *e, uint64_t record,
                                  const int64_t *values, size_t n, int64_t line, size_t offset) {
  mco_builder *b = &r->builder;
  size_t begin = 0;
  for (size_t i = 0; i <= n; ++i) {
    if (i == n || values[i] == -1 || values[i] == 0xffffffff) { /* -1 as int or as uint */
      if (b->polygon.size - begin >= 3 &&
          !emit_strip(b, b->polygon.data + begin, b->polygon.size - begin))
        return out_of_memory(r);
      begin = b->polygon.size;
      continue;
    }
    mco_result res = take_index(r, values[i], record, e, line, offset);
    if (res != MCO_OK) return res;
  }
  b->polygon.size = 0;
  return MCO_OK;
}

static mco_result truncated(ply_reader *r, const ply_element *e, uint64_t record) {
  return fail_at(r, 0, r->pos, "file ends inside %s %llu of %llu", e->name,
                 (unsigned long long)record, (unsigned long long)e->count);
}

/* Room for the element's vertices or triangles (one per face at least). */
static mco_result reserve_element(ply_reader *r, const ply_element *e) {
  mco_builder *b = &r->builder;
  if (e->kind == ELEMENT_VERTEX && !mco_vec_f64_reserve(&b->positions, (size_t)e->count * 3))
    return out_of_memory(r);
  if (e->kind == ELEMENT_FACE &&
      !mco_vec_u32_reserve(&b->indices, b->indices.size + (size_t)e->count * 3))
    return out_of_memory(r);
  return MCO_OK;
}

/* A vertex element of scalar properties only: records of one size, read
   in one sweep (*done 0 where the element has a list). */
static mco_result read_fixed_vertices(ply_reader *r, const ply_element *e, int swap, int *done) {
  size_t record_size = 0, offset[3] = {0, 0, 0};
  ply_type xyz_type[3] = {PLY_NONE, PLY_NONE, PLY_NONE};
  *done = 0;
  for (size_t k = 0; k < e->prop_count; ++k) {
    if (e->props[k].count_type) return MCO_OK;
    if (e->props[k].role >= ROLE_X && e->props[k].role <= ROLE_Z) {
      offset[e->props[k].role - ROLE_X] = record_size;
      xyz_type[e->props[k].role - ROLE_X] = e->props[k].type;
    }
    record_size += (size_t)ply_size[e->props[k].type];
  }
  *done = 1;
  const uint8_t *base = r->data + r->pos;
  double *out = r->builder.positions.data;
  int all_float =
      xyz_type[0] == PLY_F32 && xyz_type[1] == PLY_F32 && xyz_type[2] == PLY_F32 && !swap;
  for (uint64_t record = 0; record < e->count; ++record, base += record_size, out += 3) {
    if (all_float) {
      float f[3];
      memcpy(&f[0], base + offset[0], 4);
      memcpy(&f[1], base + offset[1], 4);
      memcpy(&f[2], base + offset[2], 4);
      out[0] = f[0], out[1] = f[1], out[2] = f[2];
    } else {
      for (int c = 0; c < 3; ++c) out[c] = binary_real(base + offset[c], xyz_type[c], swap);
    }
    if (!isfinite(out[0]) || !isfinite(out[1]) || !isfinite(out[2]))
      return fail_at(r, 0, (size_t)(base - r->data),
                     "vertex %llu has a coordinate that is not finite", (unsigned long long)record);
  }
  r->builder.positions.size = (size_t)e->count * 3;
  r->pos += (size_t)e->count * record_size;
  return MCO_OK;
}

/* One record of a face element that is exactly one list of 32-bit
   indices: a triangle copied as it is, a polygon index by index. */
static mco_result read_fast_face(ply_reader *r, const ply_element *e, uint64_t record, int swap) {
  mco_builder *b = &r->builder;
  const ply_property *p = &e->props[0];
  size_t record_start = r->pos;
  int cs = ply_size[p->count_type];
  if (r->size - r->pos < (size_t)cs) return truncated(r, e, record);
  int64_t count = binary_integer(r->data + r->pos, p->count_type, swap);
  r->pos += (size_t)cs;
  if (count < 3)
    return fail_at(r, 0, record_start, "face %llu has %lld vertices (at least 3 needed)",
                   (unsigned long long)record, (long long)count);
  if ((uint64_t)count > (r->size - r->pos) / 4) return truncated(r, e, record);
  if (count == 3) {
    if (b->indices.size + 3 > b->indices.capacity && !mco_vec_u32_grow(&b->indices, 3))
      return out_of_memory(r);
    uint32_t *out = b->indices.data + b->indices.size;
    memcpy(out, r->data + r->pos, 12);
    if (swap)
      for (int k = 0; k < 3; ++k)
        out[k] = (uint32_t)binary_integer(r->data + r->pos + 4 * (size_t)k, PLY_U32, 1);
    /* as unsigned, a negative int32 is >= 2^31 > any vertex count */
    if ((out[0] >= r->vertex_count) | (out[1] >= r->vertex_count) | (out[2] >= r->vertex_count)) {
      for (int k = 0; k < 3; ++k)
        if (out[k] >= r->vertex_count)
          return take_index(r, binary_integer(r->data + r->pos + 4 * (size_t)k, p->type, swap),
                            record, e, 0, r->pos + 4 * (size_t)k);
    }
    b->indices.size += 3;
    r->pos += 12;
    return MCO_OK;
  }
  for (int64_t k = 0; k < count; ++k) {
    mco_result res =
        take_index(r, binary_integer(r->data + r->pos, p->type, swap), record, e, 0, r->pos);
    if (res != MCO_OK) return res;
    r->pos += 4;
  }
  return finish_record(r, e, record, 0, record_start);
}

/* A scalar property of the current record: a coordinate or the label
   asked for is kept, the others skipped. */
static mco_result read_binary_scalar(ply_reader *r, const ply_element *e, const ply_property *p,
                                     uint64_t record, int swap, double xyz[3]) {
  int s = ply_size[p->type];
  if (r->size - r->pos < (size_t)s) return truncated(r, e, record);
  if (p->role >= ROLE_X && p->role <= ROLE_Z) {
    double v = binary_real(r->data + r->pos, p->type, swap);
    if (!isfinite(v))
      return fail_at(r, 0, r->pos, "vertex %llu has a coordinate that is not finite",
                     (unsigned long long)record);
    xyz[p->role - ROLE_X] = v;
  } else if (p->role == ROLE_LABEL) {
    mco_result res =
        take_label(r, binary_integer(r->data + r->pos, p->type, swap), record, 0, r->pos);
    if (res != MCO_OK) return res;
  }
  r->pos += (size_t)s;
  return MCO_OK;
}

/* A list property of the current record: the vertex indices of a face or a
   strip (strip: scratch for its values, grown as needed), others skipped. */
static mco_result read_binary_list(ply_reader *r, const ply_element *e, const ply_property *p,
                                   uint64_t record, int swap, strip_scratch *strip) {
  int cs = ply_size[p->count_type], s = ply_size[p->type];
  if (r->size - r->pos < (size_t)cs) return truncated(r, e, record);
  int64_t count = binary_integer(r->data + r->pos, p->count_type, swap);
  size_t count_at = r->pos;
  r->pos += (size_t)cs;
  if (count < 0)
    return fail_at(r, 0, count_at, "%s %llu has a negative list length %lld", e->name,
                   (unsigned long long)record, (long long)count);
  if ((uint64_t)count > (r->size - r->pos) / (size_t)s) return truncated(r, e, record);
  if (p->role != ROLE_INDICES) {
    r->pos += (size_t)count * (size_t)s;
    return MCO_OK;
  }
  if (e->kind == ELEMENT_STRIPS) {
    int64_t *values = strip_room(strip, (size_t)count);
    if (!values) return out_of_memory(r);
    for (int64_t i = 0; i < count; ++i)
      values[i] = binary_integer(r->data + r->pos + (size_t)i * (size_t)s, p->type, swap);
    mco_result res = read_strip_list(r, e, record, values, (size_t)count, 0, r->pos);
    r->pos += (size_t)count * (size_t)s;
    return res;
  }
  for (int64_t i = 0; i < count; ++i) {
    mco_result res =
        take_index(r, binary_integer(r->data + r->pos, p->type, swap), record, e, 0, r->pos);
    if (res != MCO_OK) return res;
    r->pos += (size_t)s;
  }
  return MCO_OK;
}

/* One record of any element, property by property. */
static mco_result read_binary_record(ply_reader *r, const ply_element *e, uint64_t record, int swap,
                                     strip_scratch *strip) {
  size_t record_start = r->pos;
  double xyz[3] = {0, 0, 0};
  for (size_t k = 0; k < e->prop_count; ++k) {
    const ply_property *p = &e->props[k];
    mco_result res = p->count_type ? read_binary_list(r, e, p, record, swap, strip)
                                   : read_binary_scalar(r, e, p, record, swap, xyz);
    if (res != MCO_OK) return res;
  }
  if (e->kind == ELEMENT_VERTEX) {
    append_vertex(&r->builder, xyz);
  } else if (e->kind == ELEMENT_FACE) {
    return finish_record(r, e, record, 0, record_start);
  }
  return MCO_OK;
}

/* A binary element: checked against the bytes that remain, then read by
   the fastest path that fits its layout. */
static mco_result read_binary_element(ply_reader *r, const ply_element *e) {
  int swap = (r->encoding == PLY_BE) == host_is_little_endian();
  mco_result res = check_room(r, e, r->size - r->pos, r->pos);
  if (res == MCO_OK) res = reserve_element(r, e);
  if (res != MCO_OK) return res;
  if (e->kind == ELEMENT_VERTEX) {
    int done = 0;
    res = read_fixed_vertices(r, e, swap, &done);
    if (res != MCO_OK || done) return res;
  }
  int fast_faces = e->kind == ELEMENT_FACE && e->prop_count == 1 &&
                   (e->props[0].type == PLY_I32 || e->props[0].type == PLY_U32);
  strip_scratch strip = {NULL, 0};
  for (uint64_t record = 0; res == MCO_OK && record < e->count; ++record)
    res = fast_faces ? read_fast_face(r, e, record, swap)
                     : read_binary_record(r, e, record, swap, &strip);
  free(strip.data);
  return res;
}

/* ---- ascii body ---- */

static mco_result ascii_integer(ply_reader *r, int64_t *out, const char *what) {
  mco_text_skip_space(&r->text);
  return mco_text_integer(&r->text, out, what);
}

static mco_result read_ascii_element(ply_reader *r, const ply_element *e) {
  mco_text *t = &r->text;
  mco_result res = check_room(r, e, (size_t)(t->end - t->p), (size_t)mco_text_offset(t));
  if (res != MCO_OK) return res;
  mco_builder *b = &r->builder;
  if (e->kind == ELEMENT_VERTEX && !mco_vec_f64_reserve(&b->positions, (size_t)e->count * 3))
    return out_of_memory(r);
  strip_scratch strip = {NULL, 0};
  int64_t *strip_values = NULL;
  for (uint64_t record = 0; record < e->count; ++record) {
    mco_text_skip_space(t);
    int64_t line = t->line;
    size_t record_start = (size_t)mco_text_offset(t);
    double xyz[3] = {0, 0, 0};
    for (size_t k = 0; k < e->prop_count; ++k) {
      const ply_property *p = &e->props[k];
      if (!p->count_type) {
        mco_text_skip_space(t);
        size_t at = (size_t)mco_text_offset(t);
        double v = 0;
        int64_t iv = 0;
        if (is_integer_type(p->type)) {
          res = mco_text_integer(t, &iv, "an integer property value");
          v = (double)iv;
        } else {
          res = mco_text_real(t, p->type == PLY_F32, &v, "a number");
        }
        if (res != MCO_OK) goto done;
        if (p->role >= ROLE_X && p->role <= ROLE_Z) xyz[p->role - ROLE_X] = v;
        if (p->role == ROLE_LABEL) {
          res = take_label(r, iv, record, t->line, at);
          if (res != MCO_OK) goto done;
        }
        continue;
      }
      int64_t count = 0;
      res = ascii_integer(r, &count, "a list length");
      if (res != MCO_OK) goto done;
      if (count < 0 || (uint64_t)count > (size_t)(t->end - t->p) / 2) {
        res = mco_text_fail(t, "%s %llu has an impossible list length %lld", e->name,
                            (unsigned long long)record, (long long)count);
        goto done;
      }
      if (e->kind == ELEMENT_STRIPS && p->role == ROLE_INDICES) {
        if (!(strip_values = strip_room(&strip, (size_t)count))) {
          res = out_of_memory(r);
          goto done;
        }
      }
      for (int64_t i = 0; i < count; ++i) {
        mco_text_skip_space(t);
        size_t at = (size_t)mco_text_offset(t);
        double v = 0;
        int64_t iv = 0;
        if (is_integer_type(p->type))
          res = mco_text_integer(t, &iv, "a list item");
        else
          res = mco_text_real(t, 0, &v, "a list item");
        if (res != MCO_OK) goto done;
        if (p->role != ROLE_INDICES) continue;
        if (e->kind == ELEMENT_STRIPS) {
          strip_values[i] = iv;
          continue;
        }
        res = take_index(r, iv, record, e, t->line, at);
        if (res != MCO_OK) goto done;
      }
      if (e->kind == ELEMENT_STRIPS && p->role == ROLE_INDICES) {
        res = read_strip_list(r, e, record, strip_values, (size_t)count, line, record_start);
        if (res != MCO_OK) goto done;
      }
    }
    if (e->kind == ELEMENT_VERTEX) {
      append_vertex(b, xyz);
    } else if (e->kind == ELEMENT_FACE) {
      res = finish_record(r, e, record, line, record_start);
      if (res != MCO_OK) goto done;
    }
  }
  res = MCO_OK;
done:
  free(strip.data);
  return res;
}

/* After the last element only blanks may follow: more data means that an
   element count is smaller than the data. */
static mco_result check_end(ply_reader *r) {
  if (r->encoding == PLY_ASCII) {
    mco_text_skip_space(&r->text);
    if (r->text.p < r->text.end)
      return mco_text_fail(&r->text,
                           "data after the last element (a count is smaller than the data)");
    return MCO_OK;
  }
  size_t pos = r->pos;
  while (pos < r->size && (r->data[pos] == ' ' || r->data[pos] == '\t' || r->data[pos] == '\r' ||
                           r->data[pos] == '\n'))
    ++pos;
  if (pos < r->size)
    return fail_at(r, 0, r->pos,
                   "%zu bytes after the last element (a count is smaller than the data)",
                   r->size - r->pos);
  return MCO_OK;
}

mco_result mco_read_ply_labelled(const uint8_t *data, size_t size, const char *name,
                                 const char *label_name, mco_mesh *mesh, uint32_t **labels,
                                 mco_error *error) {
  ply_reader r;
  memset(&r, 0, sizeof r);
  r.data = data;
  r.size = size;
  r.name = name;
  r.error = error;
  r.label_name = labels ? label_name : NULL;
  if (labels) *labels = NULL;
  if (size == 0) return mco_fail(error, MCO_ERROR_PARSE, name, 0, 0, "file is empty");
  mco_result res = parse_header(&r);
  if (res == MCO_OK && r.encoding == PLY_ASCII) {
    mco_text_init(&r.text, data, size, name, error);
    r.text.p = (const char *)data + r.pos;
    /* count header lines for error messages */
    for (const char *q = (const char *)data; q < r.text.p; ++q) r.text.line += *q == '\n';
  }
  for (size_t i = 0; res == MCO_OK && i < r.element_count; ++i) {
    if (r.elements[i].prop_count == 0) continue; /* its records take no bytes, however many */
    res = r.encoding == PLY_ASCII ? read_ascii_element(&r, &r.elements[i])
                                  : read_binary_element(&r, &r.elements[i]);
  }
  if (res == MCO_OK) res = check_end(&r);
  /* take_index checked every index against the header's vertex count, which
     is the number of vertices read */
  r.builder.indices_checked = r.builder.positions.size / 3 == r.vertex_count;
  if (res == MCO_OK) res = mco_builder_finish(&r.builder, mesh, name, error);
  if (res == MCO_OK && labels && r.labels.size != mesh->face_count) {
    /* triangle strips carry no face property */
    res = mco_fail(error, MCO_ERROR_PARSE, name, 0, -1,
                   "%zu of its %u triangles have no `%s` value (triangle strips have none)",
                   (size_t)mesh->face_count - r.labels.size, mesh->face_count, label_name);
    mco_mesh_free(mesh);
  }
  if (res == MCO_OK && labels) {
    /* one value per triangle (a mesh without faces still gets an array) */
    *labels = r.labels.data ? r.labels.data : (uint32_t *)malloc(sizeof(uint32_t));
    r.labels.data = NULL;
    if (!*labels) {
      mco_mesh_free(mesh);
      res = mco_fail(error, MCO_ERROR_OUT_OF_MEMORY, name, 0, -1, "out of memory");
    }
  }
  free_reader(&r);
  return res;
}

/* Whether every coordinate is a float's value (then written as floats). */
static int positions_are_float(const mco_mesh *mesh) {
  size_t n = (size_t)mesh->vertex_count * 3;
  for (size_t i = 0; i < n; ++i) {
    double x = mesh->positions[i];
    if ((double)(float)x != x) return 0;
  }
  return 1;
}

mco_result mco_read_ply(const uint8_t *data, size_t size, const char *name, mco_mesh *mesh,
                        mco_error *error) {
  return mco_read_ply_labelled(data, size, name, NULL, mesh, NULL, error);
}

/* ---- writer ---- */

mco_result mco_write_ply(mco_out *out, const mco_mesh *mesh, int ascii, const uint32_t *labels) {
  int as_float = positions_are_float(mesh);
  const char *type = as_float ? "float" : "double";
  mco_out_printf(out,
                 "ply\nformat %s 1.0\ncomment written by meshcoarsen %s\nelement vertex %u\n"
                 "property %s x\nproperty %s y\nproperty %s z\nelement face %u\n"
                 "property list uchar %s vertex_indices\n%s",
                 ascii ? "ascii" : "binary_little_endian", MCO_VERSION_STRING, mesh->vertex_count,
                 type, type, type, mesh->face_count,
                 mesh->vertex_count > 0x7fffffffu ? "uint" : "int",
                 labels ? "property uint cluster\nproperty uchar red\nproperty uchar green\n"
                          "property uchar blue\n"
                        : "");
  mco_out_printf(out, "end_header\n");
  const double *p = mesh->positions;
  uint8_t rgb[3];
  if (ascii) {
    mco_out_positions(out, mesh, "", as_float);
    for (uint32_t f = 0; f < mesh->face_count; ++f) {
      const uint32_t *t = mesh->indices + 3 * (size_t)f;
      if (labels) {
        mco_label_colour(labels[f], rgb);
        mco_out_printf(out, "3 %u %u %u %u %u %u %u\n", t[0], t[1], t[2], labels[f], rgb[0], rgb[1],
                       rgb[2]);
      } else {
        mco_out_printf(out, "3 %u %u %u\n", t[0], t[1], t[2]);
      }
    }
    return MCO_OK;
  }
  uint8_t record[24];
  for (uint32_t v = 0; v < mesh->vertex_count; ++v, p += 3) {
    if (as_float) {
      float f[3] = {(float)p[0], (float)p[1], (float)p[2]};
      memcpy(record, f, 12);
      mco_out_write(out, record, 12);
    } else {
      memcpy(record, p, 24);
      mco_out_write(out, record, 24);
    }
  }
  for (uint32_t f = 0; f < mesh->face_count; ++f) {
    record[0] = 3;
    memcpy(record + 1, mesh->indices + 3 * (size_t)f, 12);
    size_t size = 13;
    if (labels) {
      memcpy(record + 13, &labels[f], 4);
      mco_label_colour(labels[f], record + 17);
      size = 20;
    }
    mco_out_write(out, record, size);
  }
  return MCO_OK;
}
