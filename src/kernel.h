/*
 * kernel.h - the resampling kernels, as inline functions for the stream's
 * inner loops. K(x) is evaluated at x = (i - p) / w with w = max(1, h):
 * the kernel widens where the signal is compressed (SPEC 4).
 */
#ifndef RP_KERNEL_H
#define RP_KERNEL_H

#include <math.h>
#include "reparam.h"

/* Half-width of a kernel's support in units of w; 0 if not built. */
double rpi_kernel_support(rp_kernel kernel);

/* The tent: linear interpolation at w = 1, the paper's method. */
static inline double rp_tent(double x)
{
    double ax = fabs(x);
    return ax < 1.0 ? 1.0 - ax : 0.0;
}

/* Keys' cubic convolution kernel with a = -0.5 (Catmull-Rom at w = 1):
 * K(0) = 1 and K(+-1) = K(+-2) = 0 exactly, so integer positions give the
 * input sample itself. */
static inline double rp_keys(double x)
{
    double ax = fabs(x);
    if (ax < 1.0)
        return (1.5 * ax - 2.5) * ax * ax + 1.0;
    if (ax < 2.0)
        return ((-0.5 * ax + 2.5) * ax - 4.0) * ax + 2.0;
    return 0.0;
}

/* Keys' four weights at w = 1 for p in [i0, i0 + 1), i0 >= 3: the values
 * rp_keys((double)i - p) has for i = i0-1 .. i0+2, without its branches.
 * For i0 >= 3 each i - p is exact (Sterbenz), so the outer two distances
 * lie in [1, 2] and the inner two in [0, 1], where rp_keys takes these
 * branches (at the ends 1 and 2 both branches give exactly 0). Returns 0
 * when some weight is 0: the caller then takes the general loop, which
 * leaves zeros out of the sum. */
static inline int rp_keys4(double p, long long i0, double *w)
{
    double a0 = fabs((double)(i0 - 1) - p), a1 = fabs((double)i0 - p);
    double a2 = fabs((double)(i0 + 1) - p), a3 = fabs((double)(i0 + 2) - p);
    w[0] = ((-0.5 * a0 + 2.5) * a0 - 4.0) * a0 + 2.0;
    w[1] = (1.5 * a1 - 2.5) * a1 * a1 + 1.0;
    w[2] = (1.5 * a2 - 2.5) * a2 * a2 + 1.0;
    w[3] = ((-0.5 * a3 + 2.5) * a3 - 4.0) * a3 + 2.0;
    return (w[0] != 0.0) & (w[1] != 0.0) & (w[2] != 0.0) & (w[3] != 0.0);
}

#define RP_KEYS4_MAX_I0 4503599627370496LL /* 2^52: i0 and p stay exact */

static inline double rp_kernel_eval(rp_kernel kernel, double x)
{
    return kernel == RP_KERNEL_LINEAR ? rp_tent(x) : rp_keys(x);
}

#endif
