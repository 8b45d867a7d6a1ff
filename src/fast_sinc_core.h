/*
 * fast_sinc_core.h - the sinc kernels' fast loop, one source compiled once
 * per instruction set: fast_sinc_plain.c, fast_sinc_avx2.c and
 * fast_sinc_avx512.c each define FAST_SINC_NAME and include this file, and
 * the Makefile gives each its -m flags (doc/DESIGN.md, "Fast paths").
 *
 * It computes the generic path's bytes: the weights by kernel_sinc.c's
 * expression, the sum in the lanes of stream.c's gather_lanes (tap i into
 * lane i mod 16, each lane ascending, combined pairwise). The
 * copies differ only in the instructions the compiler picks for the same
 * IEEE operations (no FMA: -ffp-contract=off), so they give the same
 * bytes; the tests compare them with the generic path.
 *
 * Where it is faster than the generic path:
 * - w = 1 and p far enough from 0 (see phase_exact): every tap shares the
 *   sub-interval and t, so the weights are a Horner step over contiguous
 *   table rows, which vectorizes;
 * - the sums run 16 lanes at once (across taps for one and two channels,
 *   across channels for more);
 * - where an output has the fraction p - floor(p) and the width of the
 *   one before (constant speeds), its weights are the same (see
 *   phase_exact) and are not computed again.
 * It stops at the first output it cannot take: one whose taps reach past
 * the window or the signal's ends, a scatter-class output (w > GATHER_W),
 * or one with a zero weight inside its taps.
 */
#include <math.h>

#include "kernel.h"
#include "stream_impl.h"

#define LANES 16   /* the sinc descriptors' lanes (kernel_sinc.c) */

/* At w = 1 the weight of tap i is computed from pos = ((i - p) + S) * sub.
 * For 2S + 2 <= p < 2^52 each step is exact (i - p and (i - p) + S are
 * multiples of ulp(p) no larger than p; the product is by a power of 2),
 * so pos of tap first + u is pos of `first` plus u * sub exactly: the same
 * sub-interval and the same t for all taps, and unit u. */
static inline int phase_exact(const kernel *k, long long i0)
{
    return (double)i0 >= 2.0 * k->half + 2.0 && i0 < 4503599627370496LL;
}

/* The weights of the output at p (width 1 / inv_w) over candidates lo..hi:
 * *first and *n give the taps that weigh anything, wt[0 .. n) their
 * weights. 0 when a zero weight lies among them (the generic path leaves
 * it out of the sum; this loop does not try). */
static inline int weights(const kernel *k, double p, double inv_w, long long i0, long long lo,
                          long long hi, double *restrict wt, long long *first, long long *n)
{
    const size_t U = k->units;
    long long a, b, j;
    int zero = 0;
    if (inv_w == 1.0 && phase_exact(k, i0)) {
        /* p > i0: tap lo is left of the support, lo + 1 .. lo + 2S weigh;
         * p == i0: lo .. lo + 2S - 1 */
        long long f0 = p > (double)i0 ? lo + 1 : lo;
        double q = (((double)f0 - p) * inv_w + k->half) * k->scale, t;
        const double *c;
        size_t u;
        j = (long long)q;
        t = q - (double)j;
        c = k->table + (size_t)j * 4 * U;
        for (u = 0; u < U; u++) {
            double w = c[u] + t * (c[U + u] + t * (c[2 * U + u] + t * c[3 * U + u]));
            wt[u] = w;
            zero |= w == 0.0;
        }
        *first = f0;
        *n = (long long)U;
        return !zero;
    }
    {
        /* branch-free with 32-bit indices (the table has < 2^31 entries),
         * so that the loop vectorizes; the same expression as
         * kernel_sinc.c's weight function, and 0 outside the table */
        const double *c0 = k->table, *c1 = c0 + U, *c2 = c1 + U, *c3 = c2 + U;
        const double half = k->half, scale = k->scale, limit = k->limit;
        const int mask = k->sub - 1, shift = k->sub_shift, u4 = (int)(4 * U);
        const double base = (double)lo;
        const int len = (int)(hi - lo + 1);   /* taps of one output: < 2^31 */
        int q;
        for (q = 0; q < len; q++) {
            double pos = (((base + (double)q) - p) * inv_w + half) * scale;
            int ok = (pos >= 0.0) & (pos < limit);
            /* pc >= 0: floor is the truncation the weight function takes
             * (and, unlike it, lets GCC vectorize the loop) */
            double pc = ok ? pos : 0.0, fl = floor(pc), t = pc - fl, w;
            int m = (int)fl, at = (m & mask) * u4 + (m >> shift);
            w = c0[at] + t * (c1[at] + t * (c2[at] + t * c3[at]));
            /* outside the table the weight is a zero (of either sign: a
             * zero weight is left out of the sum however it is signed);
             * a product, not a select, so that the loads stay
             * unconditional */
            wt[q] = w * (ok ? 1.0 : 0.0);
        }
    }
    for (a = 0; a <= hi - lo && wt[a] == 0.0; a++)
        ;
    for (b = hi - lo; b >= a && wt[b] == 0.0; b--)
        ;
    if (a > b)
        return 0;
    for (j = a; j <= b; j++)
        zero |= wt[j] == 0.0;
    *first = lo + a;
    *n = b - a + 1;
    if (a > 0)
        for (j = 0; j < *n; j++)
            wt[j] = wt[a + j];
    return !zero;
}

/* Combine a lane array pairwise: (l0 + l1) + (l2 + l3) ..., as
 * stream.c's gather_lanes; `stride` apart, lanes of one channel. */
static inline double combine(double *a, size_t stride)
{
    size_t step, l;
    for (step = 1; step < LANES; step *= 2)
        for (l = 0; l + step < LANES; l += 2 * step)
            a[l * stride] += a[(l + step) * stride];
    return a[0];
}

/* One or two channels: the frames' samples are a flat row x[0 .. n*ch),
 * and sample m of it belongs to tap m / ch, lane (first + m / ch) mod
 * LANES. With the weights repeated per channel (wd), LANES * ch
 * accumulators over the row are the lanes of every channel, in order. */
static RPI_INLINE void sum_row(const double *restrict x, const double *restrict wt,
                           double *restrict wd, long long first, long long n, size_t ch,
                           double *acc, double *ws)
{
    double a[LANES * 2], s[LANES];
    long long j, j0;
    size_t q, c, m, len = (size_t)n * ch, m0;
    for (q = 0; q < LANES * ch; q++)
        a[q] = -0.0;
    for (q = 0; q < LANES; q++)
        s[q] = -0.0;
    /* taps before the first whole group of LANES go one by one */
    j0 = (LANES - (first & (LANES - 1))) & (LANES - 1);
    if (j0 > n)
        j0 = n;
    for (j = 0; j < j0; j++) {
        size_t l = (size_t)((first + j) & (LANES - 1));
        for (c = 0; c < ch; c++)
            a[l * ch + c] += wt[j] * x[(size_t)j * ch + c];
        s[l] += wt[j];
    }
    for (j = j0; j + LANES <= n; j += LANES)
        for (q = 0; q < LANES; q++)
            s[q] += wt[j + q];
    for (j = j0; j < n; j++)
        for (c = 0; c < ch; c++)
            wd[(size_t)j * ch + c] = wt[j];
    m0 = (size_t)j0 * ch;
    for (m = m0; m + LANES * ch <= len; m += LANES * ch)
        for (q = 0; q < LANES * ch; q++)
            a[q] += wd[m + q] * x[m + q];
    for (q = 0; m < len; m++, q++)
        a[q] += wd[m] * x[m];   /* the tail: less than one group */
    for (j = j0 + ((n - j0) / LANES) * LANES; j < n; j++)
        s[(size_t)((first + j) & (LANES - 1))] += wt[j];
    for (c = 0; c < ch; c++)
        acc[c] = combine(a + c, ch);
    *ws = combine(s, 1);
}

/* Three channels and more: the lanes' accumulators side by side, each tap
 * added across the channels (which vectorizes). */
static inline void sum_many(const double *restrict x, const double *restrict wt,
                            long long first, long long n, size_t ch, double *restrict la,
                            double *acc, double *ws)
{
    double s[LANES];
    long long j;
    size_t c;
    for (c = 0; c < LANES; c++)
        s[c] = -0.0;
    for (c = 0; c < LANES * ch; c++)
        la[c] = -0.0;
    for (j = 0; j < n; j++) {
        size_t l = (size_t)((first + j) & (LANES - 1));
        double w = wt[j], *restrict a = la + l * ch;
        const double *restrict xf = x + (size_t)j * ch;
        s[l] += w;
        for (c = 0; c < ch; c++)
            a[c] += w * xf[c];
    }
    for (c = 0; c < ch; c++)
        acc[c] = combine(la + c, ch);
    *ws = combine(s, 1);
}

void FAST_SINC_NAME(const rp_stream *st, pos_chunk *pos, void *out, size_t cap, size_t *made);
void FAST_SINC_NAME(const rp_stream *st, pos_chunk *pos, void *out, size_t cap, size_t *made)
{
    const kernel *kn = &st->kern;
    const size_t ch = (size_t)st->ch;
    long long k = st->k_act;
    size_t m = *made, c;
    double *acc = st->scratch;
    /* the last weights computed, while valid for reuse */
    int have = 0;
    double last_f = 0, last_inv_w = 0, reuse_from = 0;
    long long first_off = 0, last_n = 0;
    while (m < cap && k < st->m_bound) {
        double p, h, w, inv_w, ws, inv, f;
        long long i0, r, lo, hi, first, n;
        const double *x;
        if (k < pos->k0 || k >= pos->k0 + (long long)pos->n)
            pos_fill(st->map, pos, k);
        p = pos->p[k - pos->k0];
        h = pos->h[k - pos->k0];
        /* as stream.c's next_params */
        w = h > 1.0 ? h : 1.0;
        inv_w = w == 1.0 ? 1.0 : 1.0 / w;
        if (!(inv_w * GATHER_W >= 1.0))
            break;
        i0 = (long long)floor(p);
        r = w == 1.0 ? st->r1 : (long long)ceil(st->support * w);
        lo = i0 - r;
        hi = i0 + r + 1;
        if (lo < 0 || lo < st->buf_first || hi >= st->n_recv || (st->N >= 0 && hi > st->N - 1))
            break;
        f = p - (double)i0;
        if (have && f == last_f && inv_w == last_inv_w && (double)i0 >= reuse_from) {
            first = i0 + first_off;
            n = last_n;
        } else {
            if (!weights(kn, p, inv_w, i0, lo, hi, st->wbuf, &first, &n)) {
                have = 0;
                break;
            }
            /* the taps' distances i - p, hence their weights, depend on f
             * and the width alone where they are exact: p >= r + 2 */
            have = (double)i0 >= (double)r + 2.0 && i0 < 4503599627370496LL;
            last_f = f;
            last_inv_w = inv_w;
            first_off = first - i0;
            last_n = n;
            reuse_from = (double)r + 2.0;
        }
        x = st->buf + (size_t)(first - st->buf_first) * ch;
        /* the channel count as a constant, so that the row's loops are
         * whole vectors */
        if (ch == 1)
            sum_row(x, st->wbuf, st->wbuf + st->wbuf_taps, first, n, 1, acc, &ws);
        else if (ch == 2)
            sum_row(x, st->wbuf, st->wbuf + st->wbuf_taps, first, n, 2, acc, &ws);
        else
            sum_many(x, st->wbuf, first, n, ch, st->lane_acc, acc, &ws);
        inv = 1.0 / ws;
        if (st->sample == RP_SAMPLE_FLOAT) {
            float *o = (float *)out + m * ch;
            for (c = 0; c < ch; c++)
                o[c] = (float)(acc[c] * inv);
        } else {
            double *o = (double *)out + m * ch;
            for (c = 0; c < ch; c++)
                o[c] = acc[c] * inv;
        }
        m++;
        k++;
    }
    *made = m;
}
