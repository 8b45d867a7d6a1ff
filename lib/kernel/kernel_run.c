/*
 * kernel_run.c - the weight of a long run of taps in one step (doc/DESIGN.md,
 * "Held ends").
 *
 * Every tap past an end of the input weighs the same held frame, so a sum
 * needs only their total weight. Tap by tap that costs one evaluation a tap,
 * and a steep curve makes the kernel as wide as it likes: at w = 1e9 the
 * taps before frame 0 of one output number billions. Here the total of
 * K(x0 + m dx), m = 0 .. n-1, costs one step per piece of K's cubics, not
 * one per tap: a bound that depends on the kernel alone.
 *
 * Each kernel has its weight as cubics in t on `sub` pieces of each unit
 * of x + S (kernel.h, `by_sub`): the sinc kernels' own table, and for the
 * others a table built here at the stream's start from their weight
 * function (the tent's and Keys' pieces are polynomials of degree 3 or
 * less on the unit intervals, so their tables are exact; Lanczos-3's
 * cubics are within 2e-10 of its formula). Over one piece the taps are an
 * arithmetic progression in t, and the sum of a cubic over a progression
 * centred on its middle t_c is exact in closed form:
 *     sum_q P(t_c + e_q d) = c P(t_c) + P''(t_c) / 2 d^2 sum_q e_q^2,
 * the odd powers of the symmetric offsets e_q cancelling, sum e_q^2 =
 * c (c^2 - 1) / 12.
 */
#include <math.h>
#include <stdlib.h>

#include "kernel.h"

void rpi_cubic_through(const double *v, double *c, size_t stride)
{
    long double d1 = (long double)v[1] - v[0];
    long double d2 = (long double)v[2] - 2.0L * v[1] + v[0];
    long double d3 = (long double)v[3] - 3.0L * v[2] + 3.0L * v[1] - v[0];
    c[0] = v[0];
    c[stride] = (double)(3.0L * (d1 - d2 / 2.0L + d3 / 3.0L));
    c[2 * stride] = (double)(9.0L * (d2 / 2.0L - d3 / 2.0L));
    c[3 * stride] = (double)(27.0L * (d3 / 6.0L));
}

/* Pieces per unit for a kernel without a table of its own: the tent and
 * Keys are polynomials on the unit intervals (one piece each); a smooth
 * formula gets 64 (a cubic's error falls as the piece's width^4). */
static int run_pieces(const kernel_desc *d)
{
    return d->family == RPI_FAMILY_TABLE ? 64 : 1;
}

int rpi_kernel_run_table(kernel *k)
{
    const kernel_desc *d = k->d;
    size_t units, sub, j, g;
    double S = d->support;
    if (k->by_sub)
        return RP_OK;   /* the kernel's own (kernel_sinc.c) */
    if (S != floor(S) || S < 1.0 || S > 4096.0)
        return RP_ERR_INTERNAL; /* the pieces start on whole units */
    units = 2 * (size_t)S;
    sub = (size_t)run_pieces(d);
    k->by_sub = malloc((units * sub + 1) * 4 * sizeof(double));
    if (!k->by_sub)
        return RP_ERR_NOMEM;
    for (j = 0; j < units * sub; j++) {
        double v[4];
        for (g = 0; g < 4; g++)
            v[g] = kernel_weight(k, -S + ((double)j + (double)g / 3.0) / (double)sub);
        rpi_cubic_through(v, k->by_sub + 4 * j, 1);
    }
    for (g = 0; g < 4; g++)
        k->by_sub[4 * units * sub + g] = 0.0;
    k->units = units;
    k->sub = (int)sub;
    k->half = S;
    k->scale = (double)sub;
    k->limit = (double)(units * sub);
    return RP_OK;
}

/* The first m in [lo, hi + 1] whose place P0 + m D reaches `at`. */
static long long first_at(double P0, double D, double at, long long lo, long long hi)
{
    double m = ceil((at - P0) / D);
    if (!(m > (double)lo))
        return lo;
    if (m > (double)hi)
        return hi + 1;
    return (long long)m;
}

double rpi_kernel_run_sum(const kernel *k, double x0, double dx, long long n)
{
    const double P0 = (x0 + k->half) * k->scale, D = dx * k->scale;
    long long m_lo, m_hi, j, j_end;
    double total = -0.0;
    if (n <= 0 || !(D > 0.0))
        return total;
    /* the taps inside the support: places in [0, limit) */
    m_lo = first_at(P0, D, 0.0, 0, n - 1);
    m_hi = first_at(P0, D, k->limit, 0, n - 1) - 1;
    if (m_lo > m_hi)
        return total;
    j = (long long)floor(P0 + (double)m_lo * D);
    j_end = (long long)floor(P0 + (double)m_hi * D);
    if (j < 0)
        j = 0;
    if (j_end > (long long)k->limit - 1)
        j_end = (long long)k->limit - 1;
    for (; j <= j_end; j++) {
        long long a = first_at(P0, D, (double)j, m_lo, m_hi);
        long long b = first_at(P0, D, (double)(j + 1), m_lo, m_hi) - 1;
        const double *c = k->by_sub + 4 * j;
        double cnt, tc, pc, p2;
        if (a > b)
            continue;
        cnt = (double)(b - a + 1);
        tc = P0 + 0.5 * ((double)a + (double)b) * D - (double)j;
        pc = c[0] + tc * (c[1] + tc * (c[2] + tc * c[3]));
        p2 = 2.0 * c[2] + 6.0 * c[3] * tc;
        total += cnt * pc + 0.5 * p2 * D * D * (cnt * (cnt * cnt - 1.0) / 12.0);
    }
    return total;
}
