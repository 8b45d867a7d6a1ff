/*
 * stream_sum.c - the generic path's sums: the reference every fast loop is
 * compared with (doc/DESIGN.md, "The canonical sum"). Each output is one
 * weighted sum of input frames in one fixed order, with the weights from
 * the kernel's descriptor alone: gathered (all frames present), or added
 * tap by tap into a scatter slot as frames arrive.
 */
#include <math.h>

#include "kernel.h"
#include "stream_impl.h"

/* Frame i, with the ends held. Only called for frames that are there. */
static inline const double *frame(const rp_stream *st, long long i)
{
    if (i <= 0)
        return st->x0;
    if (st->N >= 0 && i >= st->N - 1)
        return st->xlast;
    return st->buf + (size_t)(i - st->buf_first) * (size_t)st->ch;
}

/* The taps [from, to] of the output at p (width 1 / inv_w), one by one,
 * ascending, zero weights left out. */
static void add_taps(const rp_stream *st, double p, double inv_w, long long from,
                     long long to, double *acc, double *wsum)
{
    long long i;
    int c, ch = st->ch;
    for (i = from; i <= to; i++) {
        double wt = kernel_weight(&st->kern, ((double)i - p) * inv_w);
        const double *x;
        if (wt == 0.0)
            continue;
        x = frame(st, i);
        *wsum += wt;
        for (c = 0; c < ch; c++)
            acc[c] += wt * x[c];
    }
}

/* A held run: taps [from, to], all past one end, all the frame x
 * (doc/DESIGN.md, "Held ends"). Up to RUN_TAPS taps inside the support
 * are added one by one, as any other; a longer run, which only a wide
 * output has, adds its total weight once, from kernel_run.c's sum over
 * K's pieces: the cost is bounded by the kernel, not by the width. */
#define RUN_TAPS 8192
static void add_held(const rp_stream *st, double p, double inv_w, long long from,
                     long long to, double *acc, double *wsum)
{
    const kernel *kn = &st->kern;
    const double S = kn->d->support;
    const double *x;
    double xa = ((double)from - p) * inv_w, wt, m;
    long long a = from, b = to;
    int c, ch = st->ch;
    /* the taps that can weigh anything, one more on each side */
    m = ceil((-S - xa) / inv_w) - 1.0;
    if (m > 0.0)
        a = m > (double)(to - from) ? to + 1 : from + (long long)m;
    m = floor((S - xa) / inv_w) + 1.0;
    if (m < (double)(to - from))
        b = m < 0.0 ? from - 1 : from + (long long)m;
    if (b - a < RUN_TAPS) {
        add_taps(st, p, inv_w, a, b, acc, wsum);
        return;
    }
    wt = rpi_kernel_run_sum(kn, ((double)a - p) * inv_w, inv_w, b - a + 1);
    if (wt == 0.0)
        return;
    x = frame(st, a);
    *wsum += wt;
    for (c = 0; c < ch; c++)
        acc[c] += wt * x[c];
}

/* The one-lane sum: taps [from, to] of the output at p (width 1 / inv_w)
 * added into acc and *wsum, ascending: the taps before frame 0 as one held
 * run, the real frames, the taps past frame N-1 as one held run. The
 * scatter slots call it as frames arrive (the taps past N-1 always in one
 * call, once N is known), the renderer with the runs whole, the gather
 * once from -0.0. */
static void add_range(const rp_stream *st, double p, double inv_w, long long from,
                      long long to, double *acc, double *wsum)
{
    if (from < 0) {
        add_held(st, p, inv_w, from, to < -1 ? to : -1, acc, wsum);
        from = 0;
    }
    if (st->N >= 0 && to >= st->N) {
        add_taps(st, p, inv_w, from, st->N - 1, acc, wsum);
        add_held(st, p, inv_w, from > st->N ? from : st->N, to, acc, wsum);
        return;
    }
    add_taps(st, p, inv_w, from, to, acc, wsum);
}

/* Add taps [from, to] of output s into its accumulators, ascending. */
void rpi_add_taps(const rp_stream *st, slot *s, long long from, long long to)
{
    add_range(st, s->p, s->inv_w, from, to, s->acc, &s->wsum);
}

void rpi_slot_clear(const rp_stream *st, slot *s)
{
    int c;
    s->wsum = -0.0;
    for (c = 0; c < st->ch; c++)
        s->acc[c] = -0.0;
}

/* The gathered sum of a kernel with lanes (doc/DESIGN.md, "The canonical
 * sum"): tap i into lane i mod L, each lane ascending, zero weights left
 * out, the lanes combined pairwise; the channels' sums in simd.c's copy
 * (two_b_core.h), the same operations in every one. */
static void gather_lanes(const rp_stream *st, const slot *s, double *acc, double *wsum)
{
    const int L = st->kern.d->lanes;
    const size_t mask = (size_t)L - 1, lane0 = (size_t)((unsigned long long)s->lo & mask);
    const kernel *kn = &st->kern;
    double ws[KERNEL_MAX_LANES], *wt = st->gather_w;
    const double **xs = st->gather_x;
    size_t n = (size_t)(s->hi - s->lo + 1), j;
    int l, step;
    for (l = 0; l < L; l++)
        ws[l] = -0.0;
    for (j = 0; j < n; j++) {
        long long i = s->lo + (long long)j;
        double w = kernel_weight(kn, ((double)i - s->p) * s->inv_w);
        wt[j] = w;
        xs[j] = frame(st, i);
        if (w != 0.0)
            ws[(lane0 + j) & mask] += w;
    }
    for (step = 1; step < L; step *= 2)
        for (l = 0; l + step < L; l += 2 * step)
            ws[l] += ws[l + step];
    *wsum = ws[0];
    rpi_simd_row(st->simd)->lanes(wt, xs, n, lane0, L, (size_t)st->ch, st->lane_acc, acc);
}

/* The gathered sum of output `s` (all its frames present) into acc/wsum:
 * the two stages, one lane (the short kernels) or the kernel's lanes. */
void rpi_gather(const rp_stream *st, const slot *s, double *acc, double *wsum)
{
    long long from = s->lo, to = s->hi;
    int c, ch = st->ch;
    if (s->two) {
        /* the sinc kernels where the two stages take the output
         * (two_stage.c), normalized there */
        two_plan pl;
        rpi_two_plan(st->two, s->w, &pl);
        rpi_two_output(st, &pl, s->p, acc);
        *wsum = 1.0;
        return;
    }
    if (st->kern.d->lanes > 1) {
        gather_lanes(st, s, acc, wsum);
        return;
    }
    if (s->inv_w == 1.0) {
        /* at w = 1 only i0 - S + 1 .. i0 + S can weigh anything (|i - p|
         * is at least S further out): the same sum over fewer candidates */
        long long i0 = (long long)floor(s->p);
        from = i0 - st->r1 + 1;
        to = i0 + st->r1;
    }
    for (c = 0; c < ch; c++)
        acc[c] = -0.0;
    *wsum = -0.0;
    add_range(st, s->p, s->inv_w, from, to, acc, wsum);
}

void rpi_put(const rp_stream *st, void *out, size_t at, const double *acc, double wsum)
{
    double inv = 1.0 / wsum;
    int c, ch = st->ch;
    if (st->sample == RP_SAMPLE_FLOAT) {
        float *o = (float *)out + at * (size_t)ch;
        for (c = 0; c < ch; c++)
            o[c] = rpi_to_float(acc[c] * inv);
    } else {
        double *o = (double *)out + at * (size_t)ch;
        for (c = 0; c < ch; c++)
            o[c] = acc[c] * inv;
    }
}

