/* Fitting a model's parameters to target metrics or a target trace with NLopt
 * (jawsim/study.h): every evaluation a run of the base model (jaw_study_eval, borrowing the
 * base's geometry), independent starts on forked worker processes. */
#define _GNU_SOURCE /* kill */
#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <nlopt.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "core/atomic_file.h"
#include "core/clock.h"
#include "core/csv.h"
#include "jawsim/study.h"
#include "output/fs.h"
#include "output/pool.h"
#include "output/study_internal.h"

#define OPT_PATH_LEN 1400
#define OPT_FAILED 1e30 /* the objective of a run that failed */

jaw_optim_run_def jaw_optim_run_def_default(void) {
  jaw_optim_run_def d;
  memset(&d, 0, sizeof(d));
  d.workers = 1;
  return d;
}

static const nlopt_algorithm k_nlopt[JAW_OPTIM_ALGORITHM_COUNT] = {
    NLOPT_LN_BOBYQA, NLOPT_LN_COBYLA, NLOPT_LN_SBPLX, NLOPT_GN_CRS2_LM, NLOPT_GN_ESCH};
static const char *const k_names[JAW_OPTIM_ALGORITHM_COUNT] = {"bobyqa", "cobyla", "sbplx", "crs2",
                                                               "esch"};

/* One start's state while NLopt calls the objective. */
typedef struct evaluator {
  const jaw_optim_def *od;
  const jaw_study_def *sd; /* the parameters as a sweep def, for jaw_study_eval */
  const jaw_model *base;
  const char *dir;
  int start; /* 1-based */
  int n;     /* evaluations so far */
  FILE *log; /* this start's rows of evaluations.csv */
  double best_f, best[JAW_STUDY_MAX_PARAMS];
  int best_n, failed;
  const jaw_csv_table *target; /* the target trace, or NULL */
  const volatile sig_atomic_t *cancel;
  int stopped; /* cancelled, or a run's files could not be written */
  double t0;
  nlopt_opt opt;
  jaw_progress_fn progress; /* after every evaluation (a start run in this process) */
  void *progress_user;
} evaluator;

/* The run's trace against the target: RMS over the target's rows and columns of the run's
 * columns interpolated linearly at the target's times (held beyond the run's ends). */
static int trace_rms(const evaluator *ev, const char *rdir, double *rms, char *msg, size_t cap) {
  const jaw_optim_def *od = ev->od;
  const char *cols[JAW_OPTIM_MAX_COLUMNS + 1];
  cols[0] = "time_s";
  for (int c = 0; c < od->num_columns; ++c)
    cols[c + 1] = od->columns[c];
  char path[OPT_PATH_LEN + 16];
  snprintf(path, sizeof(path), "%s/trace.csv", rdir);
  jaw_csv_table run;
  jaw_error e;
  if (jaw_csv_read(path, cols, od->num_columns + 1, &run, &e) != JAW_STATUS_OK) {
    jaw_error_format(&e, msg, cap);
    return -1;
  }
  const jaw_csv_table *tg = ev->target;
  double sum = 0;
  long count = 0;
  int j = 0;
  for (int r = 0; r < tg->num_rows; ++r) {
    double t = jaw_csv_at(tg, r, 0);
    while (j + 1 < run.num_rows && jaw_csv_at(&run, j + 1, 0) < t)
      ++j;
    int j1 = j + 1 < run.num_rows ? j + 1 : j;
    double ta = jaw_csv_at(&run, j, 0), tb = jaw_csv_at(&run, j1, 0);
    double w = tb > ta ? (t - ta) / (tb - ta) : 0;
    w = w < 0 ? 0 : w > 1 ? 1 : w;
    for (int c = 1; c <= od->num_columns; ++c) {
      double v = (1 - w) * jaw_csv_at(&run, j, c) + w * jaw_csv_at(&run, j1, c);
      double d = v - jaw_csv_at(tg, r, c);
      sum += d * d;
      ++count;
    }
  }
  jaw_csv_free(&run);
  *rms = count ? sqrt(sum / (double)count) : 0;
  return 0;
}

static double objective(unsigned np, const double *x, double *grad, void *data) {
  (void)grad; /* derivative-free algorithms only */
  evaluator *ev = data;
  const jaw_optim_def *od = ev->od;
  double t0 = jaw_clock_s();
  int n = ++ev->n;
  char rdir[OPT_PATH_LEN], msg[2048];
  snprintf(rdir, sizeof(rdir), "%s/evals/%02d/%04d", ev->dir, ev->start, n);
  cJSON *summary = NULL;
  jaw_error e;
  jaw_error_clear(&e);
  jaw_status st = jaw_study_eval(ev->sd, ev->base, ev->dir, rdir, n, x, ev->cancel, &summary, msg,
                                 sizeof(msg), &e);
  if (st != JAW_STATUS_OK) { /* cancelled, or the run's files cannot be written */
    ev->stopped = st == JAW_STATUS_ERR_CANCELLED ? 2 : 1;
    nlopt_force_stop(ev->opt);
    return OPT_FAILED;
  }
  double f = 0, metric[JAW_OPTIM_MAX_TARGETS], rms = NAN;
  for (int i = 0; summary && i < od->num_targets; ++i) {
    const cJSON *v = jaw_study_json_at(summary, od->targets[i].metric);
    if (!cJSON_IsNumber(v)) {
      snprintf(msg, sizeof(msg), "summary.json has no number '%s'", od->targets[i].metric);
      cJSON_Delete(summary);
      summary = NULL;
      break;
    }
    metric[i] = v->valuedouble;
    double d = metric[i] - od->targets[i].value;
    f += od->targets[i].weight * d * d;
  }
  if (summary && ev->target) {
    if (trace_rms(ev, rdir, &rms, msg, sizeof(msg)) == 0) {
      f += od->trace_weight * rms * rms;
    } else {
      cJSON_Delete(summary);
      summary = NULL;
    }
  }
  int ok = summary != NULL;
  cJSON_Delete(summary);
  if (!ok) {
    f = OPT_FAILED;
    ev->failed++;
  }
  if (f < ev->best_f) {
    ev->best_f = f;
    ev->best_n = n;
    memcpy(ev->best, x, np * sizeof(double));
  }
  /* the row: start, n, parameters, objective, metrics, rms, status, error, wall */
  fprintf(ev->log, "%d,%d", ev->start, n);
  for (unsigned i = 0; i < np; ++i)
    jaw_study_put_number(ev->log, x[i]);
  jaw_study_put_number(ev->log, f);
  for (int i = 0; i < od->num_targets; ++i)
    if (ok)
      jaw_study_put_number(ev->log, metric[i]);
    else
      fputc(',', ev->log);
  if (ev->target) {
    if (ok)
      jaw_study_put_number(ev->log, rms);
    else
      fputc(',', ev->log);
  }
  fprintf(ev->log, ",%s,", ok ? "ok" : "failed");
  if (!ok) {
    fputc('"', ev->log);
    for (const char *p = msg; *p; ++p)
      fputc(*p == '"' ? '\'' : *p == '\n' ? ' ' : *p, ev->log);
    fputc('"', ev->log);
  }
  fprintf(ev->log, ",%.3f\n", jaw_clock_s() - t0);
  fflush(ev->log);
  if (ev->cancel && *ev->cancel) {
    ev->stopped = 2;
    nlopt_force_stop(ev->opt);
  }
  if (ev->progress)
    ev->progress(ev->progress_user, n, od->max_evaluations, JAW_PROGRESS_UNIT_RUNS,
                 jaw_clock_s() - ev->t0);
  return f;
}

/* The header of evaluations.csv. */
static void log_header(FILE *f, const jaw_optim_def *od) {
  fputs("start,evaluation", f);
  for (int i = 0; i < od->num_params; ++i)
    fprintf(f, ",%s", od->paths[i]);
  fputs(",objective", f);
  for (int i = 0; i < od->num_targets; ++i)
    fprintf(f, ",%s", od->targets[i].metric);
  if (od->trace_file[0]) fputs(",trace_rms", f);
  fputs(",status,error,wall_s\n", f);
}

/* ---- the plan ---- */

struct jaw_optim_plan {
  const jaw_optim_def *def;
  char dir[OPT_PATH_LEN];
  jaw_study_def *sd; /* the parameters as a sweep def, for jaw_study_eval */
  double *x0;        /* starts x parameters */
  jaw_csv_table target;
  int have_target;
  jaw_model *base;
};

/* The sweep def jaw_study_eval wants: the optimisation's model and parameter paths. */
static jaw_study_def *as_sweep(const jaw_optim_def *od, int lhs_samples) {
  jaw_study_def *sd = malloc(sizeof(*sd));
  if (!sd) return NULL;
  jaw_study_def_init(sd);
  snprintf(sd->source_file, sizeof(sd->source_file), "%s", od->source_file);
  snprintf(sd->model, sizeof(sd->model), "%s", od->model);
  sd->num_params = od->num_params;
  sd->sampling = JAW_STUDY_SAMPLING_LHS;
  sd->samples = lhs_samples > 0 ? lhs_samples : 1;
  sd->seed = od->seed;
  for (int i = 0; i < od->num_params; ++i) {
    snprintf(sd->params[i].path, JAW_STUDY_PATH_LEN, "%s", od->paths[i]);
    sd->params[i].lo = od->lo[i];
    sd->params[i].hi = od->hi[i];
    sd->params[i].line = od->line[i];
  }
  return sd;
}

void jaw_optim_plan_destroy(jaw_optim_plan *p) {
  if (!p) return;
  if (p->have_target) jaw_csv_free(&p->target);
  jaw_model_destroy(p->base);
  free(p->sd);
  free(p->x0);
  free(p);
}

jaw_status jaw_optim_plan_create(const jaw_optim_def *od, const char *out_dir, jaw_optim_plan **out,
                                 jaw_error *err) {
  *out = NULL;
  if (!od || !out_dir || od->num_params < 1 || strlen(out_dir) >= OPT_PATH_LEN - 64)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "optimize: an optimisation and an output directory");
  int np = od->num_params, ns = od->starts;
  jaw_optim_plan *p = calloc(1, sizeof(*p));
  if (p) {
    p->sd = as_sweep(od, ns - 1);
    p->x0 = calloc((size_t)ns * (size_t)np, sizeof(double));
  }
  if (!p || !p->sd || !p->x0) {
    jaw_optim_plan_destroy(p);
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                         "optimize: out of memory");
  }
  p->def = od;
  snprintf(p->dir, sizeof(p->dir), "%s", out_dir);
  /* the starts: the file's, then Latin-hypercube points over the bounds */
  memcpy(p->x0, od->start, (size_t)np * sizeof(double));
  jaw_status st = ns > 1 ? jaw_study_samples(p->sd, p->x0 + np, err) : JAW_STATUS_OK;
  if (st == JAW_STATUS_OK && od->trace_file[0]) {
    const char *cols[JAW_OPTIM_MAX_COLUMNS + 1];
    cols[0] = "time_s";
    for (int c = 0; c < od->num_columns; ++c)
      cols[c + 1] = od->columns[c];
    st = jaw_csv_read(od->trace_file, cols, od->num_columns + 1, &p->target, err);
    p->have_target = st == JAW_STATUS_OK;
  }
  if (st == JAW_STATUS_OK && jaw_mkdir_p(out_dir) != 0)
    st = jaw_error_set(err, JAW_STATUS_ERR_IO, out_dir, -1, -1, NULL, -1,
                       "cannot create directory: %s", strerror(errno));
  if (st == JAW_STATUS_OK) st = jaw_model_load(od->model, &p->base, err);
  if (st != JAW_STATUS_OK) {
    jaw_optim_plan_destroy(p);
    return st;
  }
  *out = p;
  return JAW_STATUS_OK;
}

int jaw_optim_plan_starts(const jaw_optim_plan *p) { return p->def->starts; }

jaw_status jaw_optim_plan_run(const jaw_optim_plan *p, int s, const volatile sig_atomic_t *cancel,
                              jaw_progress_fn progress, void *progress_user, char **result,
                              jaw_error *err) {
  *result = NULL;
  const jaw_optim_def *od = p->def;
  if (s < 1 || s > od->starts)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, s,
                         "optimize: no start %d of %d", s, od->starts);
  char *rows = NULL;
  size_t rows_len = 0;
  FILE *log = open_memstream(&rows, &rows_len);
  if (!log)
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                         "optimize: out of memory");
  const double *x0 = p->x0 + (size_t)(s - 1) * od->num_params;
  evaluator ev;
  memset(&ev, 0, sizeof(ev));
  ev.od = od;
  ev.sd = p->sd;
  ev.base = p->base;
  ev.dir = p->dir;
  ev.start = s;
  ev.log = log;
  ev.best_f = INFINITY;
  ev.target = p->have_target ? &p->target : NULL;
  ev.cancel = cancel;
  ev.progress = progress;
  ev.progress_user = progress_user;
  ev.t0 = jaw_clock_s();
  int np = od->num_params;
  ev.opt = nlopt_create(k_nlopt[od->algorithm], (unsigned)np);
  if (!ev.opt) {
    fclose(log);
    free(rows);
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                         "optimize: NLopt could not be set up");
  }
  nlopt_srand(od->seed + (unsigned long)s - 1); /* each start its own stream, the same each time */
  nlopt_set_lower_bounds(ev.opt, od->lo);
  nlopt_set_upper_bounds(ev.opt, od->hi);
  nlopt_set_min_objective(ev.opt, objective, &ev);
  nlopt_set_maxeval(ev.opt, od->max_evaluations);
  if (od->x_tolerance > 0) nlopt_set_xtol_rel(ev.opt, od->x_tolerance);
  if (od->f_tolerance > 0) nlopt_set_ftol_abs(ev.opt, od->f_tolerance);
  if (od->algorithm == JAW_OPTIM_ESCH || od->algorithm == JAW_OPTIM_CRS2)
    nlopt_set_population(ev.opt, 0); /* NLopt's default for the global algorithms */
  double x[JAW_STUDY_MAX_PARAMS], f = 0;
  memcpy(x, x0, (size_t)np * sizeof(double));
  nlopt_result res = nlopt_optimize(ev.opt, x, &f);
  nlopt_destroy(ev.opt);
  fclose(log);
  if (ev.stopped) {
    free(rows);
    return ev.stopped == 2 ? jaw_error_set(err, JAW_STATUS_ERR_CANCELLED, NULL, -1, -1, NULL, s,
                                           "optimisation stopped on request")
                           : jaw_error_set(err, JAW_STATUS_ERR_IO, p->dir, -1, -1, NULL, s,
                                           "optimize: start %d could not write its runs", s);
  }
  /* the outcome: the start's rows of evaluations.csv and its start.json */
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "rows", rows ? rows : "");
  free(rows);
  cJSON *so = cJSON_AddObjectToObject(o, "start");
  cJSON_AddNumberToObject(so, "start", s);
  cJSON *xs = cJSON_AddArrayToObject(so, "from");
  for (int i = 0; i < np; ++i)
    cJSON_AddItemToArray(xs, cJSON_CreateNumber(x0[i]));
  cJSON *b = cJSON_AddArrayToObject(so, "best");
  for (int i = 0; i < np; ++i)
    cJSON_AddItemToArray(b, cJSON_CreateNumber(ev.best[i]));
  cJSON_AddNumberToObject(so, "best_objective", ev.best_f);
  cJSON_AddNumberToObject(so, "best_evaluation", ev.best_n);
  cJSON_AddNumberToObject(so, "evaluations", ev.n);
  cJSON_AddNumberToObject(so, "failed", ev.failed);
  cJSON_AddNumberToObject(so, "nlopt_result", (double)res);
  cJSON_AddStringToObject(so, "nlopt_message", nlopt_result_to_string(res));
  *result = cJSON_PrintUnformatted(o);
  cJSON_Delete(o);
  return *result ? JAW_STATUS_OK
                 : jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                                 "optimize: out of memory");
}

jaw_status jaw_optim_plan_record(const jaw_optim_plan *p, int s, const char *result,
                                 jaw_error *err) {
  cJSON *o = result ? cJSON_Parse(result) : NULL;
  const cJSON *rows = cJSON_GetObjectItemCaseSensitive(o, "rows");
  const cJSON *so = cJSON_GetObjectItemCaseSensitive(o, "start");
  if (!cJSON_IsString(rows) || !cJSON_IsObject(so)) {
    cJSON_Delete(o);
    return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, NULL, -1, -1, NULL, s,
                         "optimize: start %d's outcome is not one", s);
  }
  char path[OPT_PATH_LEN + 40];
  snprintf(path, sizeof(path), "%s/evals/%02d", p->dir, s);
  jaw_status st = jaw_mkdir_p(path) == 0
                      ? JAW_STATUS_OK
                      : jaw_error_set(err, JAW_STATUS_ERR_IO, path, -1, -1, NULL, -1,
                                      "cannot create directory: %s", strerror(errno));
  snprintf(path, sizeof(path), "%s/evals/%02d/evaluations.csv", p->dir, s);
  if (st == JAW_STATUS_OK) st = jaw_write_text(path, rows->valuestring, err);
  char *text = cJSON_Print(so);
  snprintf(path, sizeof(path), "%s/evals/%02d/start.json", p->dir, s);
  if (st == JAW_STATUS_OK) st = jaw_write_text(path, text, err);
  free(text);
  cJSON_Delete(o);
  return st;
}

/* best.yaml: the base model with the best parameters, as a model file. */
static jaw_status write_best(const jaw_optim_plan *p, const jaw_optim_summary *s, jaw_error *err) {
  char path[OPT_PATH_LEN];
  snprintf(path, sizeof(path), "%s/best.yaml", p->dir);
  return jaw_study_write_model(p->sd, s->best, s->best_evaluation, path, err);
}

jaw_status jaw_optim_plan_merge(const jaw_optim_plan *p, jaw_optim_summary *out, jaw_error *err) {
  const jaw_optim_def *od = p->def;
  int np = od->num_params, ns = od->starts;
  jaw_optim_summary sum;
  memset(&sum, 0, sizeof(sum));
  sum.best_f = INFINITY;
  double *hist = NULL;
  int nh = 0;
  cJSON *starts = cJSON_CreateArray();
  jaw_atomic_file af;
  char path[OPT_PATH_LEN];
  snprintf(path, sizeof(path), "%s/evaluations.csv", p->dir);
  jaw_status st = jaw_atomic_open(&af, path, err);
  if (st == JAW_STATUS_OK) {
    log_header(af.f, od);
    for (int s = 1; s <= ns && st == JAW_STATUS_OK; ++s) {
      char p2[OPT_PATH_LEN + 40];
      snprintf(p2, sizeof(p2), "%s/evals/%02d/evaluations.csv", p->dir, s);
      char *rows = jaw_read_text(p2);
      snprintf(p2, sizeof(p2), "%s/evals/%02d/start.json", p->dir, s);
      char *sj = jaw_read_text(p2);
      cJSON *o = sj ? cJSON_Parse(sj) : NULL;
      free(sj);
      if (!rows || !o) {
        st = jaw_error_set(err, JAW_STATUS_ERR_IO, p2, -1, -1, NULL, s,
                           "optimize: start %d left no result", s);
      } else {
        fputs(rows, af.f);
        /* the objective column of every row, for the history plot */
        for (const char *line = rows; *line;) {
          const char *q = line;
          for (int c = 0; c < 2 + np && q; ++c) {
            q = strchr(q, ',');
            if (q) ++q;
          }
          double *t = realloc(hist, (size_t)(nh + 1) * sizeof(double));
          if (t) {
            hist = t;
            if (q) hist[nh++] = strtod(q, NULL);
          }
          const char *nl = strchr(line, '\n');
          line = nl ? nl + 1 : line + strlen(line);
        }
        const cJSON *bf = cJSON_GetObjectItemCaseSensitive(o, "best_objective");
        const cJSON *be = cJSON_GetObjectItemCaseSensitive(o, "best_evaluation");
        const cJSON *bx = cJSON_GetObjectItemCaseSensitive(o, "best");
        const cJSON *ne = cJSON_GetObjectItemCaseSensitive(o, "evaluations");
        const cJSON *nf = cJSON_GetObjectItemCaseSensitive(o, "failed");
        const cJSON *nr = cJSON_GetObjectItemCaseSensitive(o, "nlopt_result");
        sum.evaluations += cJSON_IsNumber(ne) ? (int)ne->valuedouble : 0;
        sum.failed += cJSON_IsNumber(nf) ? (int)nf->valuedouble : 0;
        if (s == 1 && hist && nh > 0) sum.start_f = hist[0];
        if (cJSON_IsNumber(bf) && bf->valuedouble < sum.best_f) {
          sum.best_f = bf->valuedouble;
          sum.best_start = s;
          sum.best_evaluation = cJSON_IsNumber(be) ? (int)be->valuedouble : 0;
          sum.nlopt_result = cJSON_IsNumber(nr) ? (int)nr->valuedouble : 0;
          for (int i = 0; i < np; ++i) {
            const cJSON *xi = cJSON_GetArrayItem(bx, i);
            sum.best[i] = cJSON_IsNumber(xi) ? xi->valuedouble : NAN;
          }
        }
        cJSON_AddItemToArray(starts, o);
        o = NULL;
      }
      free(rows);
      cJSON_Delete(o);
    }
    if (st == JAW_STATUS_OK) st = jaw_atomic_close(&af, err);
    if (st == JAW_STATUS_OK) st = jaw_atomic_commit(&af, err);
    if (st != JAW_STATUS_OK) jaw_atomic_abort(&af);
  }
  if (st == JAW_STATUS_OK && !(sum.best_f < OPT_FAILED))
    st = jaw_error_set(err, JAW_STATUS_ERR_INVALID, p->dir, -1, -1, NULL, -1,
                       "optimize: every one of the %d evaluations failed (evaluations.csv says "
                       "why)",
                       sum.evaluations);
  if (st == JAW_STATUS_OK) st = write_best(p, &sum, err);
  if (st == JAW_STATUS_OK) {
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "model", od->model);
    cJSON_AddStringToObject(o, "algorithm", k_names[od->algorithm]);
    cJSON *b = cJSON_AddObjectToObject(o, "best");
    for (int i = 0; i < np; ++i)
      cJSON_AddNumberToObject(b, od->paths[i], sum.best[i]);
    cJSON_AddNumberToObject(o, "best_objective", sum.best_f);
    cJSON_AddNumberToObject(o, "best_start", sum.best_start);
    cJSON_AddNumberToObject(o, "best_evaluation", sum.best_evaluation);
    cJSON_AddNumberToObject(o, "first_objective", sum.start_f);
    cJSON_AddNumberToObject(o, "evaluations", sum.evaluations);
    cJSON_AddNumberToObject(o, "failed", sum.failed);
    cJSON_AddItemToObject(o, "starts", starts);
    starts = NULL;
    char *text = cJSON_Print(o);
    cJSON_Delete(o);
    snprintf(path, sizeof(path), "%s/optimize.json", p->dir);
    st = text ? jaw_write_text(path, text, err)
              : jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                              "optimize: out of memory");
    free(text);
  }
  if (st == JAW_STATUS_OK && nh > 0) {
    snprintf(path, sizeof(path), "%s/history.svg", p->dir);
    st = jaw_plot_history(path, "Optimisation: the objective of every evaluation", nh, hist, err);
  }
  cJSON_Delete(starts);
  free(hist);
  if (out) *out = sum;
  return st;
}

jaw_status jaw_optim_plan_reap(const jaw_optim_plan *p, int s, int wst,
                               const volatile sig_atomic_t *cancel, int *fin, jaw_error *err) {
  (void)cancel;
  *fin = WIFEXITED(wst) && WEXITSTATUS(wst) == 0;
  if (*fin || (WIFEXITED(wst) && WEXITSTATUS(wst) == 2)) return JAW_STATUS_OK;
  return jaw_error_set(err, JAW_STATUS_ERR_IO, p->dir, -1, -1, NULL, s,
                       "optimize: start %d failed in its worker (its files in %s/evals)", s,
                       p->dir);
}

static jaw_status pool_reap(void *ctx, int s, int wst, const volatile sig_atomic_t *cancel,
                            int *fin, jaw_error *err) {
  return jaw_optim_plan_reap(ctx, s, wst, cancel, fin, err);
}

static jaw_status pool_run(void *ctx, int s, const volatile sig_atomic_t *cancel, char **text,
                           jaw_error *err) {
  return jaw_optim_plan_run(ctx, s, cancel, NULL, NULL, text, err);
}

static jaw_status pool_record(void *ctx, int s, const char *text, jaw_error *err) {
  return jaw_optim_plan_record(ctx, s, text, err);
}

/* An optimisation's starts as the pool's tasks. */
static jaw_pool_tasks pool_tasks(const jaw_optim_plan *p) {
  jaw_pool_tasks t = {(void *)p, pool_run, pool_record, pool_reap};
  return t;
}

pid_t jaw_optim_plan_fork(const jaw_optim_plan *p, int s, const volatile sig_atomic_t *cancel) {
  jaw_pool_tasks t = pool_tasks(p);
  return jaw_pool_fork(&t, s, cancel);
}

jaw_status jaw_optim_run(const jaw_optim_def *od, const jaw_optim_run_def *run,
                         jaw_optim_summary *summary, jaw_error *err) {
  jaw_optim_run_def rd = run ? *run : jaw_optim_run_def_default();
  double wall0 = jaw_clock_s();
  if (!od || !rd.out_dir || rd.workers < 1 || rd.workers > 256)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, "workers", -1,
                         "optimize: an optimisation, an output directory and 1..256 workers");
  jaw_optim_plan *plan = NULL;
  jaw_status st = jaw_optim_plan_create(od, rd.out_dir, &plan, err);
  if (st != JAW_STATUS_OK) return st;
  int ns = od->starts;
  if (ns == 1) {
    /* one start: in this process, with a progress report after every evaluation */
    char *text = NULL;
    st = jaw_optim_plan_run(plan, 1, rd.cancel, rd.progress, rd.progress_user, &text, err);
    if (st == JAW_STATUS_OK) st = jaw_optim_plan_record(plan, 1, text, err);
    free(text);
  } else {
    /* every start in a worker process, `workers` at a time */
    int *ids = malloc((size_t)ns * sizeof(int)), done = 0, cancelled = 0;
    for (int i = 0; ids && i < ns; ++i)
      ids[i] = i + 1;
    jaw_pool_tasks t = pool_tasks(plan);
    st = ids ? jaw_pool_run(&t, ids, ns, rd.workers, rd.cancel, rd.progress, rd.progress_user,
                            &done, &cancelled, err)
             : jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                             "optimize: out of memory");
    free(ids);
    if (st == JAW_STATUS_OK && cancelled)
      st = jaw_error_set(err, JAW_STATUS_ERR_CANCELLED, NULL, -1, -1, NULL, -1,
                         "optimisation stopped on request");
  }
  jaw_optim_summary sum;
  memset(&sum, 0, sizeof(sum));
  if (st == JAW_STATUS_OK) st = jaw_optim_plan_merge(plan, &sum, err);
  jaw_optim_plan_destroy(plan);
  sum.wall_s = jaw_clock_s() - wall0;
  if (summary) *summary = sum;
  return st;
}
