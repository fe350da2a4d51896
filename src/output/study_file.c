/* Sweep files (jawsim/study.h): reading, and the samples of every run. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "jawsim/study.h"

static const char *const k_default_metrics[] = {"max_opening_mm", "max_condyle_forward_mm",
                                                "peak_tmj_force_left_N", "peak_tmj_force_right_N",
                                                "peak_occlusal_force_N"};

void jaw_study_def_init(jaw_study_def *def) {
  memset(def, 0, sizeof(*def));
  def->sampling = JAW_STUDY_SAMPLING_GRID;
  def->seed = 1;
  def->num_metrics = (int)(sizeof(k_default_metrics) / sizeof(k_default_metrics[0]));
  for (int i = 0; i < def->num_metrics; ++i)
    snprintf(def->metrics[i], JAW_STUDY_PATH_LEN, "%s", k_default_metrics[i]);
}

/* ---- reading ---- */

typedef struct reader {
  const char *path;
  yaml_document_t doc;
  jaw_error *err;
} reader;

static jaw_status fail(reader *r, const yaml_node_t *n, const char *key, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static jaw_status fail(reader *r, const yaml_node_t *n, const char *key, const char *fmt, ...) {
  char msg[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof(msg), fmt, ap);
  va_end(ap);
  int line = n ? (int)n->start_mark.line + 1 : -1, col = n ? (int)n->start_mark.column + 1 : -1;
  return jaw_error_set(r->err, JAW_STATUS_ERR_FORMAT, r->path, line, col, key, -1,
                       "%s:%d:%d: %s: %s", r->path, line, col, key ? key : "sweep", msg);
}

static yaml_node_t *node(reader *r, yaml_node_item_t i) {
  return yaml_document_get_node(&r->doc, i);
}

static const char *scalar(const yaml_node_t *n) {
  return n && n->type == YAML_SCALAR_NODE ? (const char *)n->data.scalar.value : NULL;
}

/* A finite number in scalar n. */
static jaw_status number(reader *r, const yaml_node_t *n, const char *key, double *out) {
  const char *s = scalar(n);
  char *end = NULL;
  errno = 0;
  double v = s ? strtod(s, &end) : NAN;
  if (!s || end == s || *end || errno == ERANGE || !isfinite(v))
    return fail(r, n, key, "wants a finite number, got '%s'", s ? s : "(not a scalar)");
  *out = v;
  return JAW_STATUS_OK;
}

static jaw_status integer(reader *r, const yaml_node_t *n, const char *key, long lo, long hi,
                          long *out) {
  double v = 0;
  jaw_status st = number(r, n, key, &v);
  if (st != JAW_STATUS_OK) return st;
  if (v != floor(v) || v < (double)lo || v > (double)hi)
    return fail(r, n, key, "wants a whole number in [%ld, %ld], got '%s'", lo, hi, scalar(n));
  *out = (long)v;
  return JAW_STATUS_OK;
}

/* A path: words of letters, digits and _ joined by dots, at least two words. */
static int good_path(const char *s, int min_words) {
  int words = 1, len = 0;
  for (const char *p = s; *p; ++p) {
    if (*p == '.') {
      if (len == 0) return 0;
      ++words;
      len = 0;
    } else if ((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9') ||
               *p == '_' || *p == '-') {
      ++len;
    } else {
      return 0;
    }
  }
  return len > 0 && words >= min_words;
}

static jaw_status read_list(reader *r, const yaml_node_t *n, const char *key, double *vals, int cap,
                            int *count) {
  if (!n || n->type != YAML_SEQUENCE_NODE) return fail(r, n, key, "wants a list of numbers");
  int k = 0;
  for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top;
       ++it, ++k) {
    if (k >= cap) return fail(r, n, key, "more than %d values", cap);
    jaw_status st = number(r, node(r, *it), key, &vals[k]);
    if (st != JAW_STATUS_OK) return st;
  }
  *count = k;
  return JAW_STATUS_OK;
}

/* fn on every item of the list n (at most max; key and `what` name it in errors). */
typedef jaw_status (*item_fn)(reader *r, const yaml_node_t *item, int idx, void *ctx);
static jaw_status each_item(reader *r, const yaml_node_t *n, const char *key, const char *what,
                            int max, item_fn fn, void *ctx) {
  if (!n || n->type != YAML_SEQUENCE_NODE) return fail(r, n, key, "wants a list of %s", what);
  int i = 0;
  for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top;
       ++it, ++i) {
    if (i >= max) return fail(r, n, key, "more than %d %s", max, what);
    jaw_status st = fn(r, node(r, *it), i, ctx);
    if (st != JAW_STATUS_OK) return st;
  }
  return JAW_STATUS_OK;
}

static jaw_status read_param(reader *r, const yaml_node_t *n, int idx, jaw_study_param *p) {
  char key[64];
  snprintf(key, sizeof(key), "parameters[%d]", idx);
  if (!n || n->type != YAML_MAPPING_NODE)
    return fail(r, n, key, "wants a mapping {path: ..., values: [...]} or {path, range, steps}");
  p->line = (int)n->start_mark.line + 1;
  int have_range = 0, have_values = 0;
  long steps = 0;
  const yaml_node_t *steps_node = NULL;
  for (yaml_node_pair_t *q = n->data.mapping.pairs.start; q < n->data.mapping.pairs.top; ++q) {
    const char *k = scalar(node(r, q->key));
    yaml_node_t *v = node(r, q->value);
    char sub[96];
    snprintf(sub, sizeof(sub), "%s.%s", key, k ? k : "?");
    jaw_status st = JAW_STATUS_OK;
    if (k && !strcmp(k, "path")) {
      const char *s = scalar(v);
      if (!s || strlen(s) >= JAW_STUDY_PATH_LEN || !good_path(s, 2))
        return fail(r, v, sub,
                    "wants a dotted path into the model file with at least two words, e.g. "
                    "muscles.right_anterior_digastric.max_force_N or strength.openers");
      snprintf(p->path, sizeof(p->path), "%s", s);
    } else if (k && !strcmp(k, "values")) {
      st = read_list(r, v, sub, p->values, JAW_STUDY_MAX_VALUES, &p->num_values);
      if (st == JAW_STATUS_OK && p->num_values == 0) st = fail(r, v, sub, "an empty list");
      have_values = 1;
    } else if (k && !strcmp(k, "range")) {
      double rg[JAW_STUDY_MAX_VALUES];
      int nr = 0;
      st = read_list(r, v, sub, rg, JAW_STUDY_MAX_VALUES, &nr);
      if (st == JAW_STATUS_OK && (nr != 2 || !(rg[1] > rg[0])))
        st = fail(r, v, sub, "wants [lo, hi] with lo < hi");
      p->lo = rg[0];
      p->hi = rg[1];
      have_range = 1;
    } else if (k && !strcmp(k, "steps")) {
      st = integer(r, v, sub, 2, JAW_STUDY_MAX_VALUES, &steps);
      steps_node = v;
    } else {
      return fail(r, node(r, q->key), sub, "unknown key '%s'; allowed: path, values, range, steps",
                  k ? k : "?");
    }
    if (st != JAW_STATUS_OK) return st;
  }
  if (!p->path[0]) return fail(r, n, key, "has no 'path'");
  if (have_values == have_range)
    return fail(r, n, key, "wants either 'values' or 'range' (with 'steps' for grid and list)");
  if (steps && !have_range) return fail(r, steps_node, key, "'steps' goes with 'range'");
  if (have_range && steps) {
    p->num_values = (int)steps;
    for (long i = 0; i < steps; ++i) /* lo, ..., hi: the ends exact */
      p->values[i] =
          i == steps - 1 ? p->hi : p->lo + (p->hi - p->lo) * (double)i / (double)(steps - 1);
  }
  if (have_values) {
    p->lo = p->hi = p->values[0];
    for (int i = 0; i < p->num_values; ++i) {
      p->lo = fmin(p->lo, p->values[i]);
      p->hi = fmax(p->hi, p->values[i]);
    }
  }
  return JAW_STATUS_OK;
}

/* Parameter idx of a sweep file, not swept twice. */
static jaw_status sweep_param(reader *r, const yaml_node_t *item, int idx, void *ctx) {
  jaw_study_def *def = ctx;
  jaw_status st = read_param(r, item, idx, &def->params[idx]);
  def->num_params = idx + 1;
  for (int j = 0; j < idx && st == JAW_STATUS_OK; ++j)
    if (!strcmp(def->params[j].path, def->params[idx].path))
      st = fail(r, item, "parameters", "'%s' is swept twice", def->params[idx].path);
  return st;
}

/* The directory of `path` joined with `rel` (absolute), into out. */
static int resolve(const char *path, const char *rel, char *out, size_t cap) {
  char dir[PATH_MAX];
  if (rel[0] == '/') return snprintf(out, cap, "%s", rel) < (int)cap ? 0 : -1;
  if (!realpath(path, dir)) return -1;
  char *slash = strrchr(dir, '/');
  if (slash) *slash = 0;
  return snprintf(out, cap, "%s/%s", dir, rel) < (int)cap ? 0 : -1;
}

/* Parse r->path into r->doc; errors name the file, line and column. */
static jaw_status open_doc(reader *r) {
  const char *path = r->path;
  jaw_error *err = r->err;
  FILE *f = fopen(path, "rb");
  if (!f)
    return jaw_error_set(err, JAW_STATUS_ERR_IO, path, -1, -1, NULL, -1, "%s: %s", path,
                         strerror(errno));
  yaml_parser_t parser;
  yaml_parser_initialize(&parser);
  yaml_parser_set_input_file(&parser, f);
  if (!yaml_parser_load(&parser, &r->doc)) {
    int line = (int)parser.problem_mark.line + 1, col = (int)parser.problem_mark.column + 1;
    jaw_status st =
        jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, line, col, NULL, -1, "%s:%d:%d: %s", path,
                      line, col, parser.problem ? parser.problem : "YAML syntax error");
    yaml_parser_delete(&parser);
    fclose(f);
    return st;
  }
  yaml_parser_delete(&parser);
  fclose(f);
  return JAW_STATUS_OK;
}

jaw_status jaw_study_load(const char *path, jaw_study_def *def, jaw_error *err) {
  jaw_study_def_init(def);
  if (!path)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1, "sweep: no file");
  snprintf(def->source_file, sizeof(def->source_file), "%s", path);
  reader r;
  memset(&r, 0, sizeof(r));
  r.path = path;
  r.err = err;
  jaw_status st = open_doc(&r);
  if (st != JAW_STATUS_OK) return st;
  yaml_node_t *root = yaml_document_get_root_node(&r.doc);
  if (!root || root->type != YAML_MAPPING_NODE) {
    st = fail(&r, root, NULL, "a sweep file is a mapping: model, sampling, parameters, metrics");
    goto done;
  }
  int have_model = 0, have_samples = 0;
  const yaml_node_t *params = NULL, *samples_node = NULL;
  for (yaml_node_pair_t *q = root->data.mapping.pairs.start;
       q < root->data.mapping.pairs.top && st == JAW_STATUS_OK; ++q) {
    const char *k = scalar(node(&r, q->key));
    yaml_node_t *v = node(&r, q->value);
    if (k && !strcmp(k, "model")) {
      const char *s = scalar(v);
      if (!s || !s[0] || resolve(path, s, def->model, sizeof(def->model)) != 0)
        st = fail(&r, v, "model", "wants the path of the base model file");
      have_model = 1;
    } else if (k && !strcmp(k, "sampling")) {
      const char *s = scalar(v);
      if (s && !strcmp(s, "grid"))
        def->sampling = JAW_STUDY_SAMPLING_GRID;
      else if (s && !strcmp(s, "list"))
        def->sampling = JAW_STUDY_SAMPLING_LIST;
      else if (s && !strcmp(s, "lhs"))
        def->sampling = JAW_STUDY_SAMPLING_LHS;
      else
        st = fail(&r, v, "sampling", "wants grid, list or lhs, got '%s'", s ? s : "?");
    } else if (k && !strcmp(k, "samples")) {
      long n = 0;
      st = integer(&r, v, "samples", 1, JAW_STUDY_MAX_RUNS, &n);
      def->samples = (int)n;
      have_samples = 1;
      samples_node = v;
    } else if (k && !strcmp(k, "seed")) {
      long n = 0;
      st = integer(&r, v, "seed", 0, LONG_MAX, &n);
      def->seed = (uint64_t)n;
    } else if (k && !strcmp(k, "parameters")) {
      params = v;
      st = each_item(&r, v, "parameters", "parameters", JAW_STUDY_MAX_PARAMS, sweep_param, def);
    } else if (k && !strcmp(k, "metrics")) {
      if (!v || v->type != YAML_SEQUENCE_NODE) {
        st = fail(&r, v, "metrics", "wants a list of summary.json keys");
        break;
      }
      def->num_metrics = 0;
      for (yaml_node_item_t *it = v->data.sequence.items.start;
           it < v->data.sequence.items.top && st == JAW_STATUS_OK; ++it) {
        const char *s = scalar(node(&r, *it));
        if (def->num_metrics >= JAW_STUDY_MAX_METRICS)
          st = fail(&r, v, "metrics", "more than %d metrics", JAW_STUDY_MAX_METRICS);
        else if (!s || strlen(s) >= JAW_STUDY_PATH_LEN || !good_path(s, 1))
          st = fail(&r, node(&r, *it), "metrics", "wants summary.json keys (dots for nested ones)");
        else
          snprintf(def->metrics[def->num_metrics++], JAW_STUDY_PATH_LEN, "%s", s);
      }
    } else {
      st = fail(&r, node(&r, q->key), k ? k : "?",
                "unknown key; allowed: model, sampling, samples, seed, parameters, metrics");
    }
  }
  if (st != JAW_STATUS_OK) goto done;
  if (!have_model) {
    st = fail(&r, root, "model", "the sweep names no base model");
  } else if (def->num_params == 0) {
    st = fail(&r, params ? params : root, "parameters", "the sweep varies no parameter");
  } else if (def->sampling == JAW_STUDY_SAMPLING_LHS) {
    if (!have_samples) st = fail(&r, root, "samples", "lhs sampling wants 'samples'");
    for (int i = 0; i < def->num_params && st == JAW_STATUS_OK; ++i)
      if (!(def->params[i].hi > def->params[i].lo))
        st = fail(&r, root, "parameters", "'%s': lhs sampling wants a range [lo, hi]",
                  def->params[i].path);
  } else {
    if (have_samples) st = fail(&r, samples_node, "samples", "'samples' goes with lhs sampling");
    double runs = 1;
    for (int i = 0; i < def->num_params && st == JAW_STATUS_OK; ++i) {
      const jaw_study_param *p = &def->params[i];
      if (p->num_values == 0)
        st = fail(&r, root, "parameters", "'%s': a range wants 'steps' with %s sampling", p->path,
                  def->sampling == JAW_STUDY_SAMPLING_GRID ? "grid" : "list");
      else if (def->sampling == JAW_STUDY_SAMPLING_LIST &&
               p->num_values != def->params[0].num_values)
        st = fail(&r, root, "parameters",
                  "list sampling wants as many values of every parameter: '%s' has %d, '%s' %d",
                  def->params[0].path, def->params[0].num_values, p->path, p->num_values);
      runs = def->sampling == JAW_STUDY_SAMPLING_GRID ? runs * p->num_values : p->num_values;
    }
    if (st == JAW_STATUS_OK && runs > JAW_STUDY_MAX_RUNS)
      st = fail(&r, root, "parameters", "%.0f runs, more than %d", runs, JAW_STUDY_MAX_RUNS);
  }
done:
  yaml_document_delete(&r.doc);
  return st;
}

/* ---- samples ---- */

int jaw_study_count(const jaw_study_def *def) {
  if (def->num_params < 1) return 0;
  if (def->sampling == JAW_STUDY_SAMPLING_LHS) return def->samples;
  if (def->sampling == JAW_STUDY_SAMPLING_LIST) return def->params[0].num_values;
  long n = 1;
  for (int i = 0; i < def->num_params; ++i)
    n *= def->params[i].num_values;
  return (int)n;
}

/* SplitMix64 (Steele, Lea and Flood 2014): a 64-bit stream the same on every machine. */
static uint64_t splitmix64(uint64_t *s) {
  uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/* A uniform double in [0, 1): the top 53 bits. */
static double unit(uint64_t *s) { return (double)(splitmix64(s) >> 11) * 0x1.0p-53; }

jaw_status jaw_study_samples(const jaw_study_def *def, double *table, jaw_error *err) {
  int np = def->num_params, n = jaw_study_count(def);
  if (def->sampling == JAW_STUDY_SAMPLING_LIST) {
    for (int k = 0; k < n; ++k)
      for (int i = 0; i < np; ++i)
        table[(size_t)k * np + i] = def->params[i].values[k];
    return JAW_STATUS_OK;
  }
  if (def->sampling == JAW_STUDY_SAMPLING_GRID) {
    for (int k = 0; k < n; ++k) {
      long rest = k; /* the last parameter varies fastest */
      for (int i = np - 1; i >= 0; --i) {
        int nv = def->params[i].num_values;
        table[(size_t)k * np + i] = def->params[i].values[rest % nv];
        rest /= nv;
      }
    }
    return JAW_STATUS_OK;
  }
  /* lhs: per parameter, in order, a permutation of the n strata (Fisher-Yates) and then a
   * point within each run's stratum, all from one stream */
  int *perm = malloc((size_t)n * sizeof(int));
  if (!perm)
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, def->source_file, -1, -1, NULL, -1,
                         "sweep: out of memory");
  uint64_t s = def->seed;
  for (int i = 0; i < np; ++i) {
    for (int j = 0; j < n; ++j)
      perm[j] = j;
    for (int j = n - 1; j > 0; --j) {
      int r = (int)(splitmix64(&s) % (uint64_t)(j + 1));
      int t = perm[j];
      perm[j] = perm[r];
      perm[r] = t;
    }
    const jaw_study_param *p = &def->params[i];
    for (int k = 0; k < n; ++k)
      table[(size_t)k * np + i] =
          p->lo + (p->hi - p->lo) * ((double)perm[k] + unit(&s)) / (double)n;
  }
  free(perm);
  return JAW_STATUS_OK;
}

/* ---- optimisation files ---- */

static const char *const k_algorithms[JAW_OPTIM_ALGORITHM_COUNT] = {"bobyqa", "cobyla", "sbplx",
                                                                    "crs2", "esch"};

static jaw_status read_optim_param(reader *r, const yaml_node_t *n, int idx, jaw_optim_def *d) {
  char key[64];
  snprintf(key, sizeof(key), "parameters[%d]", idx);
  if (!n || n->type != YAML_MAPPING_NODE)
    return fail(r, n, key, "wants a mapping {path: ..., start: ..., bounds: [lo, hi]}");
  d->line[idx] = (int)n->start_mark.line + 1;
  int have_start = 0, have_bounds = 0;
  for (yaml_node_pair_t *q = n->data.mapping.pairs.start; q < n->data.mapping.pairs.top; ++q) {
    const char *k = scalar(node(r, q->key));
    yaml_node_t *v = node(r, q->value);
    char sub[96];
    snprintf(sub, sizeof(sub), "%s.%s", key, k ? k : "?");
    jaw_status st = JAW_STATUS_OK;
    if (k && !strcmp(k, "path")) {
      const char *s = scalar(v);
      if (!s || strlen(s) >= JAW_STUDY_PATH_LEN || !good_path(s, 2))
        return fail(r, v, sub, "wants a dotted path into the model file with at least two words");
      snprintf(d->paths[idx], JAW_STUDY_PATH_LEN, "%s", s);
    } else if (k && !strcmp(k, "start")) {
      st = number(r, v, sub, &d->start[idx]);
      have_start = 1;
    } else if (k && !strcmp(k, "bounds")) {
      double b[JAW_STUDY_MAX_VALUES];
      int nb = 0;
      st = read_list(r, v, sub, b, JAW_STUDY_MAX_VALUES, &nb);
      if (st == JAW_STATUS_OK && (nb != 2 || !(b[1] > b[0])))
        st = fail(r, v, sub, "wants [lo, hi] with lo < hi");
      d->lo[idx] = b[0];
      d->hi[idx] = b[1];
      have_bounds = 1;
    } else {
      return fail(r, node(r, q->key), sub, "unknown key '%s'; allowed: path, start, bounds",
                  k ? k : "?");
    }
    if (st != JAW_STATUS_OK) return st;
  }
  if (!d->paths[idx][0]) return fail(r, n, key, "has no 'path'");
  if (!have_bounds) return fail(r, n, key, "has no 'bounds'");
  if (!have_start) d->start[idx] = 0.5 * (d->lo[idx] + d->hi[idx]);
  if (!(d->start[idx] >= d->lo[idx] && d->start[idx] <= d->hi[idx]))
    return fail(r, n, key, "'start' %g is outside its bounds [%g, %g]", d->start[idx], d->lo[idx],
                d->hi[idx]);
  return JAW_STATUS_OK;
}

static jaw_status read_target(reader *r, const yaml_node_t *n, int idx, jaw_optim_target *t) {
  char key[64];
  snprintf(key, sizeof(key), "targets[%d]", idx);
  if (!n || n->type != YAML_MAPPING_NODE)
    return fail(r, n, key, "wants a mapping {metric: ..., value: ..., weight: ...}");
  int have_value = 0;
  t->weight = 1;
  for (yaml_node_pair_t *q = n->data.mapping.pairs.start; q < n->data.mapping.pairs.top; ++q) {
    const char *k = scalar(node(r, q->key));
    yaml_node_t *v = node(r, q->value);
    char sub[96];
    snprintf(sub, sizeof(sub), "%s.%s", key, k ? k : "?");
    jaw_status st = JAW_STATUS_OK;
    if (k && !strcmp(k, "metric")) {
      const char *s = scalar(v);
      if (!s || strlen(s) >= JAW_STUDY_PATH_LEN || !good_path(s, 1))
        return fail(r, v, sub, "wants a summary.json key (dots for nested ones)");
      snprintf(t->metric, sizeof(t->metric), "%s", s);
    } else if (k && !strcmp(k, "value")) {
      st = number(r, v, sub, &t->value);
      have_value = 1;
    } else if (k && !strcmp(k, "weight")) {
      st = number(r, v, sub, &t->weight);
      if (st == JAW_STATUS_OK && !(t->weight > 0)) st = fail(r, v, sub, "wants a weight > 0");
    } else {
      return fail(r, node(r, q->key), sub, "unknown key '%s'; allowed: metric, value, weight",
                  k ? k : "?");
    }
    if (st != JAW_STATUS_OK) return st;
  }
  if (!t->metric[0] || !have_value) return fail(r, n, key, "wants 'metric' and 'value'");
  return JAW_STATUS_OK;
}

static jaw_status read_trace(reader *r, const yaml_node_t *n, const char *path, jaw_optim_def *d) {
  if (!n || n->type != YAML_MAPPING_NODE)
    return fail(r, n, "trace", "wants a mapping {file: ..., columns: [...], weight: ...}");
  for (yaml_node_pair_t *q = n->data.mapping.pairs.start; q < n->data.mapping.pairs.top; ++q) {
    const char *k = scalar(node(r, q->key));
    yaml_node_t *v = node(r, q->value);
    char sub[64];
    snprintf(sub, sizeof(sub), "trace.%s", k ? k : "?");
    jaw_status st = JAW_STATUS_OK;
    if (k && !strcmp(k, "file")) {
      const char *s = scalar(v);
      if (!s || !s[0] || resolve(path, s, d->trace_file, sizeof(d->trace_file)) != 0)
        return fail(r, v, sub, "wants the path of a CSV file with time_s and the columns");
    } else if (k && !strcmp(k, "columns")) {
      if (!v || v->type != YAML_SEQUENCE_NODE) return fail(r, v, sub, "wants a list of columns");
      d->num_columns = 0;
      for (yaml_node_item_t *it = v->data.sequence.items.start; it < v->data.sequence.items.top;
           ++it) {
        const char *s = scalar(node(r, *it));
        if (d->num_columns >= JAW_OPTIM_MAX_COLUMNS)
          return fail(r, v, sub, "more than %d columns", JAW_OPTIM_MAX_COLUMNS);
        if (!s || strlen(s) >= JAW_STUDY_PATH_LEN || !good_path(s, 1) || !strcmp(s, "time_s"))
          return fail(r, node(r, *it), sub, "wants trace.csv column names (not time_s)");
        snprintf(d->columns[d->num_columns++], JAW_STUDY_PATH_LEN, "%s", s);
      }
    } else if (k && !strcmp(k, "weight")) {
      st = number(r, v, sub, &d->trace_weight);
      if (st == JAW_STATUS_OK && !(d->trace_weight > 0)) st = fail(r, v, sub, "wants a weight > 0");
    } else {
      return fail(r, node(r, q->key), sub, "unknown key '%s'; allowed: file, columns, weight",
                  k ? k : "?");
    }
    if (st != JAW_STATUS_OK) return st;
  }
  if (!d->trace_file[0] || d->num_columns == 0)
    return fail(r, n, "trace", "wants 'file' and 'columns'");
  return JAW_STATUS_OK;
}

/* Parameter idx of an optimisation file, not given twice. */
static jaw_status optim_param(reader *r, const yaml_node_t *item, int idx, void *ctx) {
  jaw_optim_def *d = ctx;
  jaw_status st = read_optim_param(r, item, idx, d);
  d->num_params = idx + 1;
  for (int j = 0; j < idx && st == JAW_STATUS_OK; ++j)
    if (!strcmp(d->paths[j], d->paths[idx]))
      st = fail(r, item, "parameters", "'%s' is given twice", d->paths[idx]);
  return st;
}

static jaw_status optim_target(reader *r, const yaml_node_t *item, int idx, void *ctx) {
  jaw_optim_def *d = ctx;
  d->num_targets = idx + 1;
  return read_target(r, item, idx, &d->targets[idx]);
}

jaw_status jaw_optim_load(const char *path, jaw_optim_def *def, jaw_error *err) {
  memset(def, 0, sizeof(*def));
  def->algorithm = JAW_OPTIM_BOBYQA;
  def->trace_weight = 1;
  def->max_evaluations = 50;
  def->x_tolerance = 1e-4;
  def->seed = 1;
  def->starts = 1;
  if (!path)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1, "optimize: no file");
  snprintf(def->source_file, sizeof(def->source_file), "%s", path);
  reader r;
  memset(&r, 0, sizeof(r));
  r.path = path;
  r.err = err;
  jaw_status st = open_doc(&r);
  if (st != JAW_STATUS_OK) return st;
  yaml_node_t *root = yaml_document_get_root_node(&r.doc);
  int have_model = 0;
  if (!root || root->type != YAML_MAPPING_NODE) {
    st = fail(&r, root, NULL, "an optimisation file is a mapping: model, parameters, targets");
    goto done;
  }
  for (yaml_node_pair_t *q = root->data.mapping.pairs.start;
       q < root->data.mapping.pairs.top && st == JAW_STATUS_OK; ++q) {
    const char *k = scalar(node(&r, q->key));
    yaml_node_t *v = node(&r, q->value);
    long num = 0;
    if (k && !strcmp(k, "model")) {
      const char *s = scalar(v);
      if (!s || !s[0] || resolve(path, s, def->model, sizeof(def->model)) != 0)
        st = fail(&r, v, "model", "wants the path of the base model file");
      have_model = 1;
    } else if (k && !strcmp(k, "algorithm")) {
      const char *s = scalar(v);
      int a = 0;
      while (a < JAW_OPTIM_ALGORITHM_COUNT && (!s || strcmp(s, k_algorithms[a])))
        ++a;
      if (a == JAW_OPTIM_ALGORITHM_COUNT)
        st = fail(&r, v, "algorithm", "wants bobyqa, cobyla, sbplx, crs2 or esch, got '%s'",
                  s ? s : "?");
      def->algorithm = (jaw_optim_algorithm)a;
    } else if (k && !strcmp(k, "parameters")) {
      st = each_item(&r, v, "parameters", "parameters", JAW_STUDY_MAX_PARAMS, optim_param, def);
    } else if (k && !strcmp(k, "targets")) {
      st = each_item(&r, v, "targets", "targets", JAW_OPTIM_MAX_TARGETS, optim_target, def);
    } else if (k && !strcmp(k, "trace")) {
      st = read_trace(&r, v, path, def);
    } else if (k && !strcmp(k, "max_evaluations")) {
      st = integer(&r, v, "max_evaluations", 1, 100000, &num);
      def->max_evaluations = (int)num;
    } else if (k && !strcmp(k, "starts")) {
      st = integer(&r, v, "starts", 1, JAW_OPTIM_MAX_STARTS, &num);
      def->starts = (int)num;
    } else if (k && !strcmp(k, "seed")) {
      st = integer(&r, v, "seed", 0, LONG_MAX, &num);
      def->seed = (uint64_t)num;
    } else if (k && !strcmp(k, "x_tolerance")) {
      st = number(&r, v, "x_tolerance", &def->x_tolerance);
      if (st == JAW_STATUS_OK && !(def->x_tolerance >= 0))
        st = fail(&r, v, "x_tolerance", "wants a number >= 0");
    } else if (k && !strcmp(k, "f_tolerance")) {
      st = number(&r, v, "f_tolerance", &def->f_tolerance);
      if (st == JAW_STATUS_OK && !(def->f_tolerance >= 0))
        st = fail(&r, v, "f_tolerance", "wants a number >= 0");
    } else {
      st = fail(&r, node(&r, q->key), k ? k : "?",
                "unknown key; allowed: model, algorithm, parameters, targets, trace, "
                "max_evaluations, x_tolerance, f_tolerance, seed, starts");
    }
  }
  if (st != JAW_STATUS_OK) goto done;
  if (!have_model)
    st = fail(&r, root, "model", "the optimisation names no base model");
  else if (def->num_params == 0)
    st = fail(&r, root, "parameters", "the optimisation varies no parameter");
  else if (def->num_targets == 0 && !def->trace_file[0])
    st = fail(&r, root, "targets", "the optimisation has no target (targets or trace)");
done:
  yaml_document_delete(&r.doc);
  return st;
}
