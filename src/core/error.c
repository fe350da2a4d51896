/* Error records, warnings and the log callback. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "jawsim/error.h"

void jaw_error_clear(jaw_error *err) {
  if (!err) return;
  memset(err, 0, sizeof(*err));
  err->status = JAW_STATUS_OK;
  err->line = -1;
  err->column = -1;
  err->index = -1;
}

jaw_status jaw_error_set(jaw_error *err, jaw_status status, const char *file, int line, int column,
                         const char *key, long index, const char *fmt, ...) {
  if (!err) return status;
  jaw_error_clear(err);
  err->status = status;
  if (file) snprintf(err->file, sizeof(err->file), "%s", file);
  err->line = line;
  err->column = column;
  if (key) snprintf(err->key, sizeof(err->key), "%s", key);
  err->index = index;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err->message, sizeof(err->message), fmt, ap);
  va_end(ap);
  return status;
}

const char *jaw_status_name(jaw_status status) {
  switch (status) {
  case JAW_STATUS_OK: return "ok";
  case JAW_STATUS_ERR_IO: return "io";
  case JAW_STATUS_ERR_FORMAT: return "format";
  case JAW_STATUS_ERR_PARSE: return "parse";
  case JAW_STATUS_ERR_INVALID: return "invalid";
  case JAW_STATUS_ERR_MESH: return "mesh";
  case JAW_STATUS_ERR_NUMERIC: return "numeric";
  case JAW_STATUS_ERR_NOMEM: return "nomem";
  case JAW_STATUS_ERR_INTERNAL: return "internal";
  case JAW_STATUS_ERR_CANCELLED: return "cancelled";
  default: break;
  }
  return "unknown";
}

int jaw_error_format(const jaw_error *err, char *buf, size_t size) {
  if (!buf || size == 0) return 0;
  if (!err) {
    buf[0] = 0;
    return 0;
  }
  char where[700] = "";
  if (err->file[0]) {
    if (err->line > 0 && err->column > 0)
      snprintf(where, sizeof(where), "%s:%d:%d: ", err->file, err->line, err->column);
    else if (err->line > 0)
      snprintf(where, sizeof(where), "%s:%d: ", err->file, err->line);
    else
      snprintf(where, sizeof(where), "%s: ", err->file);
  }
  int n = snprintf(buf, size, "%s%s", where, err->message);
  return n < 0 ? 0 : (n >= (int)size ? (int)size - 1 : n);
}

void jaw_warnings_add(jaw_warnings *w, const char *fmt, ...) {
  if (!w) return;
  char tmp[JAW_WARNING_LEN];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(tmp, sizeof(tmp), fmt, ap);
  va_end(ap);
  for (int i = 0; i < w->count; ++i)
    if (strcmp(w->msg[i], tmp) == 0) return;
  if (w->count >= JAW_MAX_WARNINGS) {
    w->dropped++;
    return;
  }
  memcpy(w->msg[w->count++], tmp, sizeof(tmp));
}

void jaw_warnings_merge(jaw_warnings *dst, const jaw_warnings *src) {
  if (!dst || !src) return;
  for (int i = 0; i < src->count; ++i)
    jaw_warnings_add(dst, "%s", src->msg[i]);
  dst->dropped += src->dropped;
}

static jaw_log_fn g_log_fn;
static void *g_log_user;

void jaw_log_set_callback(jaw_log_fn fn, void *user) {
  g_log_fn = fn;
  g_log_user = user;
}

void jaw_log(jaw_log_level level, const char *fmt, ...) {
  if (!g_log_fn) return;
  char tmp[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(tmp, sizeof(tmp), fmt, ap);
  va_end(ap);
  g_log_fn(g_log_user, level, tmp);
}
