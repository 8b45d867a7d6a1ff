/*
 * map_smooth.c - tau and its inverse on a piece where the velocity is a
 * cubic (the smooth curve in source and paper mode; doc/DESIGN.md,
 * "Smooth curves"). T(u) = integral_0^u dx / v(a + x) has no closed form
 * worth having, so:
 *
 *   - at build time the piece is cut adaptively into cells on which
 *     8-point Gauss-Legendre is exact to rounding (a cell is accepted when
 *     its two halves agree with it to 1e-15, or to the rounding of v
 *     itself where that is coarser: a cubic from 2093 down to 3e-5 sums
 *     terms of 5000 into 3e-5, and chasing that noise once spent the
 *     65536 cells before the piece's end), and T at every cell's start
 *     is kept, summed with Neumaier's compensation: no rounding piles up
 *     along a long piece;
 *   - T(u) is then that start plus one Gauss-Legendre rule over the rest
 *     of u's cell;
 *   - its inverse, the distance u covered in local output time t, is the
 *     cell found by binary search and a safeguarded Newton iteration in it
 *     (Newton's step is (T(u) - t) v, kept inside the cell's bracket,
 *     bisection where it would leave it).
 *
 * Every value depends only on its argument: positions stay a function of
 * k alone, whatever runs and blocks they are computed in.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>

#include "time_map.h"

#define GL_N 8
#define MAX_DEPTH 48
#define MAX_CELLS 65536 /* a piece's cells at most */

/* 8-point Gauss-Legendre nodes and weights on [-1, 1] */
static const double gl_x[GL_N / 2] = { 0.1834346424956498049394761, 0.5255324099163289858177390,
                                       0.7966664774136267395915539, 0.9602898564975362316835609 };
static const double gl_w[GL_N / 2] = { 0.3626837833783619829651504, 0.3137066458778872873379622,
                                       0.2223810344533744705443560, 0.1012285362903762591525314 };

static inline double v_at(const rpi_piece *pc, double x)
{
    return pc->va + x * (pc->m + x * (pc->c2 + x * pc->c3));
}

/* The relative rounding of 1 / v at x: the cubic's terms' magnitude over
 * its value, times two epsilons. Where the terms do not cancel (their
 * magnitude within 2.27 of v) this is below 1e-15 and the cells are
 * 0.5.1's to the bit. */
static double v_noise(const rpi_piece *pc, double x)
{
    double ax = fabs(x);
    double mag = fabs(pc->va) + ax * (fabs(pc->m) + ax * (fabs(pc->c2) + ax * fabs(pc->c3)));
    return 2.0 * DBL_EPSILON * mag / fabs(v_at(pc, x));
}

/* integral over [x0, x1] of 1 / v */
static double gl(const rpi_piece *pc, double x0, double x1)
{
    double c = 0.5 * (x0 + x1), r = 0.5 * (x1 - x0), s = 0.0;
    int i;
    for (i = 0; i < GL_N / 2; i++)
        s += gl_w[i] * (1.0 / v_at(pc, c - r * gl_x[i]) + 1.0 / v_at(pc, c + r * gl_x[i]));
    return s * r;
}

typedef struct cells {
    double *x, *T;   /* cell starts and T there                        */
    size_t n, cap;
    double sum, comp; /* Neumaier's running sum                          */
    int full;
} cells;

static int push(cells *c, double x)
{
    if (c->n == c->cap) {
        size_t nc = c->cap ? 2 * c->cap : 64;
        double *nx = realloc(c->x, nc * sizeof *nx), *nt;
        if (!nx)
            return -1;
        c->x = nx;
        nt = realloc(c->T, nc * sizeof *nt);
        if (!nt)
            return -1;
        c->T = nt;
        c->cap = nc;
    }
    c->x[c->n] = x;
    c->T[c->n] = c->sum + c->comp;
    c->n++;
    return 0;
}

static void add(cells *c, double v)
{
    double t = c->sum + v;
    if (fabs(c->sum) >= fabs(v))
        c->comp += (c->sum - t) + v;
    else
        c->comp += (v - t) + c->sum;
    c->sum = t;
}

/* Cut [x0, x1] (whole = its rule) until each cell's rule is exact. */
static int refine(const rpi_piece *pc, cells *c, double x0, double x1, double whole, int depth)
{
    double mid = 0.5 * (x0 + x1), left = gl(pc, x0, mid), right = gl(pc, mid, x1);
    double noise = fmax(v_noise(pc, x0), fmax(v_noise(pc, mid), v_noise(pc, x1)));
    if (depth >= MAX_DEPTH || c->n >= MAX_CELLS || mid <= x0 || mid >= x1 ||
        fabs(left + right - whole) <= fmax(1e-15, noise) * fabs(left + right)) {
        if (push(c, x0) < 0)
            return -1;
        add(c, left);
        add(c, right);
        return 0;
    }
    if (refine(pc, c, x0, mid, left, depth + 1) < 0)
        return -1;
    return refine(pc, c, mid, x1, right, depth + 1);
}

int rpi_cubic_table(rpi_piece *pc, double len, double **tab, size_t *ntab)
{
    cells c = { NULL, NULL, 0, 0, 0.0, 0.0, 0 };
    double *t;
    size_t i;
    if (refine(pc, &c, 0.0, len, gl(pc, 0.0, len), 0) < 0 || push(&c, len) < 0) {
        free(c.x);
        free(c.T);
        return RP_ERR_NOMEM;
    }
    t = realloc(*tab, (*ntab + 2 * c.n) * sizeof *t);
    if (!t) {
        free(c.x);
        free(c.T);
        return RP_ERR_NOMEM;
    }
    pc->k0 = *ntab;
    pc->nk = c.n;
    for (i = 0; i < c.n; i++) {
        t[*ntab + i] = c.x[i];
        t[*ntab + c.n + i] = c.T[i];
    }
    *tab = t;
    *ntab += 2 * c.n;
    free(c.x);
    free(c.T);
    return RP_OK;
}

/* The cell of distance u: the last start at or below it. */
double rpi_cubic_time(const rpi_piece *pc, const double *tab, double u)
{
    const double *x = tab + pc->k0, *T = x + pc->nk;
    size_t j;
    if (u <= 0.0)
        return u / pc->va;
    if (u >= x[pc->nk - 1]) /* past the end (rounding): the end's slope */
        return T[pc->nk - 1] + (u - x[pc->nk - 1]) / v_at(pc, x[pc->nk - 1]);
    j = rpi_interval_of(x, pc->nk, u); /* the last knot is the piece's end */
    return T[j] + gl(pc, x[j], u);
}

double rpi_cubic_distance(const rpi_piece *pc, const double *tab, double t)
{
    const double *x = tab + pc->k0, *T = x + pc->nk;
    size_t n = pc->nk, j;
    double a, b, u;
    int it;
    if (t <= 0.0)
        return t * pc->va;
    if (t >= T[n - 1])
        return x[n - 1] + (t - T[n - 1]) * v_at(pc, x[n - 1]);
    j = rpi_interval_of(T, n, t); /* the last cell starting at or below t */
    a = x[j];
    b = x[j + 1];
    u = a + (t - T[j]) * v_at(pc, a);
    if (!(u > a && u < b))
        u = 0.5 * (a + b);
    for (it = 0; it < 60; it++) {
        double f = T[j] + gl(pc, x[j], u) - t, step, nu;
        if (f == 0.0)
            break;
        if (f > 0.0)
            b = u;
        else
            a = u;
        step = f * v_at(pc, u);
        nu = u - step;
        if (!(nu > a && nu < b))
            nu = 0.5 * (a + b); /* Newton would leave the bracket */
        if (nu == u || fabs(nu - u) <= 4e-16 * fabs(u))
            break;
        u = nu;
    }
    return u;
}
