/* Private, included by fibre_batch.c once per lane type (hence no include guard): the
 * arithmetic of straight PECK fibres, written once for one fibre (a double) and for several
 * side by side (a GCC vector of doubles), so that both evaluate the same IEEE operations in
 * the same order and give the same bits. Before each inclusion the includer defines
 *   JAW_LANE_FN        the function's name
 *   JAW_LANE_ATTR      its attributes (always_inline; the vector one its target ISA)
 *   JAW_LANE_T         double, or a vector of doubles
 *   JAW_LANE_M         the type of a comparison of two JAW_LANE_T (int, or a vector of
 *                      64-bit integers with all bits set where true)
 *   JAW_LANE_SEL(m, a, b)  a where m, else b (both JAW_LANE_T)
 *   JAW_LANE_SPLAT(x)  a double as JAW_LANE_T
 *   JAW_LANE_LOAD(p)   JAW_LANE_T from consecutive doubles at p
 *   JAW_LANE_SQRT(x)   the square root, correctly rounded
 * and this file undefines them at its end.
 *
 * JAW_LANE_FN(x, tr, fa, fpass, damp, f, n, i, out): the fibres at index i of a run block
 * whose per-fibre arrays (FIELD_* of fibre_batch.c, n doubles each) start at f; tr, fa,
 * fpass, damp the muscle's tendon ratio, activation x maximum force (N), passive maximum (N)
 * and damping (N s/mm). out: length (mm), speed (mm/s) (both 0 where degenerate), share of
 * tension (N), pull on the moving end (mN, world) and its torque about the centre of mass
 * (kg mm^2/s^2); the last four 0 where unusable. */

JAW_LANE_ATTR static inline void JAW_LANE_FN(const jaw_fibre_batch_pose *x, double tr, double fa,
                                             double fpass, double damp, const double *f, size_t n,
                                             size_t i, JAW_LANE_T out[9]) {
  typedef JAW_LANE_T T;
  typedef JAW_LANE_M M;
#define FIELD_AT(k) JAW_LANE_LOAD(f + (size_t)(k)*n + i)
  const T R0 = JAW_LANE_SPLAT(x->R[0]), R1 = JAW_LANE_SPLAT(x->R[1]), R2 = JAW_LANE_SPLAT(x->R[2]),
          R3 = JAW_LANE_SPLAT(x->R[3]), R4 = JAW_LANE_SPLAT(x->R[4]), R5 = JAW_LANE_SPLAT(x->R[5]),
          R6 = JAW_LANE_SPLAT(x->R[6]), R7 = JAW_LANE_SPLAT(x->R[7]), R8 = JAW_LANE_SPLAT(x->R[8]);
  const T px = JAW_LANE_SPLAT(x->p[0]), py = JAW_LANE_SPLAT(x->p[1]), pz = JAW_LANE_SPLAT(x->p[2]);
  const T vx = JAW_LANE_SPLAT(x->v[0]), vy = JAW_LANE_SPLAT(x->v[1]), vz = JAW_LANE_SPLAT(x->v[2]);
  const T wx = JAW_LANE_SPLAT(x->w[0]), wy = JAW_LANE_SPLAT(x->w[1]), wz = JAW_LANE_SPLAT(x->w[2]);
  const T zero = JAW_LANE_SPLAT(0.0), one = JAW_LANE_SPLAT(1.0);
  const T qx = FIELD_AT(FIELD_QX), qy = FIELD_AT(FIELD_QY), qz = FIELD_AT(FIELD_QZ);
  /* the moving end: lever r = R q, position p + r, velocity v + w x r */
  const T rx = R0 * qx + R1 * qy + R2 * qz;
  const T ry = R3 * qx + R4 * qy + R5 * qz;
  const T rz = R6 * qx + R7 * qy + R8 * qz;
  const T Px = px + rx, Py = py + ry, Pz = pz + rz;
  const T Vx = vx + (wy * rz - wz * ry), Vy = vy + (wz * rx - wx * rz),
          Vz = vz + (wx * ry - wy * rx);
  /* length and unit direction from the fixed end */
  const T dx = Px - FIELD_AT(FIELD_SX), dy = Py - FIELD_AT(FIELD_SY), dz = Pz - FIELD_AT(FIELD_SZ);
  const T l = JAW_LANE_SQRT(dx * dx + dy * dy + dz * dz);
  const M long_enough = l > 1e-12;
  const T inv = 1.0 / JAW_LANE_SEL(long_enough, l, one);
  const T ux = JAW_LANE_SEL(long_enough, dx * inv, zero),
          uy = JAW_LANE_SEL(long_enough, dy * inv, zero),
          uz = JAW_LANE_SEL(long_enough, dz * inv, zero);
  const T L = 0.0 + l;
  const T v = 0.0 + (Vx * ux + Vy * uy + Vz * uz);
  /* PECK tension (jaw_peck_force): active window, passive ramp, damping */
  const T lopt = FIELD_AT(FIELD_LOPT), lmax = FIELD_AT(FIELD_LMAX);
  const T y = (L - tr * lopt) * FIELD_AT(FIELD_INV_LF0) - 1.0;
  const T t = JAW_PECK_PI * y, u = t * t, u2 = u * u, u4 = u2 * u2, u8 = u4 * u4;
  const T c = JAW_PECK_COS_SERIES(u, u2, u4, u8);
  const M in_window = (y > JAW_PECK_MIN_STRETCH - 1.0) & (y < JAW_PECK_MAX_STRETCH - 1.0);
  const T fl = JAW_LANE_SEL(in_window, c * c, zero);
  const T fp = JAW_LANE_SEL(L <= lopt, zero,
                            JAW_LANE_SEL(L >= lmax, one, (L - lopt) * FIELD_AT(FIELD_INV_SPAN)));
  const T F = fa * fl + JAW_LANE_SEL(lmax > lopt, fpass * fp, zero) + damp * v;
  const M measured = L > 1e-9; /* else degenerate: counts as 0 */
  const M usable = measured & (L <= DBL_MAX) & (v >= -DBL_MAX) & (v <= DBL_MAX);
  const T Fs = FIELD_AT(FIELD_SHARE) * JAW_LANE_SEL(usable, F, zero);
  /* the pull on the moving end, toward the fixed end, and its torque r x f */
  const T k = Fs * JAW_MN_PER_N;
  const T fx = (0.0 - ux) * k, fy = (0.0 - uy) * k, fz = (0.0 - uz) * k;
  out[0] = JAW_LANE_SEL(measured, L, zero);
  out[1] = JAW_LANE_SEL(measured, v, zero);
  out[2] = Fs;
  out[3] = fx;
  out[4] = fy;
  out[5] = fz;
  out[6] = ry * fz - rz * fy;
  out[7] = rz * fx - rx * fz;
  out[8] = rx * fy - ry * fx;
#undef FIELD_AT
}

#undef JAW_LANE_FN
#undef JAW_LANE_ATTR
#undef JAW_LANE_T
#undef JAW_LANE_M
#undef JAW_LANE_SEL
#undef JAW_LANE_SPLAT
#undef JAW_LANE_LOAD
#undef JAW_LANE_SQRT
