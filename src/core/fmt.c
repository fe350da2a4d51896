/* Fast decimal text of doubles, byte-identical to glibc's snprintf (see fmt.h). */
#include "core/fmt.h"

#include <stdint.h>
#include <string.h>

__extension__ typedef unsigned __int128 fmt_u128;

#define FMT_U128(hi, lo) (((fmt_u128)(hi) << 64) | (fmt_u128)(lo))

/* 5^k, k = 0..32 (5^32 < 2^75, so m 5^k < 2^128 for every m < 2^53). */
static const fmt_u128 fmt_pow5[33] = {
    FMT_U128(0x0u, 0x1u),                  /* 5^0 */
    FMT_U128(0x0u, 0x5u),                  /* 5^1 */
    FMT_U128(0x0u, 0x19u),                 /* 5^2 */
    FMT_U128(0x0u, 0x7du),                 /* 5^3 */
    FMT_U128(0x0u, 0x271u),                /* 5^4 */
    FMT_U128(0x0u, 0xc35u),                /* 5^5 */
    FMT_U128(0x0u, 0x3d09u),               /* 5^6 */
    FMT_U128(0x0u, 0x1312du),              /* 5^7 */
    FMT_U128(0x0u, 0x5f5e1u),              /* 5^8 */
    FMT_U128(0x0u, 0x1dcd65u),             /* 5^9 */
    FMT_U128(0x0u, 0x9502f9u),             /* 5^10 */
    FMT_U128(0x0u, 0x2e90eddu),            /* 5^11 */
    FMT_U128(0x0u, 0xe8d4a51u),            /* 5^12 */
    FMT_U128(0x0u, 0x48c27395u),           /* 5^13 */
    FMT_U128(0x0u, 0x16bcc41e9u),          /* 5^14 */
    FMT_U128(0x0u, 0x71afd498du),          /* 5^15 */
    FMT_U128(0x0u, 0x2386f26fc1u),         /* 5^16 */
    FMT_U128(0x0u, 0xb1a2bc2ec5u),         /* 5^17 */
    FMT_U128(0x0u, 0x3782dace9d9u),        /* 5^18 */
    FMT_U128(0x0u, 0x1158e460913du),       /* 5^19 */
    FMT_U128(0x0u, 0x56bc75e2d631u),       /* 5^20 */
    FMT_U128(0x0u, 0x1b1ae4d6e2ef5u),      /* 5^21 */
    FMT_U128(0x0u, 0x878678326eac9u),      /* 5^22 */
    FMT_U128(0x0u, 0x2a5a058fc295edu),     /* 5^23 */
    FMT_U128(0x0u, 0xd3c21bcecceda1u),     /* 5^24 */
    FMT_U128(0x0u, 0x422ca8b0a00a425u),    /* 5^25 */
    FMT_U128(0x0u, 0x14adf4b7320334b9u),   /* 5^26 */
    FMT_U128(0x0u, 0x6765c793fa10079du),   /* 5^27 */
    FMT_U128(0x2u, 0x4fce5e3e2502611u),    /* 5^28 */
    FMT_U128(0xau, 0x18f07d736b90be55u),   /* 5^29 */
    FMT_U128(0x32u, 0x7cb2734119d3b7a9u),  /* 5^30 */
    FMT_U128(0xfcu, 0x6f7c40458122964du),  /* 5^31 */
    FMT_U128(0x4eeu, 0x2d6d415b85acef81u), /* 5^32 */
};

/* 10^d, d = 0..19 (10^19 < 2^64). */
static const uint64_t fmt_pow10[20] = {UINT64_C(1),
                                       UINT64_C(10),
                                       UINT64_C(100),
                                       UINT64_C(1000),
                                       UINT64_C(10000),
                                       UINT64_C(100000),
                                       UINT64_C(1000000),
                                       UINT64_C(10000000),
                                       UINT64_C(100000000),
                                       UINT64_C(1000000000),
                                       UINT64_C(10000000000),
                                       UINT64_C(100000000000),
                                       UINT64_C(1000000000000),
                                       UINT64_C(10000000000000),
                                       UINT64_C(100000000000000),
                                       UINT64_C(1000000000000000),
                                       UINT64_C(10000000000000000),
                                       UINT64_C(100000000000000000),
                                       UINT64_C(1000000000000000000),
                                       UINT64_C(10000000000000000000)};

/* "00" "01" ... "99": two digits per table entry. */
static const char fmt_digits2[201] =
    "0001020304050607080910111213141516171819202122232425262728293031323334353637383940414243444546"
    "4748495051525354555657585960616263646566676869707172737475767778798081828384858687888990919293"
    "949596979899";

static uint64_t fmt_bits(double x) {
  uint64_t u;
  memcpy(&u, &x, sizeof(u));
  return u;
}

/* v < 10^w in exactly w decimal digits (leading zeros kept) at p; w <= 9 (32-bit arithmetic,
 * cheaper than 64-bit). */
static void fmt_width(char *p, uint32_t v, int w) {
  int i = w;
  while (i >= 2) {
    i -= 2;
    memcpy(p + i, fmt_digits2 + 2 * (v % 100), 2);
    v /= 100;
  }
  if (i) p[0] = (char)('0' + v);
}

/* Decimal digits of v (1..10). */
static int fmt_len32(uint32_t v) {
  int n = 1;
  while (n < 10 && v >= fmt_pow10[n])
    ++n;
  return n;
}

/* v in decimal without leading zeros ("0" for 0) at p; returns the digit count (1..20). */
static int fmt_u64(char *p, uint64_t v) {
  if (v < 1000000000u) {
    int n = fmt_len32((uint32_t)v);
    fmt_width(p, (uint32_t)v, n);
    return n;
  }
  /* v = (hi 10^9 + mid) 10^9 + lo: at most 2 + 9 + 9 digits */
  uint64_t q = v / 1000000000u;
  uint32_t lo = (uint32_t)(v - q * 1000000000u);
  int n;
  if (q < 1000000000u) {
    n = fmt_len32((uint32_t)q);
    fmt_width(p, (uint32_t)q, n);
  } else {
    uint32_t hi = (uint32_t)(q / 1000000000u), mid = (uint32_t)(q - hi * UINT64_C(1000000000));
    n = fmt_len32(hi);
    fmt_width(p, hi, n);
    fmt_width(p + n, mid, 9);
    n += 9;
  }
  fmt_width(p + n, lo, 9);
  return n + 9;
}

int jaw_fmt_fixed(char *buf, double x, int decimals) {
  const int d = decimals < 0                      ? 0
                : decimals > JAW_FMT_MAX_DECIMALS ? JAW_FMT_MAX_DECIMALS
                                                  : decimals;
  const uint64_t u = fmt_bits(x);
  const int bexp = (int)((u >> 52) & 0x7ff);
  /* NaN, infinities and |x| >= 2^64: the integer part would not fit 64 bits */
  if (bexp >= 1023 + 64) return snprintf(buf, JAW_FMT_MAX, "%.*f", d, x);
  uint64_t m = u & ((UINT64_C(1) << 52) - 1);
  int e = -1074; /* x = m 2^e, m < 2^53 */
  if (bexp) m |= UINT64_C(1) << 52, e = bexp - 1075;
  uint64_t ip, fr = 0; /* the rounded x 10^d is ip 10^d + fr, fr < 10^d */
  if (e >= 0) {
    ip = m << e; /* e <= 11: < 2^64, an integer, no decimals to round */
  } else {
    const int s = -e;
    uint64_t f; /* the fraction is f 2^-s, f < 2^s and f < 2^53 */
    if (s < 64)
      ip = m >> s, f = m & ((UINT64_C(1) << s) - 1);
    else
      ip = 0, f = m;
    /* f 10^d < 2^53 2^30 = 2^83: for s >= 84 it is below half a unit and rounds to 0 */
    if (s < 84) {
      const fmt_u128 prod = (fmt_u128)f * fmt_pow10[d];
      uint64_t q = (uint64_t)(prod >> s); /* < 10^d as f < 2^s */
      const fmt_u128 r = prod & (((fmt_u128)1 << s) - 1), half = (fmt_u128)1 << (s - 1);
      /* half to even on the exact remainder; the parity is that of ip 10^d + q */
      const uint64_t odd = d ? (q & 1) : (ip & 1);
      if (r > half || (r == half && odd)) ++q;
      if (q == fmt_pow10[d]) ++ip, q = 0; /* 9.9999996 -> 10.000000 */
      fr = q;
    }
  }
  char *p = buf;
  if (u >> 63) *p++ = '-'; /* -0.0 and negatives that round to zero keep their sign */
  p += fmt_u64(p, ip);
  if (d) {
    *p++ = '.';
    fmt_width(p, (uint32_t)fr, d);
    p += d;
  }
  *p = 0;
  return (int)(p - buf);
}

/* round(m 2^e 10^k), half to even, exactly; UINT64_MAX when outside the exact range (k
 * outside -22..32, a shift beyond 127 bits, a quotient of 64 bits or more), which the caller
 * takes for too many digits and, failing a k in range, ends in snprintf. m < 2^53. */
static uint64_t fmt_scale(uint64_t m, int e, int k) {
  if (k >= 0) {
    if (k > 32) return UINT64_MAX;
    const fmt_u128 P = (fmt_u128)m * fmt_pow5[k]; /* < 2^128; the value is P 2^(e+k) */
    const int sh = e + k;
    if (sh >= 0) {
      if (sh >= 64 || (P >> (64 - sh)) != 0) return UINT64_MAX;
      return (uint64_t)(P << sh);
    }
    const int s = -sh;
    if (s > 127) return UINT64_MAX;
    const fmt_u128 q = P >> s;
    if (q >> 64) return UINT64_MAX;
    const fmt_u128 r = P & (((fmt_u128)1 << s) - 1), half = (fmt_u128)1 << (s - 1);
    uint64_t n = (uint64_t)q;
    if (r > half || (r == half && (n & 1))) ++n;
    return n;
  }
  /* k < 0: the integer m 2^e divided by 10^j */
  if (k < -22 || e < 0 || e + 53 > 128) return UINT64_MAX;
  const int j = -k;
  const fmt_u128 v = (fmt_u128)m << e, p = fmt_pow5[j] << j; /* 10^j = 5^j 2^j < 2^74 */
  const fmt_u128 q = v / p, r = v % p;
  if (q >> 64) return UINT64_MAX;
  uint64_t n = (uint64_t)q;
  if (2 * r > p || (2 * r == p && (n & 1))) ++n;
  return n;
}

int jaw_fmt_g17(char *buf, double x) {
  const uint64_t u = fmt_bits(x);
  const int bexp = (int)((u >> 52) & 0x7ff);
  const uint64_t mant = u & ((UINT64_C(1) << 52) - 1);
  char *p = buf;
  if (bexp == 0 && mant == 0) { /* "0", "-0" */
    if (u >> 63) *p++ = '-';
    *p++ = '0';
    *p = 0;
    return (int)(p - buf);
  }
  const int b = bexp - 1023; /* 2^b <= |x| < 2^(b+1) for a normal x */
  /* subnormals, NaN, infinities, and where m 5^k or m 2^e outgrow 128 bits */
  if (bexp == 0 || bexp == 0x7ff || b < -53 || b > 126)
    return snprintf(buf, JAW_FMT_MAX, "%.17g", x);
  const uint64_t m = mant | (UINT64_C(1) << 52);
  const int e = b - 52;
  /* decimal exponent X: floor(b log10 2) (78913 / 2^18 ~ log10 2) is X or X - 1; the
   * digits decide, so a wrong guess costs time, never exactness */
  int est = b >= 0 ? (b * 78913) >> 18 : -((-b * 78913 + (1 << 18) - 1) >> 18);
  int k = 16 - est; /* N = round(|x| 10^k) has 17 digits: 10^16 <= N < 10^17 */
  uint64_t n = 0;
  for (int tries = 0;; ++tries) {
    if (tries == 4) return snprintf(buf, JAW_FMT_MAX, "%.17g", x);
    n = fmt_scale(m, e, k);
    /* too many digits, or 9.99..e -> 10.0..: one digit fewer (then n >= 10^16) */
    if (n >= fmt_pow10[17])
      --k;
    else if (n < fmt_pow10[16])
      ++k;
    else
      break;
  }
  const int X = 16 - k;
  char dig[17];
  const uint64_t hi = n / 100000000u;
  fmt_width(dig, (uint32_t)hi, 9);
  fmt_width(dig + 9, (uint32_t)(n - hi * 100000000u), 8);
  int nd = 17; /* significant digits without the trailing zeros (dig[0] != '0') */
  while (dig[nd - 1] == '0')
    --nd;
  if (u >> 63) *p++ = '-';
  if (X < -4 || X >= 17) { /* d.ddde+XX */
    *p++ = dig[0];
    if (nd > 1) {
      *p++ = '.';
      memcpy(p, dig + 1, (size_t)(nd - 1));
      p += nd - 1;
    }
    *p++ = 'e';
    *p++ = X < 0 ? '-' : '+';
    const int ax = X < 0 ? -X : X;
    if (ax >= 100) *p++ = (char)('0' + ax / 100);
    memcpy(p, fmt_digits2 + 2 * (ax % 100), 2);
    p += 2;
  } else if (X >= 0) { /* X + 1 integer digits */
    memcpy(p, dig, (size_t)(X + 1));
    p += X + 1;
    if (nd > X + 1) {
      *p++ = '.';
      memcpy(p, dig + X + 1, (size_t)(nd - X - 1));
      p += nd - X - 1;
    }
  } else { /* 0.000ddd */
    *p++ = '0';
    *p++ = '.';
    for (int i = 0; i < -X - 1; ++i)
      *p++ = '0';
    memcpy(p, dig, (size_t)nd);
    p += nd;
  }
  *p = 0;
  return (int)(p - buf);
}

void jaw_fmt_put_fixed(FILE *f, double x, int decimals) {
  char b[JAW_FMT_MAX];
  int n = jaw_fmt_fixed(b, x, decimals);
  fwrite(b, 1, (size_t)n, f);
}

void jaw_fmt_put_g17(FILE *f, double x) {
  char b[JAW_FMT_MAX];
  int n = jaw_fmt_g17(b, x);
  fwrite(b, 1, (size_t)n, f);
}
