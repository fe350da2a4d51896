/* The glTF export (jawsim/gltf.h) of a real run, read back by assimp's glTF 2.0 importer and
 * byte by byte: the GLB container, the node tree, the meshes, the animation's keyframes
 * against trace.csv, the muscle lines against the fibres' posed end points, the contact-map
 * scene; and bad input that writes nothing. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>

#include <assimp/cimport.h>
#include <assimp/scene.h>
#include <cjson/cJSON.h>

#include "core/clock.h"
#include "core/csv.h"
#include "jawsim/gltf.h"
#include "jawsim/jawsim.h"
#include "output/display_mesh.h"
#include "sim_util.h"

/* The run every test reads: the chew example (its first 0.3 s in the sanitizer build). */
typedef struct fixture {
  char dir[64];  /* temporary directory */
  char run[600]; /* its result directory */
  jaw_model *model;
  jaw_csv_table trace; /* time_s, mandible_x_mm .. mandible_qz */
} fixture;

static fixture g_fx;

static const char *const k_trace_cols[8] = {"time_s",        "mandible_x_mm", "mandible_y_mm",
                                            "mandible_z_mm", "mandible_qw",   "mandible_qx",
                                            "mandible_qy",   "mandible_qz"};

/* Run a shell command; capture stdout+stderr into buf; return the exit code. */
static int run(const char *cmd, char *buf, size_t n) {
  char full[2048];
  snprintf(full, sizeof(full), "%s 2>&1", cmd);
  FILE *p = popen(full, "r");
  if (!p) return -1;
  size_t k = fread(buf, 1, n - 1, p);
  buf[k] = 0;
  int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* The chew example, run once for every test (about 3 s; in the sanitizer build its first
 * 0.3 s). */
static int setup(void **state) {
  (void)state;
  char cmd[2048], out[8192], model[600];
#ifdef JAW_TEST_SANITIZED
  if (write_example_model(g_fx.dir, model, "chew.yaml", "simulation:\n  duration_s: 0.3\n") != 0)
    return -1;
#else
  if (make_temp_dir(g_fx.dir, "gltf") != 0) return -1;
  snprintf(model, sizeof(model), "%s/examples/chew.yaml", JAW_SOURCE_DIR);
#endif
  snprintf(g_fx.run, sizeof(g_fx.run), "%s/run", g_fx.dir);
  mkdir(g_fx.run, 0755);
  snprintf(cmd, sizeof(cmd), "%s run %s -o %s", JAW_CLI_PATH, model, g_fx.run);
  if (run(cmd, out, sizeof(out)) != 0) {
    fprintf(stderr, "%s\n", out);
    return -1;
  }
  char path[700];
  snprintf(path, sizeof(path), "%s/model.yaml", g_fx.run);
  jaw_error err;
  if (jaw_model_load(path, &g_fx.model, &err) != JAW_STATUS_OK) {
    fprintf(stderr, "%s\n", err.message);
    return -1;
  }
  snprintf(path, sizeof(path), "%s/trace.csv", g_fx.run);
  if (jaw_csv_read(path, k_trace_cols, 8, &g_fx.trace, &err) != JAW_STATUS_OK) return -1;
  return 0;
}

static int teardown(void **state) {
  (void)state;
  jaw_model_destroy(g_fx.model);
  jaw_csv_free(&g_fx.trace);
  rm_rf(g_fx.dir);
  return 0;
}

static uint32_t le32(const unsigned char *p) {
  return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static const struct aiNode *find_node(const struct aiNode *n, const char *name) {
  if (!strcmp(n->mName.data, name)) return n;
  for (unsigned i = 0; i < n->mNumChildren; ++i) {
    const struct aiNode *f = find_node(n->mChildren[i], name);
    if (f) return f;
  }
  return NULL;
}

static const struct aiNodeAnim *find_channel(const struct aiAnimation *a, const char *name) {
  for (unsigned i = 0; i < a->mNumChannels; ++i)
    if (!strcmp(a->mChannels[i]->mNodeName.data, name)) return a->mChannels[i];
  return NULL;
}

/* x rotated by unit quaternion (w, x, y, z) q, plus p */
static void apply(const double q[4], const double p[3], const double x[3], double out[3]) {
  double w = q[0], u[3] = {q[1], q[2], q[3]};
  double t[3] = {2 * (u[1] * x[2] - u[2] * x[1]), 2 * (u[2] * x[0] - u[0] * x[2]),
                 2 * (u[0] * x[1] - u[1] * x[0])};
  double c[3] = {u[1] * t[2] - u[2] * t[1], u[2] * t[0] - u[0] * t[2], u[0] * t[1] - u[1] * t[0]};
  for (int i = 0; i < 3; ++i)
    out[i] = x[i] + w * t[i] + c[i] + p[i];
}

/* The GLB at `path` (free *file) and its JSON (cJSON_Delete); *bin_out the BIN chunk. */
static cJSON *read_glb(const char *path, unsigned char **file, const unsigned char **bin_out) {
  long len = 0;
  *file = (unsigned char *)read_all(path, &len);
  assert_non_null(*file);
  uint32_t jl = le32(*file + 12);
  *bin_out = *file + 28 + jl;
  cJSON *j = cJSON_ParseWithLength((const char *)*file + 20, jl);
  assert_non_null(j);
  return j;
}

/* The float32 data of accessor `a` and its element count. */
static const unsigned char *accessor_f32(cJSON *j, const unsigned char *bin, int a, int *count) {
  cJSON *acc = cJSON_GetArrayItem(cJSON_GetObjectItem(j, "accessors"), a);
  assert_non_null(acc);
  assert_int_equal(cJSON_GetObjectItem(acc, "componentType")->valueint, 5126);
  *count = cJSON_GetObjectItem(acc, "count")->valueint;
  cJSON *view = cJSON_GetArrayItem(cJSON_GetObjectItem(j, "bufferViews"),
                                   cJSON_GetObjectItem(acc, "bufferView")->valueint);
  cJSON *off = cJSON_GetObjectItem(view, "byteOffset");
  return bin + (off ? off->valueint : 0);
}

static float f32_at(const unsigned char *p, size_t i) {
  uint32_t u = le32(p + 4 * i);
  float f;
  memcpy(&f, &u, sizeof(f));
  return f;
}

static cJSON *named(cJSON *array, const char *name) {
  cJSON *x;
  cJSON_ArrayForEach(x, array) {
    cJSON *n = cJSON_GetObjectItem(x, "name");
    if (n && cJSON_IsString(n) && !strcmp(n->valuestring, name)) return x;
  }
  return NULL;
}

static double srgb_linear(unsigned char c) {
  double x = c / 255.0;
  return x <= 0.04045 ? x / 12.92 : pow((x + 0.055) / 1.055, 2.4);
}

/* Scene 1 of the GLB at `glb`: the occlusion pair's meshes posed at trace frame `frame`, each
 * vertex coloured as the proximity map of that pose colours it. */
static void check_map(const char *glb, const jaw_model *m, int frame) {
  const jaw_csv_table *tr = &g_fx.trace;
  double t = jaw_csv_at(tr, frame, 0);
  unsigned char *file;
  const unsigned char *bin;
  cJSON *j = read_glb(glb, &file, &bin);
  char name[128];
  snprintf(name, sizeof(name), "contact map at %.3f s", t);
  cJSON *scene = cJSON_GetArrayItem(cJSON_GetObjectItem(j, "scenes"), 1);
  assert_string_equal(cJSON_GetObjectItem(scene, "name")->valuestring, name);
  cJSON *nodes = cJSON_GetObjectItem(j, "nodes"), *meshes = cJSON_GetObjectItem(j, "meshes");
  cJSON *root = cJSON_GetArrayItem(
      nodes, cJSON_GetArrayItem(cJSON_GetObjectItem(scene, "nodes"), 0)->valueint);
  assert_string_equal(cJSON_GetObjectItem(root, "name")->valuestring, name);
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(root, "children")), 2);
  /* the lower dentition's node has the mandible's pose of the frame */
  snprintf(name, sizeof(name), "lower_teeth at %.3f s", t);
  cJSON *ln = named(nodes, name);
  assert_non_null(ln);
  cJSON *tl = cJSON_GetObjectItem(ln, "translation"), *rl = cJSON_GetObjectItem(ln, "rotation");
  for (int c = 0; c < 3; ++c)
    assert_true((float)cJSON_GetArrayItem(tl, c)->valuedouble ==
                (float)jaw_csv_at(tr, frame, 1 + c));
  assert_true((float)cJSON_GetArrayItem(rl, 3)->valuedouble == (float)jaw_csv_at(tr, frame, 4));
  /* the maps as the project's proximity maps make them */
  const int mi[2] = {jaw_model_find_mesh(m, "lower_teeth"), jaw_model_find_mesh(m, "upper_teeth")};
  jaw_proximity *prox = NULL;
  jaw_error err;
  assert_int_equal(
      jaw_proximity_create(m->meshes[mi[0]].mesh, m->meshes[mi[1]].mesh, NULL, &prox, &err),
      JAW_STATUS_OK);
  double q[4], R[9];
  for (int c = 0; c < 4; ++c)
    q[c] = jaw_csv_at(tr, frame, 4 + c);
  /* R of unit quaternion (w, x, y, z) */
  R[0] = 1 - 2 * (q[2] * q[2] + q[3] * q[3]);
  R[1] = 2 * (q[1] * q[2] - q[0] * q[3]);
  R[2] = 2 * (q[1] * q[3] + q[0] * q[2]);
  R[3] = 2 * (q[1] * q[2] + q[0] * q[3]);
  R[4] = 1 - 2 * (q[1] * q[1] + q[3] * q[3]);
  R[5] = 2 * (q[2] * q[3] - q[0] * q[1]);
  R[6] = 2 * (q[1] * q[3] - q[0] * q[2]);
  R[7] = 2 * (q[2] * q[3] + q[0] * q[1]);
  R[8] = 1 - 2 * (q[1] * q[1] + q[2] * q[2]);
  jaw_pose pa = jaw_pose_identity();
  memcpy(pa.R, R, sizeof(R));
  for (int c = 0; c < 3; ++c)
    pa.t_mm[c] = jaw_csv_at(tr, frame, 1 + c);
  assert_int_equal(jaw_proximity_pose(prox, &pa, NULL, &err), JAW_STATUS_OK);
  int within = 0, beyond = 0;
  for (int s = 0; s < 2; ++s) {
    const jaw_mesh *mesh = m->meshes[mi[s]].mesh;
    double *dist = malloc((size_t)mesh->num_vertices * sizeof(double));
    assert_int_equal(jaw_proximity_get_distances(prox, (jaw_proximity_side)s,
                                                 JAW_PROXIMITY_VALUE_CURRENT, dist,
                                                 mesh->num_vertices),
                     mesh->num_vertices);
    jaw_display_mesh dm;
    assert_int_equal(jaw_display_mesh_build(mesh, 60000, &dm, &err), JAW_STATUS_OK);
    snprintf(name, sizeof(name), "%s contact map at %.3f s", m->meshes[mi[s]].name, t);
    cJSON *cm = named(meshes, name), *plain = named(meshes, m->meshes[mi[s]].name);
    assert_non_null(cm);
    assert_non_null(plain);
    cJSON *attr = cJSON_GetObjectItem(cJSON_GetArrayItem(cJSON_GetObjectItem(cm, "primitives"), 0),
                                      "attributes");
    cJSON *pattr = cJSON_GetObjectItem(
        cJSON_GetArrayItem(cJSON_GetObjectItem(plain, "primitives"), 0), "attributes");
    /* the same vertices as the mesh in scene 0 */
    assert_int_equal(cJSON_GetObjectItem(attr, "POSITION")->valueint,
                     cJSON_GetObjectItem(pattr, "POSITION")->valueint);
    int nc = 0, np = 0;
    const unsigned char *col =
        accessor_f32(j, bin, cJSON_GetObjectItem(attr, "COLOR_0")->valueint, &nc);
    const unsigned char *pos =
        accessor_f32(j, bin, cJSON_GetObjectItem(attr, "POSITION")->valueint, &np);
    assert_int_equal(nc, dm.num_vertices);
    assert_int_equal(np, dm.num_vertices);
    for (int v = 0; v < dm.num_vertices; ++v) {
      for (int c = 0; c < 3; ++c)
        assert_true(f32_at(pos, 3 * (size_t)v + c) == dm.positions[3 * v + c]);
      unsigned char rgb[3];
      double d = dist[dm.source_vertex[v]];
      jaw_proximity_color(NULL, d, rgb);
      for (int c = 0; c < 3; ++c)
        assert_true(fabs(f32_at(col, 3 * (size_t)v + c) - srgb_linear(rgb[c])) < 1e-6);
      if (d <= 1.0)
        ++within;
      else
        ++beyond;
    }
    jaw_display_mesh_free(&dm);
    free(dist);
  }
  print_message("contact map at %.3f s: %d vertices within the 1 mm band, %d beyond\n", t, within,
                beyond);
  assert_true(within > 0);
  assert_true(beyond > 0);
  jaw_proximity_destroy(prox);
  cJSON_Delete(j);
  free(file);
}

/* The whole export: the file's container, scene 0 through assimp, the animation against
 * trace.csv, the lines against the fibres, the contact map. */
static void test_export_run(void **state) {
  (void)state;
  const jaw_model *m = g_fx.model;
  const jaw_csv_table *tr = &g_fx.trace;
  char glb[700];
  snprintf(glb, sizeof(glb), "%s/run.glb", g_fx.dir);
  jaw_gltf_def def = jaw_gltf_def_default();
  jaw_gltf_summary s;
  jaw_error err;
  jaw_error_clear(&err);
  double t0 = jaw_clock_s();
  jaw_status st = jaw_gltf_write(m, g_fx.run, glb, &def, &s, &err);
  double wall = jaw_clock_s() - t0;
  if (st != JAW_STATUS_OK) print_message("%s: %s\n", err.file, err.message);
  assert_int_equal(st, JAW_STATUS_OK);
  print_message("%s: %ld bytes in %.3f s: %d nodes, %d meshes, %d keyframes, %d channels, "
                "%d muscle and %d ligament lines, map at %.3f s (peak %.2f N, closest %.4f mm)\n",
                glb, s.file_bytes, wall, s.num_nodes, s.num_meshes, s.num_keyframes, s.num_channels,
                s.num_muscle_lines, s.num_ligament_lines, s.map_times_s[0], s.peak_occlusal_force_N,
                s.map_min_distance_mm[0]);
  assert_int_equal(s.num_frames, tr->num_rows);
  assert_int_equal(s.num_keyframes, tr->num_rows);
  assert_int_equal(s.num_body_meshes, m->num_meshes);
  assert_int_equal(s.num_simplified, 0);
  assert_int_equal(s.num_ligament_lines, m->def.num_ligaments);
  assert_int_equal(s.num_muscle_lines, m->num_fibres); /* <= 32 fibres each: one per fibre */
  assert_int_equal(s.num_maps, 1);
  assert_true(isfinite(s.peak_occlusal_force_N));

  /* the GLB container: header, JSON chunk, BIN chunk, 4-byte aligned, the whole file */
  long len = 0;
  unsigned char *b = (unsigned char *)read_all(glb, &len);
  assert_non_null(b);
  assert_int_equal(len, s.file_bytes);
  assert_int_equal(le32(b), 0x46546C67u); /* "glTF" */
  assert_int_equal(le32(b + 4), 2);
  assert_int_equal(le32(b + 8), (uint32_t)len);
  uint32_t jl = le32(b + 12);
  assert_int_equal(le32(b + 16), 0x4E4F534Au); /* "JSON" */
  assert_int_equal(jl % 4, 0);
  assert_true(20 + jl + 8 <= (uint32_t)len);
  uint32_t bl = le32(b + 20 + jl);
  assert_int_equal(le32(b + 24 + jl), 0x004E4942u); /* "BIN\0" */
  assert_int_equal(bl % 4, 0);
  assert_int_equal(28 + jl + bl, (uint32_t)len);
  /* the JSON: generator, the root's unit scale and axis rotation, the map scene */
  cJSON *j = cJSON_ParseWithLength((const char *)b + 20, jl);
  assert_non_null(j);
  cJSON *asset = cJSON_GetObjectItem(j, "asset");
  assert_string_equal(cJSON_GetObjectItem(asset, "generator")->valuestring, "jawsim");
  assert_string_equal(cJSON_GetObjectItem(asset, "version")->valuestring, "2.0");
  assert_int_equal(cJSON_GetObjectItem(j, "scene")->valueint, 0);
  cJSON *root = cJSON_GetArrayItem(cJSON_GetObjectItem(j, "nodes"), 0);
  assert_string_equal(cJSON_GetObjectItem(root, "name")->valuestring, "jawsim");
  cJSON *scale = cJSON_GetObjectItem(root, "scale"), *rot = cJSON_GetObjectItem(root, "rotation");
  for (int i = 0; i < 3; ++i)
    assert_true(cJSON_GetArrayItem(scale, i)->valuedouble == 0.001);
  const double q_root[4] = {-0.70710678, 0, 0, 0.70710678};
  for (int i = 0; i < 4; ++i)
    assert_true(fabs(cJSON_GetArrayItem(rot, i)->valuedouble - q_root[i]) < 1e-8);
  cJSON *scenes = cJSON_GetObjectItem(j, "scenes");
  assert_int_equal(cJSON_GetArraySize(scenes), 2);
  char want[64];
  snprintf(want, sizeof(want), "contact map at %.3f s", s.map_times_s[0]);
  assert_string_equal(cJSON_GetObjectItem(cJSON_GetArrayItem(scenes, 1), "name")->valuestring,
                      want);
  cJSON_Delete(j);
  free(b);

  /* scene 0 through assimp */
  const struct aiScene *sc = aiImportFile(glb, 0);
  if (!sc) print_message("assimp: %s\n", aiGetErrorString());
  assert_non_null(sc);
  assert_string_equal(sc->mRootNode->mName.data, "jawsim");
  /* the model's meshes and the muscle and the ligament line (assimp reads what scene 0 uses:
   * not the contact map's meshes, checked below from the file itself) */
  assert_int_equal(sc->mNumMeshes, (unsigned)m->num_meshes + 2);
  for (int b = 0; b < m->num_bodies; ++b) {
    const struct aiNode *bn = find_node(sc->mRootNode, m->bodies[b].def.name);
    assert_non_null(bn);
    assert_true(bn->mParent == sc->mRootNode);
  }
  for (int i = 0; i < m->num_meshes; ++i) {
    const char *name = m->meshes[i].name;
    const struct aiNode *body = find_node(sc->mRootNode, m->bodies[m->meshes[i].body].def.name);
    const struct aiNode *mn = NULL;
    for (unsigned c = 0; c < body->mNumChildren && !mn; ++c)
      if (!strcmp(body->mChildren[c]->mName.data, name)) mn = body->mChildren[c];
    assert_non_null(mn);
    assert_int_equal(mn->mNumMeshes, 1);
    const struct aiMesh *am = sc->mMeshes[mn->mMeshes[0]];
    assert_string_equal(am->mName.data, name);
    assert_int_equal(am->mNumVertices, (unsigned)m->meshes[i].mesh->num_vertices);
    assert_int_equal(am->mNumFaces, (unsigned)m->meshes[i].mesh->num_triangles);
    assert_non_null(am->mNormals);
    /* a vertex where the model has it, float32 mm */
    const struct aiFace *f = &am->mFaces[am->mNumFaces / 2];
    assert_int_equal(f->mNumIndices, 3);
    unsigned v = f->mIndices[0];
    assert_true(am->mVertices[v].x != 0 || am->mVertices[v].y != 0 || am->mVertices[v].z != 0);
  }

  /* the animation: as long as the trace, the mandible's keys the trace's values */
  assert_int_equal(sc->mNumAnimations, 1);
  const struct aiAnimation *an = sc->mAnimations[0];
  assert_string_equal(an->mName.data, "run");
  int n = tr->num_rows;
  double t_last = jaw_csv_at(tr, n - 1, 0);
  assert_true(an->mTicksPerSecond > 0);
  assert_true(fabs(an->mDuration / an->mTicksPerSecond - t_last) <= 1e-6 * t_last);
  const struct aiNodeAnim *ch = find_channel(an, "mandible");
  assert_non_null(ch);
  assert_int_equal(ch->mNumPositionKeys, (unsigned)n);
  assert_int_equal(ch->mNumRotationKeys, (unsigned)n);
  const int rows[3] = {1, n / 2, n - 1};
  double moved = 0;
  for (int k = 0; k < 3; ++k) {
    int r = rows[k];
    const struct aiVectorKey *pk = &ch->mPositionKeys[r];
    const struct aiQuatKey *qk = &ch->mRotationKeys[r];
    double t = jaw_csv_at(tr, r, 0);
    assert_true(fabs(pk->mTime / an->mTicksPerSecond - t) <= 1e-6 * t + 1e-9);
    /* float32 of the trace's numbers, exactly */
    assert_true(pk->mValue.x == (float)jaw_csv_at(tr, r, 1));
    assert_true(pk->mValue.y == (float)jaw_csv_at(tr, r, 2));
    assert_true(pk->mValue.z == (float)jaw_csv_at(tr, r, 3));
    assert_true(qk->mValue.w == (float)jaw_csv_at(tr, r, 4));
    assert_true(qk->mValue.x == (float)jaw_csv_at(tr, r, 5));
    assert_true(qk->mValue.y == (float)jaw_csv_at(tr, r, 6));
    assert_true(qk->mValue.z == (float)jaw_csv_at(tr, r, 7));
    const double pv[3] = {pk->mValue.x, pk->mValue.y, pk->mValue.z};
    for (int c = 0; c < 3; ++c)
      assert_true(fabs(pv[c] - jaw_csv_at(tr, r, 1 + c)) <=
                  1e-6 * fabs(jaw_csv_at(tr, r, 1 + c)) + 1e-9);
    moved = fmax(moved, fabs(jaw_csv_at(tr, r, 6))); /* some rotation about y: the jaw opened */
  }
  assert_true(moved > 1e-3);

  /* each fibre's line runs from its origin to its insertion at every sampled keyframe: the
   * unit line (1, 0, 0) scaled, rotated and moved */
  for (int f = 0; f < m->num_fibres; f += 7) {
    int mu = 0;
    while (m->fibre_start[mu + 1] <= f)
      ++mu;
    char name[128];
    snprintf(name, sizeof(name), "muscle:%s:%d", m->def.muscles[mu].name, f - m->fibre_start[mu]);
    assert_non_null(find_node(sc->mRootNode, name));
    const struct aiNodeAnim *lc = find_channel(an, name);
    assert_non_null(lc);
    assert_int_equal(lc->mNumScalingKeys, (unsigned)n);
    const jaw_fibre *fb = &m->fibres[f];
    for (int k = 0; k < 3; ++k) {
      int r = rows[k];
      double pose_q[4], pose_p[3], ends[2][3];
      for (int c = 0; c < 3; ++c)
        pose_p[c] = jaw_csv_at(tr, r, 1 + c);
      for (int c = 0; c < 4; ++c)
        pose_q[c] = jaw_csv_at(tr, r, 4 + c);
      const double id_q[4] = {1, 0, 0, 0}, id_p[3] = {0, 0, 0};
      const int body[2] = {fb->origin_body, fb->insertion_body};
      const double *pt[2] = {fb->origin_mm, fb->insertion_mm};
      for (int e = 0; e < 2; ++e) {
        int dyn = m->dynamic_slot[body[e]] == 0;
        apply(dyn ? pose_q : id_q, dyn ? pose_p : id_p, pt[e], ends[e]);
      }
      const struct aiQuaternion *q = &lc->mRotationKeys[r].mValue;
      double lq[4] = {q->w, q->x, q->y, q->z}, lt[3], tip[3];
      const double unit[3] = {lc->mScalingKeys[r].mValue.x, 0, 0};
      lt[0] = lc->mPositionKeys[r].mValue.x;
      lt[1] = lc->mPositionKeys[r].mValue.y;
      lt[2] = lc->mPositionKeys[r].mValue.z;
      apply(lq, lt, unit, tip);
      for (int c = 0; c < 3; ++c) {
        assert_true(fabs(lt[c] - ends[0][c]) < 1e-4);
        assert_true(fabs(tip[c] - ends[1][c]) < 1e-3);
      }
    }
  }
  for (int l = 0; l < m->def.num_ligaments; ++l) {
    char name[128];
    snprintf(name, sizeof(name), "ligament:%s", m->def.ligaments[l].name);
    assert_non_null(find_node(sc->mRootNode, name));
    assert_non_null(find_channel(an, name));
  }

  aiReleaseImport(sc);

  /* the contact map at the peak occlusal force (none in this opening: the first frame) */
  int frame = 0;
  while (frame + 1 < n && jaw_csv_at(tr, frame, 0) < s.map_times_s[0] - 1e-9)
    ++frame;
  check_map(glb, m, frame);
}

/* A via point on a ligament makes a group node with one line per segment; --fps resamples;
 * maps at given times; paths off. */
static void test_options(void **state) {
  (void)state;
#ifdef JAW_TEST_SANITIZED
  /* another model compile; the Release build runs it */
  printf("skipped in the sanitizer build (the Release build runs it)\n");
  skip();
#endif
  jaw_error err;
  jaw_model_def *d = NULL;
  char path[700];
  snprintf(path, sizeof(path), "%s/model.yaml", g_fx.run);
  assert_int_equal(jaw_model_def_create(&d, &err), JAW_STATUS_OK);
  assert_int_equal(jaw_model_def_load(path, d, NULL, &err), JAW_STATUS_OK);
  assert_true(d->num_ligaments > 0);
  jaw_ligament_def *lg = &d->ligaments[0];
  lg->num_via = 1;
  snprintf(lg->via[0].body, sizeof(lg->via[0].body), "%s", lg->origin.body);
  for (int c = 0; c < 3; ++c)
    lg->via[0].point_mm[c] = 0.5 * (lg->origin.point_mm[c] + lg->insertion.point_mm[c]) + 1.0;
  jaw_model *m = NULL;
  jaw_status st = jaw_model_compile(d, &m, &err);
  if (st != JAW_STATUS_OK) print_message("%s\n", err.message);
  assert_int_equal(st, JAW_STATUS_OK);
  char glb[700];
  snprintf(glb, sizeof(glb), "%s/options.glb", g_fx.dir);
  jaw_gltf_def def = jaw_gltf_def_default();
  def.fps = 50;
  def.num_maps = 2;
  def.map_times_s[0] = 0.05;
  def.map_times_s[1] = 0.2;
  def.max_triangles = 2000;
  jaw_gltf_summary s;
  assert_int_equal(jaw_gltf_write(m, g_fx.run, glb, &def, &s, &err), JAW_STATUS_OK);
  /* 0, 0.02, ..., 2.1 s: the chew example's 2.1 s at 50 Hz, the last frame included */
  int n = g_fx.trace.num_rows;
  double span = jaw_csv_at(&g_fx.trace, n - 1, 0) - jaw_csv_at(&g_fx.trace, 0, 0);
  int grid = (int)floor(span * 50 + 1e-9) + 1;
  assert_true(s.num_keyframes == grid || s.num_keyframes == grid + 1);
  assert_int_equal(s.num_maps, 2);
  assert_true(fabs(s.map_times_s[0] - 0.05) < 1e-9);
  assert_true(fabs(s.map_times_s[1] - 0.2) < 1e-9);
  assert_int_equal(s.num_simplified, m->num_meshes); /* every mesh has more than 2000 */
  assert_int_equal(s.num_segments, s.num_muscle_lines + s.num_ligament_lines + 1);
  const struct aiScene *sc = aiImportFile(glb, 0);
  assert_non_null(sc);
  char name[128];
  snprintf(name, sizeof(name), "ligament:%s", d->ligaments[0].name);
  const struct aiNode *gn = find_node(sc->mRootNode, name);
  assert_non_null(gn);
  assert_int_equal(gn->mNumChildren, 2);
  assert_int_equal(gn->mNumMeshes, 0);
  snprintf(name, sizeof(name), "ligament:%s:1", d->ligaments[0].name);
  assert_non_null(find_node(sc->mRootNode, name));
  const struct aiNodeAnim *ch = find_channel(sc->mAnimations[0], "mandible");
  assert_int_equal(ch->mNumPositionKeys, (unsigned)s.num_keyframes);
  /* the last keyframe is the trace's last frame */
  assert_true(ch->mPositionKeys[s.num_keyframes - 1].mValue.z ==
              (float)jaw_csv_at(&g_fx.trace, n - 1, 3));
  for (unsigned i = 0; i < sc->mNumMeshes; ++i)
    if (strstr(sc->mMeshes[i]->mName.data, "teeth") &&
        !strstr(sc->mMeshes[i]->mName.data, "contact map"))
      assert_true(sc->mMeshes[i]->mNumFaces <= 2000 + 50);
  aiReleaseImport(sc);
  /* without paths: no line nodes */
  def = jaw_gltf_def_default();
  def.paths = 0;
  def.num_maps = 0;
  assert_int_equal(jaw_gltf_write(m, g_fx.run, glb, &def, &s, &err), JAW_STATUS_OK);
  assert_int_equal(s.num_muscle_lines + s.num_ligament_lines, 0);
  assert_int_equal(s.num_maps, 0);
  assert_int_equal(s.num_meshes, m->num_meshes);
  jaw_model_destroy(m);
  jaw_model_def_destroy(d);
}

/* Entries of a directory whose name starts with '.' (temporary files). */
static int hidden_entries(const char *dir) {
  char cmd[800], out[4096];
  snprintf(cmd, sizeof(cmd), "ls -A '%s' | grep -c '^\\.' || true", dir);
  run(cmd, out, sizeof(out));
  return atoi(out);
}

/* Bad input writes nothing, and an earlier file stays as it was. */
static void test_bad_input(void **state) {
  (void)state;
  jaw_error err;
  char empty[700], glb[760];
  snprintf(empty, sizeof(empty), "%s/empty", g_fx.dir);
  assert_int_equal(mkdir(empty, 0755), 0);
  snprintf(glb, sizeof(glb), "%s/out.glb", empty);
  /* no trace.csv or poses.csv */
  jaw_error_clear(&err);
  assert_int_equal(jaw_gltf_write(g_fx.model, empty, glb, NULL, NULL, &err), JAW_STATUS_ERR_IO);
  assert_string_equal(err.file, empty);
  assert_non_null(strstr(err.message, "trace.csv"));
  assert_false(file_exists(glb));
  assert_int_equal(hidden_entries(empty), 0);
  /* bad def fields, a map time after the trace */
  jaw_gltf_def def = jaw_gltf_def_default();
  def.fps = -1;
  assert_int_equal(jaw_gltf_write(g_fx.model, g_fx.run, glb, &def, NULL, &err),
                   JAW_STATUS_ERR_INVALID);
  assert_string_equal(err.key, "fps");
  def = jaw_gltf_def_default();
  def.band_mm = 0;
  assert_int_equal(jaw_gltf_write(g_fx.model, g_fx.run, glb, &def, NULL, &err),
                   JAW_STATUS_ERR_INVALID);
  assert_string_equal(err.key, "band_mm");
  assert_false(file_exists(glb));
  /* a good file, then a failing write to the same path: the good file stays */
  assert_int_equal(jaw_gltf_write(g_fx.model, g_fx.run, glb, NULL, NULL, &err), JAW_STATUS_OK);
  long before = 0, after = 0;
  char *a = read_all(glb, &before);
  def = jaw_gltf_def_default();
  def.num_maps = 1;
  def.map_times_s[0] = 5.0;
  assert_int_equal(jaw_gltf_write(g_fx.model, g_fx.run, glb, &def, NULL, &err),
                   JAW_STATUS_ERR_INVALID);
  assert_string_equal(err.key, "map_times_s");
  assert_non_null(strstr(err.file, "trace.csv"));
  char *b = read_all(glb, &after);
  assert_int_equal(before, after);
  assert_memory_equal(a, b, (size_t)before);
  free(a);
  free(b);
  assert_int_equal(hidden_entries(empty), 0);
  /* a trace.csv with a missing column names the file and the column */
  char trace[800];
  snprintf(trace, sizeof(trace), "%s/trace.csv", empty);
  FILE *f = fopen(trace, "w");
  assert_non_null(f);
  fprintf(f, "time_s,incisal_x_mm\n0,1\n");
  fclose(f);
  remove(glb);
  assert_int_equal(jaw_gltf_write(g_fx.model, empty, glb, NULL, NULL, &err), JAW_STATUS_ERR_FORMAT);
  assert_string_equal(err.file, trace);
  assert_false(file_exists(glb));
}

/* The command: a directory without trace.csv exits non-zero and writes no .glb; a good one
 * writes DIR/animation.glb. Skipped while the command is not wired into src/cli/main.c. */
static void test_cli(void **state) {
  (void)state;
  char cmd[2048], out[8192];
  if (run(JAW_CLI_PATH " gltf --help", out, sizeof(out)) != 0 ||
      !strstr(out, "usage: jawsim gltf")) {
    print_message("jawsim gltf is not a command of %s yet: skipped\n", JAW_CLI_PATH);
    skip();
  }
  char empty[700], glb[760];
  snprintf(empty, sizeof(empty), "%s/cli-empty", g_fx.dir);
  assert_int_equal(mkdir(empty, 0755), 0);
  snprintf(glb, sizeof(glb), "%s/x.glb", empty);
  snprintf(cmd, sizeof(cmd), "%s gltf %s --model %s/model.yaml -o %s", JAW_CLI_PATH, empty,
           g_fx.run, glb);
  int rc = run(cmd, out, sizeof(out));
  print_message("%s", out);
  assert_int_equal(rc, 1);
  assert_non_null(strstr(out, empty));
  assert_false(file_exists(glb));
  snprintf(cmd, sizeof(cmd), "%s gltf %s --fps x", JAW_CLI_PATH, g_fx.run);
  assert_int_equal(run(cmd, out, sizeof(out)), 2);
  snprintf(cmd, sizeof(cmd), "%s gltf %s --maps 0.1", JAW_CLI_PATH, g_fx.run);
  rc = run(cmd, out, sizeof(out));
  print_message("%s", out);
  assert_int_equal(rc, 0);
  snprintf(glb, sizeof(glb), "%s/animation.glb", g_fx.run);
  assert_true(file_exists(glb));
  assert_non_null(strstr(out, "contact map at 0.100 s"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_export_run),
      cmocka_unit_test(test_options),
      cmocka_unit_test(test_bad_input),
      cmocka_unit_test(test_cli),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
