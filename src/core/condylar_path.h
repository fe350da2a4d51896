/* Private helpers of the condylar paths (condylar_path.c), shared with the
 * phantom generator; the public path API is in jawsim/condylar_path.h. */
#ifndef JAW_CORE_CONDYLAR_PATH_H
#define JAW_CORE_CONDYLAR_PATH_H

#include "jawsim/condylar_path.h"

/* tan(alpha) of an inclination in degrees (the one expression every path uses). */
double jaw_path_tan_deg(double alpha_deg);

/* The phantom's smoothed slope profile with T = tan(alpha) (see
 * JAW_CONDYLAR_PATH_KIND_PHANTOM in jawsim/condylar_path.h): Z(s), mm; dz, ddz may be NULL. */
double jaw_path_phantom_profile(double T, double x_ats, double x_atc, double s_mm, double *dz,
                                double *ddz);

/* The path's contact constraints at the point (X, Z) of the path frame: 1,
 * or 2 where a mirrored posterior wall meets a descending path at a ridge
 * (both hold at once). Each has a signed gap (mm, > 0 free), the nearest path
 * point foot (X, Z) and the unit normal (X, Z) into the free side; the
 * smallest gap is the path distance (jaw_condylar_path_distance). */
int jaw_path_constraints(const jaw_condylar_path_def *p, double x_mm, double z_mm, double gap[2],
                         double foot[2][2], double normal[2][2]);

/* jaw_condylar_path_distance from the constraints jaw_path_constraints found at (X, Z) (nc
 * of them): the signed distance, mm, and where foot and normal are not NULL the nearest
 * path point and the normal there. */
double jaw_path_distance_of(int nc, const double gap[2], const double foot_in[2][2],
                            const double normal_in[2][2], double x_mm, double z_mm, double foot[2],
                            double normal[2]);

#endif
