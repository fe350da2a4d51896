/* The one reading of a number from text that jawsim accepts in every file: a plain decimal
 * (optional sign, digits, an optional fraction and exponent), the whole text, finite and
 * representable. Hexadecimal (`0x1`), `inf`, `nan`, leading blanks, trailing characters
 * and values that overflow or underflow a double are refused. */
#ifndef JAW_CORE_NUMBER_H
#define JAW_CORE_NUMBER_H

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>

/* 1 and *out set when s is such a number, else 0 (*out untouched). */
static inline int jaw_number_parse(const char *s, double *out) {
  const char *p = s;
  if (*p == '+' || *p == '-') ++p;
  int digits = 0;
  while (isdigit((unsigned char)*p))
    ++p, ++digits;
  if (*p == '.') {
    ++p;
    while (isdigit((unsigned char)*p))
      ++p, ++digits;
  }
  if (!digits) return 0;
  if (*p == 'e' || *p == 'E') {
    ++p;
    if (*p == '+' || *p == '-') ++p;
    if (!isdigit((unsigned char)*p)) return 0;
    while (isdigit((unsigned char)*p))
      ++p;
  }
  if (*p) return 0;
  char *end = NULL;
  errno = 0;
  double v = strtod(s, &end);
  if (end != p || errno == ERANGE || !isfinite(v)) return 0;
  *out = v;
  return 1;
}

#endif
