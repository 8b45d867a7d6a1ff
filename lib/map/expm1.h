/*
 * expm1.h - exp(y) - 1 without calls or branches, so that the map can
 * evaluate a ramp's positions a vector at a time (map.c). libm's expm1 is
 * a call per output and cost more than the resampling itself.
 *
 * The usual reduction: y = n ln2 + r with n = round(y / ln2), |r| <= ln2/2,
 * ln2 split in a high part with 21 trailing zero bits (so n * LN2_HI is
 * exact) and the rest; expm1(r) by its Taylor series to r^13 (the first
 * term left out is below 1e-17 relative); then
 *     expm1(y) = 2^n expm1(r) + (2^n - 1),
 * where 2^n expm1(r) and 2^n - 1 are exact and the sum rounds once. 2^n is
 * built from its exponent bits. Error about 1 ulp (tests/check_map.c checks
 * it against libm). Valid for |y| <= RPI_EXPM1_MAX; rpi_expm1 hands larger
 * arguments to libm.
 */
#ifndef RPI_EXPM1_H
#define RPI_EXPM1_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#define RPI_EXPM1_MAX 700.0

static inline double rpi_expm1_core(double y)
{
    const double LN2_HI = 6.93147180369123816490e-01; /* 0x3fe62e42fee00000 */
    const double LN2_LO = 1.90821492927058770002e-10;
    const double INV_LN2 = 1.4426950408889634;
    double n = floor(y * INV_LN2 + 0.5);
    double r = (y - n * LN2_HI) - n * LN2_LO;
    double q = 1.6059043836821613e-10;
    double em, s, b;
    uint64_t u;
    q = 2.08767569878681e-09 + r * q;
    q = 2.505210838544172e-08 + r * q;
    q = 2.755731922398589e-07 + r * q;
    q = 2.7557319223985893e-06 + r * q;
    q = 2.48015873015873e-05 + r * q;
    q = 0.0001984126984126984 + r * q;
    q = 0.001388888888888889 + r * q;
    q = 0.008333333333333333 + r * q;
    q = 0.041666666666666664 + r * q;
    q = 0.16666666666666666 + r * q;
    q = 0.5 + r * q;
    em = r + r * r * q;
    /* 2^n: n + 1023 in the low bits of 2^52 + n + 1023, shifted up into
     * the exponent field */
    b = (n + 1023.0) + 4503599627370496.0;
    memcpy(&u, &b, sizeof u);
    u <<= 52;
    memcpy(&s, &u, sizeof s);
    return s * em + (s - 1.0);
}

static inline double rpi_expm1(double y)
{
    return fabs(y) <= RPI_EXPM1_MAX ? rpi_expm1_core(y) : expm1(y);
}

#endif
