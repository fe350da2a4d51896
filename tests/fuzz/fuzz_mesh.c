/* libFuzzer target: the mesh loader (jawsim's gate in front of assimp,
 * assimp, then welding, clean-up and orientation repair). The input is the
 * whole file; its extension (and with it the gate's checks and assimp's
 * importer) follows its first bytes, as a user's file would be named: "ply"
 * .ply, "OFF" (COFF, NOFF, ...) .off, "v ", "f ", "o " or "#" .obj, anything
 * else .stl (ASCII "solid" or binary). A mesh that loads is analysed and
 * repaired again, as the model compile does. */
#include <stddef.h>
#include <stdint.h>

#include "fuzz_util.h"
#include "jawsim/mesh.h"

/* Do the `size` bytes at `data` start with the string `prefix`? */
static int jaw_fuzz_starts(const unsigned char *data, size_t size, const char *prefix) {
  size_t n = strlen(prefix);
  return size >= n && memcmp(data, prefix, n) == 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *name = "input.stl";
  if (jaw_fuzz_starts(data, size, "ply"))
    name = "input.ply";
  else if (jaw_fuzz_starts(data, size, "OFF") || (size > 3 && memcmp(data + 1, "OFF", 3) == 0) ||
           (size > 4 && memcmp(data + 2, "OFF", 3) == 0))
    name = "input.off";
  else if (jaw_fuzz_starts(data, size, "v ") || jaw_fuzz_starts(data, size, "f ") ||
           jaw_fuzz_starts(data, size, "o ") || jaw_fuzz_starts(data, size, "#"))
    name = "input.obj";
  const char *path = jaw_fuzz_write(name, data, size);
  jaw_mesh_load_def ld = jaw_mesh_load_def_default();
  jaw_mesh *m = NULL;
  jaw_mesh_report rep;
  jaw_error err;
  if (jaw_mesh_load(path, &ld, &m, &rep, NULL, &err) == JAW_STATUS_OK) {
    jaw_mesh_analyze(m, &rep, &err);
    jaw_mesh_repair(m, 1e-3, &rep, &err);
    double lo[3], hi[3];
    jaw_mesh_bounds(m, lo, hi);
    jaw_mesh_destroy(m);
  }
  return 0;
}
