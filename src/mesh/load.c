/* Mesh loading through assimp's C API: import, merge every mesh of the scene
 * with its node transforms, check coordinates, convert units, repair, warn. */
#include <assimp/cimport.h>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/file_open.h"
#include "jawsim/mesh.h"
#include "mesh/mesh_gate.h"
#include "mesh/mesh_internal.h"

/* Defaults: mm, 1e-6 mm weld tolerance, repair on, label = path. */
jaw_mesh_load_def jaw_mesh_load_def_default(void) {
  jaw_mesh_load_def d;
  d.unit = JAW_LENGTH_UNIT_MM;
  d.weld_tolerance_mm = 1e-6;
  d.repair = 1;
  d.label = NULL;
  d.max_triangles = JAW_MESH_DEFAULT_MAX_TRIANGLES;
  d.max_file_mb = JAW_MESH_DEFAULT_MAX_FILE_MB;
  return d;
}

/* Row-major 4x4 affine transform in double (x' = M x, translation in column 3). */
typedef struct mat4 {
  double m[4][4];
} mat4;

/* assimp's float matrix as double. */
static mat4 mat4_from_ai(const struct aiMatrix4x4 *a) {
  mat4 r = {{{a->a1, a->a2, a->a3, a->a4},
             {a->b1, a->b2, a->b3, a->b4},
             {a->c1, a->c2, a->c3, a->c4},
             {a->d1, a->d2, a->d3, a->d4}}};
  return r;
}

/* a * b. */
static mat4 mat4_mul(const mat4 *a, const mat4 *b) {
  mat4 r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      double s = 0;
      for (int k = 0; k < 4; ++k)
        s += a->m[i][k] * b->m[k][j];
      r.m[i][j] = s;
    }
  return r;
}

/* Determinant of the linear 3x3 part (negative: mirroring, winding must flip). */
static double mat4_det3(const mat4 *a) {
  const double(*m)[4] = a->m;
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
         m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

/* Merge state: counting pass (mesh NULL) or filling pass. */
typedef struct merge_ctx {
  const struct aiScene *scene;
  jaw_mesh *mesh; /* NULL while counting */
  long nv, nt;    /* running totals */
  int corrupt;    /* a face index was out of range */
} merge_ctx;

/* Append one aiMesh, transformed by `xf`. Polygons are split into fans here (assimp's own
 * triangulation step aborts the process on some valid large PLY files, issue-tracked
 * upstream); points and lines are dropped. */
static void merge_mesh(merge_ctx *c, const struct aiMesh *am, const mat4 *xf) {
  long base = c->nv;
  if (c->mesh) {
    for (unsigned i = 0; i < am->mNumVertices; ++i) {
      double p[3] = {am->mVertices[i].x, am->mVertices[i].y, am->mVertices[i].z};
      double *q = &c->mesh->vertices[3 * (base + (long)i)];
      for (int k = 0; k < 3; ++k)
        q[k] = xf->m[k][0] * p[0] + xf->m[k][1] * p[1] + xf->m[k][2] * p[2] + xf->m[k][3];
    }
  }
  c->nv += am->mNumVertices;
  int mirror = mat4_det3(xf) < 0;
  for (unsigned f = 0; f < am->mNumFaces; ++f) {
    const struct aiFace *face = &am->mFaces[f];
    if (face->mNumIndices < 3) continue;                   /* points and lines */
    for (unsigned j = 1; j + 1 < face->mNumIndices; ++j) { /* fan (0, j, j + 1) */
      if (c->mesh) {
        unsigned fan[3] = {0, j, j + 1};
        int *t = &c->mesh->triangles[3 * c->nt];
        for (int k = 0; k < 3; ++k) {
          unsigned idx = face->mIndices[fan[mirror && k ? 3 - k : k]];
          if (idx >= am->mNumVertices) {
            c->corrupt = 1;
            idx = 0;
          }
          t[k] = (int)(base + (long)idx);
        }
      }
      c->nt++;
    }
  }
}

/* Depth-first over the node tree, accumulating transforms. */
static void merge_node(merge_ctx *c, const struct aiNode *node, const mat4 *parent, int depth) {
  mat4 local = mat4_from_ai(&node->mTransformation);
  mat4 world = mat4_mul(parent, &local);
  for (unsigned i = 0; i < node->mNumMeshes; ++i)
    if (node->mMeshes[i] < c->scene->mNumMeshes)
      merge_mesh(c, c->scene->mMeshes[node->mMeshes[i]], &world);
  if (depth > 1000) return; /* guard against cyclic or absurd graphs */
  for (unsigned i = 0; i < node->mNumChildren; ++i)
    merge_node(c, node->mChildren[i], &world, depth + 1);
}

/* Walk the whole scene once (meshes referenced by nodes, or all of them if no root). */
static void merge_scene(merge_ctx *c) {
  mat4 id = {{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}};
  c->nv = c->nt = 0;
  if (c->scene->mRootNode)
    merge_node(c, c->scene->mRootNode, &id, 0);
  else
    for (unsigned i = 0; i < c->scene->mNumMeshes; ++i)
      merge_mesh(c, c->scene->mMeshes[i], &id);
}

/* First vertex with a non-finite coordinate over all scene meshes, in mesh order. */
static long scene_find_nonfinite(const struct aiScene *s, double xyz[3]) {
  long base = 0;
  for (unsigned mi = 0; mi < s->mNumMeshes; ++mi) {
    const struct aiMesh *am = s->mMeshes[mi];
    for (unsigned i = 0; i < am->mNumVertices; ++i) {
      const struct aiVector3D *v = &am->mVertices[i];
      if (!isfinite(v->x) || !isfinite(v->y) || !isfinite(v->z)) {
        xyz[0] = v->x;
        xyz[1] = v->y;
        xyz[2] = v->z;
        return base + (long)i;
      }
    }
    base += am->mNumVertices;
  }
  return -1;
}

/* Import with assimp: triangulate, strip normals/UVs/colours so vertices join
 * by position, and check coordinates before joining (joining would merge NaN
 * vertices into others silently). Returns the joined scene or NULL + err. */
static const struct aiScene *import_scene(const char *path, const char *label, jaw_status *st,
                                          jaw_error *err) {
  struct aiPropertyStore *props = aiCreatePropertyStore();
  aiSetImportPropertyInteger(props, AI_CONFIG_PP_RVC_FLAGS,
                             aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                 aiComponent_COLORS | aiComponent_TEXCOORDS |
                                 aiComponent_BONEWEIGHTS | aiComponent_ANIMATIONS |
                                 aiComponent_TEXTURES | aiComponent_LIGHTS | aiComponent_CAMERAS);
  const struct aiScene *s =
      aiImportFileExWithProperties(path, aiProcess_RemoveComponent, NULL, props);
  aiReleasePropertyStore(props);
  if (!s) {
    const char *msg = aiGetErrorString();
    if (msg && strncmp(msg, "Unable to open file", 19) == 0)
      *st = jaw_error_set(err, JAW_STATUS_ERR_IO, path, -1, -1, NULL, -1,
                          "cannot read mesh file '%s': %s", path, msg);
    else
      *st = jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, -1, -1, NULL, -1,
                          "cannot read mesh file '%s': %s", path,
                          msg && *msg ? msg : "unknown format");
    return NULL;
  }
  /* assimp's importers can misread a valid file (its binary PLY reader on some large files)
   * and its post-processing then crashes the process: check every face first */
  for (unsigned mi = 0; mi < s->mNumMeshes; ++mi) {
    const struct aiMesh *am = s->mMeshes[mi];
    for (unsigned f = 0; am && f < am->mNumFaces; ++f) {
      const struct aiFace *face = &am->mFaces[f];
      int bad = face->mNumIndices == 0 || !face->mIndices;
      for (unsigned k = 0; !bad && k < face->mNumIndices; ++k)
        bad = face->mIndices[k] >= am->mNumVertices;
      if (bad) {
        *st = jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, -1, -1, NULL, -1,
                            "assimp misread '%s': face %u of mesh %u refers to vertex %u of %u "
                            "(a known assimp fault with some binary PLY files); save the mesh "
                            "as STL or OBJ and load that",
                            path, f, mi, face->mNumIndices ? face->mIndices[0] : 0u,
                            am->mNumVertices);
        aiReleaseImport(s);
        return NULL;
      }
    }
  }
  double raw_xyz[3];
  long raw_bad = scene_find_nonfinite(s, raw_xyz);
  s = aiApplyPostProcessing(s, aiProcess_JoinIdenticalVertices);
  if (!s) {
    *st = jaw_error_set(err, JAW_STATUS_ERR_INTERNAL, path, -1, -1, NULL, -1,
                        "assimp post-processing failed on '%s': %s", path, aiGetErrorString());
    return NULL;
  }
  if (raw_bad >= 0) {
    /* Prefer the index after joining (file order for OBJ/PLY); fall back to the raw one. */
    double xyz[3];
    long bad = scene_find_nonfinite(s, xyz);
    if (bad < 0) {
      bad = raw_bad;
      memcpy(xyz, raw_xyz, sizeof(xyz));
    }
    jaw_error_set(err, JAW_STATUS_ERR_MESH, path, -1, -1, NULL, bad,
                  "%s: vertex %ld has a non-finite coordinate (%g, %g, %g)", label, bad, xyz[0],
                  xyz[1], xyz[2]);
    aiReleaseImport(s);
    *st = JAW_STATUS_ERR_MESH;
    return NULL;
  }
  return s;
}

/* Merge the scene into one mesh in file units. */
static jaw_status scene_to_mesh(const struct aiScene *s, const char *path, const char *label,
                                jaw_mesh **out, jaw_error *err) {
  merge_ctx c = {s, NULL, 0, 0, 0};
  merge_scene(&c);
  if (c.nt == 0)
    return jaw_error_set(err, JAW_STATUS_ERR_MESH, path, -1, -1, NULL, -1,
                         "%s: mesh is empty (no triangles)", label);
  if (c.nv > 0x7fffffffL || 3 * c.nt > 0x7fffffffL)
    return jaw_error_set(err, JAW_STATUS_ERR_MESH, path, -1, -1, NULL, -1, "%s: mesh is too large",
                         label);
  jaw_mesh *m = calloc(1, sizeof(*m));
  if (!m)
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, path, -1, -1, NULL, -1, "%s: out of memory",
                         label);
  m->vertices = malloc(sizeof(double) * 3 * (size_t)(c.nv ? c.nv : 1));
  m->triangles = malloc(sizeof(int) * 3 * (size_t)c.nt);
  if (!m->vertices || !m->triangles) {
    jaw_mesh_destroy(m);
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, path, -1, -1, NULL, -1, "%s: out of memory",
                         label);
  }
  m->num_vertices = (int)c.nv;
  m->num_triangles = (int)c.nt;
  c.mesh = m;
  merge_scene(&c);
  if (c.corrupt) {
    jaw_mesh_destroy(m);
    return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, -1, -1, NULL, -1,
                         "%s: corrupt mesh (face index out of range)", label);
  }
  *out = m;
  return JAW_STATUS_OK;
}

/* Warnings about what the (final) mesh still has wrong and what was fixed. */
static void add_warnings(const char *label, const jaw_mesh_load_def *def, const jaw_mesh_report *r,
                         const jaw_mesh_repair_info *info, int total_triangles, jaw_warnings *w) {
  if (info && info->inconsistent_before > 0)
    jaw_warnings_add(w,
                     "%s: inconsistent triangle orientation (%d edges); reversed %d triangles "
                     "to make it consistent",
                     label, info->inconsistent_before, info->reoriented_triangles);
  if (r->boundary_edges > 0)
    jaw_warnings_add(w, "%s: mesh is open (%d boundary edges)", label, r->boundary_edges);
  if (r->nonmanifold_edges > 0)
    jaw_warnings_add(w, "%s: mesh is non-manifold (%d edges shared by more than two triangles)",
                     label, r->nonmanifold_edges);
  if (r->inconsistent_edges > 0)
    jaw_warnings_add(w, "%s: inconsistent triangle orientation remains on %d edges", label,
                     r->inconsistent_edges);
  if (info && info->reversed_components > 0) {
    if (info->reversed_triangles == total_triangles)
      jaw_warnings_add(w, "%s: mesh was inside out (negative volume); reversed all triangles",
                       label);
    else
      jaw_warnings_add(w, "%s: %d closed parts were inside out; reversed their %d triangles", label,
                       info->reversed_components, info->reversed_triangles);
  }
  if (r->inverted)
    jaw_warnings_add(w, "%s: mesh is inside out (negative volume %g mm^3); not fixed (repair off)",
                     label, r->signed_volume_mm3);
  double d2 = 0;
  for (int k = 0; k < 3; ++k)
    d2 += (r->bbox_max[k] - r->bbox_min[k]) * (r->bbox_max[k] - r->bbox_min[k]);
  double diag = sqrt(d2);
  if (diag < 1.0)
    jaw_warnings_add(w, "%s: bounding box diagonal is only %g mm (jaw anatomy is 5-200 mm); %s",
                     label, diag,
                     def->unit == JAW_LENGTH_UNIT_M ? "looks like the wrong unit"
                                                    : "looks like metres: declare unit: m");
  else if (diag > 2000.0)
    jaw_warnings_add(w,
                     "%s: bounding box diagonal is %g mm (jaw anatomy is 5-200 mm); looks like "
                     "the wrong unit",
                     label, diag);
}

/* Check the file, import, merge, scale, repair (optional), analyse and warn. */
jaw_status jaw_mesh_load(const char *path, const jaw_mesh_load_def *def, jaw_mesh **out,
                         jaw_mesh_report *report, jaw_warnings *warnings, jaw_error *err) {
  if (out) *out = NULL;
  if (report) memset(report, 0, sizeof(*report));
  if (!path || !out)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "mesh load: no path or output");
  jaw_mesh_load_def d = def ? *def : jaw_mesh_load_def_default();
  const char *label = d.label && *d.label ? d.label : path;
  if (d.unit != JAW_LENGTH_UNIT_MM && d.unit != JAW_LENGTH_UNIT_CM && d.unit != JAW_LENGTH_UNIT_M)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, -1, -1, NULL, -1,
                         "%s: invalid length unit %d", label, (int)d.unit);
  if (!(d.weld_tolerance_mm >= 0) || !isfinite(d.weld_tolerance_mm))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, -1, -1, NULL, -1,
                         "%s: weld tolerance must be finite and >= 0 mm, got %g", label,
                         d.weld_tolerance_mm);
  if (!(d.max_triangles > 0 && d.max_triangles <= JAW_MESH_MAX_TRIANGLES_CAP) ||
      !(d.max_file_mb > 0 && d.max_file_mb <= 1e7))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, -1, -1, NULL, -1,
                         "%s: max_triangles must be in (0, %g] and max_file_mb in (0, 1e7], got "
                         "%g and %g",
                         label, JAW_MESH_MAX_TRIANGLES_CAP, d.max_triangles, d.max_file_mb);
  double tri = d.max_triangles, mb = d.max_file_mb;
  jaw_status st =
      jaw_mesh_gate(path, (unsigned long long)(mb * 1048576.0), (unsigned long long)tri, err);
  if (st != JAW_STATUS_OK) return st;
  const struct aiScene *s = import_scene(path, label, &st, err);
  if (!s) return st;
  jaw_mesh *m = NULL;
  st = scene_to_mesh(s, path, label, &m, err);
  aiReleaseImport(s);
  if (st != JAW_STATUS_OK) return st;
  double scale = jaw_length_unit_scale(d.unit);
  for (long i = 0; i < 3L * m->num_vertices; ++i)
    m->vertices[i] *= scale;
  long bad = jaw_mesh_find_nonfinite(m); /* node transforms or scaling can overflow */
  if (bad < 0) {
    for (long i = 0; i < 3L * m->num_vertices && bad < 0; ++i)
      if (fabs(m->vertices[i]) > JAW_MAX_COORD_MM) bad = i / 3;
    if (bad >= 0) {
      const double *v = m->vertices + 3 * bad;
      jaw_error_set(err, JAW_STATUS_ERR_MESH, path, -1, -1, NULL, bad,
                    "%s: vertex %ld at (%g, %g, %g) mm is beyond %g mm of the origin (check the "
                    "file's unit and placement)",
                    label, bad, v[0], v[1], v[2], JAW_MAX_COORD_MM);
      jaw_mesh_destroy(m);
      return JAW_STATUS_ERR_MESH;
    }
  }
  if (bad >= 0) {
    jaw_error_set(err, JAW_STATUS_ERR_MESH, path, -1, -1, NULL, bad,
                  "%s: vertex %ld has a non-finite coordinate after transforms and unit scaling",
                  label, bad);
    jaw_mesh_destroy(m);
    return JAW_STATUS_ERR_MESH;
  }
  jaw_mesh_report r;
  jaw_mesh_repair_info info;
  int have_info = 0;
  if (d.repair) {
    st = jaw_mesh_repair_ex(m, d.weld_tolerance_mm, &r, &info, err);
    if (st != JAW_STATUS_OK) {
      if (err) snprintf(err->file, sizeof(err->file), "%s", path);
      jaw_mesh_destroy(m);
      return st;
    }
    have_info = 1;
    if (m->num_triangles == 0) {
      jaw_mesh_destroy(m);
      return jaw_error_set(err, JAW_STATUS_ERR_MESH, path, -1, -1, NULL, -1,
                           "%s: mesh is empty (all %d triangles are degenerate)", label,
                           r.input_triangles);
    }
    if (r.welded_vertices || r.degenerate_removed || info.unreferenced_removed)
      jaw_log(JAW_LOG_LEVEL_INFO,
              "%s: welded %d vertices (tolerance %g mm), dropped %d degenerate triangles and %d "
              "unused vertices",
              label, r.welded_vertices, d.weld_tolerance_mm, r.degenerate_removed,
              info.unreferenced_removed);
  } else {
    jaw_mesh_analyze(m, &r, NULL); /* out of memory leaves the topology counts at -1 */
  }
  add_warnings(label, &d, &r, have_info ? &info : NULL, m->num_triangles, warnings);
  jaw_log(JAW_LOG_LEVEL_DEBUG, "%s: %d vertices, %d triangles, %d components, volume %g mm^3",
          label, m->num_vertices, m->num_triangles, r.components, r.signed_volume_mm3);
  if (report) *report = r;
  *out = m;
  return JAW_STATUS_OK;
}
