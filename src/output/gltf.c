/* A run or a motion as a glTF 2.0 binary file (jawsim/gltf.h). The JSON chunk is built with
 * cJSON; the BIN chunk is one growing byte array of little-endian float32 and uint32 data,
 * every buffer view starting on a 4-byte boundary. */
#include "jawsim/gltf.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/mat3.h"
#include "core/vec.h"
#include "jawsim/proximity.h"
#include "output/display_mesh.h"
#include "output/fs.h"
#include "output/run_track.h"

/* glTF constants */
enum {
  GL_FLOAT = 5126,
  GL_UNSIGNED_INT = 5125,
  GL_ARRAY_BUFFER = 34962,
  GL_ELEMENT_ARRAY_BUFFER = 34963,
  GL_LINES = 1,
  GL_TRIANGLES = 4
};
#define GLB_MAGIC 0x46546C67u /* "glTF" */
#define GLB_JSON 0x4E4F534Au  /* "JSON" */
#define GLB_BIN 0x004E4942u   /* "BIN\0" */
#define MAX_FPS 100000.0
#define MAX_KEYFRAMES 10000000L

jaw_gltf_def jaw_gltf_def_default(void) {
  jaw_gltf_def d;
  memset(&d, 0, sizeof(d));
  d.max_triangles = 60000;
  d.fps = 0;
  d.num_maps = -1;
  d.band_mm = 1.0;
  d.max_fibre_lines = 32;
  d.paths = 1;
  return d;
}

/* ---- the binary chunk ---- */

typedef struct bin {
  unsigned char *p;
  size_t n, cap;
  int nomem;
} bin;

static unsigned char *bin_grow(bin *b, size_t add) {
  if (b->nomem) return NULL;
  if (b->n + add > b->cap) {
    size_t cap = b->cap ? b->cap : 1 << 16;
    while (cap < b->n + add)
      cap *= 2;
    unsigned char *p = realloc(b->p, cap);
    if (!p) {
      b->nomem = 1;
      return NULL;
    }
    b->p = p;
    b->cap = cap;
  }
  unsigned char *at = b->p + b->n;
  b->n += add;
  return at;
}

static void put_u32le(unsigned char *at, uint32_t v) {
  at[0] = (unsigned char)(v & 0xff);
  at[1] = (unsigned char)((v >> 8) & 0xff);
  at[2] = (unsigned char)((v >> 16) & 0xff);
  at[3] = (unsigned char)((v >> 24) & 0xff);
}

static uint32_t f32_bits(float f) {
  uint32_t u;
  memcpy(&u, &f, sizeof(u));
  return u;
}

/* ---- the JSON document ---- */

enum { MAT_BONE, MAT_TEETH, MAT_FOSSA, MAT_MUSCLE, MAT_LIGAMENT, MAT_MAP, MAT_COUNT };

typedef struct gl {
  cJSON *root, *nodes, *meshes, *materials, *accessors, *views, *scenes;
  cJSON *samplers, *channels; /* of the animation */
  bin b;
  int nomem;
  int num_nodes, num_meshes, num_accessors, num_views, num_samplers, num_channels;
  int num_materials;
  int material[MAT_COUNT]; /* index, -1 until used */
  int unlit;               /* KHR_materials_unlit used */
} gl;

static cJSON *chk(gl *g, cJSON *x) {
  if (!x) g->nomem = 1;
  return x;
}

static void add_num(gl *g, cJSON *o, const char *key, double v) {
  if (!cJSON_AddNumberToObject(o, key, v)) g->nomem = 1;
}

static void add_str(gl *g, cJSON *o, const char *key, const char *v) {
  if (!cJSON_AddStringToObject(o, key, v)) g->nomem = 1;
}

static cJSON *add_obj(gl *g, cJSON *parent_array) {
  cJSON *o = chk(g, cJSON_CreateObject());
  if (o && !cJSON_AddItemToArray(parent_array, o)) {
    cJSON_Delete(o);
    g->nomem = 1;
    return NULL;
  }
  return o;
}

static void add_array_f(gl *g, cJSON *o, const char *key, const double *v, int n) {
  cJSON *a = chk(g, cJSON_AddArrayToObject(o, key));
  for (int i = 0; a && i < n; ++i) {
    cJSON *x = chk(g, cJSON_CreateNumber(v[i]));
    if (x && !cJSON_AddItemToArray(a, x)) {
      cJSON_Delete(x);
      g->nomem = 1;
    }
  }
}

static void array_add_int(gl *g, cJSON *a, int v) {
  cJSON *x = chk(g, cJSON_CreateNumber(v));
  if (x && !cJSON_AddItemToArray(a, x)) {
    cJSON_Delete(x);
    g->nomem = 1;
  }
}

/* A buffer view of the next `bytes` of the binary chunk (4-aligned); returns its index and
 * where to write (NULL when out of memory). */
static int add_view(gl *g, size_t bytes, int target, unsigned char **at) {
  *at = NULL;
  size_t pad = (4 - g->b.n % 4) % 4;
  unsigned char *z = bin_grow(&g->b, pad);
  if (z) memset(z, 0, pad);
  size_t offset = g->b.n;
  *at = bin_grow(&g->b, bytes);
  if (!*at) return -1;
  cJSON *v = add_obj(g, g->views);
  add_num(g, v, "buffer", 0);
  add_num(g, v, "byteOffset", (double)offset);
  add_num(g, v, "byteLength", (double)bytes);
  if (target) add_num(g, v, "target", target);
  return g->num_views++;
}

static const char *type_name(int ncomp) {
  return ncomp == 1 ? "SCALAR" : ncomp == 2 ? "VEC2" : ncomp == 3 ? "VEC3" : "VEC4";
}

/* An accessor of `count` float32 elements of `ncomp` components (own buffer view); with
 * minmax its min and max. */
static int acc_f32(gl *g, const float *data, size_t count, int ncomp, int target, int minmax) {
  unsigned char *at;
  int view = add_view(g, count * (size_t)ncomp * 4, target, &at);
  if (view < 0) return -1;
  double lo[4] = {INFINITY, INFINITY, INFINITY, INFINITY};
  double hi[4] = {-INFINITY, -INFINITY, -INFINITY, -INFINITY};
  for (size_t i = 0; i < count * (size_t)ncomp; ++i) {
    put_u32le(at + 4 * i, f32_bits(data[i]));
    int c = (int)(i % (size_t)ncomp);
    if (data[i] < lo[c]) lo[c] = data[i];
    if (data[i] > hi[c]) hi[c] = data[i];
  }
  cJSON *a = add_obj(g, g->accessors);
  add_num(g, a, "bufferView", view);
  add_num(g, a, "componentType", GL_FLOAT);
  add_num(g, a, "count", (double)count);
  add_str(g, a, "type", type_name(ncomp));
  if (minmax && count > 0) {
    add_array_f(g, a, "min", lo, ncomp);
    add_array_f(g, a, "max", hi, ncomp);
  }
  return g->num_accessors++;
}

/* An accessor of uint32 triangle or line indices (own buffer view). */
static int acc_u32(gl *g, const unsigned *data, size_t count) {
  unsigned char *at;
  int view = add_view(g, count * 4, GL_ELEMENT_ARRAY_BUFFER, &at);
  if (view < 0) return -1;
  for (size_t i = 0; i < count; ++i)
    put_u32le(at + 4 * i, data[i]);
  cJSON *a = add_obj(g, g->accessors);
  add_num(g, a, "bufferView", view);
  add_num(g, a, "componentType", GL_UNSIGNED_INT);
  add_num(g, a, "count", (double)count);
  add_str(g, a, "type", "SCALAR");
  return g->num_accessors++;
}

/* The NORMAL accessor of a display mesh. glTF wants unit normals: a vertex of degenerate
 * triangles alone (simplification leaves a few) has none and gets +z, which cannot show
 * since its triangles have no area. */
static int acc_normals(gl *g, const jaw_display_mesh *d) {
  size_t n = (size_t)d->num_vertices;
  float *fixed = NULL;
  for (size_t v = 0; v < n; ++v) {
    const float *x = d->normals + 3 * v;
    if (x[0] != 0 || x[1] != 0 || x[2] != 0) continue;
    if (!fixed) {
      if (!(fixed = malloc(n * 3 * sizeof(float)))) {
        g->nomem = 1;
        return -1;
      }
      memcpy(fixed, d->normals, n * 3 * sizeof(float));
    }
    fixed[3 * v] = 0, fixed[3 * v + 1] = 0, fixed[3 * v + 2] = 1;
  }
  int a = acc_f32(g, fixed ? fixed : d->normals, n, 3, GL_ARRAY_BUFFER, 0);
  free(fixed);
  return a;
}

static int material(gl *g, int kind) {
  if (g->material[kind] >= 0) return g->material[kind];
  static const char *const names[MAT_COUNT] = {"bone",   "teeth",    "fossa",
                                               "muscle", "ligament", "contact map"};
  /* linear base colours */
  static const double color[MAT_COUNT][4] = {{0.80, 0.74, 0.60, 1.0},  {0.93, 0.92, 0.86, 1.0},
                                             {0.55, 0.68, 0.90, 0.45}, {0.75, 0.06, 0.05, 1.0},
                                             {0.95, 0.72, 0.08, 1.0},  {1.0, 1.0, 1.0, 1.0}};
  static const double roughness[MAT_COUNT] = {0.7, 0.35, 0.6, 0.8, 0.8, 0.8};
  cJSON *m = add_obj(g, g->materials);
  add_str(g, m, "name", names[kind]);
  cJSON *pbr = chk(g, cJSON_AddObjectToObject(m, "pbrMetallicRoughness"));
  add_array_f(g, pbr, "baseColorFactor", color[kind], 4);
  add_num(g, pbr, "metallicFactor", 0.0);
  add_num(g, pbr, "roughnessFactor", roughness[kind]);
  if (kind == MAT_FOSSA) {
    add_str(g, m, "alphaMode", "BLEND");
    if (!cJSON_AddTrueToObject(m, "doubleSided")) g->nomem = 1;
  }
  if (kind == MAT_MUSCLE || kind == MAT_LIGAMENT || kind == MAT_MAP) {
    /* lines and the maps' colours as they are, without lighting */
    cJSON *ext = chk(g, cJSON_AddObjectToObject(m, "extensions"));
    chk(g, cJSON_AddObjectToObject(ext, "KHR_materials_unlit"));
    g->unlit = 1;
  }
  return g->material[kind] = g->num_materials++;
}

static cJSON *add_node(gl *g, const char *name, int *index) {
  cJSON *n = add_obj(g, g->nodes);
  add_str(g, n, "name", name);
  *index = g->num_nodes++;
  return n;
}

static void node_add_child(gl *g, cJSON *node, int child) {
  cJSON *c = cJSON_GetObjectItemCaseSensitive(node, "children");
  if (!c) c = chk(g, cJSON_AddArrayToObject(node, "children"));
  array_add_int(g, c, child);
}

/* The node's translation (mm), rotation (x, y, z, w) and scale; NULL: not set. */
static void node_trs(gl *g, cJSON *node, const float *t, const float *r, const float *s) {
  double v[4];
  if (t) {
    for (int i = 0; i < 3; ++i)
      v[i] = t[i];
    add_array_f(g, node, "translation", v, 3);
  }
  if (r) {
    for (int i = 0; i < 4; ++i)
      v[i] = r[i];
    add_array_f(g, node, "rotation", v, 4);
  }
  if (s) {
    for (int i = 0; i < 3; ++i)
      v[i] = s[i];
    add_array_f(g, node, "scale", v, 3);
  }
}

/* A mesh of one primitive; nrm, col, idx < 0: absent. */
static int add_mesh(gl *g, const char *name, int pos, int nrm, int col, int idx, int mode,
                    int mat) {
  cJSON *m = add_obj(g, g->meshes);
  add_str(g, m, "name", name);
  cJSON *prims = chk(g, cJSON_AddArrayToObject(m, "primitives"));
  cJSON *p = add_obj(g, prims);
  cJSON *a = chk(g, cJSON_AddObjectToObject(p, "attributes"));
  add_num(g, a, "POSITION", pos);
  if (nrm >= 0) add_num(g, a, "NORMAL", nrm);
  if (col >= 0) add_num(g, a, "COLOR_0", col);
  if (idx >= 0) add_num(g, p, "indices", idx);
  add_num(g, p, "mode", mode);
  add_num(g, p, "material", mat);
  return g->num_meshes++;
}

/* A LINEAR channel of the animation on `node`'s `path`. */
static void add_channel(gl *g, int node, const char *path, int input, int output) {
  cJSON *s = add_obj(g, g->samplers);
  add_num(g, s, "input", input);
  add_num(g, s, "output", output);
  add_str(g, s, "interpolation", "LINEAR");
  cJSON *c = add_obj(g, g->channels);
  add_num(g, c, "sampler", g->num_samplers++);
  cJSON *t = chk(g, cJSON_AddObjectToObject(c, "target"));
  add_num(g, t, "node", node);
  add_str(g, t, "path", path);
  g->num_channels++;
}

/* ---- the keyframes ---- */

typedef struct timeline {
  int nk, nb;   /* keyframes, dynamic bodies */
  double *t;    /* [nk], s */
  double *pose; /* [nb][nk][7]: x, y, z (mm), qw, qx, qy, qz, as jaw_run_track */
} timeline;

static double *tl_pose(const timeline *tl, int slot, int k) {
  return tl->pose + ((size_t)slot * (size_t)tl->nk + (size_t)k) * 7;
}

/* Unit quaternions (w, x, y, z) a to b by u in [0, 1] along the shorter arc. */
static void quat_slerp(const double *a, const double *b, double u, double *out) {
  double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3], s = 1;
  if (d < 0) {
    d = -d;
    s = -1;
  }
  double wa = 1 - u, wb = u;
  if (d < 0.9995) {
    double th = acos(d), sn = sin(th);
    wa = sin((1 - u) * th) / sn;
    wb = sin(u * th) / sn;
  }
  double n = 0;
  for (int i = 0; i < 4; ++i) {
    out[i] = wa * a[i] + s * wb * b[i];
    n += out[i] * out[i];
  }
  n = sqrt(n);
  for (int i = 0; i < 4; ++i)
    out[i] /= n;
}

/* Every frame of the track (fps 0) or frames every 1/fps s and the last. */
static jaw_status timeline_build(const jaw_run_track *tr, double fps, timeline *tl,
                                 jaw_error *err) {
  memset(tl, 0, sizeof(*tl));
  int nf = tr->num_frames;
  double t0 = tr->time_s[0], t1 = tr->time_s[nf - 1];
  long nk = nf;
  if (fps > 0) {
    nk = (long)floor((t1 - t0) * fps + 1e-9) + 1;
    if (t0 + (double)(nk - 1) / fps < t1 - 1e-9) ++nk;
    if (nk > MAX_KEYFRAMES)
      return jaw_error_set(err, JAW_STATUS_ERR_INVALID, tr->path, -1, -1, "fps", -1,
                           "%.9g keyframes per second over %.9g s make more than %ld keyframes",
                           fps, t1 - t0, MAX_KEYFRAMES);
  }
  tl->nk = (int)nk;
  tl->nb = tr->num_bodies;
  tl->t = malloc((size_t)nk * sizeof(double));
  tl->pose = malloc((size_t)nk * (size_t)tl->nb * 7 * sizeof(double));
  if (!tl->t || !tl->pose) {
    free(tl->t);
    free(tl->pose);
    memset(tl, 0, sizeof(*tl));
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, tr->path, -1, -1, NULL, -1, "out of memory");
  }
  if (fps <= 0) {
    memcpy(tl->t, tr->time_s, (size_t)nf * sizeof(double));
    memcpy(tl->pose, tr->pose, (size_t)nf * (size_t)tl->nb * 7 * sizeof(double));
    return JAW_STATUS_OK;
  }
  int i = 0; /* frame at or before t */
  for (long k = 0; k < nk; ++k) {
    double t = k == nk - 1 ? t1 : fmin(t0 + (double)k / fps, t1);
    tl->t[k] = t;
    while (i + 1 < nf && tr->time_s[i + 1] <= t)
      ++i;
    int j = i + 1 < nf ? i + 1 : i;
    double u = j > i ? (t - tr->time_s[i]) / (tr->time_s[j] - tr->time_s[i]) : 0;
    for (int s = 0; s < tl->nb; ++s) {
      const double *a = jaw_run_track_pose(tr, s, i), *b = jaw_run_track_pose(tr, s, j);
      double *o = tl_pose(tl, s, (int)k);
      if (u <= 0) {
        memcpy(o, a, 7 * sizeof(double));
        continue;
      }
      for (int c = 0; c < 3; ++c)
        o[c] = a[c] + u * (b[c] - a[c]);
      quat_slerp(a + 3, b + 3, u, o + 3);
    }
  }
  return JAW_STATUS_OK;
}

static void timeline_free(timeline *tl) {
  free(tl->t);
  free(tl->pose);
  memset(tl, 0, sizeof(*tl));
}

/* Point x (model frame at rest, mm) of `body` at pose p (7 numbers; NULL: at rest). */
static jaw_v3 posed(const double *p, const double x[3]) {
  jaw_v3 v = jaw_v3_load(x);
  if (!p) return v;
  jaw_quat q = {p[3], p[4], p[5], p[6]};
  return jaw_v3_add(jaw_quat_rotate(q, v), jaw_v3_make(p[0], p[1], p[2]));
}

/* The pose of `body` at keyframe k (NULL: a static body, at rest). */
static const double *body_pose(const jaw_model *m, const timeline *tl, int body, int k) {
  int slot = body >= 0 && body < m->num_bodies ? m->dynamic_slot[body] : -1;
  return slot >= 0 && slot < tl->nb ? tl_pose(tl, slot, k) : NULL;
}

/* ---- muscle and ligament paths ---- */

typedef struct line_path {
  char name[2 * JAW_NAME_LEN + 32];
  int ligament;
  int n; /* points, >= 2 */
  int body[JAW_MAX_VIA + 2];
  double pt[JAW_MAX_VIA + 2][3];
} line_path;

/* The paths to draw: every fibre (or mean line) of every muscle, then every ligament. */
static jaw_status collect_paths(const jaw_model *m, int max_fibre_lines, line_path **out,
                                int *count, jaw_error *err) {
  const jaw_model_def *d = &m->def;
  int n = d->num_ligaments;
  for (int i = 0; i < d->num_muscles; ++i) {
    int nf = m->fibre_start[i + 1] - m->fibre_start[i];
    n += nf > max_fibre_lines ? 1 : nf;
  }
  *out = calloc(n > 0 ? (size_t)n : 1, sizeof(line_path));
  *count = 0;
  if (!*out)
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, d->source_file, -1, -1, NULL, -1,
                         "out of memory");
  line_path *p = *out;
  for (int i = 0; i < d->num_muscles; ++i) {
    const jaw_muscle_def *md = &d->muscles[i];
    int f0 = m->fibre_start[i], nf = m->fibre_start[i + 1] - f0;
    if (nf <= 0) continue;
    int via_body[JAW_MAX_VIA];
    for (int v = 0; v < md->num_via; ++v)
      if ((via_body[v] = jaw_model_find_body(m, md->via[v].body)) < 0)
        return jaw_error_set(err, JAW_STATUS_ERR_INVALID, d->source_file, -1, -1, "via", i,
                             "muscle %s: via point %d on unknown body '%s'", md->name, v,
                             md->via[v].body);
    int mean = nf > max_fibre_lines;
    for (int f = 0; f < (mean ? 1 : nf); ++f, ++p) {
      const jaw_fibre *fb = &m->fibres[f0 + f];
      if (mean)
        snprintf(p->name, sizeof(p->name), "muscle:%s:mean", md->name);
      else
        snprintf(p->name, sizeof(p->name), "muscle:%s:%d", md->name, f);
      p->n = md->num_via + 2;
      p->body[0] = fb->origin_body;
      p->body[p->n - 1] = fb->insertion_body;
      if (mean) {
        for (int c = 0; c < 3; ++c) {
          double o = 0, e = 0;
          for (int k = 0; k < nf; ++k) {
            o += m->fibres[f0 + k].origin_mm[c];
            e += m->fibres[f0 + k].insertion_mm[c];
          }
          p->pt[0][c] = o / nf;
          p->pt[p->n - 1][c] = e / nf;
        }
      } else {
        memcpy(p->pt[0], fb->origin_mm, sizeof(p->pt[0]));
        memcpy(p->pt[p->n - 1], fb->insertion_mm, sizeof(p->pt[0]));
      }
      for (int v = 0; v < md->num_via; ++v) {
        p->body[1 + v] = via_body[v];
        memcpy(p->pt[1 + v], md->via[v].point_mm, sizeof(p->pt[0]));
      }
      ++*count;
    }
  }
  for (int i = 0; i < d->num_ligaments; ++i, ++p) {
    const jaw_ligament_def *ld = &d->ligaments[i];
    const jaw_ligament *lg = &m->ligaments[i];
    snprintf(p->name, sizeof(p->name), "ligament:%s", ld->name);
    p->ligament = 1;
    p->n = ld->num_via + 2;
    p->body[0] = lg->origin_body;
    memcpy(p->pt[0], ld->origin.point_mm, sizeof(p->pt[0]));
    for (int v = 0; v < ld->num_via; ++v) {
      p->body[1 + v] = lg->via_body[v];
      memcpy(p->pt[1 + v], ld->via[v].point_mm, sizeof(p->pt[0]));
    }
    p->body[p->n - 1] = lg->insertion_body;
    memcpy(p->pt[p->n - 1], ld->insertion.point_mm, sizeof(p->pt[0]));
    ++*count;
  }
  return JAW_STATUS_OK;
}

/* The rotation (x, y, z, w) taking (1, 0, 0) to the unit vector d, the shorter way. */
static void rotation_from_x(jaw_v3 d, double q[4]) {
  if (d.x < -1 + 1e-12) { /* opposite: half a turn about z */
    q[0] = 0, q[1] = 0, q[2] = 1, q[3] = 0;
    return;
  }
  double w = 1 + d.x, x = 0, y = -d.z, z = d.y;
  double n = sqrt(w * w + x * x + y * y + z * z);
  q[0] = x / n, q[1] = y / n, q[2] = z / n, q[3] = w / n;
}

/* One line node from point a of body ba to point b of body bb, animated over the keyframes
 * (scratch: 10 floats per keyframe). Returns the node's index. */
static int add_segment(gl *g, const jaw_model *m, const timeline *tl, const char *name, int mesh,
                       int ba, const double *a, int bb, const double *b, int time_acc,
                       float *scratch) {
  float *T = scratch, *R = scratch + 3 * (size_t)tl->nk, *S = scratch + 7 * (size_t)tl->nk;
  double prev[4] = {0, 0, 0, 1};
  jaw_v3 dir = jaw_v3_make(1, 0, 0);
  for (int k = 0; k < tl->nk; ++k) {
    jaw_v3 pa = posed(body_pose(m, tl, ba, k), a), pb = posed(body_pose(m, tl, bb, k), b);
    jaw_v3 d = jaw_v3_sub(pb, pa);
    double len = jaw_v3_norm(d), q[4];
    if (len > 0) dir = jaw_v3_scale(d, 1.0 / len);
    rotation_from_x(dir, q);
    /* keep the sign continuous so that interpolation takes the short way */
    if (q[0] * prev[0] + q[1] * prev[1] + q[2] * prev[2] + q[3] * prev[3] < 0)
      for (int c = 0; c < 4; ++c)
        q[c] = -q[c];
    memcpy(prev, q, sizeof(prev));
    T[3 * k] = (float)pa.x, T[3 * k + 1] = (float)pa.y, T[3 * k + 2] = (float)pa.z;
    for (int c = 0; c < 4; ++c)
      R[4 * k + c] = (float)q[c];
    S[3 * k] = (float)len, S[3 * k + 1] = 1, S[3 * k + 2] = 1;
  }
  int idx;
  cJSON *node = add_node(g, name, &idx);
  add_num(g, node, "mesh", mesh);
  node_trs(g, node, T, R, S);
  add_channel(g, idx, "translation", time_acc, acc_f32(g, T, (size_t)tl->nk, 3, 0, 0));
  add_channel(g, idx, "rotation", time_acc, acc_f32(g, R, (size_t)tl->nk, 4, 0, 0));
  add_channel(g, idx, "scale", time_acc, acc_f32(g, S, (size_t)tl->nk, 3, 0, 0));
  return idx;
}

/* ---- meshes ---- */

/* The material of mesh mi: its display kind (display_mesh.h). */
static int mesh_kind(const jaw_model *m, int mi) {
  switch (jaw_display_mesh_kind(m, mi)) {
  case JAW_DISPLAY_TEETH: return MAT_TEETH;
  case JAW_DISPLAY_FOSSA: return MAT_FOSSA;
  default: return MAT_BONE;
  }
}

static double srgb_to_linear(unsigned char c) {
  double x = c / 255.0;
  return x <= 0.04045 ? x / 12.92 : pow((x + 0.055) / 1.055, 2.4);
}

/* ---- the contact maps ---- */

/* The largest occlusal force of dir/contacts.csv and its time (*found 0: no such file). */
static jaw_status peak_occlusal(const char *dir, int *found, double *force_N, double *time_s,
                                jaw_error *err) {
  char p[JAW_ATOMIC_PATH_LEN];
  *found = 0;
  if ((size_t)snprintf(p, sizeof(p), "%s/contacts.csv", dir) >= sizeof(p))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, dir, -1, -1, NULL, -1,
                         "result directory path too long");
  if (!jaw_is_file(p)) return JAW_STATUS_OK;
  static const char *const cols[4] = {"time_s", "occlusal_fx_N", "occlusal_fy_N", "occlusal_fz_N"};
  jaw_csv_table tab;
  memset(&tab, 0, sizeof(tab));
  jaw_status st = jaw_csv_read(p, cols, 4, &tab, err);
  if (st != JAW_STATUS_OK) return st;
  double best = -1, at = 0;
  for (int r = 0; r < tab.num_rows; ++r) {
    double fx = jaw_csv_at(&tab, r, 1), fy = jaw_csv_at(&tab, r, 2), fz = jaw_csv_at(&tab, r, 3);
    double f = sqrt(fx * fx + fy * fy + fz * fz);
    if (f > best) best = f, at = jaw_csv_at(&tab, r, 0);
  }
  jaw_csv_free(&tab);
  *found = 1;
  *force_N = best;
  *time_s = at;
  return JAW_STATUS_OK;
}

/* The first frame at or after t; -1 when t is after the last frame. */
static int frame_at(const jaw_run_track *tr, double t) {
  for (int i = 0; i < tr->num_frames; ++i)
    if (tr->time_s[i] >= t - 1e-9) return i;
  return -1;
}

static jaw_pose pose_of(const double *p) {
  jaw_pose ps = jaw_pose_identity();
  if (!p) return ps;
  jaw_quat q = {p[3], p[4], p[5], p[6]};
  jaw_quat_to_mat3(q, ps.R);
  for (int i = 0; i < 3; ++i)
    ps.t_mm[i] = p[i];
  return ps;
}

/* ---- the file ---- */

static jaw_status check_def(const jaw_gltf_def *d, jaw_error *err) {
  if (!(d->fps >= 0 && d->fps <= MAX_FPS))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, "fps", -1,
                         "fps must be 0 (every frame) or in (0, %g] Hz, got %g", MAX_FPS, d->fps);
  if (d->num_maps < -1 || d->num_maps > JAW_GLTF_MAX_MAPS)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, "num_maps", -1,
                         "num_maps must be -1 (peak occlusal force), 0 or up to %d, got %d",
                         JAW_GLTF_MAX_MAPS, d->num_maps);
  for (int i = 0; i < d->num_maps; ++i)
    if (!isfinite(d->map_times_s[i]))
      return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, "map_times_s", i,
                           "map time %d is not a number", i);
  if (!(d->band_mm > 0 && d->band_mm <= JAW_PROXIMITY_MAX_BAND_MM))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, "band_mm", -1,
                         "band_mm must be in (0, %g] mm, got %g", JAW_PROXIMITY_MAX_BAND_MM,
                         d->band_mm);
  if (d->max_fibre_lines < 1)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, "max_fibre_lines", -1,
                         "max_fibre_lines must be at least 1, got %d", d->max_fibre_lines);
  if (d->paths != 0 && d->paths != 1)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, "paths", -1,
                         "paths must be 0 or 1, got %d", d->paths);
  return JAW_STATUS_OK;
}

/* Write the GLB: header, JSON chunk (padded with spaces), BIN chunk (padded with zeros). */
static jaw_status write_glb(const char *path, const char *json, const bin *b, long *json_bytes,
                            long *bin_bytes, long *file_bytes, jaw_error *err) {
  size_t jn = strlen(json), jp = (jn + 3) & ~(size_t)3, bp = (b->n + 3) & ~(size_t)3;
  size_t total = 12 + 8 + jp + 8 + bp;
  if (total > 0xffffffffu)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, -1, -1, NULL, -1,
                         "the file would be %zu bytes, more than a GLB can hold (4 GiB)", total);
  unsigned char head[20], bh[8];
  put_u32le(head, GLB_MAGIC);
  put_u32le(head + 4, 2);
  put_u32le(head + 8, (uint32_t)total);
  put_u32le(head + 12, (uint32_t)jp);
  put_u32le(head + 16, GLB_JSON);
  put_u32le(bh, (uint32_t)bp);
  put_u32le(bh + 4, GLB_BIN);
  static const char spaces[4] = {' ', ' ', ' ', ' '};
  static const unsigned char zeros[4] = {0, 0, 0, 0};
  jaw_atomic_file af;
  memset(&af, 0, sizeof(af));
  jaw_status st = jaw_atomic_open(&af, path, err);
  if (st != JAW_STATUS_OK) return st;
  int ok = fwrite(head, 1, sizeof(head), af.f) == sizeof(head) && fwrite(json, 1, jn, af.f) == jn &&
           fwrite(spaces, 1, jp - jn, af.f) == jp - jn &&
           fwrite(bh, 1, sizeof(bh), af.f) == sizeof(bh) &&
           (b->n == 0 || fwrite(b->p, 1, b->n, af.f) == b->n) &&
           fwrite(zeros, 1, bp - b->n, af.f) == bp - b->n;
  /* a failed write leaves the stream's error flag: the commit reports it with the system's
   * reason and removes the temporary file */
  if (!ok && !ferror(af.f)) {
    jaw_atomic_abort(&af);
    return jaw_error_set(err, JAW_STATUS_ERR_IO, path, -1, -1, NULL, -1, "cannot write '%s'", path);
  }
  st = jaw_atomic_commit(&af, err);
  if (st != JAW_STATUS_OK) return st;
  *json_bytes = (long)jp;
  *bin_bytes = (long)bp;
  *file_bytes = (long)total;
  return JAW_STATUS_OK;
}

static const double k_root_rotation[4] = {-0.70710678118654752, 0, 0, 0.70710678118654752};

/* A root node (scale 0.001, z up to y up) named `name`. */
static cJSON *add_root(gl *g, const char *name, int *index) {
  cJSON *r = add_node(g, name, index);
  static const double scale[3] = {0.001, 0.001, 0.001};
  add_array_f(g, r, "rotation", k_root_rotation, 4);
  add_array_f(g, r, "scale", scale, 3);
  return r;
}

static void pose_trs(const double *p, float t[3], float r[4]) {
  for (int c = 0; c < 3; ++c)
    t[c] = (float)p[c];
  r[0] = (float)p[4], r[1] = (float)p[5], r[2] = (float)p[6], r[3] = (float)p[3];
}

jaw_status jaw_gltf_write(const jaw_model *model, const char *run_dir, const char *path,
                          const jaw_gltf_def *def, jaw_gltf_summary *summary, jaw_error *err) {
  jaw_gltf_summary sum_local;
  jaw_gltf_summary *sum = summary ? summary : &sum_local;
  memset(sum, 0, sizeof(*sum));
  sum->peak_occlusal_force_N = NAN;
  sum->peak_occlusal_time_s = NAN;
  if (!model || !run_dir || !path)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "gltf: NULL model, result directory or output path");
  jaw_gltf_def dd = def ? *def : jaw_gltf_def_default();
  jaw_status st = check_def(&dd, err);
  if (st != JAW_STATUS_OK) return st;

  jaw_run_track tr;
  timeline tl;
  gl g;
  memset(&tr, 0, sizeof(tr));
  memset(&tl, 0, sizeof(tl));
  memset(&g, 0, sizeof(g));
  for (int i = 0; i < MAT_COUNT; ++i)
    g.material[i] = -1;
  jaw_display_mesh *dm = NULL;
  int *pos_acc = NULL, *nrm_acc = NULL, *idx_acc = NULL;
  line_path *paths = NULL;
  float *scratch = NULL;
  jaw_proximity *prox = NULL;
  double *dist = NULL;
  float *colors = NULL;
  char *json = NULL;
  int map_frame[JAW_GLTF_MAX_MAPS], num_maps = 0;

  if ((st = jaw_run_track_read(model, run_dir, &tr, err)) != JAW_STATUS_OK) goto done;
  snprintf(sum->trace_path, sizeof(sum->trace_path), "%s", tr.path);
  sum->num_frames = tr.num_frames;

  /* the occlusion pair and the maps' frames */
  const jaw_model_def *md = &model->def;
  int occ_a = -1, occ_b = -1;
  for (int p = 0; p < md->num_contacts && occ_a < 0; ++p)
    if (md->contacts[p].kind == JAW_CONTACT_KIND_OCCLUSION) {
      occ_a = jaw_model_find_mesh(model, md->contacts[p].moving_mesh);
      occ_b = jaw_model_find_mesh(model, md->contacts[p].fixed_mesh);
      if (occ_a < 0 || occ_b < 0) occ_a = occ_b = -1;
    }
  if (dd.num_maps == -1 && occ_a >= 0) {
    int found = 0;
    double f = 0, t = 0;
    if ((st = peak_occlusal(run_dir, &found, &f, &t, err)) != JAW_STATUS_OK) goto done;
    if (found) {
      sum->peak_occlusal_force_N = f;
      sum->peak_occlusal_time_s = t;
      int fr = frame_at(&tr, t);
      if (fr >= 0) map_frame[num_maps++] = fr;
    }
  } else if (dd.num_maps > 0) {
    if (occ_a < 0) {
      st = jaw_error_set(err, JAW_STATUS_ERR_INVALID, md->source_file, -1, -1, "contact", -1,
                         "contact maps need an occlusion pair (contact kind occlusion) with its "
                         "two meshes; the model has none");
      goto done;
    }
    for (int i = 0; i < dd.num_maps; ++i) {
      int fr = frame_at(&tr, dd.map_times_s[i]);
      if (fr < 0) {
        st = jaw_error_set(err, JAW_STATUS_ERR_INVALID, tr.path, -1, -1, "map_times_s", i,
                           "map time %.9g s is after the last frame (%.9g s)", dd.map_times_s[i],
                           tr.time_s[tr.num_frames - 1]);
        goto done;
      }
      map_frame[num_maps++] = fr;
    }
  }

  if ((st = timeline_build(&tr, dd.fps, &tl, err)) != JAW_STATUS_OK) goto done;
  sum->num_keyframes = tl.nk;
  sum->duration_s = tl.t[tl.nk - 1] - tl.t[0];

  /* the meshes for display */
  int nm = model->num_meshes;
  dm = calloc(nm > 0 ? (size_t)nm : 1, sizeof(*dm));
  pos_acc = calloc(nm > 0 ? (size_t)nm : 1, sizeof(int));
  nrm_acc = calloc(nm > 0 ? (size_t)nm : 1, sizeof(int));
  idx_acc = calloc(nm > 0 ? (size_t)nm : 1, sizeof(int));
  scratch = malloc((size_t)tl.nk * 10 * sizeof(float));
  if (!dm || !pos_acc || !nrm_acc || !idx_acc || !scratch) goto nomem;
  for (int i = 0; i < nm; ++i) {
    if ((st = jaw_display_mesh_build(model->meshes[i].mesh, dd.max_triangles, &dm[i], err)) !=
        JAW_STATUS_OK) {
      if (err) {
        snprintf(err->key, sizeof(err->key), "%s", model->meshes[i].name);
        err->index = i;
      }
      goto done;
    }
    sum->num_simplified += dm[i].num_triangles < model->meshes[i].mesh->num_triangles;
    sum->num_triangles += dm[i].num_triangles;
  }

  /* the document */
  g.root = chk(&g, cJSON_CreateObject());
  if (!g.root) goto nomem;
  cJSON *asset = chk(&g, cJSON_AddObjectToObject(g.root, "asset"));
  add_str(&g, asset, "version", "2.0");
  add_str(&g, asset, "generator", "jawsim");
  cJSON *extras = chk(&g, cJSON_AddObjectToObject(asset, "extras"));
  add_str(&g, extras, "model", md->name);
  add_str(&g, extras, "trace", tr.path);
  add_str(&g, extras, "units", "mm below the root node jawsim (scale 0.001 to metres)");
  add_num(&g, g.root, "scene", 0);
  g.scenes = chk(&g, cJSON_AddArrayToObject(g.root, "scenes"));
  g.nodes = chk(&g, cJSON_AddArrayToObject(g.root, "nodes"));
  g.meshes = chk(&g, cJSON_AddArrayToObject(g.root, "meshes"));
  g.materials = chk(&g, cJSON_AddArrayToObject(g.root, "materials"));
  g.accessors = chk(&g, cJSON_AddArrayToObject(g.root, "accessors"));
  g.views = chk(&g, cJSON_AddArrayToObject(g.root, "bufferViews"));
  cJSON *anims = chk(&g, cJSON_AddArrayToObject(g.root, "animations"));
  cJSON *anim = add_obj(&g, anims);
  add_str(&g, anim, "name", "run");
  g.samplers = chk(&g, cJSON_AddArrayToObject(anim, "samplers"));
  g.channels = chk(&g, cJSON_AddArrayToObject(anim, "channels"));
  if (g.nomem) goto nomem;

  int root_idx;
  cJSON *root = add_root(&g, "jawsim", &root_idx);
  cJSON *scene0 = add_obj(&g, g.scenes);
  add_str(&g, scene0, "name", "run");
  array_add_int(&g, chk(&g, cJSON_AddArrayToObject(scene0, "nodes")), root_idx);

  /* the keyframe times, shared by every channel */
  for (int k = 0; k < tl.nk; ++k)
    scratch[k] = (float)tl.t[k];
  int time_acc = acc_f32(&g, scratch, (size_t)tl.nk, 1, 0, 1);

  /* bodies and their meshes */
  for (int b = 0; b < model->num_bodies; ++b) {
    int bi;
    cJSON *bn = add_node(&g, model->bodies[b].def.name, &bi);
    node_add_child(&g, root, bi);
    int slot = model->dynamic_slot[b];
    if (slot >= 0 && slot < tl.nb) {
      float *T = scratch, *R = scratch + 3 * (size_t)tl.nk;
      for (int k = 0; k < tl.nk; ++k)
        pose_trs(tl_pose(&tl, slot, k), T + 3 * k, R + 4 * k);
      node_trs(&g, bn, T, R, NULL);
      add_channel(&g, bi, "translation", time_acc, acc_f32(&g, T, (size_t)tl.nk, 3, 0, 0));
      add_channel(&g, bi, "rotation", time_acc, acc_f32(&g, R, (size_t)tl.nk, 4, 0, 0));
    }
    for (int i = 0; i < nm; ++i) {
      if (model->meshes[i].body != b) continue;
      const jaw_display_mesh *d = &dm[i];
      pos_acc[i] = acc_f32(&g, d->positions, (size_t)d->num_vertices, 3, GL_ARRAY_BUFFER, 1);
      nrm_acc[i] = acc_normals(&g, d);
      idx_acc[i] = acc_u32(&g, d->indices, 3 * (size_t)d->num_triangles);
      int mesh = add_mesh(&g, model->meshes[i].name, pos_acc[i], nrm_acc[i], -1, idx_acc[i],
                          GL_TRIANGLES, material(&g, mesh_kind(model, i)));
      int ni;
      cJSON *mn = add_node(&g, model->meshes[i].name, &ni);
      add_num(&g, mn, "mesh", mesh);
      node_add_child(&g, bn, ni);
      ++sum->num_body_meshes;
    }
  }

  /* muscle and ligament lines */
  if (dd.paths) {
    int np = 0;
    if ((st = collect_paths(model, dd.max_fibre_lines, &paths, &np, err)) != JAW_STATUS_OK)
      goto done;
    int line_mesh[2] = {-1, -1};
    if (np > 0) {
      static const float unit[6] = {0, 0, 0, 1, 0, 0};
      static const unsigned line_idx[2] = {0, 1};
      int pa = acc_f32(&g, unit, 2, 3, GL_ARRAY_BUFFER, 1), ia = acc_u32(&g, line_idx, 2);
      line_mesh[0] =
          add_mesh(&g, "muscle line", pa, -1, -1, ia, GL_LINES, material(&g, MAT_MUSCLE));
      line_mesh[1] =
          add_mesh(&g, "ligament line", pa, -1, -1, ia, GL_LINES, material(&g, MAT_LIGAMENT));
    }
    for (int i = 0; i < np; ++i) {
      const line_path *p = &paths[i];
      int mesh = line_mesh[p->ligament];
      if (p->n == 2) {
        int ni = add_segment(&g, model, &tl, p->name, mesh, p->body[0], p->pt[0], p->body[1],
                             p->pt[1], time_acc, scratch);
        node_add_child(&g, root, ni);
      } else {
        int gi;
        cJSON *gn = add_node(&g, p->name, &gi);
        node_add_child(&g, root, gi);
        for (int s = 0; s + 1 < p->n; ++s) {
          char name[sizeof(p->name) + 16];
          snprintf(name, sizeof(name), "%s:%d", p->name, s);
          int ni = add_segment(&g, model, &tl, name, mesh, p->body[s], p->pt[s], p->body[s + 1],
                               p->pt[s + 1], time_acc, scratch);
          node_add_child(&g, gn, ni);
        }
      }
      sum->num_segments += p->n - 1;
      if (p->ligament)
        ++sum->num_ligament_lines;
      else
        ++sum->num_muscle_lines;
    }
  }

  /* the contact maps: the occlusion pair's meshes posed at each map's frame, coloured */
  if (num_maps > 0) {
    jaw_proximity_def pd = jaw_proximity_def_default();
    pd.band_mm = dd.band_mm;
    if ((st = jaw_proximity_create(model->meshes[occ_a].mesh, model->meshes[occ_b].mesh, &pd, &prox,
                                   err)) != JAW_STATUS_OK)
      goto done;
    int nva = model->meshes[occ_a].mesh->num_vertices,
        nvb = model->meshes[occ_b].mesh->num_vertices;
    int nvmax = nva > nvb ? nva : nvb;
    int ndmax = dm[occ_a].num_vertices > dm[occ_b].num_vertices ? dm[occ_a].num_vertices
                                                                : dm[occ_b].num_vertices;
    dist = malloc((size_t)nvmax * sizeof(double));
    colors = malloc((size_t)ndmax * 3 * sizeof(float));
    if (!dist || !colors) goto nomem;
    for (int k = 0; k < num_maps; ++k) {
      int fr = map_frame[k];
      double t = tr.time_s[fr];
      const int mi[2] = {occ_a, occ_b};
      const double *bp[2];
      jaw_pose ps[2];
      for (int s = 0; s < 2; ++s) {
        int slot = model->dynamic_slot[model->meshes[mi[s]].body];
        bp[s] = slot >= 0 && slot < tr.num_bodies ? jaw_run_track_pose(&tr, slot, fr) : NULL;
        ps[s] = pose_of(bp[s]);
      }
      if ((st = jaw_proximity_pose(prox, &ps[0], &ps[1], err)) != JAW_STATUS_OK) goto done;
      jaw_proximity_summary ps_a;
      if ((st = jaw_proximity_get_summary(prox, JAW_PROXIMITY_SIDE_A, JAW_PROXIMITY_VALUE_CURRENT,
                                          &ps_a, err)) != JAW_STATUS_OK)
        goto done;
      sum->map_times_s[k] = t;
      sum->map_min_distance_mm[k] = ps_a.min_distance_mm;
      char name[96];
      snprintf(name, sizeof(name), "contact map at %.3f s", t);
      int ri;
      cJSON *rn = add_root(&g, name, &ri);
      cJSON *sc = add_obj(&g, g.scenes);
      add_str(&g, sc, "name", name);
      array_add_int(&g, chk(&g, cJSON_AddArrayToObject(sc, "nodes")), ri);
      for (int s = 0; s < 2; ++s) {
        const jaw_display_mesh *d = &dm[mi[s]];
        jaw_proximity_get_distances(prox, (jaw_proximity_side)s, JAW_PROXIMITY_VALUE_CURRENT, dist,
                                    nvmax);
        for (int v = 0; v < d->num_vertices; ++v) {
          unsigned char rgb[3];
          jaw_proximity_color(&pd, dist[d->source_vertex[v]], rgb);
          for (int c = 0; c < 3; ++c)
            colors[3 * v + c] = (float)srgb_to_linear(rgb[c]);
        }
        int ca = acc_f32(&g, colors, (size_t)d->num_vertices, 3, GL_ARRAY_BUFFER, 0);
        snprintf(name, sizeof(name), "%s contact map at %.3f s", model->meshes[mi[s]].name, t);
        int mesh = add_mesh(&g, name, pos_acc[mi[s]], nrm_acc[mi[s]], ca, idx_acc[mi[s]],
                            GL_TRIANGLES, material(&g, MAT_MAP));
        snprintf(name, sizeof(name), "%s at %.3f s", model->meshes[mi[s]].name, t);
        int ni;
        cJSON *mn = add_node(&g, name, &ni);
        add_num(&g, mn, "mesh", mesh);
        if (bp[s]) {
          float T[3], R[4];
          pose_trs(bp[s], T, R);
          node_trs(&g, mn, T, R, NULL);
        }
        node_add_child(&g, rn, ni);
      }
    }
    sum->num_maps = num_maps;
  }

  if (g.unlit) {
    cJSON *used = chk(&g, cJSON_AddArrayToObject(g.root, "extensionsUsed"));
    cJSON *s = chk(&g, cJSON_CreateString("KHR_materials_unlit"));
    if (s && !cJSON_AddItemToArray(used, s)) {
      cJSON_Delete(s);
      g.nomem = 1;
    }
  }
  cJSON *buffers = chk(&g, cJSON_AddArrayToObject(g.root, "buffers"));
  cJSON *buf0 = add_obj(&g, buffers);
  add_num(&g, buf0, "byteLength", (double)g.b.n);
  if (g.nomem || g.b.nomem) goto nomem;
  json = cJSON_PrintUnformatted(g.root);
  if (!json) goto nomem;
  sum->num_nodes = g.num_nodes;
  sum->num_meshes = g.num_meshes;
  sum->num_accessors = g.num_accessors;
  sum->num_channels = g.num_channels;
  st = write_glb(path, json, &g.b, &sum->json_bytes, &sum->bin_bytes, &sum->file_bytes, err);
  goto done;

nomem:
  st = jaw_error_set(err, JAW_STATUS_ERR_NOMEM, path, -1, -1, NULL, -1, "gltf: out of memory");
done:
  cJSON_free(json);
  cJSON_Delete(g.root);
  free(g.b.p);
  jaw_proximity_destroy(prox);
  free(dist);
  free(colors);
  free(paths);
  free(scratch);
  if (dm)
    for (int i = 0; i < model->num_meshes; ++i)
      jaw_display_mesh_free(&dm[i]);
  free(dm);
  free(pos_acc);
  free(nrm_acc);
  free(idx_acc);
  timeline_free(&tl);
  jaw_run_track_free(&tr);
  return st;
}
