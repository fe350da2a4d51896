/* jawsim: status codes, error records, warnings and the log callback. */
#ifndef JAWSIM_ERROR_H
#define JAWSIM_ERROR_H

#include <stddef.h>

#include "export.h"

JAW_API_BEGIN
#ifdef __cplusplus
extern "C" {
#endif

/* Status returned by every function that can fail. JAW_STATUS_OK is zero. */
typedef enum jaw_status {
  JAW_STATUS_OK = 0,
  JAW_STATUS_ERR_IO,        /* file missing, unreadable or unwritable */
  JAW_STATUS_ERR_FORMAT,    /* unsupported or unreadable file format */
  JAW_STATUS_ERR_PARSE,     /* syntax error in a model file */
  JAW_STATUS_ERR_INVALID,   /* a value or key is invalid (wrong type, range, unknown key) */
  JAW_STATUS_ERR_MESH,      /* a mesh is unusable (empty, NaN, open where closed is needed) */
  JAW_STATUS_ERR_NUMERIC,   /* numerical blow-up: NaN, runaway velocity, deep penetration */
  JAW_STATUS_ERR_NOMEM,     /* allocation failed */
  JAW_STATUS_ERR_INTERNAL,  /* a dependency threw or an invariant broke */
  JAW_STATUS_ERR_CANCELLED, /* stopped on request (jaw_run_def.cancel, e.g. by a signal) */
  JAW_STATUS_COUNT
} jaw_status;

/* Error record filled by a failing call. Fields that do not apply are empty
 * strings or -1. Lines and columns are 1-based. */
typedef struct jaw_error {
  jaw_status status;
  char file[512];     /* file the problem is in, or "" */
  int line;           /* 1-based line, or -1 */
  int column;         /* 1-based column, or -1 */
  char key[128];      /* model-file key or field name, or "" */
  long index;         /* element index (triangle, vertex, muscle, ...), or -1 */
  char message[1024]; /* human-readable description */
} jaw_error;

/* Reset an error record to "no error". */
void jaw_error_clear(jaw_error *err);

/* Set an error record; returns `status` so callers can `return jaw_error_set(...)`.
 * `err` may be NULL. Where the problem is: `file` (NULL when none), 1-based `line` and
 * `column` (-1 when unknown), `key` (model-file key or field name, NULL when none) and
 * `index` (element index, -1 when none). */
jaw_status jaw_error_set(jaw_error *err, jaw_status status, const char *file, int line, int column,
                         const char *key, long index, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 8, 9)))
#endif
    ;

/* Short name of a status ("ok", "io", ...). */
const char *jaw_status_name(jaw_status status);

/* Format an error as "file:line:column: message" (parts omitted when unknown).
 * Returns the number of characters written (excluding the terminator). */
int jaw_error_format(const jaw_error *err, char *buf, size_t size);

/* Maximum number of warnings kept in a list; later ones are counted only. */
#define JAW_MAX_WARNINGS 64
#define JAW_WARNING_LEN 256

/* A list of warnings collected while loading or running. */
typedef struct jaw_warnings {
  int count;   /* warnings kept in msg[] (at most JAW_MAX_WARNINGS) */
  int dropped; /* warnings beyond JAW_MAX_WARNINGS, counted only */
  char msg[JAW_MAX_WARNINGS][JAW_WARNING_LEN];
} jaw_warnings;

/* Append a warning (printf-style); `w` may be NULL. Identical repeats are kept once. */
void jaw_warnings_add(jaw_warnings *w, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* Append all warnings of `src` to `dst`. */
void jaw_warnings_merge(jaw_warnings *dst, const jaw_warnings *src);

/* Log levels and the process-wide log callback. The library never prints;
 * with no callback installed, log messages are dropped. */
typedef enum jaw_log_level {
  JAW_LOG_LEVEL_DEBUG,
  JAW_LOG_LEVEL_INFO,
  JAW_LOG_LEVEL_WARN,
  JAW_LOG_LEVEL_ERROR,
  JAW_LOG_LEVEL_COUNT
} jaw_log_level;
typedef void (*jaw_log_fn)(void *user, jaw_log_level level, const char *message);
void jaw_log_set_callback(jaw_log_fn fn, void *user);
void jaw_log(jaw_log_level level, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

#ifdef __cplusplus
}
#endif
JAW_API_END
#endif
