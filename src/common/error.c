/*
 * Results and error records: the library's version, each result's name and
 * text, the error record that readers fill with the file, the line or byte
 * offset and what was wrong, and the text of a system error (strerror_r,
 * safe on threads).
 */
#define _GNU_SOURCE
#include "common/common.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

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

/* strerror's text without its shared buffer (strerror is not safe on
   threads): strerror_r, whether the GNU one (returns the text) or the
   POSIX one (fills buf, returns 0). */
static const char *gnu_error_text(char *text, char *buf) {
  (void)buf;
  return text;
}
static const char *posix_error_text(int failed, char *buf) {
  return !failed || buf[0] ? buf : "unknown error";
}
const char *mco_error_text(int e, char *buf, size_t size) {
  buf[0] = '\0';
  return _Generic(strerror_r(e, buf, size), char *: gnu_error_text, int: posix_error_text)(
      strerror_r(e, buf, size), buf);
}
