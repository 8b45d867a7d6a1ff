/*
 * smooth.c - the smooth velocity curve (doc/DESIGN.md, "Smooth curves"):
 * a monotone piecewise cubic through the breakpoints (Fritsch-Carlson,
 * the PCHIP of numerical libraries). Each interval is a Hermite cubic
 * whose end slopes keep it monotone between its two values, so the curve
 * never overshoots a breakpoint: v stays inside the range the file gives.
 * Two equal times (a step) end one run of the curve and start the next;
 * at the ends of a run the slope is 0, so the curve joins the held end
 * values smoothly. Breakpoints less than RPI_SMOOTH_MIN_GAP frames apart
 * are joined by a straight line.
 */
#include <math.h>

#include "time_map.h"

/* The slope at breakpoint j of n. A run of the curve ends at the file's
 * ends and at each step (two equal times); its end slopes are 0. Whether
 * j ends a run is known from its neighbours alone: no scan to the nearest
 * step, so that building the map of n breakpoints stays n log n. */
static double slope_at(const double *t, const double *v, size_t n, size_t j)
{
    double h0, h1, d0, d1, w1, w2;
    if (j == 0 || j + 1 >= n || t[j - 1] == t[j] || t[j + 1] == t[j])
        return 0.0;
    h0 = t[j] - t[j - 1];
    h1 = t[j + 1] - t[j];
    d0 = (v[j] - v[j - 1]) / h0;
    d1 = (v[j + 1] - v[j]) / h1;
    if (d0 == 0.0 || d1 == 0.0 || (d0 < 0.0) != (d1 < 0.0))
        return 0.0; /* an extremum or a flat side: the curve turns flat */
    /* the weighted harmonic mean of Fritsch and Butland: inside the
     * Fritsch-Carlson region, so the cubic on each side stays monotone */
    w1 = 2.0 * h1 + h0;
    w2 = h1 + 2.0 * h0;
    return (w1 + w2) / (w1 / d0 + w2 / d1);
}

void rpi_smooth_coeffs(const double *t, const double *v, size_t n, double a, double e,
                       double w[4])
{
    size_t j;
    double H, x, y0, y1, s0, s1, dl, c2, c3;
    (void)e;
    w[1] = w[2] = w[3] = 0.0;
    if (n < 2 || a < t[0] || a >= t[n - 1]) { /* the held ends */
        w[0] = rpi_v_after(t, v, n, a);
        return;
    }
    j = rpi_interval_of(t, n, a); /* the last j with t[j] <= a */
    H = t[j + 1] - t[j];
    y0 = v[j];
    y1 = v[j + 1];
    x = a - t[j];
    if (H < RPI_SMOOTH_MIN_GAP) {
        /* breakpoints closer than the map's precision: a cubic there has
         * coefficients in 1 / H^3, past what a double holds (a fuzzed file
         * had 6e-125 frames), so they are joined by a straight line, or by
         * a step where even its slope overflows */
        dl = (y1 - y0) / H;
        if (isfinite(dl)) {
            w[0] = y0 + x * dl;
            w[1] = dl;
        } else {
            w[0] = y0;
        }
        return;
    }
    s0 = slope_at(t, v, n, j);
    s1 = slope_at(t, v, n, j + 1);
    dl = (y1 - y0) / H;
    c2 = (3.0 * dl - 2.0 * s0 - s1) / H;
    c3 = (s0 + s1 - 2.0 * dl) / (H * H);
    /* the cubic about a (a piece may start inside the interval: at 0 or
     * at the input's end) */
    w[0] = y0 + x * (s0 + x * (c2 + x * c3));
    w[1] = s0 + x * (2.0 * c2 + x * 3.0 * c3);
    w[2] = c2 + x * 3.0 * c3;
    w[3] = c3;
}
