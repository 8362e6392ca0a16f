/*
 * Reading and writing mesh files: the text cursor and number parsing the
 * text formats share, each format's reader (from a whole,
 * decompressed buffer) and writer (through a buffered output stream), and
 * the atomic writer. Uses common/ only.
 */
#ifndef MCO_IO_H
#define MCO_IO_H

#include "common/common.h"

/* ---- text scanning ---- */

/* Parses a decimal number (optional sign, digits, '.', exponent; also "inf"
   and "nan", which the callers reject) starting exactly at p, correctly
   rounded to double (as_float 0) or to float (as_float 1). Returns the
   position after it, or NULL when p does not start a number that ends at a
   delimiter (space, tab, CR, LF, '/', '#' or end). */
const char *mco_parse_real(const char *p, const char *end, int as_float, double *out);
/* Parses an optional sign and decimal digits into a 64-bit integer (saturating
   beyond +-2^62). Returns the position after it or NULL. */
const char *mco_parse_integer(const char *p, const char *end, int64_t *out);

/* A cursor over a text buffer that counts lines. */
typedef struct mco_text {
  const char *begin, *p, *end;
  int64_t line;
  const char *name;
  mco_error *error;
} mco_text;
void mco_text_init(mco_text *t, const void *data, size_t size, const char *name, mco_error *error);
void mco_text_skip_blanks(mco_text *t);      /* spaces, tabs, CR on the current line */
void mco_text_skip_space(mco_text *t);       /* blanks and line ends, counting lines */
void mco_text_next_line(mco_text *t);        /* past the next LF */
int mco_text_at_line_end(const mco_text *t); /* LF, end, or '#' comment */
int64_t mco_text_offset(const mco_text *t);
/* Whether the text goes on with `word` (case as given), then a blank, a line
   end or the end. */
int mco_text_word(const mco_text *t, const char *word);
/* Error at the cursor: "file:line: message". */
mco_result mco_text_fail(mco_text *t, const char *format, ...) MCO_PRINTF(2, 3);
/* "out of memory" at the cursor's line. */
mco_result mco_text_out_of_memory(mco_text *t);
/* Reads a finite real on the current line after blanks; on failure reports
   "expected WHAT". */
mco_result mco_text_real(mco_text *t, int as_float, double *out, const char *what);
mco_result mco_text_integer(mco_text *t, int64_t *out, const char *what);

/* Text of a double with the fewest significant digits that read back to
   exactly the same value (as a float when as_float). Returns the length. */
int mco_format_real(char *buf, double value, int as_float);

/* ---- formats: read from a complete, decompressed buffer ---- */

mco_result mco_read_ply(const uint8_t *data, size_t size, const char *name, mco_mesh *mesh,
                        mco_error *error);
/* mco_read_ply that also gives, with `labels` not NULL, the face property
   `label_name` (a scalar of an integer type, 0 to 2^32 - 1) of each
   triangle (a polygon's value repeated for each triangle of its fan); a
   file without it fails (MCO_ERROR_PARSE). *labels is released with free. */
mco_result mco_read_ply_labelled(const uint8_t *data, size_t size, const char *name,
                                 const char *label_name, mco_mesh *mesh, uint32_t **labels,
                                 mco_error *error);
mco_result mco_read_obj(const uint8_t *data, size_t size, const char *name, mco_mesh *mesh,
                        mco_error *error);
mco_result mco_read_off(const uint8_t *data, size_t size, const char *name, mco_mesh *mesh,
                        mco_error *error);
mco_result mco_read_stl(const uint8_t *data, size_t size, const char *name, mco_mesh *mesh,
                        mco_error *error);

/* An output stream: buffered, optionally gzip-compressing, reporting the
   first failure. */
typedef struct mco_out mco_out;
void mco_out_write(mco_out *out, const void *data, size_t size);
void mco_out_printf(mco_out *out, const char *format, ...) MCO_PRINTF(2, 3);
/* Writes each vertex as `prefix` x y z on a line (text formats). */
void mco_out_positions(mco_out *out, const mco_mesh *mesh, const char *prefix, int as_float);

/* Writes `path` through a temporary file beside it, renamed into place only
   when body() succeeded and everything reached the disk (gzip-compressed
   when gzipped); on failure no file is left and `error` says why. */
mco_result mco_write_atomically(const char *path, int gzipped,
                                mco_result (*body)(mco_out *out, void *ctx), void *ctx,
                                mco_error *error);
/* body() into a buffer of memory that grows: on success *data (released with
   free) and *size hold what it wrote; `name` is for the error. */
mco_result mco_write_to_memory(const char *name, mco_result (*body)(mco_out *out, void *ctx),
                               void *ctx, void **data, size_t *size, mco_error *error);
/* mco_write_atomically of `size` bytes as they are. */
mco_result mco_write_bytes_atomically(const char *path, const void *data, size_t size,
                                      mco_error *error);
mco_result mco_write_ply(mco_out *out, const mco_mesh *mesh, int ascii, const uint32_t *labels);
mco_result mco_write_obj(mco_out *out, const mco_mesh *mesh);
mco_result mco_write_off(mco_out *out, const mco_mesh *mesh);
mco_result mco_write_stl(mco_out *out, const mco_mesh *mesh);

#endif /* MCO_IO_H */
