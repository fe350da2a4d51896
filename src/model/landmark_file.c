/* Landmark files (jawsim/model.h): 3D Slicer markups (.mrk.json through cJSON, .fcsv) and
 * plain CSV, read into named points in the frame asked for. */
#include <cjson/cJSON.h>
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/file_open.h"
#include "core/number.h"
#include "jawsim/model.h"
#include "model/model_internal.h"

/* Largest landmark file read, bytes. */
#define LM_MAX_BYTES (16ull << 20)
/* Longest line of a .fcsv or .csv file. */
#define LM_LINE_MAX 4096

jaw_landmark_read_def jaw_landmark_read_def_default(void) {
  jaw_landmark_read_def d;
  d.unit = JAW_LENGTH_UNIT_MM;
  d.frame = JAW_POINT_FRAME_LPS;
  return d;
}

/* Whole file into a NUL-terminated buffer (a NUL inside is an error). */
static jaw_status lm_read_all(const char *path, char **out, size_t *n, jaw_error *err) {
  FILE *f = NULL;
  unsigned long long size = 0;
  jaw_status st = jaw_file_open(path, "landmark file", LM_MAX_BYTES, &f, &size, err);
  if (st != JAW_STATUS_OK) return st;
  char *buf = malloc((size_t)size + 1);
  if (!buf) {
    fclose(f);
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, path, -1, -1, NULL, -1,
                         "landmark file '%s': out of memory", path);
  }
  size_t got = fread(buf, 1, (size_t)size, f);
  int bad = ferror(f);
  fclose(f);
  if (bad || got != (size_t)size) {
    free(buf);
    return jaw_error_set(err, JAW_STATUS_ERR_IO, path, -1, -1, NULL, -1,
                         "cannot read landmark file '%s'", path);
  }
  buf[got] = 0;
  const char *nul = memchr(buf, 0, got);
  if (nul) {
    int line = 1;
    for (const char *p = buf; p < nul; ++p)
      line += *p == '\n';
    free(buf);
    return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, line, -1, NULL, -1,
                         "landmark file '%s', line %d: a NUL byte", path, line);
  }
  *out = buf;
  *n = got;
  return JAW_STATUS_OK;
}

/* Append a point read in frame `from` (scaled by `scale` to mm), converted to def's frame. */
static jaw_status lm_add(const char *path, int line, const char *label, const double xyz[3],
                         double scale, jaw_point_frame from, const jaw_landmark_read_def *def,
                         jaw_landmark_set *out, jaw_error *err) {
  if (!jaw_model_name_valid(label))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, line, -1, NULL, -1,
                         "landmark file '%s', line %d: label '%.60s' is not a jawsim name "
                         "(1 to %d letters, digits, '_', '-' or '.')",
                         path, line, label, JAW_NAME_LEN - 1);
  for (int i = 0; i < out->count; ++i)
    if (strcmp(out->points[i].name, label) == 0)
      return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, line, -1, NULL, -1,
                           "landmark file '%s', line %d: label '%s' again (first at line %d)", path,
                           line, label, out->points[i].line);
  if (out->count == JAW_MAX_LANDMARKS)
    return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, line, -1, NULL, -1,
                         "landmark file '%s', line %d: more than %d points (JAW_MAX_LANDMARKS)",
                         path, line, JAW_MAX_LANDMARKS);
  jaw_landmark_point *p = &out->points[out->count];
  snprintf(p->name, sizeof(p->name), "%s", label);
  /* LPS and RAS differ in the signs of x and y */
  double flip = from == def->frame ? 1.0 : -1.0;
  p->point_mm[0] = flip * xyz[0] * scale;
  p->point_mm[1] = flip * xyz[1] * scale;
  p->point_mm[2] = xyz[2] * scale;
  for (int k = 0; k < 3; ++k)
    if (!(fabs(p->point_mm[k]) <= JAW_MAX_COORD_MM))
      return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, line, -1, NULL, -1,
                           "landmark file '%s', line %d: point '%s' is not finite or beyond %g mm",
                           path, line, label, JAW_MAX_COORD_MM);
  p->line = line;
  out->count++;
  return JAW_STATUS_OK;
}

/* "LPS" / "RAS" (any case), or Slicer's older 0 (RAS) and 1 (LPS); -1 otherwise. */
static int lm_frame_of(const char *s) {
  while (isspace((unsigned char)*s))
    ++s;
  char w[8] = "";
  size_t n = 0;
  while (s[n] && !isspace((unsigned char)s[n]) && n < sizeof(w) - 1) {
    w[n] = (char)toupper((unsigned char)s[n]);
    ++n;
  }
  if (s[n] && !isspace((unsigned char)s[n])) return -1;
  if (!strcmp(w, "LPS") || !strcmp(w, "1")) return JAW_POINT_FRAME_LPS;
  if (!strcmp(w, "RAS") || !strcmp(w, "0")) return JAW_POINT_FRAME_RAS;
  return -1;
}

/* 1-based line and column of byte `at` of buf. */
static void lm_place(const char *buf, const char *at, int *line, int *col) {
  *line = 1, *col = 1;
  for (const char *p = buf; p < at && *p; ++p)
    if (*p == '\n')
      ++*line, *col = 1;
    else
      ++*col;
}

/* Line of the first occurrence of `"label"` after byte `from` (for messages). */
static int lm_label_line(const char *buf, const char *label, const char **from) {
  char key[JAW_NAME_LEN + 70];
  snprintf(key, sizeof(key), "\"%.60s\"", label);
  const char *p = strstr(*from, key);
  if (!p) return -1;
  *from = p + 1;
  int line, col;
  lm_place(buf, p, &line, &col);
  return line;
}

/* Slicer's .mrk.json: markups[] of any type, each with coordinateSystem (LPS when absent),
 * coordinateUnits (mm) and controlPoints[] of {label, position [x, y, z], positionStatus}. */
static jaw_status lm_read_json(const char *path, const char *buf, const jaw_landmark_read_def *def,
                               jaw_landmark_set *out, jaw_warnings *w, jaw_error *err) {
  const char *end = NULL;
  cJSON *root = cJSON_ParseWithOpts(buf, &end, 1);
  if (!root) {
    int line, col;
    lm_place(buf, end ? end : cJSON_GetErrorPtr(), &line, &col);
    return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, line, col, NULL, -1,
                         "landmark file '%s', line %d, column %d: not valid JSON here", path, line,
                         col);
  }
  jaw_status st = JAW_STATUS_OK;
  const cJSON *markups = cJSON_GetObjectItemCaseSensitive(root, "markups");
  if (!cJSON_IsArray(markups)) {
    st = jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, -1, -1, "markups", -1,
                       "landmark file '%s': no 'markups' list (a Slicer markups file has one)",
                       path);
    goto done;
  }
  const char *search = buf;
  int mi = 0;
  for (const cJSON *mk = markups->child; mk && st == JAW_STATUS_OK; mk = mk->next, ++mi) {
    char key[96];
    const cJSON *cs = cJSON_GetObjectItemCaseSensitive(mk, "coordinateSystem");
    int frame = cs ? (cJSON_IsString(cs) ? lm_frame_of(cs->valuestring) : -1) : 0;
    if (frame < 0) {
      snprintf(key, sizeof(key), "markups[%d].coordinateSystem", mi);
      st = jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, -1, -1, key, mi,
                         "landmark file '%s': %s must be \"LPS\" or \"RAS\"", path, key);
      break;
    }
    const cJSON *cu = cJSON_GetObjectItemCaseSensitive(mk, "coordinateUnits");
    if (cu && !(cJSON_IsString(cu) && strcmp(cu->valuestring, "mm") == 0)) {
      snprintf(key, sizeof(key), "markups[%d].coordinateUnits", mi);
      st = jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, -1, -1, key, mi,
                         "landmark file '%s': %s must be \"mm\"", path, key);
      break;
    }
    const cJSON *cps = cJSON_GetObjectItemCaseSensitive(mk, "controlPoints");
    int pi = 0;
    for (const cJSON *cp = cJSON_IsArray(cps) ? cps->child : NULL; cp && st == JAW_STATUS_OK;
         cp = cp->next, ++pi) {
      snprintf(key, sizeof(key), "markups[%d].controlPoints[%d]", mi, pi);
      const cJSON *lab = cJSON_GetObjectItemCaseSensitive(cp, "label");
      const cJSON *pos = cJSON_GetObjectItemCaseSensitive(cp, "position");
      const cJSON *ps = cJSON_GetObjectItemCaseSensitive(cp, "positionStatus");
      const char *label = cJSON_IsString(lab) ? lab->valuestring : "";
      int line = label[0] ? lm_label_line(buf, label, &search) : -1;
      if (cJSON_IsString(ps) &&
          (strcmp(ps->valuestring, "undefined") == 0 || strcmp(ps->valuestring, "missing") == 0)) {
        jaw_warnings_add(w, "%s: point '%s' (%s) is not placed (%s): left out", path, label, key,
                         ps->valuestring);
        continue;
      }
      double xyz[3];
      int ok = cJSON_IsArray(pos) && cJSON_GetArraySize(pos) == 3;
      for (int k = 0; ok && k < 3; ++k) {
        const cJSON *v = cJSON_GetArrayItem(pos, k);
        ok = cJSON_IsNumber(v) && isfinite(v->valuedouble);
        if (ok) xyz[k] = v->valuedouble;
      }
      if (!ok) {
        char pkey[110];
        snprintf(pkey, sizeof(pkey), "%s.position", key);
        st = jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, line, -1, pkey, pi,
                           "landmark file '%s': %s ('%s') must be 3 finite numbers", path, pkey,
                           label);
        break;
      }
      st = lm_add(path, line, label, xyz, 1.0, (jaw_point_frame)frame, def, out, err);
    }
  }
done:
  cJSON_Delete(root);
  return st;
}

/* Split a CSV line in place at commas (double quotes group, "" is a quote); the field
 * count, or -1 when there are more than cap. */
static int lm_fields(char *s, char **f, int cap) {
  int n = 0;
  for (char *p = s;;) {
    if (n == cap) return -1;
    while (*p == ' ' || *p == '\t')
      ++p;
    char *start = p, *o = p;
    if (*p == '"') {
      start = o = ++p;
      while (*p && !(*p == '"' && p[1] != '"')) {
        if (*p == '"') ++p;
        *o++ = *p++;
      }
      if (*p == '"') ++p;
      while (*p && *p != ',')
        ++p;
    } else {
      while (*p && *p != ',')
        ++p;
      o = p;
      while (o > start && (o[-1] == ' ' || o[-1] == '\t' || o[-1] == '\r'))
        --o;
    }
    char sep = *p;
    *o = 0;
    f[n++] = start;
    if (sep != ',') return n;
    p = p + 1; /* past the comma (sep kept it) */
  }
}

/* .fcsv ("# CoordinateSystem = ...", "# columns = ..." then rows; Slicer's default columns
 * id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID) and plain .csv (a header
 * with name, x, y, z). */
static jaw_status lm_read_table(const char *path, char *buf, int fcsv,
                                const jaw_landmark_read_def *def, jaw_landmark_set *out,
                                jaw_error *err) {
  int frame = fcsv ? JAW_POINT_FRAME_LPS : (int)def->frame;
  int cx = fcsv ? 1 : -1, cy = fcsv ? 2 : -1, cz = fcsv ? 3 : -1, cl = fcsv ? 11 : -1;
  int have_header = fcsv, line = 0;
  double scale = fcsv ? 1.0 : jaw_length_unit_scale(def->unit);
  char *save = NULL;
  for (char *ln = buf; ln; ln = save) {
    save = strchr(ln, '\n');
    if (save) *save++ = 0;
    ++line;
    if (strlen(ln) > LM_LINE_MAX)
      return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, line, -1, NULL, -1,
                           "landmark file '%s', line %d: longer than %d bytes", path, line,
                           LM_LINE_MAX);
    char *p = ln;
    if (line == 1 && (unsigned char)p[0] == 0xEF && (unsigned char)p[1] == 0xBB &&
        (unsigned char)p[2] == 0xBF)
      p += 3;
    while (*p == ' ' || *p == '\t' || *p == '\r')
      ++p;
    if (!*p) continue;
    char *f[64];
    if (*p == '#') {
      if (!fcsv) continue;
      char *eq = strchr(p, '=');
      if (!eq) continue;
      if (strstr(p, "CoordinateSystem") && (frame = lm_frame_of(eq + 1)) < 0)
        return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, line, -1, NULL, -1,
                             "landmark file '%s', line %d: CoordinateSystem must be LPS, RAS, 0 "
                             "or 1",
                             path, line);
      if (strstr(p, "columns")) {
        int n = lm_fields(eq + 1, f, 64);
        cx = cy = cz = cl = -1;
        for (int i = 0; i < n; ++i) {
          if (!strcmp(f[i], "x")) cx = i;
          if (!strcmp(f[i], "y")) cy = i;
          if (!strcmp(f[i], "z")) cz = i;
          if (!strcmp(f[i], "label")) cl = i;
        }
        if (cx < 0 || cy < 0 || cz < 0 || cl < 0)
          return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, line, -1, NULL, -1,
                               "landmark file '%s', line %d: the columns must name x, y, z and "
                               "label",
                               path, line);
      }
      continue;
    }
    int n = lm_fields(p, f, 64);
    if (n < 0)
      return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, line, -1, NULL, -1,
                           "landmark file '%s', line %d: more than 64 fields", path, line);
    if (!have_header) { /* plain CSV: the header */
      for (int i = 0; i < n; ++i) {
        if (!strcmp(f[i], "name")) cl = i;
        if (!strcmp(f[i], "x") || !strcmp(f[i], "x_mm")) cx = i;
        if (!strcmp(f[i], "y") || !strcmp(f[i], "y_mm")) cy = i;
        if (!strcmp(f[i], "z") || !strcmp(f[i], "z_mm")) cz = i;
      }
      if (cx < 0 || cy < 0 || cz < 0 || cl < 0)
        return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, line, -1, NULL, -1,
                             "landmark file '%s', line %d: the header must name the columns "
                             "name, x, y and z",
                             path, line);
      have_header = 1;
      continue;
    }
    int need = cx > cy ? cx : cy;
    need = need > cz ? need : cz;
    need = need > cl ? need : cl;
    if (n <= need)
      return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, line, -1, NULL, -1,
                           "landmark file '%s', line %d: %d fields, the point needs %d", path, line,
                           n, need + 1);
    double xyz[3];
    const int col[3] = {cx, cy, cz};
    for (int k = 0; k < 3; ++k)
      if (!jaw_number_parse(f[col[k]], &xyz[k]))
        return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, line, col[k] + 1, NULL, -1,
                             "landmark file '%s', line %d, column %d: '%.40s' is not a number",
                             path, line, col[k] + 1, f[col[k]]);
    jaw_status st = lm_add(path, line, f[cl], xyz, scale, (jaw_point_frame)frame, def, out, err);
    if (st != JAW_STATUS_OK) return st;
  }
  if (!have_header)
    return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, -1, -1, NULL, -1,
                         "landmark file '%s': no header line (name, x, y, z)", path);
  return JAW_STATUS_OK;
}

static int lm_ends(const char *s, const char *tail) {
  size_t n = strlen(s), m = strlen(tail);
  return n >= m && strcmp(s + n - m, tail) == 0;
}

jaw_status jaw_landmark_file_read(const char *path, const jaw_landmark_read_def *def,
                                  jaw_landmark_set *out, jaw_warnings *warnings, jaw_error *err) {
  jaw_landmark_read_def d = def ? *def : jaw_landmark_read_def_default();
  if (!path || !out)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "landmark file: no path or no output");
  memset(out, 0, sizeof(*out));
  if ((unsigned)d.frame >= JAW_POINT_FRAME_COUNT || (unsigned)d.unit >= JAW_LENGTH_UNIT_COUNT)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, -1, -1, NULL, -1,
                         "landmark file '%s': invalid frame or unit", path);
  int json = lm_ends(path, ".json"), fcsv = lm_ends(path, ".fcsv"), csv = lm_ends(path, ".csv");
  if (!json && !fcsv && !csv)
    return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, -1, -1, NULL, -1,
                         "landmark file '%s': unknown format (.mrk.json, .fcsv or .csv)", path);
  char *buf = NULL;
  size_t n = 0;
  jaw_status st = lm_read_all(path, &buf, &n, err);
  if (st != JAW_STATUS_OK) return st;
  st = json ? lm_read_json(path, buf, &d, out, warnings, err)
            : lm_read_table(path, buf, fcsv, &d, out, err);
  free(buf);
  if (st != JAW_STATUS_OK) out->count = 0;
  return st;
}
