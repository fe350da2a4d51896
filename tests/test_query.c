/* The pose query on the default anatomy against what the simulation detected and against
 * FCL's exact distances:
 *   (a) at 20 poses of examples/open_close.yaml the query (with the simulation's margins)
 *       gives the contact set and depths the simulation's substep used there (1e-9 mm);
 *   (b) at those poses and at the poses opened by 0.3 and 1 mm, each pair's minimum gap
 *       agrees with FCL's exact distance within 0.02 mm where 0 < gap < 2 mm, and every
 *       intersection FCL reports is reported as penetration;
 *   plus regions, bands, coherent sequences and errors. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "collide_util.h"
#include "core/mat3.h"
#include "core/vec.h"
#include "jawsim/jawsim.h"

#define NPOSES 20
#define MAXPTS 8192

typedef struct recorded {
  jaw_pose pose;
  double v[3], w_deg[3];
  int n;                         /* contacts the substep detected */
  jaw_contact_point pts[MAXPTS]; /* (mesh pairs) */
} recorded;

static recorded g_rec[NPOSES];
static jaw_model *g_model;
static double g_h;

/* Run open_close and record, at 20 evenly spaced steps, the pose and velocity before a
 * substep and the contacts that substep detected. */
static int setup(void **state) {
  (void)state;
  jaw_error err;
  if (jaw_model_load(JAW_SOURCE_DIR "/examples/open_close.yaml", &g_model, &err) != JAW_STATUS_OK) {
    print_error("%s\n", err.message);
    return -1;
  }
  jaw_sim *sim = NULL;
  if (jaw_sim_create(g_model, NULL, &sim, &err) != JAW_STATUS_OK) return -1;
  const jaw_sim_settings *ss = &g_model->def.sim;
  g_h = ss->step_s / ss->substeps;
  long steps = (long)(ss->duration_s / ss->step_s + 0.5);
  int k = 0;
  for (long i = 0; i < steps && k < NPOSES; ++i) {
    if (i == (long)((double)(k + 1) * steps / (NPOSES + 1))) {
      jaw_sim_state s;
      jaw_sim_get_state(sim, &s);
      recorded *r = &g_rec[k++];
      r->pose = test_state_pose(&s);
      memcpy(r->v, s.com_velocity_mm_s, sizeof(r->v));
      memcpy(r->w_deg, s.angular_velocity_deg_s, sizeof(r->w_deg));
      if (jaw_sim_substep(sim, &err) != JAW_STATUS_OK) return -1;
      r->n = jaw_sim_get_detected_contacts(sim, r->pts, MAXPTS);
      if (r->n > MAXPTS) return -1;
      for (int j = 1; j < ss->substeps; ++j)
        if (jaw_sim_substep(sim, &err) != JAW_STATUS_OK) return -1;
    } else if (jaw_sim_step(sim, &err) != JAW_STATUS_OK) {
      return -1;
    }
  }
  jaw_sim_destroy(sim);
  return k == NPOSES ? 0 : -1;
}

static int teardown(void **state) {
  (void)state;
  jaw_model_destroy(g_model);
  return 0;
}

/* (a) the simulation's contacts, by the query with the simulation's margins */
static void test_query_matches_simulation(void **state) {
  (void)state;
  jaw_query *q = NULL;
  jaw_error err;
  assert_int_equal(jaw_query_create(g_model, NULL, &q, &err), JAW_STATUS_OK);
  static jaw_query_point qp[MAXPTS];
  int total = 0, penetrating = 0;
  double worst = 0;
  for (int k = 0; k < NPOSES; ++k) {
    const recorded *r = &g_rec[k];
    assert_int_equal(jaw_query_pose_moving(q, &r->pose, r->v, r->w_deg, g_h, &err), JAW_STATUS_OK);
    int n = jaw_query_get_points(q, qp, MAXPTS);
    if (n != r->n) fail_msg("pose %d: query %d contacts, simulation %d", k, n, r->n);
    for (int i = 0; i < n; ++i) {
      const jaw_contact_point *c = &r->pts[i];
      assert_int_equal(qp[i].pair, c->pair);
      assert_int_equal(qp[i].region, c->region);
      double dd = fabs(-qp[i].gap_mm - c->depth_mm);
      worst = fmax(worst, dd);
      for (int j = 0; j < 3; ++j)
        worst = fmax(worst, fabs(qp[i].point_mm[j] - c->point_mm[j]));
      penetrating += c->depth_mm > 0;
    }
    total += n;
  }
  print_message("(a) %d contacts at %d poses (%d penetrating), largest depth or point "
                "difference %.3g mm\n",
                total, NPOSES, penetrating, worst);
  assert_true(total > 200 && penetrating > 0);
  assert_true(worst < 1e-9);
  jaw_query_destroy(q);
}

/* Pose r lifted by `down_mm` (the mandible moved down, opening every contact). */
static jaw_pose lowered(const jaw_pose *p, double down_mm) {
  jaw_pose o = *p;
  o.t_mm[2] -= down_mm;
  return o;
}

/* (b) minimum gaps against FCL */
static void test_query_gaps_match_fcl(void **state) {
  (void)state;
  const jaw_model *m = g_model;
  jaw_error err;
  jaw_query *q = NULL;
  assert_int_equal(jaw_query_create(m, NULL, &q, &err), JAW_STATUS_OK);
  int np = m->def.num_contacts;
  jaw_collide_mesh *mov[JAW_MAX_CONTACTS], *fix[JAW_MAX_CONTACTS];
  for (int i = 0; i < np; ++i) {
    const jaw_contact_def *c = &m->def.contacts[i];
    assert_int_equal(jaw_collide_mesh_create(m->meshes[jaw_model_find_mesh(m, c->moving_mesh)].mesh,
                                             &mov[i], &err),
                     JAW_STATUS_OK);
    assert_int_equal(jaw_collide_mesh_create(m->meshes[jaw_model_find_mesh(m, c->fixed_mesh)].mesh,
                                             &fix[i], &err),
                     JAW_STATUS_OK);
  }
  const double offsets[3] = {0, 0.3, 1.0};
  jaw_pose id = jaw_pose_identity();
  int compared = 0, crossing = 0, exact = 0;
  double worst = 0;
  for (int k = 0; k < NPOSES; ++k)
    for (int o = 0; o < 3; ++o) {
      jaw_pose p = lowered(&g_rec[k].pose, offsets[o]);
      assert_int_equal(jaw_query_pose(q, &p, &err), JAW_STATUS_OK);
      jaw_query_pair qr[JAW_MAX_CONTACTS];
      assert_int_equal(jaw_query_get_pairs(q, qr, JAW_MAX_CONTACTS), np);
      for (int i = 0; i < np; ++i) {
        jaw_collide_distance_result d;
        assert_int_equal(jaw_collide_distance(mov[i], &p, fix[i], &id, &d, &err), JAW_STATUS_OK);
        if (d.intersecting) {
          crossing++;
          if (!qr[i].penetrating || qr[i].min_gap_mm > 0)
            fail_msg("pose %d+%.1f pair %d: FCL reports intersection, query gap %.4f mm", k,
                     offsets[o], i, qr[i].min_gap_mm);
          continue;
        }
        if (!(d.distance_mm > 0 && d.distance_mm < 2.0)) continue;
        compared++;
        exact += qr[i].exact;
        double e = fabs(qr[i].min_gap_mm - d.distance_mm);
        if (e > worst) worst = e;
        if (e > 0.02)
          fail_msg("pose %d+%.1f pair %d: query gap %.4f mm, FCL %.4f mm", k, offsets[o], i,
                   qr[i].min_gap_mm, d.distance_mm);
      }
    }
  print_message("(b) %d gaps in (0, 2) mm compared with FCL (%d exact), largest difference "
                "%.2e mm; %d intersections all reported as penetration\n",
                compared, exact, worst, crossing);
  assert_true(compared >= 30);
  assert_true(crossing >= 5);
  for (int i = 0; i < np; ++i) {
    jaw_collide_mesh_destroy(mov[i]);
    jaw_collide_mesh_destroy(fix[i]);
  }
  jaw_query_destroy(q);
}

/* Regions, band, coherence and the sampled mode agree with each other. */
static void test_query_regions_band_coherent(void **state) {
  (void)state;
  const jaw_model *m = g_model;
  jaw_error err;
  jaw_query_def d = jaw_query_def_default();
  d.band_mm = 0.5;
  jaw_query *a = NULL, *b = NULL, *s = NULL;
  assert_int_equal(jaw_query_create(m, &d, &a, &err), JAW_STATUS_OK);
  d.coherent = 1;
  assert_int_equal(jaw_query_create(m, &d, &b, &err), JAW_STATUS_OK);
  d.coherent = 0;
  d.exact_gap = 0;
  assert_int_equal(jaw_query_create(m, &d, &s, &err), JAW_STATUS_OK);
  static jaw_query_point pa[MAXPTS], pb[MAXPTS];
  int occl = -1;
  for (int i = 0; i < m->def.num_contacts; ++i)
    if (m->def.contacts[i].kind == JAW_CONTACT_KIND_OCCLUSION) occl = i;
  assert_true(occl >= 0);
  int region_checked = 0;
  for (int k = 0; k < NPOSES; ++k) {
    const jaw_pose *p = &g_rec[k].pose;
    assert_int_equal(jaw_query_pose(a, p, &err), JAW_STATUS_OK);
    assert_int_equal(jaw_query_pose(b, p, &err), JAW_STATUS_OK);
    assert_int_equal(jaw_query_pose(s, p, &err), JAW_STATUS_OK);
    int na = jaw_query_get_points(a, pa, MAXPTS), nb = jaw_query_get_points(b, pb, MAXPTS);
    assert_int_equal(na, nb); /* coherent culling changes nothing */
    assert_memory_equal(pa, pb, sizeof(jaw_query_point) * (size_t)na);
    for (int i = 0; i < na; ++i)
      assert_true(pa[i].gap_mm < 0.5 && pa[i].area_mm2 > 0);
    jaw_query_pair ra[JAW_MAX_CONTACTS], rs[JAW_MAX_CONTACTS];
    jaw_query_get_pairs(a, ra, JAW_MAX_CONTACTS);
    jaw_query_get_pairs(s, rs, JAW_MAX_CONTACTS);
    jaw_query_region rg[JAW_MAX_REGIONS];
    int nr = jaw_query_get_regions(a, rg, JAW_MAX_REGIONS);
    assert_int_equal(nr, m->def.num_regions);
    double region_min = INFINITY;
    int region_pts = 0;
    for (int r = 0; r < nr; ++r) {
      region_min = fmin(region_min, rg[r].min_gap_mm);
      region_pts += rg[r].num_points;
    }
    /* the teeth's regions cover the occlusion's patches: the same sampled minimum */
    assert_true(region_min == rs[occl].min_gap_mm ||
                (isinf(region_min) && isinf(rs[occl].min_gap_mm)));
    assert_int_equal(region_pts, ra[occl].num_points);
    if (isfinite(region_min)) region_checked++;
    for (int i = 0; i < m->def.num_contacts; ++i) {
      /* exact gaps are never above the sampled ones by more than the grid's error */
      if (isfinite(rs[i].min_gap_mm) && rs[i].min_gap_mm > 0)
        assert_true(ra[i].min_gap_mm <= rs[i].min_gap_mm + 0.5);
      assert_true(ra[i].max_penetration_mm == rs[i].max_penetration_mm);
    }
  }
  assert_true(region_checked > 5);
  jaw_query_destroy(a);
  jaw_query_destroy(b);
  jaw_query_destroy(s);
}

/* A dense motion near occlusion: opened about the condylar axis (the model frame's y axis) by
 * 0 .. 1.2 degrees and back, sliding sideways by up to 0.6 mm, forward by up to 0.3 mm and
 * up and down by 0.1 mm, a few micrometres between poses. */
static jaw_pose glide_pose(int k, int n) {
  double s = (double)k / (n - 1);
  double th = 1.2 * sin(JAW_PI * s) * JAW_PI / 180.0;
  jaw_pose p = jaw_pose_identity();
  p.R[0] = cos(th);
  p.R[2] = sin(th);
  p.R[6] = -sin(th);
  p.R[8] = cos(th);
  p.t_mm[0] = 0.3 * s;
  p.t_mm[1] = 0.6 * sin(2 * JAW_PI * s);
  p.t_mm[2] = 0.1 * cos(2 * JAW_PI * s);
  return p;
}

/* Without contact points the minima are those with points, coherent or not, bit for bit, and
 * each region's point is where its minimum is. */
static void test_query_without_points(void **state) {
  (void)state;
  const jaw_model *m = g_model;
  jaw_error err;
  jaw_query_def d = jaw_query_def_default();
  d.exact_gap = 0;
  jaw_query *full = NULL, *lean = NULL, *coh = NULL;
  assert_int_equal(jaw_query_create(m, &d, &full, &err), JAW_STATUS_OK);
  d.points = 0;
  assert_int_equal(jaw_query_create(m, &d, &lean, &err), JAW_STATUS_OK);
  d.coherent = 1;
  assert_int_equal(jaw_query_create(m, &d, &coh, &err), JAW_STATUS_OK);
#ifdef JAW_TEST_SANITIZED
  const int n = 150; /* the Release build checks 600 */
#else
  const int n = 600;
#endif
  int touching = 0, near = 0;
  for (int k = 0; k < n; ++k) {
    jaw_pose p = glide_pose(k, n);
    assert_int_equal(jaw_query_pose(full, &p, &err), JAW_STATUS_OK);
    assert_int_equal(jaw_query_pose(lean, &p, &err), JAW_STATUS_OK);
    assert_int_equal(jaw_query_pose(coh, &p, &err), JAW_STATUS_OK);
    assert_int_equal(jaw_query_get_points(lean, NULL, 0), 0);
    assert_int_equal(jaw_query_get_points(coh, NULL, 0), 0);
    jaw_query_pair pf[JAW_MAX_CONTACTS], pl[JAW_MAX_CONTACTS], pc[JAW_MAX_CONTACTS];
    int np = jaw_query_get_pairs(full, pf, JAW_MAX_CONTACTS);
    jaw_query_get_pairs(lean, pl, JAW_MAX_CONTACTS);
    jaw_query_get_pairs(coh, pc, JAW_MAX_CONTACTS);
    for (int i = 0; i < np; ++i) {
      assert_int_equal(pl[i].num_points, 0);
      pf[i].num_points = 0;
      assert_memory_equal(&pf[i], &pl[i], sizeof(jaw_query_pair));
      assert_memory_equal(&pl[i], &pc[i], sizeof(jaw_query_pair));
    }
    jaw_query_region rf[JAW_MAX_REGIONS], rl[JAW_MAX_REGIONS], rc[JAW_MAX_REGIONS];
    int nr = jaw_query_get_regions(full, rf, JAW_MAX_REGIONS);
    jaw_query_get_regions(lean, rl, JAW_MAX_REGIONS);
    jaw_query_get_regions(coh, rc, JAW_MAX_REGIONS);
    for (int r = 0; r < nr; ++r) {
      rf[r].num_points = 0;
      assert_memory_equal(&rf[r], &rl[r], sizeof(jaw_query_region));
      assert_memory_equal(&rl[r], &rc[r], sizeof(jaw_query_region));
      double g = rl[r].min_gap_mm;
      if (!isfinite(g)) {
        assert_true(isnan(rl[r].point_mm[0]));
        continue;
      }
      /* the point is the deepest sample, its projection |gap| away along the normal */
      double d2 = 0;
      for (int a = 0; a < 3; ++a)
        d2 += (rl[r].point_mm[a] - rl[r].point_fixed_mm[a]) *
              (rl[r].point_mm[a] - rl[r].point_fixed_mm[a]);
      assert_true(fabs(sqrt(d2) - fabs(g)) < 1e-9);
      touching += g <= 0;
      near += g > 0 && g < 0.5;
    }
  }
  print_message("%d touching, %d near region minima\n", touching, near);
  /* the motion touches and separates */
  assert_true(touching > 0 && near > 0);
  jaw_query_destroy(full);
  jaw_query_destroy(lean);
  jaw_query_destroy(coh);
}

/* The travel bound's largest eigenvalue (closed form) against the Jacobi sweep: never below it
 * beyond rounding, within 1e-9 of the trace above it, for the rotation changes the query sees
 * and for rank-deficient, diagonal and zero matrices. */
static void test_travel_eigenvalue(void **state) {
  (void)state;
  unsigned long long seed = 7;
  for (int k = 0; k < 2000; ++k) {
    double M[9], A[9], w[3], V[9];
    for (int i = 0; i < 9; ++i) {
      seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
      M[i] = ((double)(seed >> 11) / 9007199254740992.0 - 0.5) * (k % 3 == 0 ? 1e-4 : 1.0);
    }
    if (k % 5 == 1) /* rank one */
      for (int i = 3; i < 9; ++i)
        M[i] = M[i % 3] * (i / 3);
    if (k % 7 == 2) /* diagonal */
      M[1] = M[2] = M[3] = M[5] = M[6] = M[7] = 0;
    if (k == 3) memset(M, 0, sizeof(M));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        A[3 * i + j] = M[i] * M[j] + M[3 + i] * M[3 + j] + M[6 + i] * M[6 + j];
    jaw_mat3_sym_eigen(A, w, V);
    double ref = fmax(w[0], fmax(w[1], w[2])), tr = A[0] + A[4] + A[8];
    double l = jaw_mat3_sym_psd_max_eigenvalue(A);
    assert_true(l >= ref - 1e-12 * tr);
    assert_true(l <= ref + 1e-9 * tr + 1e-300);
    assert_true(l <= tr);
  }
}

static void test_query_errors(void **state) {
  (void)state;
  jaw_error err;
  jaw_query *q = NULL;
  jaw_query_def d = jaw_query_def_default();
  d.band_mm = -1;
  assert_int_equal(jaw_query_create(g_model, &d, &q, &err), JAW_STATUS_ERR_INVALID);
  assert_string_equal(err.key, "band_mm");
  assert_int_equal(jaw_query_create(NULL, NULL, &q, &err), JAW_STATUS_ERR_INVALID);
  assert_int_equal(jaw_query_create(g_model, NULL, &q, &err), JAW_STATUS_OK);
  jaw_pose p = jaw_pose_identity();
  p.R[0] = 2;
  assert_int_equal(jaw_query_pose(q, &p, &err), JAW_STATUS_ERR_INVALID);
  assert_non_null(strstr(err.message, "rigid"));
  p = jaw_pose_identity();
  p.t_mm[1] = NAN;
  assert_int_equal(jaw_query_pose(q, &p, &err), JAW_STATUS_ERR_INVALID);
  double v[3] = {0, 0, 0};
  p = jaw_pose_identity();
  assert_int_equal(jaw_query_pose_moving(q, &p, v, v, 0, &err), JAW_STATUS_ERR_INVALID);
  /* far away: nothing within reach */
  p.t_mm[2] = -100;
  assert_int_equal(jaw_query_pose(q, &p, &err), JAW_STATUS_OK);
  jaw_query_pair r[JAW_MAX_CONTACTS];
  int n = jaw_query_get_pairs(q, r, JAW_MAX_CONTACTS);
  for (int i = 0; i < n; ++i)
    assert_true(isinf(r[i].min_gap_mm) && r[i].num_points == 0);
  assert_int_equal(jaw_query_get_points(q, NULL, 0), 0);
  assert_true(jaw_query_get_reach_mm(q) > 2.0);
  jaw_query_destroy(q);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_query_matches_simulation),
      cmocka_unit_test(test_query_gaps_match_fcl),
      cmocka_unit_test(test_query_regions_band_coherent),
      cmocka_unit_test(test_query_without_points),
      cmocka_unit_test(test_travel_eigenvalue),
      cmocka_unit_test(test_query_errors),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
