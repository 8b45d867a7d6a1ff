/*
 * curve.c - closed-form integrals over one linear velocity segment.
 *
 * On a segment where v(s) = va + m (s - a), the output time to cover a
 * source distance d is  t(d) = integral_0^d du / (va + m u)
 *                            = log1p(m d / va) / m,
 * and its inverse is        d(t) = va (expm1(m t)) / m.
 * Written as va t E(m t) and (d/va) L(m d/va) with E(y) = expm1(y)/y and
 * L(x) = log1p(x)/x, both tend to 1 as the slope goes to 0, so a flat or
 * nearly flat segment takes the linear formula without a special case
 * that could jump. log1p and expm1 keep full relative precision for small
 * arguments, where log(1+x) and exp(y)-1 would cancel.
 */
#include <math.h>

#include "expm1.h"
#include "time_map.h"

/* E(y) = expm1(y)/y, 1 at y = 0. Below 1e-300 in magnitude the ratio is 1
 * to double precision and the division could underflow. The exponential
 * is expm1.h's, so that map.c's vector loop gives these same values. */
static double ratio_expm1(double y)
{
    return fabs(y) < 1e-300 ? 1.0 : rpi_expm1(y) / y;
}

static double ratio_log1p(double x)
{
    return fabs(x) < 1e-300 ? 1.0 : log1p(x) / x;
}

double rpi_seg_distance(double va, double m, double t)
{
    return va * t * ratio_expm1(m * t);
}

double rpi_seg_time(double va, double m, double d)
{
    return d / va * ratio_log1p(m * d / va);
}
