/* Point-triangle geometry. */
#include "core/geom.h"

/* Closest point on triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5). */
jaw_v3 jaw_closest_on_triangle(jaw_v3 p, jaw_v3 a, jaw_v3 b, jaw_v3 c, int *feat) {
  int dummy;
  if (!feat) feat = &dummy;
  jaw_v3 ab = jaw_v3_sub(b, a), ac = jaw_v3_sub(c, a), ap = jaw_v3_sub(p, a);
  double d1 = jaw_v3_dot(ab, ap), d2 = jaw_v3_dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) {
    *feat = JAW_FEAT_A;
    return a;
  }
  jaw_v3 bp = jaw_v3_sub(p, b);
  double d3 = jaw_v3_dot(ab, bp), d4 = jaw_v3_dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) {
    *feat = JAW_FEAT_B;
    return b;
  }
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    double v = d1 / (d1 - d3);
    *feat = JAW_FEAT_AB;
    return jaw_v3_add(a, jaw_v3_scale(ab, v));
  }
  jaw_v3 cp = jaw_v3_sub(p, c);
  double d5 = jaw_v3_dot(ab, cp), d6 = jaw_v3_dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) {
    *feat = JAW_FEAT_C;
    return c;
  }
  double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    double w = d2 / (d2 - d6);
    *feat = JAW_FEAT_CA;
    return jaw_v3_add(a, jaw_v3_scale(ac, w));
  }
  double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    *feat = JAW_FEAT_BC;
    return jaw_v3_add(b, jaw_v3_scale(jaw_v3_sub(c, b), w));
  }
  double denom = 1.0 / (va + vb + vc);
  double v = vb * denom, w = vc * denom;
  *feat = JAW_FEAT_FACE;
  return jaw_v3_add(a, jaw_v3_add(jaw_v3_scale(ab, v), jaw_v3_scale(ac, w)));
}
