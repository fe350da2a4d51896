/* The articulation: the pose query along a motion, each tooth's gap, contact events and their
 * role for the movement (guiding or interfering), the first contact of a closing approach. */
#define _XOPEN_SOURCE 700
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "collide/pose.h"
#include "core/mat3.h"
#include "jawsim/articulate.h"

#define DEG (M_PI / 180.0)
#define MAX_POINTS 16384
/* Poses measured per batch (jaw_articulate_batch). */
#define ARTIC_BATCH 4096

typedef struct region_info {
  int pair;                /* the region's contact pair */
  int side;                /* 0 left, 1 right */
  int anterior;            /* incisor or canine */
  double seed_mm[3];       /* its landmark, model frame at rest */
  char fdi[3];             /* the lower tooth's FDI number, or "" */
  jaw_collide_mesh *exact; /* its triangles (exact_regions), or NULL */
} region_info;

/* A measured batch: per pose its pairs, regions and exact region distances. */
typedef struct artic_batch {
  int n;
  jaw_pose *pose;
  jaw_query_pair *pair;               /* batch_cap * num_pairs */
  jaw_query_region *region;           /* batch_cap * num_regions */
  jaw_collide_distance_result *exact; /* batch_cap * num_regions (exact_regions) */
} artic_batch;

/* A stretch of a batch, poses [lo, lo + len), that two threads measure from either end, each
 * pose claimed by counting `taken` up, until they meet: they share its work whatever its poses
 * cost, and each goes from pose to neighbouring pose. */
typedef struct artic_segment {
  atomic_int taken;
  int lo, len;
} artic_segment;

/* One thread of a measurement: its query and its end of a segment. */
typedef struct artic_worker {
  jaw_articulate *a;
  artic_batch *b;
  int w; /* its query: a->wq[w] */
  artic_segment *seg;
  int backward; /* 1: from the segment's last pose down */
  jaw_status st;
  int failed_at; /* batch index of the pose that failed */
  jaw_error err;
} artic_worker;

struct jaw_articulate {
  const jaw_model *m;
  jaw_articulate_def def;
  jaw_kin_def kin;
  int num_threads;
  jaw_query *wq[JAW_ARTIC_MAX_THREADS]; /* one per thread; the others are clones of wq[0] */
  /* two batches: the one taken from (cur) and the one being measured */
  int batch_cap, num_pairs;
  artic_batch batch[2];
  int cur;
  /* the measurement under way (jaw_articulate_measure_start .. _wait) */
  int running, nt;
  artic_segment seg[JAW_ARTIC_MAX_THREADS];
  artic_worker wk[JAW_ARTIC_MAX_THREADS];
  pthread_t th[JAW_ARTIC_MAX_THREADS];
  int started[JAW_ARTIC_MAX_THREADS];
  jaw_query_pair pair_now[JAW_MAX_CONTACTS]; /* at the last taken pose */
  int num_regions;
  region_info info[JAW_MAX_REGIONS];
  jaw_collide_mesh *fixed[JAW_MAX_CONTACTS]; /* exact_regions: each pair's fixed mesh */
  jaw_artic_region region[JAW_MAX_REGIONS];
  jaw_query_point *points;
  int num_points;
  jaw_artic_phase phase;
  /* events */
  jaw_artic_event *events;
  int num_events, dropped_events;
  int open[JAW_MAX_REGIONS];                /* event index of an open contact, or -1 */
  double best_moving[JAW_ARTIC_MAX_EVENTS]; /* an event's smallest gap away from rest */
  int seen_apart;                           /* a pose with every region apart has been seen */
  double first_contact_s;
  int first_contact_region;
};

jaw_articulate_def jaw_articulate_def_default(void) {
  jaw_articulate_def d;
  d.contact_mm = 0.1;
  d.band_mm = 0.2;
  d.exact_regions = 0;
  d.points = 0;
  d.threads = 0;
  return d;
}

static const char *const k_phase[] = {"rest",          "protrusive", "lateral_left",
                                      "lateral_right", "retrusive",  "open"};
const char *jaw_artic_phase_name(jaw_artic_phase p) {
  return (unsigned)p < 6 ? k_phase[p] : "unknown";
}
static const char *const k_role[] = {"intercuspal", "guiding", "interfering", "contact"};
const char *jaw_artic_role_name(jaw_artic_role r) {
  return (unsigned)r < 4 ? k_role[r] : "unknown";
}

/* The FDI number of a lower tooth region: its name when that is one ("31".."48"). */
static void fdi_of(const char *name, char out[3]) {
  out[0] = 0;
  if (strlen(name) == 2 && (name[0] == '3' || name[0] == '4') && name[1] >= '1' && name[1] <= '8') {
    out[0] = name[0];
    out[1] = name[1];
    out[2] = 0;
  }
}

static int is_anterior(const char *fdi, const char *landmark) {
  if (fdi[0]) return fdi[1] <= '3';
  return strstr(landmark, "incisor") || strstr(landmark, "canine");
}

/* Triangles of the pair's moving mesh nearest to region r's seed among the pair's regions
 * (centroids at rest, within the model's region distance), as a collide mesh. */
static jaw_status region_mesh(jaw_articulate *a, int r, jaw_error *err) {
  const jaw_model *m = a->m;
  const jaw_contact_def *cd = &m->def.contacts[a->info[r].pair];
  int mi = jaw_model_find_mesh(m, cd->moving_mesh);
  if (mi < 0)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, m->def.source_file, -1, -1, "contact", r,
                         "articulate: region '%s': its pair has no moving mesh",
                         m->def.regions[r].name);
  const jaw_mesh *me = m->meshes[mi].mesh;
  int *tri = malloc(sizeof(int) * 3 * (size_t)me->num_triangles);
  if (!tri)
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                         "articulate: out of memory");
  int nt = 0;
  double lim = m->def.region_max_distance_mm;
  for (int t = 0; t < me->num_triangles; ++t) {
    const int *v = &me->triangles[3 * t];
    double c[3];
    for (int i = 0; i < 3; ++i)
      c[i] =
          (me->vertices[3 * v[0] + i] + me->vertices[3 * v[1] + i] + me->vertices[3 * v[2] + i]) /
          3.0;
    int best = -1;
    double bd = INFINITY;
    for (int s = 0; s < a->num_regions; ++s) {
      if (a->info[s].pair != a->info[r].pair) continue;
      double d2 = 0;
      for (int i = 0; i < 3; ++i)
        d2 += (c[i] - a->info[s].seed_mm[i]) * (c[i] - a->info[s].seed_mm[i]);
      if (d2 < bd) bd = d2, best = s;
    }
    if (best == r && sqrt(bd) <= lim) memcpy(&tri[3 * nt++], v, sizeof(int) * 3);
  }
  jaw_status st = JAW_STATUS_OK;
  if (nt == 0)
    st = jaw_error_set(err, JAW_STATUS_ERR_INVALID, m->def.source_file, -1, -1, "contact.regions",
                       r, "articulate: region '%s' has no triangles of mesh '%s' within %g mm",
                       m->def.regions[r].name, cd->moving_mesh, lim);
  jaw_mesh *sub = NULL;
  if (st == JAW_STATUS_OK) st = jaw_mesh_create(me->num_vertices, me->vertices, nt, tri, &sub, err);
  free(tri);
  if (st == JAW_STATUS_OK) st = jaw_collide_mesh_create(sub, &a->info[r].exact, err);
  jaw_mesh_destroy(sub);
  return st;
}

jaw_status jaw_articulate_create(const jaw_model *m, const jaw_articulate_def *def,
                                 jaw_articulate **out, jaw_error *err) {
  if (!m || !out)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "articulate: no model or output");
  *out = NULL;
  jaw_articulate_def d = def ? *def : jaw_articulate_def_default();
  if (!(d.band_mm >= 0))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, "band_mm", -1,
                         "articulate: band %g mm must be >= 0", d.band_mm);
  if (d.threads < 0 || d.threads > JAW_ARTIC_MAX_THREADS)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, "threads", -1,
                         "articulate: threads %d must be within 0..%d", d.threads,
                         JAW_ARTIC_MAX_THREADS);
  if (!(d.contact_mm >= 0 && d.contact_mm <= d.band_mm))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, "contact_mm", -1,
                         "articulate: contact threshold %g mm must be within 0..band (%g mm)",
                         d.contact_mm, d.band_mm);
  jaw_articulate *a = calloc(1, sizeof(*a));
  if (!a)
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                         "articulate: out of memory");
  a->m = m;
  a->def = d;
  a->first_contact_s = NAN;
  a->first_contact_region = -1;
  jaw_status st = jaw_kin_def_from_model(m, &a->kin, err);
  jaw_query_def qd = jaw_query_def_default();
  qd.band_mm = d.band_mm;
  qd.coherent = 1;
  qd.exact_gap = d.exact_regions;
  qd.points = d.points != 0;
  /* threads: one per processor by default; contact points are taken pose by pose */
  long cpus = sysconf(_SC_NPROCESSORS_ONLN);
  a->num_threads = d.threads > 0 ? d.threads : (cpus > 0 ? (int)cpus : 1);
  if (a->num_threads > JAW_ARTIC_MAX_THREADS) a->num_threads = JAW_ARTIC_MAX_THREADS;
  if (d.points) a->num_threads = 1;
  a->batch_cap = d.points ? 1 : ARTIC_BATCH;
  a->num_pairs = m->def.num_contacts;
  a->num_regions = m->def.num_regions;
  if (st == JAW_STATUS_OK) st = jaw_query_create(m, &qd, &a->wq[0], err);
  for (int w = 1; w < a->num_threads && st == JAW_STATUS_OK; ++w)
    st = jaw_query_clone(a->wq[0], &a->wq[w], err);
  if (st == JAW_STATUS_OK) {
    size_t nb = (size_t)a->batch_cap, nr = (size_t)(a->num_regions > 0 ? a->num_regions : 1);
    size_t np = (size_t)(a->num_pairs > 0 ? a->num_pairs : 1);
    a->points = malloc(sizeof(jaw_query_point) * MAX_POINTS);
    a->events = malloc(sizeof(jaw_artic_event) * JAW_ARTIC_MAX_EVENTS);
    int ok = a->points && a->events;
    for (int b = 0; b < 2; ++b) {
      artic_batch *bt = &a->batch[b];
      bt->pose = malloc(sizeof(jaw_pose) * nb);
      bt->pair = malloc(sizeof(jaw_query_pair) * nb * np);
      bt->region = malloc(sizeof(jaw_query_region) * nb * nr);
      bt->exact = d.exact_regions ? malloc(sizeof(jaw_collide_distance_result) * nb * nr) : NULL;
      ok = ok && bt->pose && bt->pair && bt->region && (bt->exact || !d.exact_regions);
    }
    if (!ok)
      st = jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                         "articulate: out of memory");
  }
  for (int r = 0; r < a->num_regions && st == JAW_STATUS_OK; ++r) {
    const jaw_region_def *rd = &m->def.regions[r];
    region_info *ri = &a->info[r];
    ri->pair = -1;
    for (int p = 0; p < m->def.num_contacts; ++p)
      if (!strcmp(m->def.contacts[p].name, rd->pair)) ri->pair = p;
    int l = jaw_model_find_landmark(m, rd->landmark);
    if (ri->pair < 0 || l < 0) {
      st = jaw_error_set(err, JAW_STATUS_ERR_INVALID, m->def.source_file, -1, -1, "contact.regions",
                         r, "articulate: region '%s' names no pair or landmark", rd->name);
      break;
    }
    memcpy(ri->seed_mm, m->def.landmarks[l].point_mm, sizeof(ri->seed_mm));
    fdi_of(rd->name, ri->fdi);
    ri->side = ri->fdi[0] ? (ri->fdi[0] == '4') : (ri->seed_mm[1] < 0);
    ri->anterior = is_anterior(ri->fdi, rd->landmark);
    a->open[r] = -1;
  }
  if (st == JAW_STATUS_OK && d.exact_regions) {
    for (int r = 0; r < a->num_regions && st == JAW_STATUS_OK; ++r)
      st = region_mesh(a, r, err);
    for (int p = 0; p < m->def.num_contacts && st == JAW_STATUS_OK; ++p) {
      int fi = jaw_model_find_mesh(m, m->def.contacts[p].fixed_mesh);
      int used = 0;
      for (int r = 0; r < a->num_regions; ++r)
        used |= a->info[r].pair == p;
      if (used && fi >= 0) st = jaw_collide_mesh_create(m->meshes[fi].mesh, &a->fixed[p], err);
    }
  }
  if (st != JAW_STATUS_OK) {
    jaw_articulate_destroy(a);
    return st;
  }
  *out = a;
  return JAW_STATUS_OK;
}

void jaw_articulate_destroy(jaw_articulate *a) {
  if (!a) return;
  jaw_articulate_measure_wait(a, NULL);                /* threads still measuring */
  for (int w = JAW_ARTIC_MAX_THREADS - 1; w >= 0; --w) /* the clones before their source */
    jaw_query_destroy(a->wq[w]);
  for (int b = 0; b < 2; ++b) {
    free(a->batch[b].pose);
    free(a->batch[b].pair);
    free(a->batch[b].region);
    free(a->batch[b].exact);
  }
  for (int r = 0; r < JAW_MAX_REGIONS; ++r)
    jaw_collide_mesh_destroy(a->info[r].exact);
  for (int p = 0; p < JAW_MAX_CONTACTS; ++p)
    jaw_collide_mesh_destroy(a->fixed[p]);
  free(a->points);
  free(a->events);
  free(a);
}

const jaw_kin_def *jaw_articulate_get_kin(const jaw_articulate *a) { return a ? &a->kin : NULL; }
const jaw_query *jaw_articulate_get_query(const jaw_articulate *a) { return a ? a->wq[0] : NULL; }
jaw_artic_phase jaw_articulate_get_phase(const jaw_articulate *a) {
  return a ? a->phase : JAW_ARTIC_PHASE_REST;
}

static jaw_artic_phase phase_of(const jaw_articulate *a, const jaw_pose *p) {
  jaw_v3 d = jaw_v3_sub(jaw_pose_apply(p, a->kin.incisal_mm), jaw_v3_load(a->kin.incisal_mm));
  if (jaw_v3_norm(d) < 0.5) return JAW_ARTIC_PHASE_REST;
  double c = 0.5 * (p->R[0] + p->R[4] + p->R[8] - 1);
  double rot = acos(fmax(-1.0, fmin(1.0, c))) / DEG;
  if (rot > 5 && -d.z > fmax(fabs(d.x), fabs(d.y))) return JAW_ARTIC_PHASE_OPEN;
  if (fabs(d.y) >= fabs(d.x))
    return d.y > 0 ? JAW_ARTIC_PHASE_LATERAL_LEFT : JAW_ARTIC_PHASE_LATERAL_RIGHT;
  return d.x > 0 ? JAW_ARTIC_PHASE_PROTRUSIVE : JAW_ARTIC_PHASE_RETRUSIVE;
}

/* The upper tooth opposite a point of the fixed mesh: the FDI number mirrored from the nearest
 * lower tooth's seed (quadrant 3 -> 2, 4 -> 1). */
static void antagonist(const jaw_articulate *a, int pair, const double p[3], char out[8]) {
  int best = -1;
  double bd = INFINITY;
  for (int r = 0; r < a->num_regions; ++r) {
    if (a->info[r].pair != pair || !a->info[r].fdi[0]) continue;
    double d2 = 0;
    for (int i = 0; i < 3; ++i)
      d2 += (p[i] - a->info[r].seed_mm[i]) * (p[i] - a->info[r].seed_mm[i]);
    if (d2 < bd) bd = d2, best = r;
  }
  out[0] = 0;
  if (best >= 0) {
    out[0] = a->info[best].fdi[0] == '3' ? '2' : '1';
    out[1] = a->info[best].fdi[1];
    out[2] = 0;
  }
}

static void close_event(jaw_articulate *a, int r) {
  int e = a->open[r];
  a->open[r] = -1;
  if (e < 0) return;
  jaw_artic_event *ev = &a->events[e];
  const region_info *ri = &a->info[r];
  ev->working = -1;
  switch (ev->phase) {
  case JAW_ARTIC_PHASE_REST: ev->role = JAW_ARTIC_ROLE_INTERCUSPAL; break;
  case JAW_ARTIC_PHASE_LATERAL_LEFT:
  case JAW_ARTIC_PHASE_LATERAL_RIGHT:
    /* an incisor or canine crossing the midline guides too; a balancing-side premolar or
     * molar interferes */
    ev->working = (ev->phase == JAW_ARTIC_PHASE_LATERAL_LEFT) == (ri->side == 0);
    ev->role = ev->working || ri->anterior ? JAW_ARTIC_ROLE_GUIDING : JAW_ARTIC_ROLE_INTERFERING;
    break;
  case JAW_ARTIC_PHASE_PROTRUSIVE:
    ev->role = ri->anterior ? JAW_ARTIC_ROLE_GUIDING : JAW_ARTIC_ROLE_INTERFERING;
    break;
  default: ev->role = JAW_ARTIC_ROLE_CONTACT;
  }
}

/* Measure one worker's share of a batch: the query at each pose, and the exact distance of
 * each region (exact_regions). */
static void *measure_share(void *arg) {
  artic_worker *wk = arg;
  jaw_articulate *a = wk->a;
  artic_batch *b = wk->b;
  jaw_query *q = a->wq[wk->w];
  const int np = a->num_pairs, nr = a->num_regions;
  jaw_error_clear(&wk->err);
  wk->st = JAW_STATUS_OK;
  artic_segment *sg = wk->seg;
  for (int mine = 0;; ++mine) {
    if (atomic_fetch_add(&sg->taken, 1) >= sg->len) break;
    int k = wk->backward ? sg->lo + sg->len - 1 - mine : sg->lo + mine;
    const jaw_pose *pose = &b->pose[k];
    jaw_status st = jaw_query_pose(q, pose, &wk->err);
    for (int r = 0; r < nr && st == JAW_STATUS_OK; ++r) {
      if (!a->info[r].exact) continue;
      jaw_pose id = jaw_pose_identity();
      st = jaw_collide_distance(a->info[r].exact, pose, a->fixed[a->info[r].pair], &id,
                                &b->exact[(size_t)k * nr + r], &wk->err);
    }
    if (st != JAW_STATUS_OK) {
      wk->st = st;
      wk->failed_at = k;
      return NULL;
    }
    jaw_query_get_pairs(q, &b->pair[(size_t)k * np], np);
    jaw_query_get_regions(q, &b->region[(size_t)k * nr], nr);
  }
  return NULL;
}

int jaw_articulate_batch(const jaw_articulate *a) { return a ? a->batch_cap : 0; }

jaw_status jaw_articulate_measure_start(jaw_articulate *a, const jaw_pose *poses, int count,
                                        jaw_error *err) {
  if (!a || !poses || count < 1 || count > a->batch_cap || a->running)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "articulate: measure 1..%d poses, one batch at a time",
                         a ? a->batch_cap : 0);
  artic_batch *b = &a->batch[1 - a->cur];
  memcpy(b->pose, poses, sizeof(jaw_pose) * (size_t)count);
  b->n = count;
  a->nt = a->num_threads < count ? a->num_threads : count;
  /* threads 2s and 2s + 1 share segment s; a thread that fails stops, and the one at the
   * other end goes on, so the earliest failing pose is always met */
  int nseg = (a->nt + 1) / 2;
  for (int sgi = 0; sgi < nseg; ++sgi) {
    int lo = (int)((long)count * sgi / nseg), hi = (int)((long)count * (sgi + 1) / nseg);
    atomic_init(&a->seg[sgi].taken, 0);
    a->seg[sgi].lo = lo;
    a->seg[sgi].len = hi - lo;
  }
  for (int w = 0; w < a->nt; ++w)
    a->wk[w] = (artic_worker){a, b, w, &a->seg[w / 2], w % 2, JAW_STATUS_OK, -1, {0}};
  a->running = 1;
  /* one thread measures here; a thread that cannot start is measured at the wait */
  if (a->nt == 1) {
    a->started[0] = 0;
    measure_share(&a->wk[0]);
    return JAW_STATUS_OK;
  }
  for (int w = 0; w < a->nt; ++w)
    a->started[w] = pthread_create(&a->th[w], NULL, measure_share, &a->wk[w]) == 0;
  return JAW_STATUS_OK;
}

jaw_status jaw_articulate_measure_wait(jaw_articulate *a, jaw_error *err) {
  if (!a || !a->running) return JAW_STATUS_OK;
  for (int w = 0; w < a->nt; ++w) {
    if (a->started[w])
      pthread_join(a->th[w], NULL);
    else if (a->nt > 1)
      measure_share(&a->wk[w]);
  }
  a->running = 0;
  artic_batch *b = &a->batch[1 - a->cur];
  /* the earliest failing pose, whichever thread met it */
  int bad = -1;
  for (int w = 0; w < a->nt; ++w)
    if (a->wk[w].st != JAW_STATUS_OK && (bad < 0 || a->wk[w].failed_at < a->wk[bad].failed_at))
      bad = w;
  if (bad >= 0) {
    b->n = 0;
    if (err) {
      *err = a->wk[bad].err;
      err->index = a->wk[bad].failed_at;
    }
    return a->wk[bad].st;
  }
  if (a->def.points) {
    int np = jaw_query_get_points(a->wq[0], a->points, MAX_POINTS);
    a->num_points = np > MAX_POINTS ? MAX_POINTS : np;
  }
  a->cur = 1 - a->cur;
  return JAW_STATUS_OK;
}

jaw_status jaw_articulate_measure(jaw_articulate *a, const jaw_pose *poses, int count,
                                  jaw_error *err) {
  jaw_status st = jaw_articulate_measure_start(a, poses, count, err);
  return st == JAW_STATUS_OK ? jaw_articulate_measure_wait(a, err) : st;
}

jaw_status jaw_articulate_take(jaw_articulate *a, int k, double t_s, jaw_error *err) {
  const artic_batch *b = a ? &a->batch[a->cur] : NULL;
  if (!a || k < 0 || k >= b->n)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "articulate: pose %d of the batch was not measured", k);
  const jaw_pose *pose = &b->pose[k];
  a->phase = phase_of(a, pose);
  const jaw_query_region *qr = &b->region[(size_t)k * a->num_regions];
  memcpy(a->pair_now, &b->pair[(size_t)k * a->num_pairs],
         sizeof(jaw_query_pair) * (size_t)a->num_pairs);
  int any = 0, deepest = -1;
  for (int r = 0; r < a->num_regions; ++r) {
    jaw_artic_region *g = &a->region[r];
    g->gap_mm = qr[r].min_gap_mm;
    g->penetration_mm = qr[r].max_penetration_mm;
    if (a->info[r].exact) {
      const jaw_collide_distance_result *d = &b->exact[(size_t)k * a->num_regions + r];
      if (!d->intersecting)
        g->gap_mm = d->distance_mm;
      else if (!(g->gap_mm < 0))
        g->gap_mm = 0;
    }
    g->in_contact = g->gap_mm <= a->def.contact_mm;
    g->antagonist[0] = 0;
    if (g->in_contact) {
      /* the region's deepest sample and its projection on the antagonist */
      if (!isnan(qr[r].point_mm[0])) {
        memcpy(g->point_mm, qr[r].point_mm, sizeof(g->point_mm));
        antagonist(a, a->info[r].pair, qr[r].point_fixed_mm, g->antagonist);
      }
      any = 1;
      if (deepest < 0 || g->gap_mm < a->region[deepest].gap_mm) deepest = r;
    }
  }
  /* events */
  for (int r = 0; r < a->num_regions; ++r) {
    const jaw_artic_region *g = &a->region[r];
    if (!g->in_contact) {
      close_event(a, r);
      continue;
    }
    int e = a->open[r];
    if (e < 0) {
      if (a->num_events >= JAW_ARTIC_MAX_EVENTS) {
        a->dropped_events++;
        continue;
      }
      e = a->open[r] = a->num_events++;
      jaw_artic_event *ev = &a->events[e];
      memset(ev, 0, sizeof(*ev));
      ev->region = r;
      ev->t_start_s = t_s;
      ev->min_gap_mm = INFINITY;
      ev->side = a->info[r].side;
      ev->phase = JAW_ARTIC_PHASE_REST;
      a->best_moving[e] = INFINITY;
    }
    jaw_artic_event *ev = &a->events[e];
    ev->t_end_s = t_s;
    if (g->gap_mm < ev->min_gap_mm) {
      ev->min_gap_mm = g->gap_mm;
      ev->t_deepest_s = t_s;
      memcpy(ev->point_mm, g->point_mm, sizeof(ev->point_mm));
      memcpy(ev->antagonist, g->antagonist, sizeof(ev->antagonist));
    }
    if (a->phase != JAW_ARTIC_PHASE_REST && g->gap_mm <= a->best_moving[e]) {
      a->best_moving[e] = g->gap_mm;
      ev->phase = a->phase;
    }
  }
  if (!any)
    a->seen_apart = 1;
  else if (a->seen_apart && isnan(a->first_contact_s)) {
    a->first_contact_s = t_s;
    a->first_contact_region = deepest;
  }
  return JAW_STATUS_OK;
}

jaw_status jaw_articulate_pose(jaw_articulate *a, double t_s, const jaw_pose *pose,
                               jaw_error *err) {
  if (!a || !pose)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "articulate: no articulation or pose");
  jaw_status st = jaw_articulate_measure(a, pose, 1, err);
  return st == JAW_STATUS_OK ? jaw_articulate_take(a, 0, t_s, err) : st;
}

int jaw_articulate_get_pairs(const jaw_articulate *a, jaw_query_pair *out, int cap) {
  if (!a) return 0;
  for (int p = 0; p < a->num_pairs && p < cap; ++p)
    out[p] = a->pair_now[p];
  return a->num_pairs;
}

void jaw_articulate_finish(jaw_articulate *a) {
  if (!a) return;
  for (int r = 0; r < a->num_regions; ++r)
    close_event(a, r);
}

const jaw_query_point *jaw_articulate_get_points(const jaw_articulate *a, int *count) {
  if (count) *count = a ? a->num_points : 0;
  return a ? a->points : NULL;
}

int jaw_articulate_get_regions(const jaw_articulate *a, jaw_artic_region *out, int cap) {
  if (!a) return 0;
  for (int r = 0; r < a->num_regions && r < cap; ++r)
    out[r] = a->region[r];
  return a->num_regions;
}

int jaw_articulate_get_events(const jaw_articulate *a, jaw_artic_event *out, int cap) {
  if (!a) return 0;
  for (int e = 0; e < a->num_events && e < cap; ++e)
    out[e] = a->events[e];
  return a->num_events;
}

double jaw_articulate_get_first_contact(const jaw_articulate *a, int *region) {
  if (region) *region = a ? a->first_contact_region : -1;
  return a ? a->first_contact_s : NAN;
}
