/* Name lookups in model descriptions and compiled models; group resolution. */
#include <ctype.h>
#include <string.h>

#include "model/model_internal.h"

/* Index of a body by name in a def. */
int jaw_model_def_find_body(const jaw_model_def *def, const char *name) {
  if (!def || !name) return -1;
  for (int i = 0; i < def->num_bodies && i < JAW_MAX_BODIES; ++i)
    if (strcmp(def->bodies[i].name, name) == 0) return i;
  return -1;
}

/* Index of a landmark by name in a def. */
int jaw_model_def_find_landmark(const jaw_model_def *def, const char *name) {
  if (!def || !name) return -1;
  for (int i = 0; i < def->num_landmarks && i < JAW_MAX_LANDMARKS; ++i)
    if (strcmp(def->landmarks[i].name, name) == 0) return i;
  return -1;
}

/* Index of a muscle by name in a def. */
int jaw_model_def_find_muscle(const jaw_model_def *def, const char *name) {
  if (!def || !name) return -1;
  for (int i = 0; i < def->num_muscles && i < JAW_MAX_MUSCLES; ++i)
    if (strcmp(def->muscles[i].name, name) == 0) return i;
  return -1;
}

/* Index of a group by name in a def. */
int jaw_model_def_find_group(const jaw_model_def *def, const char *name) {
  if (!def || !name) return -1;
  for (int i = 0; i < def->num_groups && i < JAW_MAX_GROUPS; ++i)
    if (strcmp(def->groups[i].name, name) == 0) return i;
  return -1;
}

/* Owning body of a mesh by name (mesh index within the body in *mesh). */
int jaw_model_def_find_mesh(const jaw_model_def *def, const char *name, int *mesh) {
  if (!def || !name) return -1;
  for (int b = 0; b < def->num_bodies && b < JAW_MAX_BODIES; ++b) {
    const jaw_body_def *bd = &def->bodies[b];
    for (int k = 0; k < bd->num_meshes && k < JAW_MAX_BODY_MESHES; ++k) {
      if (strcmp(bd->meshes[k].name, name) == 0) {
        if (mesh) *mesh = k;
        return b;
      }
    }
  }
  return -1;
}

/* Depth-first resolution with an explicit "on the current path" mark. */
static jaw_group_resolve resolve_rec(const jaw_model_def *def, int g, unsigned char *muscles,
                                     unsigned char *on_path, int *bad_group, int *bad_member) {
  const jaw_group_def *gd = &def->groups[g];
  on_path[g] = 1;
  for (int k = 0; k < gd->num_members && k < JAW_MAX_GROUP_MEMBERS; ++k) {
    const char *member = gd->members[k];
    int m = jaw_model_def_find_muscle(def, member);
    if (m >= 0) {
      muscles[m] = 1;
      continue;
    }
    int sub = jaw_model_def_find_group(def, member);
    if (sub < 0) {
      *bad_group = g;
      *bad_member = k;
      return JAW_GROUP_UNKNOWN_MEMBER;
    }
    if (on_path[sub]) {
      *bad_group = g;
      *bad_member = k;
      return JAW_GROUP_CYCLE;
    }
    jaw_group_resolve r = resolve_rec(def, sub, muscles, on_path, bad_group, bad_member);
    if (r != JAW_GROUP_OK) return r;
  }
  on_path[g] = 0;
  return JAW_GROUP_OK;
}

/* Resolve a group (and its sub-groups) into member muscles. */
jaw_group_resolve jaw_model_def_resolve_group(const jaw_model_def *def, int g,
                                              unsigned char *muscles, int *bad_group,
                                              int *bad_member) {
  unsigned char on_path[JAW_MAX_GROUPS];
  int dummy_g = -1, dummy_m = -1;
  if (!bad_group) bad_group = &dummy_g;
  if (!bad_member) bad_member = &dummy_m;
  *bad_group = -1;
  *bad_member = -1;
  if (!def || g < 0 || g >= def->num_groups || g >= JAW_MAX_GROUPS) return JAW_GROUP_UNKNOWN_MEMBER;
  memset(on_path, 0, sizeof(on_path));
  return resolve_rec(def, g, muscles, on_path, bad_group, bad_member);
}

/* Names: [A-Za-z0-9_.-]+, shorter than JAW_NAME_LEN. */
int jaw_model_name_valid(const char *name) {
  if (!name || !name[0]) return 0;
  size_t n = strlen(name);
  if (n >= JAW_NAME_LEN) return 0;
  for (size_t i = 0; i < n; ++i) {
    unsigned char ch = (unsigned char)name[i];
    if (!(isalnum(ch) || ch == '_' || ch == '-' || ch == '.')) return 0;
  }
  return 1;
}

/* Index of a body of a compiled model. */
int jaw_model_find_body(const jaw_model *m, const char *name) {
  return m ? jaw_model_def_find_body(&m->def, name) : -1;
}

/* Index into jaw_model.meshes of a mesh by name. */
int jaw_model_find_mesh(const jaw_model *m, const char *name) {
  if (!m || !name) return -1;
  for (int i = 0; i < m->num_meshes; ++i)
    if (strcmp(m->meshes[i].name, name) == 0) return i;
  return -1;
}

/* Index of a muscle of a compiled model. */
int jaw_model_find_muscle(const jaw_model *m, const char *name) {
  return m ? jaw_model_def_find_muscle(&m->def, name) : -1;
}

/* Index of a landmark of a compiled model. */
int jaw_model_find_landmark(const jaw_model *m, const char *name) {
  return m ? jaw_model_def_find_landmark(&m->def, name) : -1;
}

/* Index of a group of a compiled model. */
int jaw_model_find_group(const jaw_model *m, const char *name) {
  return m ? jaw_model_def_find_group(&m->def, name) : -1;
}
