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

static inline double rp_kernel_eval(rp_kernel kernel, double x)
{
    return kernel == RP_KERNEL_LINEAR ? rp_tent(x) : rp_keys(x);
}

#endif
