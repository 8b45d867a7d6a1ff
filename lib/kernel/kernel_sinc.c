/*
 * kernel_sinc.c - the Kaiser-windowed sinc kernels `sinc` and `sinc-best`
 * (doc/DESIGN.md, "The sinc kernels").
 *
 *   K(x) = 2 fc sinc(2 fc x) I0(beta sqrt(1 - (x/S)^2)) / I0(beta),  |x| < S
 *
 * in units of the kernel's x = (i - p) / w: the stopband starts at 0.5
 * cycles per unit, the output's Nyquist (the input's at w = 1), so nothing
 * folds back. The cutoff fc sits in the middle of the transition band
 * between the passband edge (0.45 / 0.475: 0.9 / 0.95 of Nyquist) and 0.5;
 * S and beta were chosen with a double-precision model of the stream's sum
 * (the figures are in doc/DESIGN.md) and are checked by the quality tests.
 *
 * K is not evaluated per tap: each stream builds a table of cubics, one per
 * sub-interval of width 1/sub, through K at t = 0, 1/3, 2/3 and 1 of it
 * (exact at the ends, so the pieces join). Their error (about 0.04 /
 * sub^4 of K's peak) stays below -160 dB: 32 sub-intervals for sinc, 64 for
 * sinc-best (the kernel tests measure it). The weight is then
 * one Horner step from four table entries:
 *   pos = (x + S) * sub,  j = floor(pos),  t = pos - j,
 *   K = c0 + t (c1 + t (c2 + t c3))  of sub-interval j mod sub of unit j / sub.
 * That is the weight function every path uses; the fast loops compute the
 * same expression (fast_sinc_core.h). The exception, for the outputs of
 * one width w > 1 a stream chooses: the phase table (sinc_phase below,
 * kernel.h, doc/DESIGN.md "The phase table").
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
 * J0 of |z|, the window continued past its ends, see kaiser_sinc) only
 * occurs for small |q| there, where the terms fall fast. inv_k2[k] =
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

/* K(x); with `continued`, the same formula past the support's ends, the
 * window's I0(beta sqrt(1 - r^2)) continued analytically for r^2 > 1 (a
 * smooth function there), where the phase table's cubics need values on
 * both sides of the end (they are cut at the end afterwards). */
static double kaiser_eval(const sinc_design *d, double x, double i0_beta, const double *inv_k2,
                          int continued)
{
    double r = x / d->half, y = 2.0 * d->cutoff * x, s;
    double win = 1.0 - r * r;
    if (win >= 0.0 || !continued) {
        if (win <= 0.0)
            win = 0.0;
        win = bessel_i0(d->beta * sqrt(win), inv_k2) / i0_beta;
    } else {
        double z = d->beta * sqrt(-win);
        win = bessel_i0q(-0.25 * z * z, inv_k2) / i0_beta;
    }
    s = y == 0.0 ? 1.0 : sin(PI * y) / (PI * y);
    return 2.0 * d->cutoff * s * win;
}

static double kaiser_sinc(const sinc_design *d, double x, double i0_beta, const double *inv_k2)
{
    return kaiser_eval(d, x, i0_beta, inv_k2, 0);
}

static void inverse_squares(double *inv_k2)
{
    int g;
    for (g = 1; g < I0_TERMS; g++)
        inv_k2[g] = 1.0 / ((double)g * (double)g);
    inv_k2[0] = 0.0;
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

static int init_sinc(kernel *k)
{
    return sinc_build(k, &design_sinc);
}

static int init_best(kernel *k)
{
    return sinc_build(k, &design_best);
}

/* The phase table of width w (kernel.h, doc/DESIGN.md "The phase
 * table"): for candidate u of an output at p = i0 + f, the weight is
 * K(((u - r) - f) / w), a smooth function of f. Its cubics run on psub
 * cells of f through K's values at their thirds, evaluated by the formula
 * (continued past the support's ends, so that a cell the end crosses is
 * still fitted to a smooth function; the end itself is the support test
 * of rpi_phase_inside). psub = sub / 2^floor(log2 w): a cell of f is
 * 1 / (psub w) of x, no wider than the base table's 1 / sub, so its error
 * is no larger, and the table is at most 2 S sub 2 x 4 doubles at any w. */
static int sinc_phase(kernel *k, const sinc_design *d, double w)
{
    long long r = (long long)ceil(k->d->support * w);
    size_t T = 2 * (size_t)r + 2, P = (size_t)k->sub, G, u, s, g;
    double inv_k2[I0_TERMS], i0_beta, *y;
    while (P > 2 && w >= 2.0 * (double)((size_t)k->sub / P))
        P /= 2;
    G = 3 * P;
    inverse_squares(inv_k2);
    i0_beta = bessel_i0(d->beta, inv_k2);
    free(k->phase);
    k->phase = malloc(T * P * 4 * sizeof(double));
    y = malloc((G + 1) * sizeof *y);
    if (!k->phase || !y) {
        free(y);
        free(k->phase);
        k->phase = NULL;
        return RP_ERR_NOMEM;
    }
    for (u = 0; u < T; u++) {
        for (g = 0; g <= G; g++) {
            double f = (double)g / (double)G;
            y[g] = kaiser_eval(d, (((double)u - (double)r) - f) / w, i0_beta, inv_k2, 1);
        }
        for (s = 0; s < P; s++)
            rpi_cubic_through(y + 3 * s, k->phase + s * 4 * T + u, T);
    }
    free(y);
    k->phase_w = w;
    k->phase_inv_w = 1.0 / w;
    k->phase_r = r;
    k->ptaps = T;
    k->psub = (int)P;
    k->pscale = (double)P;
    return RP_OK;
}

static int phase_sinc(kernel *k, double w)
{
    return sinc_phase(k, &design_sinc, w);
}

static int phase_best(kernel *k, double w)
{
    return sinc_phase(k, &design_best, w);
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
    RP_KERNEL_SINC, "sinc", "Kaiser sinc, 164 taps, passband to 0.9 of Nyquist: audio", RPI_FAMILY_TABLE, 82.0, 16, init_sinc, sinc_weight,
    phase_sinc
};
const kernel_desc rpi_kernel_sinc_best = {
    RP_KERNEL_SINC_BEST, "sinc-best", "Kaiser sinc, 384 taps, passband to 0.95: mastering",
    RPI_FAMILY_TABLE, 192.0, 16, init_best, sinc_weight, phase_best
};
