/* Simulation state: a run saved at 0.5 s and restored continues bit-identically (the same
 * readout rows, printed to the last bit), under both contact solvers; a state moves to a
 * second simulation of the same model; reset gives a fresh run; a state of another model
 * or with other options is refused. The open-close model is compiled once for the file and
 * serves every case but the bolus one (its solver chosen by the simulation's options). The
 * models have coarser distance grids than the examples (1 mm cells, COARSE): what is checked
 * here is bit identity and bookkeeping, which hold for any grid, and such models compile at
 * once (the teeth still meet and load their contact points). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "collide_util.h"
#include "jawsim/jawsim.h"
#include "sim_util.h"

/* Growing text buffer of readout rows. */
typedef struct rows {
  char *text;
  size_t len, cap;
} rows;

static void put(rows *r, const char *fmt, ...) {
  char line[512];
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(line, sizeof(line), fmt, ap);
  va_end(ap);
  assert_true(n > 0 && n < (int)sizeof(line));
  if (r->len + (size_t)n + 1 > r->cap) {
    r->cap = 2 * (r->cap + (size_t)n + 1);
    r->text = realloc(r->text, r->cap);
    assert_non_null(r->text);
  }
  memcpy(r->text + r->len, line, (size_t)n + 1);
  r->len += (size_t)n;
}

/* One row per output step of every readout the result files hold: pose and landmarks,
 * contact forces, muscles, ligaments, boluses and the loaded contact points. */
static void put_rows(jaw_sim *sim, const jaw_model *m, int steps, rows *r) {
  jaw_error err;
  jaw_muscle_probe mp[JAW_MAX_MUSCLES];
  jaw_ligament_probe lp[JAW_MAX_LIGAMENTS];
  jaw_bolus_probe bp[JAW_MAX_BOLUSES];
  static jaw_contact_point cp[4096];
  for (int i = 0; i < steps; ++i) {
    assert_int_equal(jaw_sim_step(sim, &err), JAW_STATUS_OK);
    jaw_sim_state st;
    jaw_sim_get_state(sim, &st);
    put(r, "%.17g", st.time_s);
    for (int k = 0; k < 3; ++k)
      put(r, ",%.17g,%.17g,%.17g", st.position_mm[k], st.incisal_mm[k], st.skull_reaction_N[k]);
    for (int k = 0; k < 4; ++k)
      put(r, ",%.17g,%.17g,%.17g,%d", st.orientation[k], st.contact[k].force_N[0],
          st.contact[k].force_N[2], st.contact[k].count);
    put(r, ",%.17g\n", st.max_penetration_mm);
    jaw_sim_get_muscles(sim, mp, JAW_MAX_MUSCLES);
    for (int k = 0; k < m->def.num_muscles; ++k)
      put(r, "m%d,%.17g,%.17g,%.17g\n", k, mp[k].activation, mp[k].length_mm, mp[k].force_N);
    jaw_sim_get_ligaments(sim, lp, JAW_MAX_LIGAMENTS);
    for (int k = 0; k < m->def.num_ligaments; ++k)
      put(r, "l%d,%.17g\n", k, lp[k].tension_N);
    int nb = jaw_sim_get_boluses(sim, bp, JAW_MAX_BOLUSES);
    for (int k = 0; k < nb; ++k)
      put(r, "b%d,%.17g,%d\n", k, bp[k].force_mag_N, bp[k].hits);
    int nc = jaw_sim_get_contact_points(sim, cp, 4096);
    assert_true(nc <= 4096);
    for (int k = 0; k < nc; ++k)
      put(r, "c%d,%.17g,%.17g,%.17g\n", cp[k].pair, cp[k].point_mm[0], cp[k].depth_mm,
          cp[k].force_N);
  }
}

/* The contact block every model of the file adds to its example. */
#define COARSE "contact: {grid_cell_mm: 1}\n"

static jaw_model *load(const char *example, const char *extra) {
  char dir[64], path[600];
  assert_int_equal(write_example_model(dir, path, example, extra), 0);
  jaw_model *m = NULL;
  jaw_error err;
  jaw_status st = jaw_model_load(path, &m, &err);
  if (st != JAW_STATUS_OK) fail_msg("%s", err.message);
  rm_rf(dir);
  return m;
}

/* examples/open_close.yaml with COARSE, compiled on first use. */
static jaw_model *g_open_close;

static const jaw_model *open_close(void) {
  if (!g_open_close) g_open_close = load("open_close.yaml", COARSE);
  return g_open_close;
}

static int teardown(void **state) {
  (void)state;
  jaw_model_destroy(g_open_close);
  return 0;
}

/* Run 0.5 s, save, run 0.5 s (rows a); restore, run 0.5 s (rows b); restore into a second
 * simulation and run 0.5 s (rows c): a, b and c are the same bytes. sd: the simulations'
 * options (NULL: the defaults). */
static void check_save_restore(const jaw_model *m, const jaw_sim_def *sd) {
  int half = (int)(0.5 / m->def.sim.step_s + 0.5);
  jaw_sim *sim = NULL, *other = NULL;
  jaw_error err;
  assert_int_equal(jaw_sim_create(m, sd, &sim, &err), JAW_STATUS_OK);
  assert_int_equal(jaw_sim_create(m, sd, &other, &err), JAW_STATUS_OK);
  rows warm = {0}, a = {0}, b = {0}, c = {0};
  put_rows(sim, m, half, &warm);
  size_t size = jaw_sim_save_size(sim);
  assert_true(size > 1000);
  void *buf = malloc(size);
  assert_non_null(buf);
  assert_int_equal(jaw_sim_save(sim, buf, size - 1, &err), JAW_STATUS_ERR_INVALID);
  assert_int_equal(jaw_sim_save(sim, buf, size, &err), JAW_STATUS_OK);
  put_rows(sim, m, half, &a);
  assert_int_equal(jaw_sim_restore(sim, buf, size, &err), JAW_STATUS_OK);
  assert_true(jaw_sim_get_time(sim) == 0.5 || fabs(jaw_sim_get_time(sim) - 0.5) < 1e-9);
  put_rows(sim, m, half, &b);
  assert_int_equal(jaw_sim_restore(other, buf, size, &err), JAW_STATUS_OK);
  put_rows(other, m, half, &c);
  assert_true(a.len > 10000);
  int loaded = 0; /* rows of loaded contact points in a */
  for (const char *c = a.text; (c = strstr(c, "\nc")) != NULL; ++c)
    ++loaded;
  print_message("%zu bytes of rows after the save, %d of them loaded contact points\n", a.len,
                loaded);
  assert_true(loaded > 100);
  assert_int_equal(a.len, b.len);
  assert_memory_equal(a.text, b.text, a.len);
  assert_int_equal(a.len, c.len);
  assert_memory_equal(a.text, c.text, a.len);
  /* the run did something: the second half differs from the first */
  assert_true(warm.len != a.len || memcmp(warm.text, a.text, a.len) != 0);

  /* reset: the same rows as a fresh simulation */
  rows again = {0};
  jaw_sim_reset(sim);
  assert_true(jaw_sim_get_time(sim) == 0);
  put_rows(sim, m, half, &again);
  assert_int_equal(again.len, warm.len);
  assert_memory_equal(again.text, warm.text, warm.len);
  free(warm.text);
  free(a.text);
  free(b.text);
  free(c.text);
  free(again.text);
  free(buf);
  jaw_sim_destroy(sim);
  jaw_sim_destroy(other);
}

static void test_save_restore_implicit(void **state) {
  (void)state;
  jaw_model *m = load("chew_bolus.yaml", COARSE);
  assert_int_equal(m->def.contact.solver, JAW_CONTACT_SOLVER_IMPLICIT);
  check_save_restore(m, NULL);
  jaw_model_destroy(m);
}

static void test_save_restore_bullet(void **state) {
  (void)state;
  jaw_sim_def sd = jaw_sim_def_default();
  sd.use_model_solver = 0;
  sd.solver = JAW_CONTACT_SOLVER_BULLET;
  check_save_restore(open_close(), &sd);
}

/* A state of another model (the same with a bolus), or of other options, is refused and
 * changes nothing. */
static void test_restore_refused(void **state) {
  (void)state;
  const jaw_model *m = open_close();
  jaw_model *m2 =
      load("open_close.yaml", "boluses:\n  - {name: b, bite_point: first_molar_right}\n" COARSE);
  jaw_error err;
  jaw_sim *s1 = NULL, *s2 = NULL, *s3 = NULL;
  jaw_sim_def sub = jaw_sim_def_default();
  sub.substeps = 4;
  assert_int_equal(jaw_sim_create(m, NULL, &s1, &err), JAW_STATUS_OK);
  assert_int_equal(jaw_sim_create(m2, NULL, &s2, &err), JAW_STATUS_OK);
  assert_int_equal(jaw_sim_create(m, &sub, &s3, &err), JAW_STATUS_OK);
  assert_int_equal(jaw_sim_step(s1, &err), JAW_STATUS_OK);
  size_t n1 = jaw_sim_save_size(s1);
  void *buf = malloc(n1);
  assert_int_equal(jaw_sim_save(s1, buf, n1, &err), JAW_STATUS_OK);
  assert_int_equal(jaw_sim_restore(s2, buf, n1, &err), JAW_STATUS_ERR_INVALID);
  assert_non_null(strstr(err.message, "another model"));
  assert_true(jaw_sim_get_time(s2) == 0);
  assert_int_equal(jaw_sim_restore(s3, buf, n1, &err), JAW_STATUS_ERR_INVALID);
  assert_int_equal(jaw_sim_restore(s1, buf, 16, &err), JAW_STATUS_ERR_INVALID);
  memset(buf, 0, n1);
  assert_int_equal(jaw_sim_restore(s1, buf, n1, &err), JAW_STATUS_ERR_INVALID);
  free(buf);
  jaw_sim_destroy(s1);
  jaw_sim_destroy(s2);
  jaw_sim_destroy(s3);
  jaw_model_destroy(m2);
}

/* The origin's and the centre of mass's velocities match their finite differences during
 * opening (symplectic Euler: x(t + h) - x(t) = h v(t + h) for the centre of mass). */
static void test_velocity_readouts(void **state) {
  (void)state;
  const jaw_model *m = open_close();
  jaw_sim *sim = NULL;
  jaw_error err;
  assert_int_equal(jaw_sim_create(m, NULL, &sim, &err), JAW_STATUS_OK);
  while (jaw_sim_get_time(sim) < 0.25)
    assert_int_equal(jaw_sim_step(sim, &err), JAW_STATUS_OK);
  jaw_sim_state a, b;
  jaw_sim_get_state(sim, &a);
  assert_int_equal(jaw_sim_substep(sim, &err), JAW_STATUS_OK);
  jaw_sim_get_state(sim, &b);
  double h = b.time_s - a.time_s, e_o = 0, e_c = 0, n_o = 0;
  const double *com = m->frame.com_mm;
  for (int k = 0; k < 3; ++k) {
    /* the centre of mass: the pose applied to com_mm */
    double R_a[9], R_b[9];
    test_quat_to_R(a.orientation, R_a);
    test_quat_to_R(b.orientation, R_b);
    double ca = a.position_mm[k], cb = b.position_mm[k];
    for (int j = 0; j < 3; ++j) {
      ca += R_a[3 * k + j] * com[j];
      cb += R_b[3 * k + j] * com[j];
    }
    double fo = (b.position_mm[k] - a.position_mm[k]) / h, fc = (cb - ca) / h;
    e_o += pow(fo - 0.5 * (a.velocity_mm_s[k] + b.velocity_mm_s[k]), 2);
    e_c += pow(fc - b.com_velocity_mm_s[k], 2);
    n_o += pow(b.velocity_mm_s[k], 2);
  }
  print_message("origin speed %.2f mm/s, finite-difference error origin %.4f, centre of mass "
                "%.2e mm/s\n",
                sqrt(n_o), sqrt(e_o), sqrt(e_c));
  assert_true(sqrt(n_o) > 10);               /* it is moving */
  assert_true(sqrt(e_o) < 0.01 * sqrt(n_o)); /* origin velocity is the origin's */
  assert_true(sqrt(e_c) < 1e-6 * sqrt(n_o)); /* centre-of-mass velocity is exact */
  jaw_sim_destroy(sim);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_save_restore_implicit),
      cmocka_unit_test(test_save_restore_bullet),
      cmocka_unit_test(test_restore_refused),
      cmocka_unit_test(test_velocity_readouts),
  };
  return cmocka_run_group_tests(tests, NULL, teardown);
}
