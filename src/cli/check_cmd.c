/* jawsim check: contact of the mandible at one pose (the pose query; FCL's exact distance
 * with --exact). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static void usage(FILE *f) {
  fprintf(f,
          "usage: jawsim check MODEL.yaml [--pose X,Y,Z,ALPHA,BETA,GAMMA] [--on-paths] [--exact]\n"
          "  --pose    the kinematic pose (jawsim/kinematics.h): translation of the condylar\n"
          "            midpoint, mm, and rotations about x, y (opening), z, degrees\n"
          "            (default: rest)\n"
          "  --on-paths  Z and ALPHA solved so that both condyles are on their condylar\n"
          "            paths (forward kinematics of X, Y, BETA, GAMMA)\n"
          "  --exact   also FCL's exact distance between the meshes of every pair, and\n"
          "            between each region's (tooth's) triangles and its antagonist\n");
}

int jaw_cli_check(int argc, char **argv) {
  const char *path = NULL;
  int exact = 0, on_paths = 0;
  jaw_kin_pose q = {0, 0, 0, 0, 0, 0};
  for (int i = 0; i < argc; ++i) {
    if (!strcmp(argv[i], "--exact"))
      exact = 1;
    else if (!strcmp(argv[i], "--on-paths"))
      on_paths = 1;
    else if (!strcmp(argv[i], "--pose") && i + 1 < argc) {
      double v[6];
      char tail;
      if (sscanf(argv[++i], "%lf,%lf,%lf,%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5],
                 &tail) != 6) {
        fprintf(stderr, "jawsim check: --pose wants six numbers X,Y,Z,ALPHA,BETA,GAMMA, got '%s'\n",
                argv[i]);
        return 2;
      }
      q = (jaw_kin_pose){v[0], v[1], v[2], v[3], v[4], v[5]};
    } else if (!path && argv[i][0] != '-')
      path = argv[i];
    else {
      usage(stderr);
      return 2;
    }
  }
  if (!path) {
    usage(stderr);
    return 2;
  }
  jaw_error err;
  jaw_error_clear(&err);
  jaw_model *m = NULL;
  if (jaw_model_load(path, &m, &err) != JAW_STATUS_OK) {
    jaw_cli_print_error(&err);
    return 1;
  }
  if (on_paths) {
    jaw_kin_def k;
    if (jaw_kin_def_from_model(m, &k, &err) != JAW_STATUS_OK ||
        jaw_kin_forward(&k, &q, NULL, &err) != JAW_STATUS_OK) {
      jaw_cli_print_error(&err);
      jaw_model_destroy(m);
      return 1;
    }
  }
  /* the pose about the condylar midpoint o: x = o + t + R (p - o) */
  double R[9], t[3], o[3] = {0, 0, 0};
  jaw_kin_transform(&q, R, t);
  if (m->landmark_condyle_left >= 0 && m->landmark_condyle_right >= 0)
    for (int k = 0; k < 3; ++k)
      o[k] = 0.5 * (m->def.landmarks[m->landmark_condyle_left].point_mm[k] +
                    m->def.landmarks[m->landmark_condyle_right].point_mm[k]);
  jaw_pose pose;
  memcpy(pose.R, R, sizeof(R));
  for (int k = 0; k < 3; ++k) {
    double ro = R[3 * k] * o[0] + R[3 * k + 1] * o[1] + R[3 * k + 2] * o[2];
    pose.t_mm[k] = o[k] + t[k] - ro;
  }
  jaw_query *qu = NULL;
  jaw_query_def qd = jaw_query_def_default();
  int rc = 0;
  if (jaw_query_create(m, &qd, &qu, &err) != JAW_STATUS_OK ||
      jaw_query_pose(qu, &pose, &err) != JAW_STATUS_OK) {
    jaw_cli_print_error(&err);
    jaw_query_destroy(qu);
    jaw_model_destroy(m);
    return 1;
  }
  printf("%s at X %g Y %g Z %g mm, alpha %g beta %g gamma %g deg (reach %.2f mm)\n", path, q.X, q.Y,
         q.Z, q.alpha, q.beta, q.gamma, jaw_query_get_reach_mm(qu));
  jaw_query_pair pairs[JAW_MAX_CONTACTS];
  int np = jaw_query_get_pairs(qu, pairs, JAW_MAX_CONTACTS);
  for (int p = 0; p < np && p < m->def.num_contacts; ++p) {
    const jaw_contact_def *cd = &m->def.contacts[p];
    printf("  pair %-12s min gap %s", cd->name, isinf(pairs[p].min_gap_mm) ? "beyond reach" : "");
    if (!isinf(pairs[p].min_gap_mm)) printf("%.3f mm", pairs[p].min_gap_mm);
    printf(", penetration %.3f mm%s, %d contact points", pairs[p].max_penetration_mm,
           pairs[p].penetrating ? " (PENETRATING)" : "", pairs[p].num_points);
    if (exact) {
      int mi = jaw_model_find_mesh(m, cd->moving_mesh), fi = jaw_model_find_mesh(m, cd->fixed_mesh);
      jaw_collide_mesh *a = NULL, *b = NULL;
      jaw_collide_distance_result d;
      jaw_pose id = jaw_pose_identity();
      if (mi >= 0 && fi >= 0 &&
          jaw_collide_mesh_create(m->meshes[mi].mesh, &a, &err) == JAW_STATUS_OK &&
          jaw_collide_mesh_create(m->meshes[fi].mesh, &b, &err) == JAW_STATUS_OK &&
          jaw_collide_distance(a, &pose, b, &id, &d, &err) == JAW_STATUS_OK)
        printf("; exact (FCL) %.4f mm%s at (%.2f, %.2f, %.2f) mm", d.distance_mm,
               d.intersecting ? " INTERSECTING" : "", d.point_a_mm[0], d.point_a_mm[1],
               d.point_a_mm[2]);
      else {
        printf("; exact: failed\n");
        jaw_cli_print_error(&err);
        rc = 1;
      }
      jaw_collide_mesh_destroy(a);
      jaw_collide_mesh_destroy(b);
    }
    printf("\n");
  }
  jaw_query_region regions[JAW_MAX_REGIONS];
  int nr = jaw_query_get_regions(qu, regions, JAW_MAX_REGIONS);
  /* --exact: each region's triangles against the antagonist by FCL, at any distance */
  jaw_artic_region exact_regions[JAW_MAX_REGIONS];
  int have_exact = 0;
  if (exact && nr > 0) {
    jaw_articulate_def ad = jaw_articulate_def_default();
    ad.exact_regions = 1;
    jaw_articulate *a = NULL;
    if (jaw_articulate_create(m, &ad, &a, &err) == JAW_STATUS_OK &&
        jaw_articulate_pose(a, 0, &pose, &err) == JAW_STATUS_OK) {
      jaw_articulate_get_regions(a, exact_regions, JAW_MAX_REGIONS);
      have_exact = 1;
    } else {
      printf("  regions: exact distances failed\n");
      jaw_cli_print_error(&err);
      rc = 1;
    }
    jaw_articulate_destroy(a);
  }
  for (int r = 0; r < nr && r < m->def.num_regions; ++r) {
    printf("  region %-6s min gap ", m->def.regions[r].name);
    if (isinf(regions[r].min_gap_mm))
      printf("beyond reach");
    else
      printf("%.3f mm", regions[r].min_gap_mm);
    printf(", penetration %.3f mm, %d contact points", regions[r].max_penetration_mm,
           regions[r].num_points);
    if (have_exact) printf("; exact (FCL) %.4f mm", exact_regions[r].gap_mm);
    printf("\n");
  }
  jaw_query_destroy(qu);
  jaw_model_destroy(m);
  return rc;
}
