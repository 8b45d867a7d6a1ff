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
 */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "kernel.h"
#include "simd.h"
#include "stream_impl.h"
#include "time_map.h"
#include "two_stage.h"

#define GRID_STEP 1.03  /* the blends' grid: w a factor of 1.03 apart      */
#define SLOTS 3         /* filters with blocks: the two of a blend, one more */
#define DESIGNS 16      /* designs kept: a ramp comes back to its widths   */
#define MAX_FLAT 64     /* the map's constant widths that get their own   */
#define STEEP_OUTPUTS 128 /* fewer outputs a grid cell: the sum over K     */

/* Where z of a filter of width w lives. */
typedef struct geo {
    int up, dec;        /* z at up / dec samples an input frame           */
    double inv_lz;      /* 1 / lz, for the block of a z sample (block_of)  */
    long long m;        /* the taps' half-length, at up samples a frame   */
    long long mh;       /* m padded: the block's first output is at mh     */
    size_t f_in, f_f;   /* FFT points: the input block; at the filter's rate */
    long long lz;       /* z samples a block                              */
} geo;

/* One design: a width's geometry and its taps' spectrum over f_f points,
 * times 2 / f_f. */
typedef struct design {
    double w;           /* 0 while empty                                   */
    geo g;
    double *h_re, *h_im;
    unsigned long stamp;
} design;

typedef struct filt {
    double w;           /* its width; 0 while empty                       */
    geo g;
    const double *h_re, *h_im; /* its design's spectrum                   */
    long long blk[2];   /* the blocks held                                */
    double *z[2];       /* their z, lz frames of ch values                */
    unsigned long stamp;
} filt;

struct rpi_two {
    const kernel *k;
    const rpi_two_design *d;
    int ch;
    double w_top;       /* the widest width the map asks of the two stages */
    double *grid;       /* 1 = grid[0] < ... = w_top                      */
    size_t ngrid;
    double flat[MAX_FLAT];
    size_t nflat;
    filt slot[SLOTS];
    size_t nslot;
    design des[DESIGNS];
    size_t ndes;
    size_t f_max;       /* the largest FFT, the work arrays' points        */
    long long lz_max, reach, width;
    double *tw_re, *tw_im; /* exp(-2 pi i j / f_max), j < f_max           */
    double *ar, *ai, *br, *bi;
    double *taps;       /* one design's taps                               */
    double *rows;       /* an output's taps' rows, where two blocks hold them */
    unsigned long clock;
    /* the geometries of the widths last asked (a ramp asks a few, a
     * constant speed one): computing one is a design's length */
    double gw[4];
    geo gc[4];
    unsigned gnext;
};

#define NO_BLOCK (-(1LL << 62))

static size_t pow2_at_least(size_t n)
{
    size_t p = 1;
    while (p < n)
        p *= 2;
    return p;
}

static void geo_of(const rpi_two *t, double w, geo *g)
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

/* floor(m / lz) without a division: the reciprocal's guess, corrected. */
static long long block_of(const geo *g, long long m)
{
    long long b = (long long)floor((double)m * g->inv_lz);
    if (b * g->lz > m)
        b--;
    else if ((b + 1) * g->lz <= m)
        b++;
    return b;
}

/* The geometry of width w, from the cache. */
static const geo *geo_cached(rpi_two *t, double w)
{
    unsigned i;
    for (i = 0; i < 4; i++)
        if (t->gw[i] == w)
            return &t->gc[i];
    i = t->gnext++ & 3;
    geo_of(t, w, &t->gc[i]);
    t->gw[i] = w;
    return &t->gc[i];
}

/* The first input frame of block b. */
static long long block_start(const geo *g, long long b)
{
    /* exact: even on the 2x grid (geo_of); by 2 a shift, not a division */
    long long q = b * g->lz * g->dec - g->mh;
    return g->up == 2 ? q / 2 : q;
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
        geo_of(t, t->grid[i], &g);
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

/* ---- stage A ------------------------------------------------------------ */

static double *fft(const rp_stream *st, size_t n, int inverse, double *re, double *im,
                   double *wre, double *wim)
{
    const rpi_two *t = st->two;
    return rpi_simd_row(st->simd)->fft(n, inverse, re, im, wre, wim, t->tw_re, t->tw_im,
                                       t->f_max);
}

/* The design of width w: kept, or made in the place least lately used. */
static const design *design_of(const rp_stream *st, double w)
{
    rpi_two *t = st->two;
    design *d = NULL;
    size_t i, n, f;
    long long m, j;
    double *r;
    for (i = 0; i < t->ndes; i++)
        if (t->des[i].w == w) {
            t->des[i].stamp = ++t->clock;
            return &t->des[i];
        }
    for (i = 0; i < t->ndes; i++) {
        design *c = &t->des[i];
        if (!d || c->w == 0.0 || (d->w != 0.0 && c->stamp < d->stamp))
            d = c;
    }
    geo_of(t, w, &d->g);
    f = d->g.f_f;
    m = rpi_two_stage_a(t->k, w, d->g.up, t->taps);
    for (n = 0; n < f; n++)
        t->ar[n] = t->ai[n] = 0.0;
    /* over f / 2: the real inverse of half the points (make_block) */
    for (j = -m; j <= m; j++)
        t->ar[(size_t)(j + (long long)f) % f] = t->taps[j + m] * (2.0 / (double)f);
    r = fft(st, f, 0, t->ar, t->ai, t->br, t->bi);
    memcpy(d->h_re, r, f * sizeof(double));
    memcpy(d->h_im, r == t->ar ? t->ai : t->bi, f * sizeof(double));
    d->w = w;
    d->stamp = ++t->clock;
    return d;
}

/* The slot of filter w, given its design if no slot has it (not `keep`,
 * the other filter of the output): its blocks start anew. */
static filt *slot_of(const rp_stream *st, double w, const filt *keep)
{
    rpi_two *t = st->two;
    filt *s = NULL;
    const design *d;
    size_t i;
    for (i = 0; i < t->nslot; i++)
        if (t->slot[i].w == w) {
            s = &t->slot[i];
            s->stamp = ++t->clock;
            return s;
        }
    for (i = 0; i < t->nslot; i++) {
        filt *c = &t->slot[i];
        if (c == keep)
            continue;
        if (!s || c->w == 0.0 || (s->w != 0.0 && c->stamp < s->stamp))
            s = c;
    }
    d = design_of(st, w);
    s->g = d->g;
    s->h_re = d->h_re;
    s->h_im = d->h_im;
    s->w = w;
    s->blk[0] = s->blk[1] = NO_BLOCK;
    s->stamp = ++t->clock;
    return s;
}

/* Input frame i, the ends held; present in the window (the span). */
static const double *frame(const rp_stream *st, long long i)
{
    if (i <= 0)
        return st->x0;
    if (st->N >= 0 && i >= st->N - 1)
        return st->xlast;
    return st->buf + (size_t)(i - st->buf_first) * (size_t)st->ch;
}

/* The spectrum X[0 .. n/2] of n real samples from the transform (zr, zi)
 * of their n/2 pairs (x[2j] + i x[2j+1]) into (xr, xi): with E and O the
 * even and odd samples' transforms, X[k] = E[k] + W^k O[k], W = e^{-2 pi
 * i / n}. */
static void real_unpack(const rpi_two *t, size_t n, const double *zr, const double *zi,
                        double *xr, double *xi)
{
    const size_t h = n / 2, step = t->f_max / n;
    size_t k;
    xr[0] = zr[0] + zi[0];
    xi[0] = 0.0;
    xr[h] = zr[0] - zi[0];
    xi[h] = 0.0;
    for (k = 1; k < h; k++) {
        const double ar = zr[k], ai = zi[k], br = zr[h - k], bi = -zi[h - k];
        const double er = 0.5 * (ar + br), ei = 0.5 * (ai + bi);
        const double or_ = 0.5 * (ai - bi), oi = -0.5 * (ar - br); /* (a - b) / 2i */
        const double wr = t->tw_re[k * step], wi = t->tw_im[k * step];
        xr[k] = er + (or_ * wr - oi * wi);
        xi[k] = ei + (or_ * wi + oi * wr);
    }
}

/* The reverse: the transform (zr, zi) of the n/2 pairs of the real
 * samples whose spectrum is X[0 .. n/2] (Hermitian), E[k] + i O[k] with
 * E[k] = (X[k] + conj X[n/2 - k]) / 2, O[k] = (X[k] - conj X[n/2 - k])
 * conj(W^k) / 2. */
static void real_pack(const rpi_two *t, size_t n, const double *xr, const double *xi, double *zr,
                      double *zi)
{
    const size_t h = n / 2, step = t->f_max / n;
    size_t k;
    for (k = 0; k < h; k++) {
        const double ar = xr[k], ai = xi[k], br = xr[h - k], bi = -xi[h - k];
        const double er = 0.5 * (ar + br), ei = 0.5 * (ai + bi);
        const double dr = 0.5 * (ar - br), di = 0.5 * (ai - bi);
        const double wr = t->tw_re[k * step], wi = -t->tw_im[k * step]; /* conj W^k */
        const double or_ = dr * wr - di * wi, oi = dr * wi + di * wr;
        zr[k] = er - oi;   /* E + i O */
        zi[k] = ei + or_;
    }
}

/* Block b of slot s into z, a channel at a time (a channel's z depends on
 * its samples alone, whatever travels with it): a real transform of the
 * input block (its pairs through a complex one of half the size), the
 * product with the filter's spectrum, the real inverse. */
static void make_block(const rp_stream *st, filt *s, long long b, double *z)
{
    rpi_two *t = st->two;
    const geo *g = &s->g;
    const size_t f_in = g->f_in, nf = g->f_f / (size_t)g->dec, ch = (size_t)t->ch;
    const size_t hin = f_in / 2, hout = nf / 2;
    const long long i0 = block_start(g, b), first = g->mh / g->dec;
    size_t c, j, kk;
    long long m;
    /* the block's frames in the window, none of them held: read in place */
    const int inside = i0 > 0 && i0 >= st->buf_first &&
                       i0 + (long long)f_in <= st->n_recv &&
                       !(st->N >= 0 && i0 + (long long)f_in > st->N - 1);
    for (c = 0; c < ch; c++) {
        double *pr, *pi, *qr, *qi, *yr, *yi;
        if (inside) {
            const double *x = st->buf + (size_t)(i0 - st->buf_first) * ch + c;
            for (j = 0; j < hin; j++) {
                t->ar[j] = x[2 * j * ch];
                t->ai[j] = x[(2 * j + 1) * ch];
            }
        } else {
            for (j = 0; j < hin; j++) {
                t->ar[j] = frame(st, i0 + 2 * (long long)j)[c];
                t->ai[j] = frame(st, i0 + 2 * (long long)j + 1)[c];
            }
        }
        pr = fft(st, hin, 0, t->ar, t->ai, t->br, t->bi);
        pi = pr == t->ar ? t->ai : t->bi;
        qr = pr == t->ar ? t->br : t->ar;
        qi = pr == t->ar ? t->bi : t->ai;
        real_unpack(t, f_in, pr, pi, qr, qi);           /* U[0 .. f_in/2] in q */
        /* the spectrum at the filter's rate (U repeated up times: the
         * input zero-stuffed), times the filter's, folded dec times (the
         * decimated grid), bins 0 .. nf/2 into p */
        if (g->dec == 1 && g->up == 2) {
            /* the common case, the oversampled grid: bins 0 .. f_in of the
             * filter's rate read U at k (to f_in / 2), its mirror (to
             * f_in), and U[0] again at f_in */
            const double *restrict hr = s->h_re, *restrict hi = s->h_im;
            for (kk = 0; kk <= hin; kk++) {
                double xr = qr[kk], xi = qi[kk];
                pr[kk] = 0.0 + (hr[kk] * xr - hi[kk] * xi);
                pi[kk] = 0.0 + (hr[kk] * xi + hi[kk] * xr);
            }
            for (; kk < f_in; kk++) {
                double xr = qr[f_in - kk], xi = -qi[f_in - kk];
                pr[kk] = 0.0 + (hr[kk] * xr - hi[kk] * xi);
                pi[kk] = 0.0 + (hr[kk] * xi + hi[kk] * xr);
            }
            pr[f_in] = 0.0 + (hr[f_in] * qr[0] - hi[f_in] * qi[0]);
            pi[f_in] = 0.0 + (hr[f_in] * qi[0] + hi[f_in] * qr[0]);
        } else {
            for (kk = 0; kk <= hout; kk++) {
                double sr = 0.0, si = 0.0;
                size_t q;
                for (q = 0; q < (size_t)g->dec; q++) {
                    size_t k = kk + q * nf, ki = k & (f_in - 1);
                    double hr = s->h_re[k], hi = s->h_im[k], xr, xi;
                    if (ki <= hin) {
                        xr = qr[ki];
                        xi = qi[ki];
                    } else {
                        xr = qr[f_in - ki];
                        xi = -qi[f_in - ki];
                    }
                    sr += hr * xr - hi * xi;
                    si += hr * xi + hi * xr;
                }
                pr[kk] = sr;
                pi[kk] = si;
            }
        }
        real_pack(t, nf, pr, pi, qr, qi);
        yr = fft(st, hout, 1, qr, qi, pr, pi);
        yi = yr == qr ? qi : pi;
        /* z sample first + m is the real part of pair (first + m) / 2 when
         * even, the imaginary part when odd */
        {
            double *zc = z + c;
            const long long a = first;
            m = 0;
            if (a & 1) {
                zc[0] = yi[a >> 1];
                m = 1;
            }
            for (; m + 1 < g->lz; m += 2) {
                const size_t pidx = (size_t)((a + m) >> 1);
                zc[(size_t)m * ch] = yr[pidx];
                zc[(size_t)(m + 1) * ch] = yi[pidx];
            }
            if (m < g->lz)
                zc[(size_t)m * ch] = yr[(a + m) >> 1];
        }
    }
}

/* z of block b of slot s, made if neither of its two held blocks is it:
 * the one farther from b gives way, never block `keep` (one the caller
 * still reads). */
static const double *block(const rp_stream *st, filt *s, long long b, long long keep)
{
    int j;
    if (s->blk[0] == b)
        return s->z[0];
    if (s->blk[1] == b)
        return s->z[1];
    j = s->blk[0] == NO_BLOCK ? 0 : s->blk[1] == NO_BLOCK ? 1
        : llabs(s->blk[0] - b) >= llabs(s->blk[1] - b) ? 0 : 1;
    if (s->blk[j] == keep && keep != NO_BLOCK)
        j = 1 - j;
    make_block(st, s, b, s->z[j]);
    s->blk[j] = b;
    return s->z[j];
}

/* ---- stage B ------------------------------------------------------------ */

/* Stage B's cell of the fraction of zpos: the coefficients, u, and
 * 1 / the weights' sum. */
static const double *b_cell(const kernel *k, double zpos, long long j0, double *u, double *inv)
{
    const size_t T = (size_t)k->btaps;
    double v = (zpos - (double)j0) * k->bscale;
    int cl = (int)v;
    const double *bs = k->bsum + (size_t)cl * 4;
    *u = v - (double)cl;
    *inv = 1.0 / (bs[0] + *u * (bs[1] + *u * (bs[2] + *u * bs[3])));
    return k->btab + (size_t)cl * 4 * T;
}

/* The rows of z from m0 on, T of them, where one held block has them all. */
static const double *held_rows(const filt *s, long long m0, size_t T, size_t ch)
{
    int i;
    for (i = 0; i < 2; i++) {
        long long base;
        if (s->blk[i] == NO_BLOCK) /* an empty slot: its index times lz overflows */
            continue;
        base = s->blk[i] * s->g.lz;
        if (m0 >= base && m0 + (long long)T <= base + s->g.lz)
            return s->z[i] + (size_t)(m0 - base) * ch;
    }
    return NULL;
}

/* The output at p from slot s into y (ch values). */
static void stage_b(const rp_stream *st, filt *s, double p, double *y)
{
    rpi_two *t = st->two;
    const kernel *k = t->k;
    const size_t T = (size_t)k->btaps, ch = (size_t)t->ch;
    const geo *g = &s->g;
    double zpos = p * (double)g->up / (double)g->dec, u, inv;
    long long j0 = (long long)floor(zpos), m0 = j0 - t->d->b_half + 1, b0, b1;
    const double *cell = b_cell(k, zpos, j0, &u, &inv), *rows;
    size_t i;
    /* most outputs read inside a block already made */
    rows = held_rows(s, m0, T, ch);
    if (!rows) {
        b0 = block_of(g, m0);
        b1 = block_of(g, m0 + (long long)T - 1);
        if (b0 == b1) {
            rows = block(st, s, b0, NO_BLOCK) + (size_t)(m0 - b0 * g->lz) * ch;
        } else {
            /* the taps straddle two blocks: their rows side by side */
            const double *z0 = block(st, s, b0, NO_BLOCK), *z1 = block(st, s, b1, b0);
            for (i = 0; i < T; i++) {
                long long m = m0 + (long long)i;
                const double *src = m < b1 * g->lz ? z0 + (size_t)(m - b0 * g->lz) * ch
                                                   : z1 + (size_t)(m - b1 * g->lz) * ch;
                memcpy(t->rows + i * ch, src, ch * sizeof(double));
            }
            rows = t->rows;
        }
    }
    rpi_simd_row(st->simd)->two_b(cell, T, u, rows, ch, inv, y);
}

void rpi_two_output(const rp_stream *st, const two_plan *pl, double p, double *y)
{
    rpi_two *t = st->two;
    filt *s0 = slot_of(st, pl->w[0], NULL);
    size_t c;
    stage_b(st, s0, p, y);
    if (pl->n == 2 && pl->alpha > 0.0) {
        filt *s1 = slot_of(st, pl->w[1], s0);
        double *y1 = st->scratch == y ? st->lane_acc : st->scratch;
        stage_b(st, s1, p, y1);
        for (c = 0; c < (size_t)t->ch; c++)
            y[c] += pl->alpha * (y1[c] - y[c]);
    }
}

/* ---- the loop ----------------------------------------------------------- */

/* Whether the input frames lo .. hi an output reads are there: before 0
 * and from N-1 on held (once N-1 is in), the rest in the window. */
static int frames_there(const rp_stream *st, long long lo, long long hi)
{
    long long a = lo < 1 ? 1 : lo;
    long long e = st->N >= 0 && hi > st->N - 2 ? st->N - 2 : hi;
    if ((st->N >= 0 && hi > st->N - 1 ? st->N - 1 : hi) >= st->n_recv)
        return 0;
    return !(a <= e && a < st->buf_first);
}

void rpi_two_run(const rp_stream *st, pos_chunk *pos, void *out, size_t cap, size_t *made)
{
    rpi_two *t = st->two;
    const kernel *kn = t->k;
    const size_t T = (size_t)kn->btaps, ch = (size_t)t->ch;
    const int half = t->d->b_half, is_float = st->sample == RP_SAMPLE_FLOAT;
    void (*sum)(const double *, size_t, double, const double *, size_t, double, double *) =
        rpi_simd_row(st->simd)->two_b;
    long long k = st->k_act;
    double last_w = -1.0, r = 0.0;
    two_plan pl = { 0, { 0.0, 0.0 }, 0.0 };
    filt *one = NULL;   /* the slot of a plan of one filter */
    double *y = st->scratch;
    while (*made < cap && k < st->m_bound && (st->M < 0 || k < st->M)) {
        size_t j, c;
        double p, h, w;
        const double *rows = NULL;
        if (k < pos->k0 || k >= pos->k0 + (long long)pos->n)
            pos_fill(st->map, pos, k);
        j = (size_t)(k - pos->k0);
        p = pos->p[j];
        h = pos->h[j];
        w = h > 1.0 ? h : 1.0;
        if (!rpi_two_takes(t, w, pos_w_next(st->map, pos, k))) {
            /* the sum over K, gathered as the stream gathers it (wider
             * outputs the generic path's) */
            slot s;
            long long i0 = (long long)floor(p), rr;
            double wsum;
            if (!(w <= t->w_top))
                return;
            rr = w == 1.0 ? st->r1 : (long long)ceil(st->support * w);
            s.p = p;
            s.w = w;
            s.inv_w = w == 1.0 ? 1.0 : 1.0 / w;
            s.lo = i0 - rr;
            s.hi = i0 + rr + 1;
            s.two = 0;
            if (!frames_there(st, s.lo, s.hi))
                return;
            rpi_gather(st, &s, y, &wsum);
            rpi_put(st, out, *made, y, wsum);
            (*made)++;
            k++;
            continue;
        }
        if (w != last_w) {
            rpi_two_plan(t, w, &pl);
            last_w = w;
            one = NULL;
            if (pl.n == 1 || (pl.n == 2 && pl.alpha == 0.0)) {
                one = slot_of(st, pl.w[0], NULL);
                r = (double)one->g.up / (double)one->g.dec;
            }
        }
        if (one) {
            /* one filter whose held block has the taps: no window to ask */
            double zpos = p * r;
            long long j0 = (long long)floor(zpos);
            rows = held_rows(one, j0 - half + 1, T, ch);
            if (rows) {
                double u, inv;
                const double *cell = b_cell(kn, zpos, j0, &u, &inv);
                sum(cell, T, u, rows, ch, inv, y);
            }
        }
        if (!rows) {
            long long lo, hi;
            rpi_two_span(t, &pl, p, &lo, &hi);
            if (!frames_there(st, lo, hi))
                return;
            rpi_two_output(st, &pl, p, y);
            if (one && one->w != pl.w[0])
                one = NULL;   /* not expected: its slot was taken */
        }
        /* rpi_put with a weight sum of 1: the same bytes */
        if (is_float) {
            float *o = (float *)out + *made * ch;
            for (c = 0; c < ch; c++)
                o[c] = rpi_to_float(y[c]);
        } else {
            memcpy((double *)out + *made * ch, y, ch * sizeof(double));
        }
        (*made)++;
        k++;
    }
}
