/* Proximity maps (proximity.h) of the lower against the upper dentition of the default anatomy,
 * timed per pose along a closing glide.
 *
 * Sizes are the phantom's total triangle budget (jawsim phantom --triangles; the dentitions get
 * about 15 % each); "default" is the committed anatomy (meshes/, 40k in all). Per size: the
 * dentitions' vertex counts, the create time and the memory the map holds, the time of
 * jaw_proximity_pose (both sides, the running minimum included) over --poses poses of a closing
 * glide (opened 1.5 degrees about the condylar axis down to 0.05 degrees closed past occlusion,
 * i.e. into the upper crowns, while moving sideways, up to 0.6 mm to the left mid-glide, and
 * 0.3 mm forward: the occlusal surfaces come into the band and the last poses penetrate), each
 * pose the best of --reps calls, with the mean over the glide, the median and the maximum; the time
 * at a pose opened 15 degrees (every vertex beyond the band); the vertices within the band at the
 * last pose and in the minimum; and the time to write the binary PLY of the lower map. CSV lines
 * are prefixed "csv,". A SIZE of the form LOWER,UPPER names two mesh files instead (model frame,
 * mm). Usage: bench_proximity [--poses N] [--reps R] [--band MM] [SIZE ...] (default: --poses 40
 * --reps 3 --band 1, sizes default 400000) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "jawsim/jawsim.h"
#include "stats.h"

/* Opening by `deg` degrees about the condylar axis (y), then translation. */
static jaw_pose pose_open(double deg, double tx, double ty, double tz) {
  double a = deg * 3.14159265358979323846 / 180, c = cos(a), s = sin(a);
  jaw_pose p = {{c, 0, s, 0, 1, 0, -s, 0, c}, {tx, ty, tz}};
  return p;
}

/* Pose i of n of the closing glide. */
static jaw_pose glide(int i, int n) {
  double f = n > 1 ? (double)i / (n - 1) : 1;
  return pose_open(1.5 * (1 - f) - 0.05 * f, 0.3 * f, 0.6 * sin(3.14159265358979323846 * f), 0);
}

/* "default", a phantom's triangle budget, or LOWER_FILE,UPPER_FILE. */
static int load_pair(const char *size, jaw_mesh **lower, jaw_mesh **upper, jaw_error *err) {
  char lp[1024], up[1024];
  const char *comma = strchr(size, ',');
  if (!strcmp(size, "default")) {
    snprintf(lp, sizeof(lp), "%s/meshes/lower_teeth.ply", JAW_SOURCE_DIR);
    snprintf(up, sizeof(up), "%s/meshes/upper_teeth.ply", JAW_SOURCE_DIR);
  } else if (comma) {
    snprintf(lp, sizeof(lp), "%.*s", (int)(comma - size), size);
    snprintf(up, sizeof(up), "%s", comma + 1);
  }
  if (!strcmp(size, "default") || comma) {
    if (jaw_mesh_load(lp, NULL, lower, NULL, NULL, err) != JAW_STATUS_OK) return 0;
    return jaw_mesh_load(up, NULL, upper, NULL, NULL, err) == JAW_STATUS_OK;
  }
  jaw_phantom_def def = jaw_phantom_def_default();
  def.triangles = atoi(size);
  jaw_phantom ph;
  if (jaw_phantom_generate(&def, &ph, err) != JAW_STATUS_OK) return 0;
  *lower = ph.lower_teeth, *upper = ph.upper_teeth;
  ph.lower_teeth = ph.upper_teeth = NULL;
  jaw_phantom_destroy(&ph);
  return 1;
}

static int run(const char *size, int poses, int reps, double band) {
  jaw_error err;
  jaw_error_clear(&err);
  jaw_mesh *lower = NULL, *upper = NULL;
  double t0 = bench_now_s();
  if (!load_pair(size, &lower, &upper, &err)) {
    fprintf(stderr, "bench_proximity: %s: %s\n", size, err.message);
    return 1;
  }
  double gen_s = bench_now_s() - t0;
  jaw_proximity_def def = jaw_proximity_def_default();
  def.band_mm = band;
  jaw_proximity *p = NULL;
  double heap0 = bench_heap_mb();
  t0 = bench_now_s();
  if (jaw_proximity_create(lower, upper, &def, &p, &err) != JAW_STATUS_OK) {
    fprintf(stderr, "bench_proximity: create: %s\n", err.message);
    return 1;
  }
  double create_s = bench_now_s() - t0, map_mb = bench_heap_mb() - heap0;
  double *ms = malloc(sizeof(double) * (size_t)poses);
  if (!ms) return 1;
  jaw_pose pb = jaw_pose_identity();
  for (int i = 0; i < poses; ++i) {
    jaw_pose pa = glide(i, poses);
    double best = INFINITY;
    for (int r = 0; r < reps; ++r) {
      t0 = bench_now_s();
      jaw_proximity_pose(p, &pa, &pb, &err);
      best = fmin(best, bench_now_s() - t0);
    }
    ms[i] = 1e3 * best;
  }
  bench_stats st = bench_stats_of(ms, poses);
  jaw_proximity_summary cur, min;
  jaw_proximity_get_summary(p, JAW_PROXIMITY_SIDE_A, JAW_PROXIMITY_VALUE_CURRENT, &cur, &err);
  jaw_proximity_get_summary(p, JAW_PROXIMITY_SIDE_A, JAW_PROXIMITY_VALUE_MIN, &min, &err);
  jaw_pose far = pose_open(15, 0, 0, 0);
  double far_ms = INFINITY;
  for (int r = 0; r < reps; ++r) {
    t0 = bench_now_s();
    jaw_proximity_pose(p, &far, &pb, &err);
    far_ms = fmin(far_ms, 1e3 * (bench_now_s() - t0));
  }
  char path[64];
  snprintf(path, sizeof(path), "/tmp/bench_proximity_%ld.ply", (long)getpid());
  t0 = bench_now_s();
  jaw_status ws =
      jaw_proximity_write_ply(p, JAW_PROXIMITY_SIDE_A, JAW_PROXIMITY_VALUE_MIN, NULL, path, &err);
  double write_ms = 1e3 * (bench_now_s() - t0);
  remove(path);
  if (ws != JAW_STATUS_OK) {
    fprintf(stderr, "bench_proximity: write: %s\n", err.message);
    return 1;
  }
  printf("%-8s lower %d / upper %d vertices (%d / %d triangles), generated in %.2f s\n", size,
         lower->num_vertices, upper->num_vertices, lower->num_triangles, upper->num_triangles,
         gen_s);
  printf("  create %.1f ms (%.1f MB); per pose (both sides) mean %.3f ms, median %.3f, max %.3f; "
         "opened 15 deg %.3f ms\n",
         1e3 * create_s, map_mb, st.mean, st.p50, st.max, far_ms);
  printf("  lower vertices within %.2f mm: %d at the last pose (%d penetrating, min %.4f mm), %d "
         "over the glide; binary PLY written in %.2f ms\n",
         band, cur.within_band, cur.penetrating, cur.min_distance_mm, min.within_band, write_ms);
  printf("csv,%s,%d,%d,%.3f,%.4f,%.4f,%.4f,%.4f,%d,%d,%.3f\n", size, lower->num_vertices,
         upper->num_vertices, 1e3 * create_s, st.mean, st.p50, st.max, far_ms, cur.within_band,
         min.within_band, write_ms);
  free(ms);
  jaw_proximity_destroy(p);
  jaw_mesh_destroy(lower), jaw_mesh_destroy(upper);
  return 0;
}

int main(int argc, char **argv) {
  int poses = 40, reps = 3, nsizes = 0;
  double band = 1.0;
  const char *sizes[16];
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "--poses") && i + 1 < argc) {
      poses = atoi(argv[++i]);
    } else if (!strcmp(argv[i], "--reps") && i + 1 < argc) {
      reps = atoi(argv[++i]);
    } else if (!strcmp(argv[i], "--band") && i + 1 < argc) {
      band = atof(argv[++i]);
    } else if (argv[i][0] != '-' && nsizes < 16) {
      sizes[nsizes++] = argv[i];
    } else {
      fprintf(stderr, "usage: bench_proximity [--poses N] [--reps R] [--band MM] [SIZE ...]\n");
      return 2;
    }
  }
  if (poses < 1 || reps < 1) return 2;
  if (!nsizes) sizes[nsizes++] = "default", sizes[nsizes++] = "400000";
  char cpu[128];
  bench_cpu_model(cpu, sizeof(cpu));
  printf("bench_proximity: %s; %d poses, best of %d calls each, band %.2f mm\n", cpu, poses, reps,
         band);
  printf("csv,size,lower_vertices,upper_vertices,create_ms,pose_mean_ms,pose_median_ms,"
         "pose_max_ms,far_ms,within_last,within_min,write_ms\n");
  for (int i = 0; i < nsizes; ++i)
    if (run(sizes[i], poses, reps, band)) return 1;
  return 0;
}
