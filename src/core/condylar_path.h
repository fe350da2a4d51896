/* Private helpers of the condylar paths (condylar_path.c), shared with the
 * phantom generator; the public path API is in jawsim/tmj.h. */
#ifndef JAW_CORE_CONDYLAR_PATH_H
#define JAW_CORE_CONDYLAR_PATH_H

/* tan(alpha) of an inclination in degrees (the one expression every path uses). */
double jaw_path_tan_deg(double alpha_deg);

/* The phantom's smoothed slope profile with T = tan(alpha) (see
 * JAW_PATH_PHANTOM in jawsim/tmj.h): Z(s), mm; dz, ddz may be NULL. */
double jaw_path_phantom_profile(double T, double x_ats, double x_atc, double s_mm, double *dz,
                                double *ddz);

#endif
