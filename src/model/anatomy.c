/* The anatomical landmarks jawsim knows by name (jawsim/model.h). The teeth are named as in
 * the default anatomy (examples/jaw_default.yaml); left and right are the subject's. */
#include <string.h>

#include "jawsim/model.h"

#define SIDES(stem, body, req, what)                                                               \
  {stem "_left", body, req, what " (left)"}, { stem "_right", body, req, what " (right)" }

static const jaw_anatomical_landmark k_set[] = {
    SIDES("condyle", "mandible", 1,
          "centre of the condylar head, the joint's centre of rotation in occlusion; the model "
          "frame's origin is the midpoint of the two"),
    {"incisal_point", "mandible", 1,
     "lower incisal point: between the incisal edges of the lower central incisors; the model "
     "frame's x axis points from the condylar midpoint towards it"},
    SIDES("first_molar", "mandible", 1,
          "mesiobuccal cusp tip of the lower first molar; with the incisal point it spans the "
          "occlusal plane (the model frame's z is its normal, upward)"),
    {"upper_incisal_point", "skull", 0,
     "upper incisal point: between the incisal edges of the upper central incisors"},
    SIDES("upper_first_molar", "skull", 0, "mesiobuccal cusp tip of the upper first molar"),
    SIDES("gonion", "mandible", 0,
          "gonion: the most inferior, posterior, outward point of the "
          "mandibular angle"),
    SIDES("coronoid", "mandible", 0, "tip of the coronoid process"),
    {"menton", "mandible", 0, "menton: the lowest point of the mandibular symphysis"},
    SIDES("eminence", "skull", 0, "crest of the articular eminence"),
    SIDES("fossa_roof", "skull", 0, "highest point of the glenoid fossa"),
    {"hyoid", "hyoid", 0, "centre of the front of the hyoid body"},
    SIDES("central_incisor", "mandible", 0, "incisal edge midpoint of the lower central incisor"),
    SIDES("lateral_incisor", "mandible", 0, "incisal edge midpoint of the lower lateral incisor"),
    SIDES("canine", "mandible", 0, "cusp tip of the lower canine"),
    SIDES("first_premolar", "mandible", 0, "buccal cusp tip of the lower first premolar"),
    SIDES("second_premolar", "mandible", 0, "buccal cusp tip of the lower second premolar"),
    SIDES("second_molar", "mandible", 0, "mesiobuccal cusp tip of the lower second molar"),
    SIDES("third_molar", "mandible", 0, "mesiobuccal cusp tip of the lower third molar"),
};

const jaw_anatomical_landmark *jaw_anatomical_landmarks(int *count) {
  if (count) *count = (int)(sizeof(k_set) / sizeof(k_set[0]));
  return k_set;
}

const jaw_anatomical_landmark *jaw_anatomical_landmark_find(const char *name) {
  if (!name) return NULL;
  for (size_t i = 0; i < sizeof(k_set) / sizeof(k_set[0]); ++i)
    if (strcmp(k_set[i].name, name) == 0) return &k_set[i];
  return NULL;
}
