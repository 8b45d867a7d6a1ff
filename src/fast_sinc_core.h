/*
 * fast_sinc_core.h - the sinc kernels' fast loop, one source compiled once
 * per instruction set: fast_sinc_plain.c, fast_sinc_avx2.c and
 * fast_sinc_avx512.c each define FAST_SINC_NAME and include this file, and
 * the Makefile gives each its -m flags (doc/DESIGN.md, "Fast paths").
 *
 * It computes the generic path's bytes: the weights by kernel_sinc.c's
 * expression, the sum in the lanes of stream.c's gather_lanes (tap i into
 * lane i mod 4, each lane ascending, combined (l0 + l1) + (l2 + l3)). The
 * copies differ only in the instructions the compiler picks for the same
 * IEEE operations (no FMA: -ffp-contract=off), so they give the same
 * bytes; the tests compare them with the generic path.
 *
 * Where it is faster than the generic path:
 * - w = 1 and p far enough from 0 (see phase_exact): every tap shares the
 *   sub-interval and t, so the weights are a Horner step over contiguous
 *   table rows, which vectorizes;
 * - the sums run four lanes at once (across taps for one and two
 *   channels, across channels for more).
 * It stops at the first output it cannot take: one whose taps reach past
 * the window or the signal's ends, a scatter-class output (w > GATHER_W),
 * or one with a zero weight inside its taps.
 */
#include <math.h>

#include "kernel.h"
#include "stream_impl.h"

#define LANES 4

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
    for (j = 0; j <= hi - lo; j++) {
        double pos = (((double)(lo + j) - p) * inv_w + k->half) * k->scale, t;
        long long m;
        const double *c;
        if (!(pos >= 0.0) || pos >= k->limit) {
            wt[j] = 0.0;
            continue;
        }
        m = (long long)pos;
        t = pos - (double)m;
        c = k->table + ((size_t)(m & (k->sub - 1)) * 4) * U + (size_t)(m >> k->sub_shift);
        wt[j] = c[0] + t * (c[U] + t * (c[2 * U] + t * c[3 * U]));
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

/* One channel: four lanes across taps. */
static inline void sum1(const double *restrict x, const double *restrict wt, long long first,
                        long long n, double *acc, double *ws)
{
    double a[LANES] = { -0.0, -0.0, -0.0, -0.0 }, s[LANES] = { -0.0, -0.0, -0.0, -0.0 };
    long long j = 0;
    for (; j < n && ((first + j) & (LANES - 1)); j++) {
        int l = (int)((first + j) & (LANES - 1));
        a[l] += wt[j] * x[j];
        s[l] += wt[j];
    }
    for (; j + LANES <= n; j += LANES) {
        int l;
        for (l = 0; l < LANES; l++) {
            a[l] += wt[j + l] * x[j + l];
            s[l] += wt[j + l];
        }
    }
    for (; j < n; j++) {
        int l = (int)((first + j) & (LANES - 1));
        a[l] += wt[j] * x[j];
        s[l] += wt[j];
    }
    *acc = (a[0] + a[1]) + (a[2] + a[3]);
    *ws = (s[0] + s[1]) + (s[2] + s[3]);
}

/* Two channels, interleaved: four lanes of two channels across taps. */
static inline void sum2(const double *restrict x, const double *restrict wt, long long first,
                        long long n, double *acc, double *ws)
{
    double a[LANES][2], s[LANES] = { -0.0, -0.0, -0.0, -0.0 };
    long long j = 0;
    int l;
    for (l = 0; l < LANES; l++)
        a[l][0] = a[l][1] = -0.0;
    for (; j < n && ((first + j) & (LANES - 1)); j++) {
        l = (int)((first + j) & (LANES - 1));
        a[l][0] += wt[j] * x[2 * j];
        a[l][1] += wt[j] * x[2 * j + 1];
        s[l] += wt[j];
    }
    for (; j + LANES <= n; j += LANES) {
        for (l = 0; l < LANES; l++) {
            a[l][0] += wt[j + l] * x[2 * (j + l)];
            a[l][1] += wt[j + l] * x[2 * (j + l) + 1];
            s[l] += wt[j + l];
        }
    }
    for (; j < n; j++) {
        l = (int)((first + j) & (LANES - 1));
        a[l][0] += wt[j] * x[2 * j];
        a[l][1] += wt[j] * x[2 * j + 1];
        s[l] += wt[j];
    }
    acc[0] = (a[0][0] + a[1][0]) + (a[2][0] + a[3][0]);
    acc[1] = (a[0][1] + a[1][1]) + (a[2][1] + a[3][1]);
    *ws = (s[0] + s[1]) + (s[2] + s[3]);
}

/* Three channels and more: the lanes' accumulators side by side, each tap
 * added across the channels (which vectorizes). */
static inline void sum_many(const double *restrict x, const double *restrict wt,
                            long long first, long long n, size_t ch, double *restrict la,
                            double *acc, double *ws)
{
    double s[LANES] = { -0.0, -0.0, -0.0, -0.0 };
    long long j;
    size_t c;
    for (c = 0; c < LANES * ch; c++)
        la[c] = -0.0;
    for (j = 0; j < n; j++) {
        int l = (int)((first + j) & (LANES - 1));
        double w = wt[j], *restrict a = la + (size_t)l * ch;
        const double *restrict xf = x + (size_t)j * ch;
        s[l] += w;
        for (c = 0; c < ch; c++)
            a[c] += w * xf[c];
    }
    for (c = 0; c < ch; c++)
        acc[c] = (la[c] + la[ch + c]) + (la[2 * ch + c] + la[3 * ch + c]);
    *ws = (s[0] + s[1]) + (s[2] + s[3]);
}

void FAST_SINC_NAME(rp_stream *st, void *out, size_t cap, size_t *made)
{
    const kernel *kn = &st->kern;
    const size_t ch = (size_t)st->ch;
    long long k = st->k_act;
    size_t m = *made, c;
    double *acc = st->scratch;
    while (m < cap && k < st->m_bound) {
        double p, h, w, inv_w, ws, inv;
        long long i0, r, lo, hi, first, n;
        const double *x;
        if (k < st->pc_k0 || k >= st->pc_k0 + (long long)st->pc_n) {
            st->pc_k0 = k;
            st->pc_n = POS_CHUNK;
            rpi_map_eval_run(st->map, k, POS_CHUNK, &st->hint, st->pc_p, st->pc_h);
        }
        p = st->pc_p[k - st->pc_k0];
        h = st->pc_h[k - st->pc_k0];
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
        if (!weights(kn, p, inv_w, i0, lo, hi, st->wbuf, &first, &n))
            break;
        x = st->buf + (size_t)(first - st->buf_first) * ch;
        if (ch == 1)
            sum1(x, st->wbuf, first, n, acc, &ws);
        else if (ch == 2)
            sum2(x, st->wbuf, first, n, acc, &ws);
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
    st->k_out += (long long)(m - *made);
    st->k_act = k;
    *made = m;
}
