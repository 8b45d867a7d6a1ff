/*
 * fast_core.h - the stream's fast loops for the tent and Keys: almost every
 * output of those kernels is computed here. One source compiled once per
 * instruction set (doc/DESIGN.md, "Fast paths"): fast_plain.c, fast_avx2.c
 * and fast_avx512.c each define RPI_ISA and include this file, and the
 * Makefile gives each its -m flags. simd.c holds the table of the copies.
 *
 * Each computes the stream's canonical sum (stream.c): taps ascending,
 * zero weights left out, from -0.0, times 1 / the sum of the weights.
 *   batches (1-2 channels): the weights of up to RPI_BATCH outputs of one
 *            class in one loop across outputs, then the sums;
 *   fast_loop (3+ channels): one output at a time, summed across channels
 *            (sum.h), with batches for the wide class and a cache of the
 *            last output's taps for constant speeds.
 * The copies do the same IEEE operations in the same order (no FMA:
 * -ffp-contract=off), so they give the same bytes; the tests compare them.
 * They read the double window, or a float block in place (stream.c's
 * direct()), and stop at the first output they cannot take: produce()
 * then decides it one tap at a time.
 *
 * FAST_MANY_ONLY (the AVX-512 copy) builds the loops of 3 channels and
 * more only: for one and two channels AVX-512 measured slower than AVX2.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "time_map.h"
#include "kernel.h"
#include "stream_impl.h"
#include "sum.h"

/* this copy's entry points: rpi_fast_run_avx2 and so on (simd.h) */
#define FAST_NAME(x) RPI_ISA_NAME(rpi_fast_##x)

#include "fast_common.h"
#include "fast_batch.h"

/* The common case, in one tight loop: no output waits in the queue, the
 * kernel is narrow enough to gather, and all of an output's taps are real
 * frames in the window. It computes the canonical sum (the same weights,
 * zeros left out, ascending) straight into the output, with the hot state
 * in locals and the usual shapes (w = 1, one or two channels) spelled out.
 * It stops at the first output that is not such a case and leaves it to
 * produce(). */

/* The loop for 3 channels and more (and 1 or 2 of doubles), written once;
 * the entry points call it with constant LINEAR and SRC_FLOAT so that the
 * compiler makes one lean copy per case; IS_FLOAT, the output's type, is
 * a branch a frame (doc/DESIGN.md, "Fast paths": a copy each measured no
 * faster). 1 and 2 float channels go to small_loop. */
static RPI_SPECIALIZE void fast_loop(const rp_stream *st, pos_chunk *pos, void *out, size_t cap, size_t *made,
                                    const src_view *v, const int LINEAR, const int IS_FLOAT,
                                    const int SRC_FLOAT)
{
    const void *xs[RPI_SUM_MAX_TAPS];
    double wt[RPI_SUM_MAX_TAPS];
    /* the last wide output's taps (which candidates, their weights), for
     * the next one with the same fraction and step (constant speeds) */
    double c_wt[RPI_SUM_MAX_TAPS], c_f = -1.0, c_h = -1.0, c_ws = 1.0;
    unsigned long long c_kept = 0;
    int c_n = 0;
    const char *buf = v->base;
    const long long buf_first = v->first;
    long long last_in = v->last;          /* last frame present           */
    const int chi = st->ch;
    const size_t ch = (size_t)chi;
    const size_t osize = IS_FLOAT ? sizeof(float) : sizeof(double);
    const size_t fsize = ch * (SRC_FLOAT ? sizeof(float) : sizeof(double));
    const double support = st->support;
    const long long m_bound = v->m_bound;
    long long k = st->k_act, pc_k0 = pos->k0, pc_end = pos->k0 + (long long)pos->n;
    size_t m = *made;
    double last_h = -1.0, inv_w = 1.0;
    long long r = 0;
    if (st->N >= 0 && last_in > st->N - 1)
        last_in = st->N - 1;               /* held frames go by frame()    */
    if (k < pc_k0)
        return;
    while (m < cap && k < m_bound) {
        double p, h, ws;
        long long i0, i;
        int n = 0;
        chunk_position(st, pos, k, &pc_k0, &pc_end, &p, &h);
        i0 = floor_ll(p);
        prefetch_frames((uintptr_t)buf + (uintptr_t)((i0 - buf_first) * (long long)fsize) +
                            8 * fsize, 2 * fsize, SRC_FLOAT);
        if (h <= 1.0) {
            /* w = 1: the tent's two taps i0, i0+1 or Keys' four i0-1..i0+2;
             * the weights are rpi_tent / rpi_keys at those points */
            double f = p - (double)i0;
            if (LINEAR) {
                if (i0 < buf_first || i0 + 1 > last_in)
                    break;
                xs[0] = buf + (size_t)(i0 - buf_first) * fsize;
                wt[0] = rpi_tent(-f);
                n = 1;
                ws = wt[0];
                if (f != 0.0) {
                    xs[1] = (const char *)xs[0] + fsize;
                    wt[1] = rpi_tent((double)(i0 + 1) - p);
                    ws += wt[1];
                    n = 2;
                }
            } else {
                if (i0 - 1 < buf_first || i0 + 2 > last_in)
                    break;
                ws = -0.0;
                if (p == (double)i0) {
                    /* on a frame: K(0) = 1, K(+-1) = K(2) = 0 */
                    xs[0] = buf + (size_t)(i0 - buf_first) * fsize;
                    wt[0] = 1.0;
                    ws = 1.0;
                    n = 1;
                } else if (i0 >= 3 && i0 < RPI_KEYS4_MAX_I0 && rpi_keys4(p, i0, wt)) {
                    xs[0] = buf + (size_t)(i0 - 1 - buf_first) * fsize;
                    xs[1] = (const char *)xs[0] + fsize;
                    xs[2] = (const char *)xs[1] + fsize;
                    xs[3] = (const char *)xs[2] + fsize;
                    ws = ((wt[0] + wt[1]) + wt[2]) + wt[3];
                    n = 4;
                } else {
                    for (i = i0 - 1; i <= i0 + 2; i++) {
                        double kw = rpi_keys((double)i - p);
                        if (kw == 0.0)
                            continue;
                        xs[n] = buf + (size_t)(i - buf_first) * fsize;
                        wt[n++] = kw;
                        ws += kw;
                    }
                }
            }
        } else {
            long long from, to;
            if (h > GATHER_W)
                break;
            double f = p - (double)i0;
            kernel_reach(h, support, &last_h, &inv_w, &r);
            from = i0 - r;
            to = i0 + r + 1;
            if (from < buf_first || to > last_in)
                break;
            if (h <= 2.0 && !(f == c_f && h == c_h)) {
                size_t nb = batch_many(st, pos, v, out, m, cap, k, pc_k0, pc_end, LINEAR, IS_FLOAT,
                                       SRC_FLOAT);
                if (nb > 0) {
                    m += nb;
                    k += (long long)nb;
                    continue;
                }
            }
            if (f == c_f && h == c_h && p >= 0.0 && to - from < 64) {
                /* the last wide output's fraction and step, so its weights
                 * (i - p is computed exactly as (i - i0) - f, and f = p - i0
                 * is exact for p >= 0): only the frames move */
                const char *x = buf + (size_t)(from - buf_first) * fsize;
                unsigned long long kept = c_kept;
                int u = 0;
                for (; kept; kept >>= 1, x += fsize)
                    if (kept & 1u)
                        xs[u++] = x;
                emit((char *)out + m * ch * osize, xs, c_wt, c_n, c_ws, IS_FLOAT, SRC_FLOAT,
                     chi, st->scratch);
                m++;
                k++;
                continue;
            }
            ws = -0.0;
            c_kept = 0;
            for (i = from; i <= to; i++) {
                double kw = LINEAR ? rpi_tent(((double)i - p) * inv_w)
                                   : rpi_keys(((double)i - p) * inv_w);
                /* branch-free: a zero weight is written and not counted;
                 * ws + 0.0 changes only a -0.0 start, which the first
                 * nonzero weight replaces anyway (n == 0 is refused) */
                xs[n] = buf + (size_t)(i - buf_first) * fsize;
                c_wt[n] = kw;
                c_kept |= (unsigned long long)(kw != 0.0) << ((i - from) & 63);
                n += kw != 0.0;
                ws += kw;
            }
            if (n == 0)
                break; /* cannot happen for these kernels; produce() decides */
            c_f = f;
            c_h = h;
            c_n = n;
            c_ws = ws;
            emit((char *)out + m * ch * osize, xs, c_wt, n, ws, IS_FLOAT, SRC_FLOAT, chi,
                 st->scratch);
            m++;
            k++;
            continue;
        }
        if (n == 0)
            break; /* cannot happen for these kernels; produce() decides */
        {
            /* w = 1: at most 4 taps, summed inline */
            void *o = (char *)out + m * ch * osize;
            double inv = 1.0 / ws;
            if (IS_FLOAT && SRC_FLOAT)
                rpi_sum4_float_f(o, xs, wt, n, inv, chi);
            else if (IS_FLOAT)
                rpi_sum4_float(o, xs, wt, n, inv, chi);
            else
                rpi_sum4_double(o, xs, wt, n, inv, chi);
        }
        m++;
        k++;
    }
    *made = m;
}

/* fast_loop for one or two channels (audio): no tap lists, the sums stay
 * in registers. The same canonical sum: taps ascending, zero weights
 * left out, from -0.0, times 1 / wsum. */
static RPI_SPECIALIZE void small_loop(const rp_stream *st, pos_chunk *pos, void *out, size_t cap, size_t *made,
                                     const int LINEAR, const int IS_FLOAT, const int CH)
{
    const double *buf = st->buf;
    const long long buf_first = st->buf_first;
    long long last_in = st->n_recv - 1;
    const double support = st->support;
    const long long m_bound = st->m_bound;
    long long k = st->k_act, pc_k0 = pos->k0, pc_end = pos->k0 + (long long)pos->n;
    size_t m = *made;
    double last_h = -1.0, inv_w = 1.0;
    long long r = 0;
    if (st->N >= 0 && last_in > st->N - 1)
        last_in = st->N - 1;
    if (k < pc_k0)
        return;
    while (m < cap && k < m_bound) {
        double p, h, ws, acc[2] = { -0.0, -0.0 }, inv, kw4[4];
        long long i0, i, from, to;
        int c;
        size_t nb;
        chunk_position(st, pos, k, &pc_k0, &pc_end, &p, &h);
        {
            size_t avail = (size_t)(pc_end - k);
            if (avail > cap - m)
                avail = cap - m;
            if ((long long)avail > m_bound - k)
                avail = (size_t)(m_bound - k);
            if (avail > RPI_BATCH)
                avail = RPI_BATCH;
            nb = batch_small(pos->p + (k - pc_k0), pos->h + (k - pc_k0), avail, buf,
                             buf_first, last_in, out, m, LINEAR, IS_FLOAT, CH, 0);
            if (nb > 0) {
                m += nb;
                k += (long long)nb;
                continue;
            }
        }
        i0 = floor_ll(p);
        if (h <= 1.0 && LINEAR) {
            /* the tent's two taps: w0 = K(-f) never 0 (f < 1); w1 is 0 when
             * p sits on i0 (or so near that 1 - f rounds to 1) */
            const double *a;
            double f = p - (double)i0, w0, w1;
            if (i0 < buf_first || i0 + 1 > last_in)
                break;
            a = buf + (size_t)(i0 - buf_first) * CH;
            w0 = rpi_tent(-f);
            w1 = rpi_tent((double)(i0 + 1) - p);
            if (w1 != 0.0) {
                ws = w0 + w1;
                inv = 1.0 / ws;
                for (c = 0; c < CH; c++)
                    acc[c] = (w0 * a[c] + w1 * a[CH + c]) * inv;
            } else {
                inv = 1.0 / w0;
                for (c = 0; c < CH; c++)
                    acc[c] = w0 * a[c] * inv;
            }
        } else if (!LINEAR && h <= 1.0 && p == (double)i0 && i0 - 1 >= buf_first &&
                   i0 + 2 <= last_in) {
            /* Keys at w = 1 on a frame: K(0) = 1, K(+-1) = K(2) = 0 */
            const double *a = buf + (size_t)(i0 - buf_first) * CH;
            for (c = 0; c < CH; c++)
                acc[c] = 1.0 * a[c];
        } else if (!LINEAR && h <= 1.0 && i0 >= 3 && i0 < RPI_KEYS4_MAX_I0 &&
                   i0 - 1 >= buf_first && i0 + 2 <= last_in && p != (double)i0 &&
                   rpi_keys4(p, i0, kw4)) {
            /* Keys at w = 1 with four nonzero weights, in their order */
            const double *a = buf + (size_t)(i0 - 1 - buf_first) * CH;
            ws = ((kw4[0] + kw4[1]) + kw4[2]) + kw4[3];
            inv = 1.0 / ws;
            for (c = 0; c < CH; c++)
                acc[c] = (((kw4[0] * a[c] + kw4[1] * a[CH + c]) + kw4[2] * a[2 * CH + c]) +
                          kw4[3] * a[3 * CH + c]) * inv;
        } else {
            if (h <= 1.0) {
                from = i0 - 1;
                to = i0 + 2;
                if (last_h != 1.0) {
                    last_h = 1.0;
                    inv_w = 1.0;
                }
            } else {
                if (h > GATHER_W)
                    break;
                kernel_reach(h, support, &last_h, &inv_w, &r);
                from = i0 - r;
                to = i0 + r + 1;
            }
            if (from < buf_first || to > last_in)
                break;
            ws = -0.0;
            for (i = from; i <= to; i++) {
                double kw = LINEAR ? rpi_tent(((double)i - p) * inv_w)
                                   : rpi_keys(((double)i - p) * inv_w);
                const double *x = buf + (size_t)(i - buf_first) * CH;
                if (kw == 0.0)
                    continue;
                ws += kw;
                for (c = 0; c < CH; c++)
                    acc[c] += kw * x[c];
            }
            if (ws == -0.0)
                break; /* no weight: cannot happen; produce() decides */
            inv = 1.0 / ws;
            for (c = 0; c < CH; c++)
                acc[c] *= inv;
        }
        if (IS_FLOAT) {
            float *o = (float *)out + m * CH;
            for (c = 0; c < CH; c++)
                o[c] = rpi_to_float(acc[c]);
        } else {
            double *o = (double *)out + m * CH;
            for (c = 0; c < CH; c++)
                o[c] = acc[c];
        }
        m++;
        k++;
    }
    *made = m;
}


/* ---- this copy's entry points (loops.c's table) -------------------------- */

void FAST_NAME(run)(const rp_stream *st, pos_chunk *pos, void *out, size_t cap, size_t *made);
void FAST_NAME(direct)(const rp_stream *st, pos_chunk *pos, void *out, size_t cap,
                       size_t *made, const src_view *v);
void FAST_NAME(widen)(double *restrict dst, const float *restrict src, size_t n);

/* The loops for the stream's kernel, sample type and channel shape. */
void FAST_NAME(run)(const rp_stream *st, pos_chunk *pos, void *out, size_t cap, size_t *made)
{
    int lin = st->kern.d->family == RPI_FAMILY_TENT, fl = st->sample == RP_SAMPLE_FLOAT;
    src_view v;
#ifndef FAST_MANY_ONLY
    /* one or two channels of floats (audio) have loops of their own; of
     * doubles (a text column, a BVH joint) they take the loop of many:
     * their own copies cost build time and bought nothing measurable */
    if (st->ch == 2 && fl) {
        if (lin)
            small_loop(st, pos, out, cap, made, 1, 1, 2);
        else
            small_loop(st, pos, out, cap, made, 0, 1, 2);
        return;
    }
    if (st->ch == 1 && fl) {
        if (lin)
            small_loop(st, pos, out, cap, made, 1, 1, 1);
        else
            small_loop(st, pos, out, cap, made, 0, 1, 1);
        return;
    }
#endif
    v = window_view(st);
    /* the output's type is a store an output: a branch, not a copy */
    if (lin)
        fast_loop(st, pos, out, cap, made, &v, 1, fl, 0);
    else
        fast_loop(st, pos, out, cap, made, &v, 0, fl, 0);
}

/* The in-place loops for the stream's kernel and channel shape. */
void FAST_NAME(direct)(const rp_stream *st, pos_chunk *pos, void *out, size_t cap,
                       size_t *made, const src_view *v)
{
#ifndef FAST_MANY_ONLY
    if (st->ch == 2) {
        small_direct(st, pos, out, cap, made, v, 1, 2);
        return;
    }
    if (st->ch == 1) {
        small_direct(st, pos, out, cap, made, v, 1, 1);
        return;
    }
#endif
    if (st->kern.d->family == RPI_FAMILY_TENT)
        fast_loop(st, pos, out, cap, made, v, 1, 1, 1);
    else
        fast_loop(st, pos, out, cap, made, v, 0, 1, 1);
}

/* Float input into the double window: exact, and the widest loop of all
 * when there are many channels. The vector copies read 4 KiB ahead. */
void FAST_NAME(widen)(double *restrict dst, const float *restrict src, size_t n)
{
    size_t i = 0;
#if defined(__GNUC__) && defined(FAST_PREFETCH)
    size_t j;
    for (; i + 16 <= n; i += 16) {
        __builtin_prefetch((const void *)((uintptr_t)(src + i) + 4096));
        for (j = 0; j < 16; j++)
            dst[i + j] = (double)src[i + j];
    }
#endif
    for (; i < n; i++)
        dst[i] = (double)src[i];
}
