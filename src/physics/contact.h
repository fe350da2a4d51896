/* Contact data of a model: for each contact pair, the distance grid of its
 * fixed mesh and the sample points of its moving mesh. Read-only once built. */
#ifndef JAW_PHYSICS_CONTACT_H
#define JAW_PHYSICS_CONTACT_H

#include "jawsim/model.h"
#include "physics/sdf.h"

typedef struct jaw_contact_pair_data {
  jaw_contact_kind kind;
  jaw_sdf *sdf;      /* fixed mesh distance grid, world = model frame */
  int num_points;    /* sample points on the moving mesh */
  double *points_mm; /* 3 * num_points, model frame at rest */
  double friction;   /* Coulomb coefficient */
  double margin_mm;  /* contacts are created at gaps below this */
} jaw_contact_pair_data;

typedef struct jaw_contact_data {
  int num_pairs;
  jaw_contact_pair_data pairs[JAW_MAX_CONTACTS];
  double build_seconds; /* wall time spent building */
} jaw_contact_data;

/* Build grids and sample points for every contact pair of a compiled model. */
jaw_status jaw_contact_data_build(const jaw_model *model, jaw_contact_data **out, jaw_error *err);
void jaw_contact_data_destroy(jaw_contact_data *c);

#endif
