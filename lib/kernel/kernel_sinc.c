/*
 * kernel_sinc.c - the Kaiser-windowed sinc kernels `sinc` and `sinc-best`
 * (doc/DESIGN.md, "The sinc kernels" and "Two stages").
 *
 * Up to a width of the design's w_max (8) an output is made in two stages
 * (below, and lib/stream/two_stage.c): this file designs stage A's taps for
 * a width and builds stage B's table. Wider outputs (a speed above 8) are
 * the one-stage sum over
 *
 *   K(x) = 2 fc sinc(2 fc x) I0(beta sqrt(1 - (x/S)^2)) / I0(beta),  |x| < S
 *
 * in units of the kernel's x = (i - p) / w: the stopband starts at 0.5
 * cycles per unit, the output's Nyquist, so nothing folds back; the cutoff
 * fc sits in the middle of the transition band between the passband edge
 * (0.45 / 0.475: 0.9 / 0.95 of Nyquist) and 0.5. K is a table of cubics,
 * one per sub-interval of width 1/sub, through K at t = 0, 1/3, 2/3 and 1
 * of it (exact at the ends, so the pieces join), within -160 dB of K's
 * peak (32 sub-intervals for sinc, 64 for sinc-best; the kernel tests
 * measure it):
 *   pos = (x + S) * sub,  j = floor(pos),  t = pos - j,
 *   K = c0 + t (c1 + t (c2 + t c3))  of sub-interval j mod sub of unit j / sub.
 */
#include <math.h>
#include <stdlib.h>

#include "kernel.h"

#define PI 3.14159265358979323846

typedef struct sinc_design {
    int half;           /* S: half-width in units                         */
    double beta;        /* Kaiser's shape                                 */
    double cutoff;      /* fc, cycles per unit                            */
    int sub_shift;      /* log2 of the sub-intervals per unit              */
} sinc_design;

static const sinc_design design_sinc = { 82, 12.8, 0.475, 5 };
static const sinc_design design_best = { 192, 14.8, 0.4875, 6 };

#define I0_TERMS 64

/* I0(z), the modified Bessel function of order 0, by its power series in
 * q = z^2 / 4: sum q^k / (k!)^2. For q >= 0 every term is positive, so
 * no cancellation; 64 terms reach 1e-17 for z <= 30. q < 0 (z imaginary:
 * J0 of |z|) does not occur here. inv_k2[k] =
 * 1 / k^2, so that the loop has no division. */
static double bessel_i0q(double q, const double *inv_k2)
{
    double term = 1.0, sum = 1.0;
    int k;
    for (k = 1; k < I0_TERMS && fabs(term) > 1e-17 * fabs(sum); k++) {
        term *= q * inv_k2[k];
        sum += term;
    }
    return sum;
}

static double bessel_i0(double z, const double *inv_k2)
{
    return bessel_i0q(0.25 * z * z, inv_k2);
}

static void inverse_squares(double *inv_k2)
{
    int g;
    for (g = 1; g < I0_TERMS; g++)
        inv_k2[g] = 1.0 / ((double)g * (double)g);
    inv_k2[0] = 0.0;
}

/* Kaiser's beta for an attenuation of a dB (above 50). */
static double beta_of(double a)
{
    return 0.1102 * (a - 8.7);
}

/* sinc(x) sin(pi x) / (pi x) times the Kaiser window of half-width m at
 * x, i0_beta = I0(beta). */
static double windowed_sinc(double x, double fc, double m, double beta, double i0_beta,
                            const double *inv_k2)
{
    double r = x / m, win = 1.0 - r * r, y = 2.0 * fc * x;
    if (!(win > 0.0))
        win = 0.0;
    win = bessel_i0(beta * sqrt(win), inv_k2) / i0_beta;
    return 2.0 * fc * (y == 0.0 ? 1.0 : sin(PI * y) / (PI * y)) * win;
}

/* K(x) of a direct design (the outputs wider than the two stages serve). */
static double kaiser_sinc(const sinc_design *d, double x, double i0_beta, const double *inv_k2)
{
    return windowed_sinc(x, d->cutoff, (double)d->half, d->beta, i0_beta, inv_k2);
}

static int sinc_build(kernel *k, const sinc_design *d)
{
    size_t units = 2 * (size_t)d->half, sub = (size_t)1 << d->sub_shift, u, s, g;
    /* K on the grid of thirds of the sub-intervals, x_g = -S + g / (3 sub):
     * the cubics' nodes, shared by neighbouring pieces; K is even, so half
     * of it is computed and mirrored (which makes the table even too) */
    size_t G = units * sub * 3;
    double inv_k2[I0_TERMS], i0_beta, *y;
    if (k->d->support != (double)d->half)
        return RP_ERR_INTERNAL; /* the descriptor and the design disagree */
    inverse_squares(inv_k2);
    i0_beta = bessel_i0(d->beta, inv_k2);
    y = malloc((G + 1) * sizeof *y);
    k->table = malloc(units * sub * 4 * sizeof(double));
    k->by_sub = malloc((units * sub + 1) * 4 * sizeof(double));
    if (!y || !k->table || !k->by_sub) {
        free(y);
        return RP_ERR_NOMEM;
    }
    for (g = 0; g <= G / 2; g++)
        y[g] = y[G - g] = kaiser_sinc(d, -(double)d->half + (double)g / (double)(3 * sub),
                                      i0_beta, inv_k2);
    k->units = units;
    k->sub = (int)sub;
    k->sub_shift = d->sub_shift;
    k->half = d->half;
    k->scale = (double)sub;
    k->limit = (double)(units * sub);
    for (u = 0; u < units; u++)
        for (s = 0; s < sub; s++) {
            double *c = k->table + (s * 4) * units + u;
            rpi_cubic_through(y + 3 * (u * sub + s), c, units);
            for (g = 0; g < 4; g++)
                k->by_sub[4 * (u * sub + s) + g] = c[g * units];
        }
    for (g = 0; g < 4; g++)
        k->by_sub[4 * units * sub + g] = 0.0;   /* the zero piece (kernel.h) */
    free(y);
    return RP_OK;
}

/* The two stages' designs (doc/DESIGN.md, "Two stages": the figures they
 * were chosen by): stage A 165 / 175 dB with the passband to 0.9 / 0.95
 * of the output's Nyquist, stage B 24 / 26 taps. */
static const rpi_two_design two_sinc = { 165.0, 0.9, 12, 0.4875, 165.0, 5, 8.0 };
static const rpi_two_design two_best = { 175.0, 0.95, 13, 0.5, 175.0, 6, 8.0 };

/* ---- the two stages (doc/DESIGN.md, "Two stages") ---------------------
 *
 * Outputs up to the design's w_max are not summed over K at all: stage A
 * turns the input into a signal z at 2 / D samples an input frame (a
 * half-band 2x oversampler at w <= 1, and for wider outputs a low-pass at
 * the output's Nyquist, decimated by D, a power of 2 no larger than w),
 * and stage B, a short Kaiser sinc of 2 b_half taps that is never
 * stretched, reads z at the output's exact position. Here: stage A's taps
 * for a width, and stage B's table. */

typedef struct two_params {
    rpi_two_design two;
    double a_beta, b_beta;
} two_params;

long long rpi_two_half(const kernel *k, double w, int up)
{
    const rpi_two_design *d = k->d->two;
    /* the transition, cycles a sample at `up` samples an input frame:
     * from the passband edge to the output's Nyquist, 0.5 / w */
    double delta = (1.0 - d->a_pass) * 0.5 / (w * (double)up);
    double len = (d->a_db - 8.0) / (2.285 * 2.0 * PI * delta);
    return (long long)ceil(len / 2.0) + 1;
}

long long rpi_two_stage_a(const kernel *k, double w, int up, double *taps)
{
    const rpi_two_design *d = k->d->two;
    long long m = rpi_two_half(k, w, up), n;
    double inv_k2[I0_TERMS], beta = beta_of(d->a_db), i0_beta;
    double fc = (1.0 + d->a_pass) / 2.0 * 0.5 / (w * (double)up);
    int ph;
    inverse_squares(inv_k2);
    i0_beta = bessel_i0(beta, inv_k2);
    for (n = -m; n <= m; n++)
        taps[n + m] = (double)up * windowed_sinc((double)n, fc, (double)m, beta, i0_beta,
                                                 inv_k2);
    /* each of the `up` phases sums to 1: a constant stays that constant
     * through the stage, at every place of the oversampled grid */
    for (ph = 0; ph < up; ph++) {
        long double sum = 0;
        for (n = -m; n <= m; n++)
            if (((n % up) + up) % up == ph)
                sum += taps[n + m];
        for (n = -m; n <= m; n++)
            if (((n % up) + up) % up == ph)
                taps[n + m] = (double)((long double)taps[n + m] / sum);
    }
    return m;
}

/* Stage B's table: for the fraction f of an output's place in z, in cell
 * s = floor(f sub) at u = f sub - s, tap t's weight B(f + S_B - 1 - t) is
 * the cubic btab[(s * 4 + c) * T + t] in u (c the power), through B at
 * u = 0, 1/3, 2/3, 1; bsum[s * 4 + c] the same cubic of the cell's sum of
 * weights (the taps' coefficients summed), so that an output's weight sum
 * is one more Horner step. RP_OK or RP_ERR_NOMEM. */
static int two_build(kernel *k)
{
    const rpi_two_design *d = k->d->two;
    size_t T = 2 * (size_t)d->b_half, sub = (size_t)1 << d->b_sub_shift, s, t, g, c;
    double inv_k2[I0_TERMS], beta = beta_of(d->b_db), i0_beta;
    inverse_squares(inv_k2);
    i0_beta = bessel_i0(beta, inv_k2);
    k->btab = malloc(sub * 4 * T * sizeof(double));
    k->bsum = malloc(sub * 4 * sizeof(double));
    if (!k->btab || !k->bsum)
        return RP_ERR_NOMEM;
    for (s = 0; s < sub; s++) {
        for (t = 0; t < T; t++) {
            double v[4];
            for (g = 0; g < 4; g++) {
                double dist = ((double)s + (double)g / 3.0) / (double)sub +
                              (double)d->b_half - 1.0 - (double)t;
                v[g] = fabs(dist) < (double)d->b_half
                           ? windowed_sinc(dist, d->b_cutoff, (double)d->b_half, beta, i0_beta,
                                           inv_k2)
                           : 0.0;
            }
            rpi_cubic_through(v, k->btab + s * 4 * T + t, T);
        }
        for (c = 0; c < 4; c++) {
            long double sum = 0;
            for (t = 0; t < T; t++)
                sum += k->btab[(s * 4 + c) * T + t];
            k->bsum[s * 4 + c] = (double)sum;
        }
    }
    k->btaps = (int)T;
    k->bsub = (int)sub;
    k->bscale = (double)sub;
    return RP_OK;
}

static int init_sinc(kernel *k)
{
    int rc = sinc_build(k, &design_sinc);
    return rc == RP_OK ? two_build(k) : rc;
}

static int init_best(kernel *k)
{
    int rc = sinc_build(k, &design_best);
    return rc == RP_OK ? two_build(k) : rc;
}

/* The weight function of both: see the top of this file. */
static double sinc_weight(const kernel *k, double x)
{
    double pos = (x + k->half) * k->scale, t;
    long long j;
    const double *c;
    if (!(pos >= 0.0) || pos >= k->limit)
        return 0.0;
    j = (long long)pos;
    t = pos - (double)j;
    c = k->table + ((size_t)(j & (k->sub - 1)) * 4) * k->units + (size_t)(j >> k->sub_shift);
    return c[0] + t * (c[k->units] + t * (c[2 * k->units] + t * c[3 * k->units]));
}

const kernel_desc rpi_kernel_sinc = {
    RP_KERNEL_SINC, "sinc", "Kaiser sinc in two stages, passband to 0.9 of Nyquist: audio",
    RPI_FAMILY_TABLE, 82.0, 16, init_sinc, sinc_weight, &two_sinc
};
const kernel_desc rpi_kernel_sinc_best = {
    RP_KERNEL_SINC_BEST, "sinc-best", "Kaiser sinc in two stages, passband to 0.95: mastering",
    RPI_FAMILY_TABLE, 192.0, 16, init_best, sinc_weight, &two_best
};
