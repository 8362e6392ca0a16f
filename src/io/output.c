/*
 * Writing: a buffered output stream (gzip-compressing when asked) that keeps
 * the first failure, and the atomic writer: a temporary file beside the
 * target, renamed into place only when everything was written and flushed,
 * so that a failed write leaves no file and never clobbers one; or the
 * same stream into a growing buffer in memory (mco_write_memory). Built with
 * MCO_NO_ZLIB (the WebAssembly build), gzip is refused.
 */
#define _GNU_SOURCE
#include "io/io.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#ifndef MCO_NO_ZLIB
#include <zlib.h>
#endif

struct mco_out {
  int fd;
#ifndef MCO_NO_ZLIB
  gzFile gz;
#endif
  int in_memory; /* the buffer grows and is the result: nothing is flushed */
  uint8_t *buf;
  size_t used, capacity;
  int failed;
  int saved_errno;
};

static void out_flush(mco_out *out) {
  if (out->failed || out->used == 0) {
    out->used = 0;
    return;
  }
#ifndef MCO_NO_ZLIB
  if (out->gz) {
    size_t done = 0;
    while (done < out->used) {
      unsigned chunk = out->used - done > (1u << 30) ? (1u << 30) : (unsigned)(out->used - done);
      int n = gzwrite(out->gz, out->buf + done, chunk);
      if (n <= 0) {
        out->failed = 1;
        out->saved_errno = errno ? errno : EIO;
        break;
      }
      done += (size_t)n;
    }
  } else
#endif
  {
    size_t done = 0;
    while (done < out->used) {
      ssize_t n = write(out->fd, out->buf + done, out->used - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        out->failed = 1;
        out->saved_errno = n < 0 ? errno : EIO;
        break;
      }
      done += (size_t)n;
    }
  }
  out->used = 0;
}

/* In memory: twice the room, or the stream fails (out of memory). */
static void out_grow(mco_out *out) {
  uint8_t *grown = (uint8_t *)mco_realloc_array(out->buf, out->capacity, 2);
  if (!grown) {
    out->failed = 1;
    out->saved_errno = ENOMEM;
    return;
  }
  out->buf = grown;
  out->capacity *= 2;
}

void mco_out_write(mco_out *out, const void *data, size_t size) {
  const uint8_t *p = (const uint8_t *)data;
  while (size && !out->failed) {
    size_t room = out->capacity - out->used;
    size_t n = size < room ? size : room;
    memcpy(out->buf + out->used, p, n);
    out->used += n;
    p += n;
    size -= n;
    if (out->used == out->capacity) out->in_memory ? out_grow(out) : out_flush(out);
  }
}

void mco_out_printf(mco_out *out, const char *format, ...) {
  char line[1024];
  va_list args;
  va_start(args, format);
  int n = vsnprintf(line, sizeof line, format, args);
  va_end(args);
  if (n < 0) {
    out->failed = 1;
    return;
  }
  mco_out_write(out, line, (size_t)n < sizeof line ? (size_t)n : sizeof line - 1);
}

/* mco_format_real's text. */
static void out_real(mco_out *out, double value, int as_float) {
  char buf[40];
  int n = mco_format_real(buf, value, as_float);
  mco_out_write(out, buf, (size_t)n);
}

void mco_out_positions(mco_out *out, const mco_mesh *mesh, const char *prefix, int as_float) {
  size_t prefix_length = strlen(prefix);
  const double *p = mesh->positions;
  for (uint32_t v = 0; v < mesh->vertex_count; ++v, p += 3) {
    mco_out_write(out, prefix, prefix_length);
    out_real(out, p[0], as_float);
    mco_out_write(out, " ", 1);
    out_real(out, p[1], as_float);
    mco_out_write(out, " ", 1);
    out_real(out, p[2], as_float);
    mco_out_write(out, "\n", 1);
  }
}

/* Creates the file `temp` names, its last six characters (XXXXXX) made
   unique, as mkostemp does but with the mode of any new file (0666 less
   the process's umask, applied by the kernel): mkostemp's 0600 would have
   to be widened with the umask, which cannot be read without changing it
   for every thread of the process. -1 and errno on failure. */
static int create_temp(char *temp) {
  static const char letters[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789";
  char *x = temp + strlen(temp) - 6;
  /* distinct in every call alive at once (its own buffer), then the clock */
  uint64_t state = (uint64_t)(uintptr_t)temp ^ ((uint64_t)getpid() << 40);
  for (int attempt = 0; attempt < 1000; ++attempt) {
    struct timespec now;
    clock_gettime(CLOCK_REALTIME, &now);
    state += (uint64_t)now.tv_nsec + ((uint64_t)now.tv_sec << 30);
    uint64_t z = mco_splitmix_next(&state);
    for (int i = 0; i < 6; ++i, z /= 62) x[i] = letters[z % 62];
    int fd = open(temp, O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
  errno = EEXIST;
  return -1;
}

#ifdef MCO_NO_ZLIB
static mco_result out_start_gzip(mco_out *out) {
  (void)out;
  return MCO_ERROR_INVALID_ARGUMENT; /* refused before: see mco_write_atomically */
}
static int out_end_gzip(mco_out *out) {
  (void)out;
  return 0;
}
#else
/* The stream compresses from here on, into a duplicate of its descriptor
   (closed by gzclose, so the file's own stays for fsync and close). */
static mco_result out_start_gzip(mco_out *out) {
  int dup_fd = dup(out->fd);
  out->gz = dup_fd >= 0 ? gzdopen(dup_fd, "wb6") : NULL;
  if (out->gz) return MCO_OK;
  if (dup_fd >= 0) close(dup_fd);
  return MCO_ERROR_OUT_OF_MEMORY;
}
/* Ends the compressed stream; nonzero when it could not be completed. */
static int out_end_gzip(mco_out *out) {
  int failed = out->gz && gzclose(out->gz) != Z_OK;
  out->gz = NULL;
  return failed;
}
#endif

mco_result mco_write_atomically(const char *path, int gzipped,
                                mco_result (*body)(mco_out *out, void *ctx), void *ctx,
                                mco_error *error) {
#ifdef MCO_NO_ZLIB
  if (gzipped)
    return mco_fail(error, MCO_ERROR_INVALID_ARGUMENT, path, 0, -1,
                    "cannot compress: this build has no zlib");
#endif
  size_t len = strlen(path);
  char *temp = (char *)malloc(len + 16);
  if (!temp) return mco_fail(error, MCO_ERROR_OUT_OF_MEMORY, path, 0, -1, "out of memory");
  snprintf(temp, len + 16, "%s.tmp-XXXXXX", path);
  char why[256];
  int fd = create_temp(temp);
  if (fd < 0) {
    int e = errno;
    free(temp);
    return mco_fail(error, MCO_ERROR_WRITE, path, 0, -1,
                    "cannot create a temporary file beside it: %s",
                    mco_error_text(e, why, sizeof why));
  }

  mco_out out;
  memset(&out, 0, sizeof out);
  out.fd = fd;
  out.capacity = (size_t)1 << 20;
  out.buf = (uint8_t *)malloc(out.capacity);
  mco_result r = MCO_OK;
  if (!out.buf) r = MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK && gzipped) r = out_start_gzip(&out);
  if (r == MCO_OK) {
    r = body(&out, ctx);
    out_flush(&out);
    if (out_end_gzip(&out) != 0 && !out.failed) {
      out.failed = 1;
      out.saved_errno = EIO;
    }
    if (r == MCO_OK && out.failed) r = MCO_ERROR_WRITE;
  }
  if (r == MCO_OK && fsync(fd) != 0 && errno != EINVAL && errno != EROFS) {
    out.saved_errno = errno;
    r = MCO_ERROR_WRITE;
  }
  if (close(fd) != 0 && r == MCO_OK) {
    out.saved_errno = errno;
    r = MCO_ERROR_WRITE;
  }
  if (r == MCO_OK && rename(temp, path) != 0) {
    out.saved_errno = errno;
    r = MCO_ERROR_WRITE;
  }
  if (r != MCO_OK) {
    unlink(temp);
    if (r == MCO_ERROR_WRITE)
      mco_fail(error, r, path, 0, -1, "cannot write: %s",
               mco_error_text(out.saved_errno ? out.saved_errno : EIO, why, sizeof why));
    else
      mco_fail(error, r, path, 0, -1, "%s", mco_result_string(r));
  }
  free(out.buf);
  free(temp);
  return r;
}

mco_result mco_write_to_memory(const char *name, mco_result (*body)(mco_out *out, void *ctx),
                               void *ctx, void **data, size_t *size, mco_error *error) {
  mco_out out;
  memset(&out, 0, sizeof out);
  out.fd = -1;
  out.in_memory = 1;
  out.capacity = (size_t)1 << 16;
  out.buf = (uint8_t *)mco_alloc_array(out.capacity, 1);
  mco_result r = out.buf ? body(&out, ctx) : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK && out.failed) r = MCO_ERROR_OUT_OF_MEMORY; /* only growing fails */
  if (r != MCO_OK) {
    free(out.buf);
    return mco_fail(error, r, name, 0, -1, "%s", mco_result_string(r));
  }
  *data = out.buf;
  *size = out.used;
  return MCO_OK;
}

typedef struct bytes_body {
  const void *data;
  size_t size;
} bytes_body;

static mco_result write_bytes(mco_out *out, void *ctx) {
  const bytes_body *b = (const bytes_body *)ctx;
  mco_out_write(out, b->data, b->size);
  return MCO_OK;
}

mco_result mco_write_bytes_atomically(const char *path, const void *data, size_t size,
                                      mco_error *error) {
  bytes_body body = {data, size};
  return mco_write_atomically(path, 0, write_bytes, &body, error);
}
