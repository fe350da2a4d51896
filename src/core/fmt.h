/* Fast decimal text of doubles, byte for byte what glibc's snprintf writes for "%.*f"
 * (0..9 decimals) and "%.17g" in the default rounding mode and the "C" numeric locale.
 * The result files write tens of numbers per pose; printf's general machinery costs
 * several hundred ns a number, these a few tens.
 *
 * The digits come from the exact binary value x = m 2^e (m < 2^53) with integer
 * arithmetic: the scaled value m 10^k 2^e is split into its integer part and an exact
 * remainder in 128 bits, and rounded half to even on that remainder, as glibc does. Where
 * that is not provably exact (see the ranges below) and for NaN and infinities the text is
 * snprintf's own, so every double gives snprintf's bytes.
 *
 * Fast paths: jaw_fmt_fixed for |x| < 2^64 (about 1.8e19), zero and subnormals included;
 * jaw_fmt_g17 for zero and 2^-53 <= |x| < 2^127 (about 1.1e-16 to 1.7e38). */
#ifndef JAW_CORE_FMT_H
#define JAW_CORE_FMT_H

#include <stdio.h>

/* Bytes a buffer of these functions needs, NUL included: "%.9f" of -DBL_MAX is a sign,
 * 309 integer digits, a point and 9 decimals (320 characters); "%.17g" needs at most 24. */
#define JAW_FMT_MAX 328

/* Most decimals jaw_fmt_fixed takes. */
#define JAW_FMT_MAX_DECIMALS 9

/* Write x with `decimals` digits after the point (0..JAW_FMT_MAX_DECIMALS; no point at
 * 0) into buf, NUL-terminated: the bytes of snprintf(buf, JAW_FMT_MAX, "%.*f", decimals,
 * x), "-0.000000", "inf", "-nan" and the like included. buf holds JAW_FMT_MAX bytes.
 * Returns the length (without the NUL). decimals outside 0..9 are clamped to that range. */
int jaw_fmt_fixed(char *buf, double x, int decimals);

/* Write x with 17 significant digits into buf, NUL-terminated: the bytes of
 * snprintf(buf, JAW_FMT_MAX, "%.17g", x) (fixed notation for decimal exponents -4..16,
 * else d.ddde+XX; trailing zeros and a trailing point removed). 17 digits identify every
 * double: strtod of the text gives x back. buf holds JAW_FMT_MAX bytes. Returns the
 * length (without the NUL). */
int jaw_fmt_g17(char *buf, double x);

/* fwrite of jaw_fmt_fixed's text to f (errors stay in ferror(f), as with fprintf). */
void jaw_fmt_put_fixed(FILE *f, double x, int decimals);

/* fwrite of jaw_fmt_g17's text to f (errors stay in ferror(f), as with fprintf). */
void jaw_fmt_put_g17(FILE *f, double x);

#endif
