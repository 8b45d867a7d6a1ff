/*
 * two_stage.c - the sinc kernels' outputs of width up to the design's w_max
 * in two stages (doc/DESIGN.md, "Two stages").
 *
 * Stage A turns the input x into a signal z at r = up / dec samples an input
 * frame: at w <= 1 a 2x oversampler whose stopband is the input's Nyquist
 * (up = 2, dec = 1), for wider outputs a low-pass at the output's Nyquist
 * 0.5 / w, decimated so that z keeps at least 2 samples an output frame's
 * band (D = 2^floor(log2 w) as a 2x grid: up = 2, dec = 1 below w = 2;
 * up = 1, dec = D / 2 above). Its taps come from the kernel
 * (rpi_two_stage_a). It runs by overlap-save FFT on blocks at absolute
 * places: block b gives z[b lz .. (b + 1) lz - 1] from the input frames
 * i0(b) .. i0(b) + f_in - 1, held beyond the ends, so z is a function of
 * the input alone, whatever the caller's blocks, threads or ranges, and a
 * channel's z of its samples alone (each channel through real transforms
 * of its own, their pairs of samples through complex ones of half the
 * size), whatever travels with it.
 *
 * Stage B reads z at the output's exact place zpos = p r through 2 b_half
 * taps of a short Kaiser sinc that is never stretched (the kernel's table
 * of cubics by cell of the fraction), normalized by the weights' sum from
 * the table's own row sums; taps summed in 4 lanes by tap index, combined
 * (l0 + l1) + (l2 + l3).
 *
 * Which filter: an output of width w = max(1, |h|) on a piece of constant
 * speed reads the filter designed for its w; elsewhere (ramps, an LFO) it
 * blends the filters of the two points of the grid around w, y0 + alpha
 * (y1 - y0) with alpha linear in w, the grid being 1.03^n, the map's
 * constant widths and w_max: so the response moves with w without a step,
 * and where a ramp meets a constant piece the blend is that piece's
 * filter. A few filters are kept with their last two blocks (SLOTS) and
 * more designs (DESIGNS, a ramp coming back to its widths); another is
 * designed when an output needs it.
 *
 * Where a ramp is so steep that w crosses a cell of the grid in fewer than
 * STEEP_OUTPUTS outputs (a ramp of a few hundred frames: motion capture's
 * rates), a filter's blocks would serve a few outputs each: those outputs
 * take the gathered sum over K instead (rpi_two_takes, from w and the next
 * output's w, so a function of the map). Measured on the bench's random
 * ramp: 64 channels at 120 Hz 1.9 -> 17 M samples/s, 48 kHz audio the
 * same speed as with no such rule (its ramps are thousands of outputs a
 * cell).
 *
 * This file: the widths (which filters an output reads), their geometry,
 * making and freeing. Stage A's designs and blocks are two_stage_a.c,
 * stage B and the stream's loop two_stage_b.c; what they share,
 * two_stage_impl.h.
 */
#include <limits.h>
#include <math.h>
#include <stdlib.h>

#include "simd.h"
#include "time_map.h"
#include "two_stage_impl.h"

static size_t pow2_at_least(size_t n)
{
    size_t p = 1;
    while (p < n)
        p *= 2;
    return p;
}

void rpi_two_geo_of(const rpi_two *t, double w, geo *g)
{
    long long step;
    int D = 1;
    while (D < 64 && 2.0 * D <= w)
        D *= 2;
    g->up = D == 1 ? 2 : 1;
    g->dec = D == 1 ? 1 : D / 2;
    g->m = rpi_two_half(t->k, w, g->up);
    /* the first output of a block sits at mh: a whole number of z
     * samples (dec), and at an even place on the 2x grid */
    step = g->up == 2 ? 2 : g->dec;
    g->mh = (g->m + step - 1) / step * step;
    g->f_f = pow2_at_least((size_t)(3 * (2 * g->mh + 1)));
    if (g->f_f < 256)
        g->f_f = 256;
    g->f_in = g->f_f / (size_t)g->up;
    g->lz = ((long long)g->f_f - 1 - 2 * g->mh) / g->dec + 1;
    if (g->up == 2)
        g->lz &= ~1LL;
    g->inv_lz = 1.0 / (double)g->lz;
}

/* The geometry of width w, from the cache. */
static const geo *geo_cached(rpi_two *t, double w)
{
    unsigned i;
    for (i = 0; i < 4; i++)
        if (t->gw[i] == w)
            return &t->gc[i];
    i = t->gnext++ & 3;
    rpi_two_geo_of(t, w, &t->gc[i]);
    t->gw[i] = w;
    return &t->gc[i];
}

/* ---- the widths --------------------------------------------------------- */

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

void rpi_two_plan(const rpi_two *t, double w, two_plan *pl)
{
    size_t lo, hi, i;
    pl->alpha = 0.0;
    if (w <= 1.0) {
        pl->n = 1;
        pl->w[0] = pl->w[1] = 1.0;
        return;
    }
    if (!(w <= t->w_top)) {
        pl->n = 0;
        return;
    }
    for (i = 0; i < t->nflat; i++)
        if (t->flat[i] == w) {
            pl->n = 1;
            pl->w[0] = pl->w[1] = w;
            return;
        }
    /* the grid point at or below w, and the one above */
    lo = 0;
    hi = t->ngrid - 1;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (t->grid[mid] <= w)
            lo = mid;
        else
            hi = mid;
    }
    if (t->grid[lo] == w || lo + 1 >= t->ngrid) {
        pl->n = 1;
        pl->w[0] = pl->w[1] = t->grid[lo];
        return;
    }
    pl->n = 2;
    pl->w[0] = t->grid[lo];
    pl->w[1] = t->grid[lo + 1];
    pl->alpha = (w - pl->w[0]) / (pl->w[1] - pl->w[0]);
}

int rpi_two_takes(const rpi_two *t, double w, double w_next)
{
    if (!(w <= t->w_top))
        return 0;
    if (w <= 1.0 && w_next <= 1.0)
        return 1;   /* one filter below 1: nothing to cross */
    return !(fabs(w_next - w) * STEEP_OUTPUTS > (GRID_STEP - 1.0) * w);
}

/* z's taps of an output at p of filter g: m_first .. m_first + T - 1. */
static long long first_tap(const rpi_two *t, const geo *g, double p)
{
    double zpos = p * (double)g->up / (double)g->dec;
    return (long long)floor(zpos) - t->d->b_half + 1;
}

void rpi_two_span(rpi_two *t, const two_plan *pl, double p, long long *lo, long long *hi)
{
    int i;
    *lo = LLONG_MAX;
    *hi = LLONG_MIN;
    for (i = 0; i < pl->n; i++) {
        const geo *g = geo_cached(t, pl->w[i]);
        long long m0, b0, b1, a, e;
        m0 = first_tap(t, g, p);
        b0 = block_of(g, m0);
        b1 = block_of(g, m0 + t->k->btaps - 1);
        a = block_start(g, b0);
        e = block_start(g, b1) + (long long)g->f_in - 1;
        if (a < *lo)
            *lo = a;
        if (e > *hi)
            *hi = e;
    }
}

long long rpi_two_reach(const rpi_two *t)
{
    return t->reach;
}

long long rpi_two_width(const rpi_two *t)
{
    return t->width;
}

/* ---- making and freeing ------------------------------------------------- */

void rpi_two_free(rpi_two *t)
{
    size_t i;
    if (!t)
        return;
    for (i = 0; i < t->nslot; i++) {
        free(t->slot[i].z[0]);
        free(t->slot[i].z[1]);
    }
    for (i = 0; i < t->ndes; i++) {
        free(t->des[i].h_re);
        free(t->des[i].h_im);
    }
    free(t->grid);
    free(t->tw_re);
    free(t->tw_im);
    free(t->ar);
    free(t->ai);
    free(t->br);
    free(t->bi);
    free(t->taps);
    free(t->rows);
    free(t);
}

int rpi_two_new(rp_stream *st)
{
    const kernel *k = &st->kern;
    const rpi_two_design *d = k->d->two;
    rpi_two *t;
    double w, wmap;
    size_t i, n, f_taps = 0;
    st->two = NULL;
    if (!d)
        return RP_OK;
    t = calloc(1, sizeof *t);
    if (!t)
        return RP_ERR_NOMEM;
    t->k = k;
    t->d = d;
    t->ch = st->ch;
    /* the widths the map can ask: up to its widest step, at most w_max */
    wmap = st->map->h_max > 1.0 && !st->map->no_antialias ? st->map->h_max : 1.0;
    t->w_top = wmap < d->w_max ? wmap : d->w_max;
    t->nflat = rpi_map_flat_steps(st->map, 1.0, t->w_top, t->flat, MAX_FLAT);
    /* the grid: 1.03^n up to w_top, where a blend may need it; a map whose
     * width never changes above 1 (one constant piece) asks 1 and its
     * flat widths alone */
    for (n = 1, w = 1.0; st->map->h_change > 1.0 && w * GRID_STEP < t->w_top; w *= GRID_STEP)
        n++;
    t->grid = malloc((n + 1 + t->nflat) * sizeof *t->grid);
    if (!t->grid) {
        rpi_two_free(t);
        return RP_ERR_NOMEM;
    }
    for (i = 0, w = 1.0; i < n; i++, w *= GRID_STEP)
        t->grid[i] = w;
    if (t->w_top > 1.0 && st->map->h_change > 1.0)
        t->grid[n++] = t->w_top;
    for (i = 0; i < t->nflat; i++)
        t->grid[n++] = t->flat[i];
    qsort(t->grid, n, sizeof *t->grid, cmp_double);
    for (i = 1, t->ngrid = 1; i < n; i++)
        if (t->grid[i] != t->grid[t->ngrid - 1])
            t->grid[t->ngrid++] = t->grid[i];
    /* the largest geometry of any width it may design */
    for (i = 0; i < t->ngrid; i++) {
        geo g;
        long long back, span;
        rpi_two_geo_of(t, t->grid[i], &g);
        if (g.f_f > t->f_max)
            t->f_max = g.f_f;
        if (g.lz > t->lz_max)
            t->lz_max = g.lz;
        if ((size_t)(2 * g.m + 1) > f_taps)
            f_taps = (size_t)(2 * g.m + 1);
        /* a span starts at most a block and the taps before p, and holds
         * two blocks of input */
        back = (g.lz * g.dec + g.mh) / g.up + (long long)d->b_half * g.dec / g.up + 4;
        span = 2 * (long long)g.f_in + (long long)(g.lz * g.dec) / g.up + 8;
        if (back > t->reach)
            t->reach = back;
        if (span > t->width)
            t->width = span;
    }
    t->nslot = t->ngrid < SLOTS ? t->ngrid : SLOTS;
    t->ndes = t->ngrid < DESIGNS ? t->ngrid : DESIGNS;
    t->tw_re = malloc(t->f_max * sizeof(double));
    t->tw_im = malloc(t->f_max * sizeof(double));
    t->ar = malloc(t->f_max * sizeof(double));
    t->ai = malloc(t->f_max * sizeof(double));
    t->br = malloc(t->f_max * sizeof(double));
    t->bi = malloc(t->f_max * sizeof(double));
    t->taps = malloc(f_taps * sizeof(double));
    t->rows = malloc((size_t)k->btaps * (size_t)t->ch * sizeof(double));
    if (!t->tw_re || !t->tw_im || !t->ar || !t->ai || !t->br || !t->bi || !t->taps ||
        !t->rows) {
        rpi_two_free(t);
        return RP_ERR_NOMEM;
    }
    for (i = 0; i < t->nslot; i++) {
        filt *s = &t->slot[i];
        s->z[0] = malloc((size_t)t->lz_max * (size_t)t->ch * sizeof(double));
        s->z[1] = malloc((size_t)t->lz_max * (size_t)t->ch * sizeof(double));
        s->blk[0] = s->blk[1] = NO_BLOCK;
        if (!s->z[0] || !s->z[1]) {
            rpi_two_free(t);
            return RP_ERR_NOMEM;
        }
    }
    for (i = 0; i < t->ndes; i++) {
        t->des[i].h_re = malloc(t->f_max * sizeof(double));
        t->des[i].h_im = malloc(t->f_max * sizeof(double));
        if (!t->des[i].h_re || !t->des[i].h_im) {
            rpi_two_free(t);
            return RP_ERR_NOMEM;
        }
    }
    /* the twiddles, by symmetry from the first eighth of the circle (each
     * exactly the mirror of another), so that every table of a size has
     * the same values */
    {
        size_t N = t->f_max, e = N / 8, j;
        for (j = 0; j < N; j++) {
            size_t q = j % (N / 4), o = j / (N / 4);
            double c, s, r, i;
            if (q <= e) {
                double a = 2.0 * 3.14159265358979323846 * (double)q / (double)N;
                c = cos(a);
                s = sin(a);
            } else {
                double a = 2.0 * 3.14159265358979323846 * (double)(N / 4 - q) / (double)N;
                c = sin(a);
                s = cos(a);
            }
            /* exp(-i (q + o N/4) 2 pi / N): each quarter turn takes
             * (re, im) to (im, -re) */
            r = c;
            i = -s;
            while (o-- > 0) {
                double nr = i, ni = -r;
                r = nr;
                i = ni;
            }
            t->tw_re[j] = r;
            t->tw_im[j] = i;
        }
    }
    st->two = t;
    return RP_OK;
}

size_t rpi_two_memory(const rpi_two *t)
{
    if (!t)
        return 0;
    return sizeof *t +
           (t->ndes * 2 * t->f_max + t->nslot * 2 * (size_t)t->lz_max * (size_t)t->ch) *
               sizeof(double) +
           (6 * t->f_max + t->ngrid + (size_t)t->k->btaps * (size_t)t->ch) * sizeof(double);
}
