/* Running a sweep (jawsim/study.h): the runs' model files, worker processes, result.json per
 * run and the merged results.csv. */
#define _GNU_SOURCE /* kill, strdup with -std=c11 */
#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "core/atomic_file.h"
#include "core/clock.h"
#include "jawsim/study.h"
#include "output/fs.h"
#include "output/pool.h"
#include "output/study_internal.h"

#define STUDY_PATH_LEN 1400

jaw_study_run_def jaw_study_run_def_default(void) {
  jaw_study_run_def d;
  memset(&d, 0, sizeof(d));
  d.workers = 1;
  return d;
}

/* ---- the run's model file ---- */

/* A tree of the keys the parameters set: a node is a key with children or a value. */
#define TREE_MAX 256
typedef struct tree_node {
  char key[JAW_STUDY_PATH_LEN];
  int parent;   /* -1: the root's children */
  int is_value; /* 1: a leaf holding value */
  double value;
} tree_node;

typedef struct tree {
  int n;
  tree_node nodes[TREE_MAX];
} tree;

/* The child `key` of `parent`, made if missing; -1 when full or when a value is in the way. */
static int tree_child(tree *t, int parent, const char *key, size_t len) {
  for (int i = 0; i < t->n; ++i)
    if (t->nodes[i].parent == parent && strlen(t->nodes[i].key) == len &&
        !strncmp(t->nodes[i].key, key, len))
      return t->nodes[i].is_value ? -1 : i;
  if (t->n >= TREE_MAX || len >= JAW_STUDY_PATH_LEN) return -1;
  tree_node *nd = &t->nodes[t->n];
  memset(nd, 0, sizeof(*nd));
  memcpy(nd->key, key, len);
  nd->parent = parent;
  return t->n++;
}

/* Add path = value; muscles., bodies. and ligaments. paths go under `overrides`. -1 when a
 * path is a prefix of another. */
static int tree_add(tree *t, const char *path, double value) {
  int at = -1;
  const char *p = path;
  size_t first = strcspn(p, ".");
  if ((first == 7 && !strncmp(p, "muscles", 7)) || (first == 6 && !strncmp(p, "bodies", 6)) ||
      (first == 9 && !strncmp(p, "ligaments", 9)))
    at = tree_child(t, -1, "overrides", 9);
  if (at < -1) return -1;
  for (;;) {
    size_t len = strcspn(p, ".");
    int last = p[len] == '\0';
    int c = tree_child(t, at, p, len);
    if (c < 0) return -1;
    if (last) {
      for (int i = 0; i < t->n; ++i)
        if (t->nodes[i].parent == c) return -1; /* it has children: a prefix of another */
      t->nodes[c].is_value = 1;
      t->nodes[c].value = value;
      return 0;
    }
    at = c;
    p += len + 1;
  }
}

static void tree_write(FILE *f, const tree *t, int parent, int depth) {
  for (int i = 0; i < t->n; ++i) {
    if (t->nodes[i].parent != parent) continue;
    fprintf(f, "%*s%s:", 2 * depth, "", t->nodes[i].key);
    if (t->nodes[i].is_value) {
      fprintf(f, " %.17g\n", t->nodes[i].value);
    } else {
      fputc('\n', f);
      tree_write(f, t, i, depth + 1);
    }
  }
}

jaw_status jaw_study_write_model(const jaw_study_def *def, const double *vals, int id,
                                 const char *path, jaw_error *err) {
  tree *t = calloc(1, sizeof(*t));
  if (!t)
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, path, -1, -1, NULL, -1, "sweep: out of memory");
  for (int i = 0; i < def->num_params; ++i)
    if (tree_add(t, def->params[i].path, vals[i]) != 0) {
      free(t);
      return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, def->source_file, def->params[i].line, -1,
                           def->params[i].path, -1,
                           "%s:%d: parameter '%s' conflicts with another parameter's path (one "
                           "is part of the other)",
                           def->source_file, def->params[i].line, def->params[i].path);
    }
  jaw_atomic_file af;
  jaw_status st = jaw_atomic_open(&af, path, err);
  if (st == JAW_STATUS_OK) {
    fprintf(af.f, "# run %d of %s: the base model with the run's values\n", id, def->source_file);
    fprintf(af.f, "include: \"%s\"\n", def->model);
    tree_write(af.f, t, -1, 0);
    st = jaw_atomic_close(&af, err);
    if (st == JAW_STATUS_OK) st = jaw_atomic_commit(&af, err);
    if (st != JAW_STATUS_OK) jaw_atomic_abort(&af);
  }
  free(t);
  return st;
}

/* ---- one run ---- */

static int id_width(int n) {
  int w = 1;
  for (int x = n; x >= 10; x /= 10)
    ++w;
  return w < 4 ? 4 : w;
}

static void run_dir(char *out, size_t cap, const char *dir, int k, int n) {
  snprintf(out, cap, "%s/runs/%0*d", dir, id_width(n), k + 1);
}

/* The value at a dotted path of a JSON object, or NULL. */
const cJSON *jaw_study_json_at(const cJSON *o, const char *path) {
  char key[JAW_STUDY_PATH_LEN];
  while (o && *path) {
    size_t len = strcspn(path, ".");
    if (len >= sizeof(key)) return NULL;
    memcpy(key, path, len);
    key[len] = 0;
    o = cJSON_GetObjectItemCaseSensitive(o, key);
    path += len + (path[len] == '.');
  }
  return o;
}

/* The result.json text of a run: its values, status, metrics (ok) or error (failed), wall
 * time. NULL on no memory. */
static char *result_text(const jaw_study_def *def, const double *vals, const cJSON *summary,
                         const char *error, double wall) {
  cJSON *o = cJSON_CreateObject();
  cJSON *v = cJSON_AddArrayToObject(o, "values");
  for (int i = 0; i < def->num_params; ++i)
    cJSON_AddItemToArray(v, cJSON_CreateNumber(vals[i]));
  char missing[JAW_STUDY_PATH_LEN + 64] = "";
  cJSON *m = cJSON_CreateObject();
  for (int i = 0; summary && i < def->num_metrics; ++i) {
    const cJSON *x = jaw_study_json_at(summary, def->metrics[i]);
    if (cJSON_IsNumber(x))
      cJSON_AddNumberToObject(m, def->metrics[i], x->valuedouble);
    else if (cJSON_IsNull(x)) /* not measured (e.g. no upper incisal point) */
      cJSON_AddNullToObject(m, def->metrics[i]);
    else if (!missing[0])
      snprintf(missing, sizeof(missing), "summary.json has no number '%s'", def->metrics[i]);
  }
  if (!error && missing[0]) error = missing;
  cJSON_AddStringToObject(o, "status", error ? "failed" : "ok");
  cJSON_AddItemToObject(o, "metrics", m);
  if (error)
    cJSON_AddStringToObject(o, "error", error);
  else
    cJSON_AddNullToObject(o, "error");
  cJSON_AddNumberToObject(o, "wall_s", wall);
  char *text = cJSON_Print(o);
  cJSON_Delete(o);
  return text;
}

/* result.json of run k, which marks it finished. */
static jaw_status record(const jaw_study_def *def, const char *dir, int k, const char *text,
                         jaw_error *err) {
  char path[STUDY_PATH_LEN];
  run_dir(path, sizeof(path), dir, k, jaw_study_count(def));
  if (jaw_mkdir_p(path) != 0)
    return jaw_error_set(err, JAW_STATUS_ERR_IO, path, -1, -1, NULL, -1,
                         "cannot create directory: %s", strerror(errno));
  strncat(path, "/result.json", sizeof(path) - strlen(path) - 1);
  return jaw_write_text(path, text, err);
}

jaw_status jaw_study_eval(const jaw_study_def *def, const jaw_model *base, const char *top,
                          const char *rdir, int id, const double *vals,
                          const volatile sig_atomic_t *cancel, cJSON **summary, char *msg,
                          size_t msg_cap, jaw_error *err) {
  *summary = NULL;
  msg[0] = 0;
  char model_path[STUDY_PATH_LEN + 16];
  if (jaw_mkdir_p(rdir) != 0)
    return jaw_error_set(err, JAW_STATUS_ERR_IO, rdir, -1, -1, NULL, -1,
                         "cannot create directory: %s", strerror(errno));
  snprintf(model_path, sizeof(model_path), "%s/run.yaml", rdir);
  jaw_status st = jaw_study_write_model(def, vals, id, model_path, err);
  if (st != JAW_STATUS_OK) return st;
  jaw_error e;
  jaw_error_clear(&e);
  jaw_model_def *d = NULL;
  jaw_model *m = NULL;
  st = jaw_model_def_create(&d, &e);
  if (st == JAW_STATUS_OK) st = jaw_model_def_load(model_path, d, NULL, &e);
  if (st == JAW_STATUS_OK) st = jaw_model_compile_shared(d, base, &m, &e);
  if (st == JAW_STATUS_OK) {
    jaw_run_def rd = jaw_run_def_default();
    rd.out_dir = rdir;
    rd.write_model = 1;
    rd.cancel = cancel;
    jaw_run_summary s;
    st = jaw_run(m, &rd, &s, &e);
  }
  jaw_model_destroy(m);
  jaw_model_def_destroy(d);
  if (st == JAW_STATUS_ERR_CANCELLED) {
    if (err) *err = e;
    return st;
  }
  if (st == JAW_STATUS_OK) {
    char spath[STUDY_PATH_LEN + 16];
    snprintf(spath, sizeof(spath), "%s/summary.json", rdir);
    char *text = jaw_read_text(spath);
    *summary = text ? cJSON_Parse(text) : NULL;
    free(text);
    if (!*summary) snprintf(msg, msg_cap, "cannot read %s", spath);
  } else {
    jaw_error_format(&e, msg, msg_cap);
    /* paths in the message relative to the study's directory: the same text wherever it is */
    size_t dl = strlen(top);
    for (char *p = msg; (p = strstr(p, top)) != NULL;)
      if (p[dl] == '/')
        memmove(p, p + dl + 1, strlen(p + dl + 1) + 1);
      else
        p += dl;
  }
  return JAW_STATUS_OK;
}

/* Run k: jaw_study_eval into its directory; *result gets its result.json text, a failed
 * run's too (with its error). */
static jaw_status run_one(const jaw_study_def *def, const jaw_model *base, const char *dir, int k,
                          const double *vals, const volatile sig_atomic_t *cancel, char **result,
                          jaw_error *err) {
  *result = NULL;
  double t0 = jaw_clock_s();
  char rdir[STUDY_PATH_LEN], msg[2048];
  run_dir(rdir, sizeof(rdir), dir, k, jaw_study_count(def));
  cJSON *summary = NULL;
  jaw_status st =
      jaw_study_eval(def, base, dir, rdir, k + 1, vals, cancel, &summary, msg, sizeof(msg), err);
  if (st != JAW_STATUS_OK) return st;
  *result = result_text(def, vals, summary, summary ? NULL : msg, jaw_clock_s() - t0);
  cJSON_Delete(summary);
  return *result ? JAW_STATUS_OK
                 : jaw_error_set(err, JAW_STATUS_ERR_NOMEM, rdir, -1, -1, NULL, -1,
                                 "sweep: out of memory");
}

/* ---- the sweep ---- */

static int finished(const jaw_study_def *def, const char *dir, int k) {
  char path[STUDY_PATH_LEN + 16];
  run_dir(path, sizeof(path), dir, k, jaw_study_count(def));
  strncat(path, "/result.json", sizeof(path) - strlen(path) - 1);
  return jaw_is_file(path);
}

/* sweep.json: what the sweep is, to check that a rerun into the directory is the same one. */
static char *sweep_json(const jaw_study_def *def, const double *table, int n) {
  static const char *const sampling[] = {"grid", "list", "lhs"};
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "model", def->model);
  cJSON_AddStringToObject(o, "sampling", sampling[def->sampling]);
  cJSON *p = cJSON_AddArrayToObject(o, "parameters");
  for (int i = 0; i < def->num_params; ++i)
    cJSON_AddItemToArray(p, cJSON_CreateString(def->params[i].path));
  cJSON *mt = cJSON_AddArrayToObject(o, "metrics");
  for (int i = 0; i < def->num_metrics; ++i)
    cJSON_AddItemToArray(mt, cJSON_CreateString(def->metrics[i]));
  cJSON *runs = cJSON_AddArrayToObject(o, "runs");
  for (int k = 0; k < n; ++k) {
    cJSON *r = cJSON_CreateArray();
    for (int i = 0; i < def->num_params; ++i)
      cJSON_AddItemToArray(r, cJSON_CreateNumber(table[(size_t)k * def->num_params + i]));
    cJSON_AddItemToArray(runs, r);
  }
  char *s = cJSON_Print(o);
  cJSON_Delete(o);
  return s;
}

/* A CSV field: quoted when it holds a comma, a quote or a line break. */
static void put_field(FILE *f, const char *s) {
  if (!strpbrk(s, ",\"\n\r")) {
    fputs(s, f);
    return;
  }
  fputc('"', f);
  for (; *s; ++s) {
    if (*s == '"') fputc('"', f);
    fputc(*s == '\n' || *s == '\r' ? ' ' : *s, f);
  }
  fputc('"', f);
}

void jaw_study_put_number(FILE *f, double v) {
  char b[40];
  for (int prec = 15; prec <= 17; ++prec) {
    snprintf(b, sizeof(b), "%.*g", prec, v);
    if (strtod(b, NULL) == v) break;
  }
  fprintf(f, ",%s", b);
}

/* results.csv from every run's result.json, in id order. */
static jaw_status merge_results(const jaw_study_def *def, const char *dir, const double *table,
                                int n, int *failed, jaw_error *err) {
  char path[STUDY_PATH_LEN];
  snprintf(path, sizeof(path), "%s/results.csv", dir);
  jaw_atomic_file af;
  jaw_status st = jaw_atomic_open(&af, path, err);
  if (st != JAW_STATUS_OK) return st;
  FILE *f = af.f;
  fputs("id", f);
  for (int i = 0; i < def->num_params; ++i)
    fprintf(f, ",%s", def->params[i].path);
  for (int i = 0; i < def->num_metrics; ++i)
    fprintf(f, ",%s", def->metrics[i]);
  fputs(",status,error,wall_s\n", f);
  *failed = 0;
  double *res = def->num_metrics > 0 ? malloc((size_t)n * def->num_metrics * sizeof(double)) : NULL;
  for (int k = 0; k < n; ++k) {
    char rp[STUDY_PATH_LEN + 16];
    run_dir(rp, sizeof(rp), dir, k, n);
    strncat(rp, "/result.json", sizeof(rp) - strlen(rp) - 1);
    char *text = jaw_read_text(rp);
    cJSON *o = text ? cJSON_Parse(text) : NULL;
    free(text);
    fprintf(f, "%0*d", id_width(n), k + 1);
    for (int i = 0; i < def->num_params; ++i)
      jaw_study_put_number(f, table[(size_t)k * def->num_params + i]);
    const cJSON *m = cJSON_GetObjectItemCaseSensitive(o, "metrics");
    for (int i = 0; i < def->num_metrics; ++i) {
      const cJSON *x = cJSON_GetObjectItemCaseSensitive(m, def->metrics[i]);
      if (cJSON_IsNumber(x))
        jaw_study_put_number(f, x->valuedouble);
      else
        fputc(',', f);
      if (res) res[(size_t)k * def->num_metrics + i] = cJSON_IsNumber(x) ? x->valuedouble : NAN;
    }
    const cJSON *status = cJSON_GetObjectItemCaseSensitive(o, "status");
    const cJSON *error = cJSON_GetObjectItemCaseSensitive(o, "error");
    const cJSON *wall = cJSON_GetObjectItemCaseSensitive(o, "wall_s");
    const char *ss = cJSON_IsString(status) ? status->valuestring : "missing";
    *failed += strcmp(ss, "ok") != 0;
    fprintf(f, ",%s,", ss);
    put_field(f, cJSON_IsString(error) ? error->valuestring : o ? "" : "no result.json");
    if (cJSON_IsNumber(wall))
      fprintf(f, ",%.3f\n", wall->valuedouble);
    else
      fputs(",\n", f);
    cJSON_Delete(o);
  }
  st = jaw_atomic_close(&af, err);
  if (st == JAW_STATUS_OK) st = jaw_atomic_commit(&af, err);
  if (st != JAW_STATUS_OK) jaw_atomic_abort(&af);
  /* sweep.svg: every metric against every parameter */
  if (st == JAW_STATUS_OK && res) {
    const char *pn[JAW_STUDY_MAX_PARAMS], *mn[JAW_STUDY_MAX_METRICS];
    for (int i = 0; i < def->num_params; ++i)
      pn[i] = def->params[i].path;
    for (int i = 0; i < def->num_metrics; ++i)
      mn[i] = def->metrics[i];
    char title[JAW_PATH_LEN + 64];
    snprintf(title, sizeof(title), "Sweep %s: %d runs", def->source_file, n);
    snprintf(path, sizeof(path), "%s/sweep.svg", dir);
    st = jaw_plot_study(path, title, def->num_params, pn, def->num_metrics, mn, n, table, res, err);
  }
  free(res);
  return st;
}

/* ---- the plan ---- */

struct jaw_study_plan {
  const jaw_study_def *def;
  char dir[STUDY_PATH_LEN];
  int n;           /* runs */
  double *table;   /* n x num_params values */
  jaw_model *base; /* the base model, compiled once */
};

jaw_status jaw_study_plan_create(const jaw_study_def *def, const char *out_dir, int primary,
                                 jaw_study_plan **out, jaw_error *err) {
  *out = NULL;
  if (!def || !out_dir || strlen(out_dir) >= STUDY_PATH_LEN - 64)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "sweep: a sweep and an output directory");
  int n = jaw_study_count(def);
  if (n < 1)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, def->source_file, -1, -1, NULL, -1,
                         "sweep: no runs");
  jaw_study_plan *p = calloc(1, sizeof(*p));
  if (p) p->table = malloc((size_t)n * (size_t)def->num_params * sizeof(double));
  if (!p || !p->table) {
    free(p);
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1, "sweep: out of memory");
  }
  p->def = def;
  p->n = n;
  snprintf(p->dir, sizeof(p->dir), "%s", out_dir);
  jaw_status st = jaw_study_samples(def, p->table, err);
  char path[STUDY_PATH_LEN];
  snprintf(path, sizeof(path), "%s/runs", out_dir);
  if (st == JAW_STATUS_OK && jaw_mkdir_p(path) != 0)
    st = jaw_error_set(err, JAW_STATUS_ERR_IO, path, -1, -1, NULL, -1,
                       "cannot create directory: %s", strerror(errno));
  /* the same sweep as an earlier one into the directory, or a new one */
  if (st == JAW_STATUS_OK && primary) {
    char *want = sweep_json(def, p->table, n);
    snprintf(path, sizeof(path), "%s/sweep.json", out_dir);
    char *have = jaw_read_text(path);
    if (!want)
      st = jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1, "sweep: out of memory");
    else if (have && strcmp(have, want) != 0)
      st = jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, -1, -1, NULL, -1,
                         "%s holds another sweep (its sweep.json differs: model, parameters, "
                         "metrics or samples); give another output directory",
                         out_dir);
    else if (!have)
      st = jaw_write_text(path, want, err);
    free(have);
    free(want);
  }
  if (st == JAW_STATUS_OK) st = jaw_model_load(def->model, &p->base, err);
  if (st != JAW_STATUS_OK) {
    jaw_study_plan_destroy(p);
    return st;
  }
  *out = p;
  return JAW_STATUS_OK;
}

void jaw_study_plan_destroy(jaw_study_plan *p) {
  if (!p) return;
  jaw_model_destroy(p->base);
  free(p->table);
  free(p);
}

int jaw_study_plan_runs(const jaw_study_plan *p) { return p->n; }

int jaw_study_plan_todo(const jaw_study_plan *p, int *runs) {
  int m = 0;
  for (int k = 0; k < p->n; ++k)
    if (!finished(p->def, p->dir, k)) {
      if (runs) runs[m] = k;
      ++m;
    }
  return m;
}

jaw_status jaw_study_plan_run(const jaw_study_plan *p, int k, const volatile sig_atomic_t *cancel,
                              char **result, jaw_error *err) {
  *result = NULL;
  if (k < 0 || k >= p->n)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, k,
                         "sweep: no run %d of %d", k + 1, p->n);
  return run_one(p->def, p->base, p->dir, k, p->table + (size_t)k * p->def->num_params, cancel,
                 result, err);
}

jaw_status jaw_study_plan_record(const jaw_study_plan *p, int k, const char *result,
                                 jaw_error *err) {
  if (k < 0 || k >= p->n || !result)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, k,
                         "sweep: no run %d of %d, or no result", k + 1, p->n);
  return record(p->def, p->dir, k, result, err);
}

jaw_status jaw_study_plan_fail(const jaw_study_plan *p, int k, const char *why, jaw_error *err) {
  if (k < 0 || k >= p->n)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, k,
                         "sweep: no run %d of %d", k + 1, p->n);
  char *text = result_text(p->def, p->table + (size_t)k * p->def->num_params, NULL, why, 0.0);
  jaw_status st = text ? record(p->def, p->dir, k, text, err)
                       : jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                                       "sweep: out of memory");
  free(text);
  return st;
}

jaw_status jaw_study_plan_merge(const jaw_study_plan *p, int *failed, jaw_error *err) {
  int f = 0;
  jaw_status st = merge_results(p->def, p->dir, p->table, p->n, &f, err);
  if (failed) *failed = f;
  return st;
}

/* ---- local workers ---- */

jaw_status jaw_study_plan_reap(const jaw_study_plan *p, int k, int wait_status,
                               const volatile sig_atomic_t *cancel, int *finished_run,
                               jaw_error *err) {
  *finished_run = 0;
  if (WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 2) return JAW_STATUS_OK;
  if (cancel && *cancel && !finished(p->def, p->dir, k)) return JAW_STATUS_OK;
  jaw_status st = JAW_STATUS_OK;
  if (!(WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0)) {
    /* the worker died or could not record: the run failed, recorded here */
    char msg[160];
    if (WIFSIGNALED(wait_status))
      snprintf(msg, sizeof(msg), "the worker of the run was killed by signal %d",
               WTERMSIG(wait_status));
    else
      snprintf(msg, sizeof(msg), "the worker of the run could not record its result");
    st = jaw_study_plan_fail(p, k, msg, err);
  }
  *finished_run = finished(p->def, p->dir, k);
  return st;
}

static jaw_status pool_reap(void *ctx, int k, int wst, const volatile sig_atomic_t *cancel,
                            int *fin, jaw_error *err) {
  return jaw_study_plan_reap(ctx, k, wst, cancel, fin, err);
}

static jaw_status pool_run(void *ctx, int k, const volatile sig_atomic_t *cancel, char **text,
                           jaw_error *err) {
  return jaw_study_plan_run(ctx, k, cancel, text, err);
}

static jaw_status pool_record(void *ctx, int k, const char *text, jaw_error *err) {
  return jaw_study_plan_record(ctx, k, text, err);
}

/* A sweep's runs as the pool's tasks. */
static jaw_pool_tasks pool_tasks(const jaw_study_plan *p) {
  jaw_pool_tasks t = {(void *)p, pool_run, pool_record, pool_reap};
  return t;
}

pid_t jaw_study_plan_fork(const jaw_study_plan *p, int k, const volatile sig_atomic_t *cancel) {
  jaw_pool_tasks t = pool_tasks(p);
  return jaw_pool_fork(&t, k, cancel);
}

jaw_status jaw_study_run(const jaw_study_def *def, const jaw_study_run_def *run,
                         jaw_study_summary *summary, jaw_error *err) {
  jaw_study_run_def rd = run ? *run : jaw_study_run_def_default();
  jaw_study_summary sum;
  memset(&sum, 0, sizeof(sum));
  double wall0 = jaw_clock_s();
  if (!def || !rd.out_dir || rd.workers < 1 || rd.workers > 256)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, "workers", -1,
                         "sweep: a sweep, an output directory and 1..256 workers");
  jaw_study_plan *plan = NULL;
  jaw_status st = jaw_study_plan_create(def, rd.out_dir, 1, &plan, err);
  if (st != JAW_STATUS_OK) return st;
  int n = plan->n;
  sum.runs = n;
  int *todo = malloc((size_t)n * sizeof(int));
  if (!todo)
    st = jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1, "sweep: out of memory");
  int ntodo = st == JAW_STATUS_OK ? jaw_study_plan_todo(plan, todo) : 0;
  sum.skipped = n - ntodo;
  int cancelled = 0;
  jaw_pool_tasks t = pool_tasks(plan);
  if (st == JAW_STATUS_OK)
    st = jaw_pool_run(&t, todo, ntodo, rd.workers, rd.cancel, rd.progress, rd.progress_user,
                      &sum.done, &cancelled, err);
  if (st == JAW_STATUS_OK) st = jaw_study_plan_merge(plan, &sum.failed, err);
  if (st == JAW_STATUS_OK && cancelled)
    st = jaw_error_set(err, JAW_STATUS_ERR_CANCELLED, NULL, -1, -1, NULL, -1,
                       "sweep stopped on request after %d of %d runs; run it again into %s to "
                       "finish it",
                       sum.skipped + sum.done, n, rd.out_dir);
  free(todo);
  jaw_study_plan_destroy(plan);
  sum.wall_s = jaw_clock_s() - wall0;
  sum.runs_per_minute = sum.wall_s > 0 ? 60.0 * sum.done / sum.wall_s : 0;
  if (summary) *summary = sum;
  return st;
}
