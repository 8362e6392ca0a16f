/*
 * File access for every format: tells the format from the extension, loads
 * a file (inflating gzip with zlib, growing the buffer as decoded data
 * arrives), hands the bytes to the format's reader, and writes a mesh in the
 * format of its path through the atomic writer (output.c), or into memory.
 * Built with MCO_NO_ZLIB (the WebAssembly build), a gzip stream is refused.
 */
#define _GNU_SOURCE
#include "io/io.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#ifndef MCO_NO_ZLIB
#include <zlib.h>
#endif

static int ends_with_ci(const char *s, size_t len, const char *suffix) {
  size_t n = strlen(suffix);
  if (len < n) return 0;
  for (size_t i = 0; i < n; ++i) {
    char c = s[len - n + i];
    if (c >= 'A' && c <= 'Z') c = (char)(c + 32);
    if (c != suffix[i]) return 0;
  }
  return 1;
}

mco_format mco_format_from_path(const char *path, int *gzipped) {
  if (gzipped) *gzipped = 0;
  if (!path) return MCO_FORMAT_UNKNOWN;
  size_t len = strlen(path);
  if (ends_with_ci(path, len, ".gz")) {
    len -= 3;
    if (gzipped) *gzipped = 1;
  }
  if (ends_with_ci(path, len, ".ply")) return MCO_FORMAT_PLY;
  if (ends_with_ci(path, len, ".obj")) return MCO_FORMAT_OBJ;
  if (ends_with_ci(path, len, ".off")) return MCO_FORMAT_OFF;
  if (ends_with_ci(path, len, ".stl")) return MCO_FORMAT_STL;
  return MCO_FORMAT_UNKNOWN;
}

const char *mco_format_name(mco_format format) {
  switch (format) {
    case MCO_FORMAT_PLY: return "ply";
    case MCO_FORMAT_OBJ: return "obj";
    case MCO_FORMAT_OFF: return "off";
    case MCO_FORMAT_STL: return "stl";
    default: return "unknown";
  }
}

/* ---- reading ---- */

#ifdef MCO_NO_ZLIB
static mco_result inflate_all(const uint8_t *data, size_t size, const char *name, uint8_t **out,
                              size_t *out_size, mco_error *error) {
  (void)data, (void)size, (void)out, (void)out_size;
  return mco_fail(error, MCO_ERROR_PARSE, name, 0, 0,
                  "a gzip stream, and this build has no zlib: decompress it first");
}
#else
static mco_result inflate_all(const uint8_t *data, size_t size, const char *name, uint8_t **out,
                              size_t *out_size, mco_error *error) {
  z_stream z;
  memset(&z, 0, sizeof z);
  if (inflateInit2(&z, 15 + 16) != Z_OK)
    return mco_fail(error, MCO_ERROR_OUT_OF_MEMORY, name, 0, -1, "cannot start zlib");
  size_t capacity = size < ((size_t)1 << 26) ? size * 4 + 4096 : size * 2, used = 0;
  uint8_t *buf = (uint8_t *)mco_alloc_array(capacity, 1);
  if (!buf) {
    inflateEnd(&z);
    return mco_fail(error, MCO_ERROR_OUT_OF_MEMORY, name, 0, -1, "out of memory");
  }
  size_t consumed = 0;
  int status = Z_OK;
  /* a gzip bomb must fail cleanly, not exhaust the machine: no more than
     half of the physical memory for the decompressed bytes */
  long pages = sysconf(_SC_PHYS_PAGES), page_size = sysconf(_SC_PAGESIZE);
  size_t limit = pages > 0 && page_size > 0 ? (size_t)pages / 2 * (size_t)page_size : SIZE_MAX;
  for (;;) {
    if (used == capacity) {
      if (capacity >= limit) {
        free(buf);
        inflateEnd(&z);
        return mco_fail(
            error, MCO_ERROR_OUT_OF_MEMORY, name, 0, (int64_t)consumed,
            "gzip stream decompresses to more than %zu bytes, half of this machine's memory",
            limit);
      }
      size_t grown = capacity + capacity / 2;
      if (grown > limit) grown = limit;
      uint8_t *next = grown > capacity ? (uint8_t *)mco_realloc_array(buf, grown, 1) : NULL;
      if (!next) {
        free(buf);
        inflateEnd(&z);
        return mco_fail(error, MCO_ERROR_OUT_OF_MEMORY, name, 0, -1,
                        "out of memory after inflating %zu bytes", used);
      }
      buf = next;
      capacity = grown;
    }
    size_t in_chunk = size - consumed > (1u << 30) ? (1u << 30) : size - consumed;
    size_t out_chunk = capacity - used > (1u << 30) ? (1u << 30) : capacity - used;
    z.next_in = (Bytef *)(data + consumed);
    z.avail_in = (uInt)in_chunk;
    z.next_out = buf + used;
    z.avail_out = (uInt)out_chunk;
    status = inflate(&z, Z_NO_FLUSH);
    consumed += in_chunk - z.avail_in;
    used += out_chunk - z.avail_out;
    if (status == Z_STREAM_END) {
      /* concatenated gzip members continue; trailing zero padding ends it */
      size_t rest = consumed;
      while (rest < size && data[rest] == 0) ++rest;
      if (rest >= size) break;
      if (size - rest >= 2 && data[rest] == 0x1f && data[rest + 1] == 0x8b) {
        consumed = rest;
        inflateReset(&z);
        continue;
      }
      break; /* trailing garbage after the stream is ignored, as gzip does */
    }
    if (status == Z_BUF_ERROR && consumed == size) {
      free(buf);
      inflateEnd(&z);
      return mco_fail(error, MCO_ERROR_PARSE, name, 0, (int64_t)consumed,
                      "gzip stream is truncated (%zu bytes decoded)", used);
    }
    if (status != Z_OK && status != Z_BUF_ERROR) {
      const char *why = z.msg ? z.msg : "corrupt data";
      mco_fail(error, status == Z_MEM_ERROR ? MCO_ERROR_OUT_OF_MEMORY : MCO_ERROR_PARSE, name, 0,
               (int64_t)consumed, "gzip stream is invalid: %s", why);
      free(buf);
      inflateEnd(&z);
      return status == Z_MEM_ERROR ? MCO_ERROR_OUT_OF_MEMORY : MCO_ERROR_PARSE;
    }
  }
  inflateEnd(&z);
  *out = buf;
  *out_size = used;
  return MCO_OK;
}
#endif

/* The format's reader; with `labels`, the PLY reader that also keeps the
   face property `label_name` (other formats have none). */
static mco_result dispatch(const uint8_t *data, size_t size, mco_format format, const char *name,
                           const char *label_name, uint32_t **labels, mco_mesh *mesh,
                           mco_error *error) {
  if (labels && format != MCO_FORMAT_PLY && format != MCO_FORMAT_UNKNOWN)
    return mco_fail(error, MCO_ERROR_PARSE, name, 0, -1,
                    "has no integer face property '%s' (an %s file: only PLY files have face "
                    "properties)",
                    label_name, mco_format_name(format));
  switch (format) {
    case MCO_FORMAT_PLY:
      return labels ? mco_read_ply_labelled(data, size, name, label_name, mesh, labels, error)
                    : mco_read_ply(data, size, name, mesh, error);
    case MCO_FORMAT_OBJ: return mco_read_obj(data, size, name, mesh, error);
    case MCO_FORMAT_OFF: return mco_read_off(data, size, name, mesh, error);
    case MCO_FORMAT_STL: return mco_read_stl(data, size, name, mesh, error);
    default:
      return mco_fail(error, MCO_ERROR_UNKNOWN_FORMAT, name, 0, -1,
                      "unknown format (expected .ply, .obj, .off or .stl, optionally .gz)");
  }
}

/* mco_read_memory, also keeping a face property when `labels` is not NULL. */
static mco_result read_memory(const void *data, size_t size, mco_format format, int gzipped,
                              const char *name, const char *label_name, uint32_t **labels,
                              mco_mesh *mesh, mco_error *error) {
  if (format == MCO_FORMAT_UNKNOWN)
    return dispatch(NULL, 0, format, name, label_name, labels, mesh, error);
  if (!gzipped)
    return dispatch((const uint8_t *)data, size, format, name, label_name, labels, mesh, error);
  if (size < 2 || ((const uint8_t *)data)[0] != 0x1f || ((const uint8_t *)data)[1] != 0x8b)
    return mco_fail(error, MCO_ERROR_PARSE, name, 0, 0, "not a gzip file (no gzip signature)");
  uint8_t *plain = NULL;
  size_t plain_size = 0;
  mco_result r = inflate_all((const uint8_t *)data, size, name, &plain, &plain_size, error);
  if (r != MCO_OK) return r;
  r = dispatch(plain, plain_size, format, name, label_name, labels, mesh, error);
  free(plain);
  return r;
}

mco_result mco_read_memory(const void *data, size_t size, mco_format format, int gzipped,
                           const char *name, mco_mesh *mesh, mco_error *error) {
  if (!name) name = "<memory>";
  mco_error_clear(error, name);
  if (!mesh || (!data && size))
    return mco_fail(error, MCO_ERROR_INVALID_ARGUMENT, name, 0, -1, "no data");
  memset(mesh, 0, sizeof *mesh);
  return read_memory(data, size, format, gzipped, name, NULL, NULL, mesh, error);
}

/* mco_read, also keeping a face property when `labels` is not NULL. */
static mco_result read_path(const char *path, const char *label_name, uint32_t **labels,
                            mco_mesh *mesh, mco_error *error) {
  int gzipped = 0;
  mco_format format = mco_format_from_path(path, &gzipped);
  if (format == MCO_FORMAT_UNKNOWN)
    return dispatch(NULL, 0, format, path, label_name, labels, mesh, error);
  char why[256];
  int fd = open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    return mco_fail(error, MCO_ERROR_OPEN, path, 0, -1, "cannot open: %s",
                    mco_error_text(errno, why, sizeof why));
  struct stat st;
  if (fstat(fd, &st) != 0) {
    int e = errno;
    close(fd);
    return mco_fail(error, MCO_ERROR_OPEN, path, 0, -1, "cannot stat: %s",
                    mco_error_text(e, why, sizeof why));
  }
  if (S_ISDIR(st.st_mode)) {
    close(fd);
    return mco_fail(error, MCO_ERROR_OPEN, path, 0, -1, "is a directory, not a file");
  }
  size_t capacity = S_ISREG(st.st_mode) && st.st_size > 0 ? (size_t)st.st_size : 65536, size = 0;
  uint8_t *data = (uint8_t *)mco_alloc_array(capacity, 1);
  if (!data) {
    close(fd);
    return mco_fail(error, MCO_ERROR_OUT_OF_MEMORY, path, 0, -1, "out of memory for %zu bytes",
                    capacity);
  }
  for (;;) {
    if (size == capacity) {
      if (S_ISREG(st.st_mode) && size == (size_t)st.st_size) {
        /* a regular file read completely: check for growth without reallocating first */
        uint8_t probe;
        ssize_t extra = read(fd, &probe, 1);
        if (extra == 0) break;
        if (extra < 0) {
          if (errno == EINTR) continue;
          break;
        }
        uint8_t *grown = (uint8_t *)mco_realloc_array(data, capacity, 2);
        if (!grown) {
          free(data);
          close(fd);
          return mco_fail(error, MCO_ERROR_OUT_OF_MEMORY, path, 0, -1, "out of memory");
        }
        data = grown;
        capacity *= 2;
        data[size++] = probe;
        continue;
      }
      size_t grown_capacity = capacity * 2;
      uint8_t *grown =
          grown_capacity > capacity ? (uint8_t *)mco_realloc_array(data, grown_capacity, 1) : NULL;
      if (!grown) {
        free(data);
        close(fd);
        return mco_fail(error, MCO_ERROR_OUT_OF_MEMORY, path, 0, -1, "out of memory");
      }
      data = grown;
      capacity = grown_capacity;
    }
    size_t want = capacity - size > (1u << 30) ? (1u << 30) : capacity - size;
    ssize_t got = read(fd, data + size, want);
    if (got < 0) {
      if (errno == EINTR) continue;
      int e = errno;
      free(data);
      close(fd);
      return mco_fail(error, MCO_ERROR_READ, path, 0, (int64_t)size, "read failed: %s",
                      mco_error_text(e, why, sizeof why));
    }
    if (got == 0) break;
    size += (size_t)got;
  }
  close(fd);
  mco_result r = read_memory(data, size, format, gzipped, path, label_name, labels, mesh, error);
  free(data);
  return r;
}

mco_result mco_read(const char *path, mco_mesh *mesh, mco_error *error) {
  mco_error_clear(error, path);
  if (!path || !mesh) return mco_fail(error, MCO_ERROR_INVALID_ARGUMENT, path, 0, -1, "no path");
  memset(mesh, 0, sizeof *mesh);
  return read_path(path, NULL, NULL, mesh, error);
}

mco_result mco_read_face_property(const char *path, const char *name, uint32_t **values,
                                  uint32_t *count, mco_error *error) {
  mco_error_clear(error, path);
  if (values) *values = NULL;
  if (count) *count = 0;
  if (!path || !name || !*name || !values || !count)
    return mco_fail(error, MCO_ERROR_INVALID_ARGUMENT, path, 0, -1,
                    "no path, property name or place for the values");
  mco_mesh mesh;
  memset(&mesh, 0, sizeof mesh);
  mco_result r = read_path(path, name, values, &mesh, error);
  if (r != MCO_OK) return r;
  *count = mesh.face_count;
  mco_mesh_free(&mesh);
  return MCO_OK;
}

typedef struct mesh_body {
  const mco_mesh *mesh;
  const mco_write_options *opts;
  mco_format format;
} mesh_body;

static mco_result write_mesh_body(mco_out *out, void *ctx) {
  const mesh_body *b = (const mesh_body *)ctx;
  switch (b->format) {
    case MCO_FORMAT_PLY: return mco_write_ply(out, b->mesh, b->opts->ascii, b->opts->face_labels);
    case MCO_FORMAT_OBJ: return mco_write_obj(out, b->mesh);
    case MCO_FORMAT_OFF: return mco_write_off(out, b->mesh);
    default: return mco_write_stl(out, b->mesh);
  }
}

/* Checks a mesh to write and tells its format and compression, from the
   options, else from `path` (when given). */
static mco_result write_request(const char *path, const mco_mesh *mesh,
                                const mco_write_options *options, mco_write_options *opts,
                                mco_format *format, int *gzipped, mco_error *error) {
  memset(opts, 0, sizeof *opts);
  if (options) *opts = *options;
  if (!mesh || (mesh->vertex_count && !mesh->positions) || (mesh->face_count && !mesh->indices))
    return mco_fail(error, MCO_ERROR_INVALID_ARGUMENT, path, 0, -1, "no mesh");
  *gzipped = 0;
  mco_format from_path = path ? mco_format_from_path(path, gzipped) : MCO_FORMAT_UNKNOWN;
  *format = opts->format ? opts->format : from_path;
  if (*format == MCO_FORMAT_UNKNOWN || *format > MCO_FORMAT_STL)
    return mco_fail(
        error, MCO_ERROR_UNKNOWN_FORMAT, path, 0, -1,
        path ? "unknown output format (expected .ply, .obj, .off or .stl, optionally .gz)"
             : "no output format given (options.format)");
  if (opts->gzip) *gzipped = opts->gzip > 0;
  for (size_t i = 0; i < (size_t)mesh->face_count * 3; ++i)
    if (mesh->indices[i] >= mesh->vertex_count)
      return mco_fail(error, MCO_ERROR_INVALID_ARGUMENT, path, 0, -1,
                      "face %zu uses vertex %u of %u", i / 3, mesh->indices[i], mesh->vertex_count);
  return MCO_OK;
}

mco_result mco_write(const char *path, const mco_mesh *mesh, const mco_write_options *options,
                     mco_error *error) {
  mco_error_clear(error, path);
  if (!path) return mco_fail(error, MCO_ERROR_INVALID_ARGUMENT, path, 0, -1, "no path");
  mco_write_options opts;
  mco_format format = MCO_FORMAT_UNKNOWN;
  int gzipped = 0;
  mco_result r = write_request(path, mesh, options, &opts, &format, &gzipped, error);
  if (r != MCO_OK) return r;
  mesh_body b = {mesh, &opts, format};
  return mco_write_atomically(path, gzipped, write_mesh_body, &b, error);
}

mco_result mco_write_memory(const mco_mesh *mesh, const mco_write_options *options, void **data,
                            size_t *size, mco_error *error) {
  mco_error_clear(error, NULL);
  if (!data || !size)
    return mco_fail(error, MCO_ERROR_INVALID_ARGUMENT, NULL, 0, -1, "no place for the bytes");
  *data = NULL;
  *size = 0;
  mco_write_options opts;
  mco_format format = MCO_FORMAT_UNKNOWN;
  int gzipped = 0;
  mco_result r = write_request(NULL, mesh, options, &opts, &format, &gzipped, error);
  if (r == MCO_OK && gzipped)
    r = mco_fail(error, MCO_ERROR_INVALID_ARGUMENT, NULL, 0, -1,
                 "gzip is written to files only (mco_write)");
  if (r != MCO_OK) return r;
  mesh_body b = {mesh, &opts, format};
  return mco_write_to_memory(NULL, write_mesh_body, &b, data, size, error);
}
