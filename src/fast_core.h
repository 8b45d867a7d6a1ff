/*
 * fast_core.h - the stream's fast loops for the tent and Keys: almost every
 * output of those kernels is computed here. One source compiled once per
 * instruction set (doc/DESIGN.md, "Fast paths"): fast_plain.c, fast_avx2.c
 * and fast_avx512.c each define FAST_ISA and include this file, and the
 * Makefile gives each its -m flags. fast.c holds the table of the copies.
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

#include "internal.h"
#include "kernel.h"
#include "stream_impl.h"
#include "sum.h"

#define FAST_CAT2(a, b) a##_##b
#define FAST_CAT(a, b) FAST_CAT2(a, b)
#define FAST_NAME(x) FAST_CAT(rpi_fast_##x, FAST_ISA)


/* The common case, in one tight loop: no output waits in the queue, the
 * kernel is narrow enough to gather, and all of an output's taps are real
 * frames in the window. It computes the canonical sum (the same weights,
 * zeros left out, ascending) straight into the output, with the hot state
 * in locals and the usual shapes (w = 1, one or two channels) spelled out.
 * It stops at the first output that is not such a case and leaves it to
 * produce(). */

/* floor for the finite positions of a map, without a libm call (plain
 * x86-64 has no rounding instruction, and this runs once per output). */
static inline long long floor_ll(double p)
{
    long long i = (long long)p;
    return (double)i > p ? i - 1 : i;
}

static inline long long ceil_ll(double x)
{
    long long i = (long long)x;
    return (double)i < x ? i + 1 : i;
}

/* The loops are written once and must be copied per case: tell GCC and
 * Clang to inline them even where their size heuristics would not. */
#if defined(__GNUC__)
#define RPI_SPECIALIZE inline __attribute__((always_inline))
#else
#define RPI_SPECIALIZE inline
#endif

/* One output from n taps into o, through sum.h; the taps are doubles in the
 * window, or floats when read straight from a float stream's input. */
/* The sum for the sample types, from the copy of instruction set SFX. */
#define RPI_SUM_FOR()                                                                    \
    do {                                                                                \
        if (IS_FLOAT && SRC_FLOAT)                                                      \
            rpi_sum_float_f(o, xs, wt, n, inv, ch, scratch);                             \
        else if (IS_FLOAT)                                                              \
            rpi_sum_float(o, xs, wt, n, inv, ch, scratch);                               \
        else                                                                            \
            rpi_sum_double(o, xs, wt, n, inv, ch, scratch);                              \
        return;                                                                         \
    } while (0)

static RPI_SPECIALIZE void emit_inv(void *o, const void *const *xs, const double *wt, int n,
                                   double inv, const int IS_FLOAT, const int SRC_FLOAT, int ch,
                                   double *scratch)
{
    RPI_SUM_FOR();
}
#undef RPI_SUM_FOR

static RPI_SPECIALIZE void emit(void *o, const void *const *xs, const double *wt, int n,
                               double ws, const int IS_FLOAT, const int SRC_FLOAT, int ch,
                               double *scratch)
{
    emit_inv(o, xs, wt, n, 1.0 / ws, IS_FLOAT, SRC_FLOAT, ch, scratch);
}

static src_view window_view(const rp_stream *st)
{
    src_view v;
    v.base = (const char *)st->buf;
    v.first = st->buf_first;
    v.last = st->n_recv - 1;
    v.m_bound = st->m_bound;
    return v;
}

/* The position of output k from the chunk of POS_CHUNK positions, refilled
 * when k leaves it. */
static RPI_SPECIALIZE void chunk_position(rp_stream *st, long long k, long long *pc_k0,
                                         long long *pc_end, double *p, double *h)
{
    if (k >= *pc_end) {
        st->pc_k0 = *pc_k0 = k;
        st->pc_n = POS_CHUNK;
        *pc_end = k + POS_CHUNK;
        rpi_map_eval_run(st->map, k, POS_CHUNK, &st->hint, st->pc_p, st->pc_h);
    }
    *p = st->pc_p[k - *pc_k0];
    *h = st->pc_h[k - *pc_k0];
}

/* 1 / w and the candidate half-range for a widened kernel; h is constant
 * within flat pieces, so divide and round only when it changes. */
static RPI_SPECIALIZE void kernel_reach(double h, double support, double *last_h,
                                       double *inv_w, long long *r)
{
    if (h != *last_h) {
        *last_h = h;
        *inv_w = 1.0 / h;
        *r = ceil_ll(support * h);
    }
}

/* ---- batches, for one and two channels ------------------------------------
 *
 * With one or two channels the per-output work is the weights, not the
 * multiply-adds, so outputs go a batch at a time: first every weight of
 * the batch in one loop across outputs (which vectorizes), then the sums.
 * A batch holds outputs of one class, which fixes the candidate taps:
 *   w = 1 (h <= 1):     tent i0, i0+1;         Keys i0-1 .. i0+2
 *   1 < w <= 2:         tent i0-1 .. i0+2;     Keys i0-3 .. i0+4
 * with i0 = floor(p). These contain every tap that can weigh anything: for
 * w <= 2 the computed |i - p| of the next candidate out is at least 2 (or
 * 4), and fl(1/w) >= 1/2, so its |x| rounds to at least 1 (or 2), where the
 * kernel is 0. The sum is the canonical one: a zero weight's product is
 * replaced by -0.0, the additive identity, which is the same as leaving the
 * tap out. Wider kernels and outputs near the window's ends go one at a
 * time. */

#define RPI_BATCH 64
/* sample idx of the frames at byte pointer a: float input read in place,
 * or the double window (SRC_FLOAT in scope) */
#define RPI_SAMPLE(a, idx)                                                               \
    (SRC_FLOAT ? (double)((const float *)(const void *)(a))[idx]                        \
               : ((const double *)(const void *)(a))[idx])
#define RPI_BATCH_MAX_P 4503599627370496.0 /* 2^52: i0 + j stays exact */
/* Reading a caller's block in place, the loads waited on memory (half the
 * time, where the widening copy into the window had streamed it): ask for
 * the input 2 KiB ahead of the frames being summed. */
#if defined(__GNUC__)
#define RPI_PREFETCH_AHEAD(a)                                                            \
    do {                                                                                \
        if (SRC_FLOAT)                                                                  \
            __builtin_prefetch((const void *)((uintptr_t)(a) + 2048));                  \
    } while (0)
#else
#define RPI_PREFETCH_AHEAD(a) ((void)0)
#endif

/* The weight of candidate j of a batch class at ax = |x|: rpi_tent or
 * rpi_keys there, as selects rather than branches so that the loop across
 * outputs vectorizes, and only the pieces the candidate can reach. With
 * i0 = floor(p), f = p - i0 and fl(1/w) in [1/2, 1], the computed |i - p|
 * of candidate j lies in a known interval, which rounding keeps:
 *   tent  w = 1:  f, 1 - f                       (below 1: 1 - ax)
 *   tent  wide:   1 + f, f, 1 - f, 2 - f        (the middle two: 1 - ax)
 *   Keys  w = 1:  1 + f, f, 1 - f, 2 - f        (outer [1, 2], inner [0, 1])
 *   Keys  wide:   3 + f .. 4 - f                (the middle two below 1)
 * and where an interval touches 1 or 2 both neighbouring pieces give 0
 * there, so the piece taken is rpi_keys's value. */
static RPI_SPECIALIZE double tap_weight(double ax, const int LINEAR, const int WIDE,
                                       const int j)
{
    double in, out;
    if (LINEAR) {
        int sure = WIDE ? (j == 1 || j == 2) : j == 0;
        return sure || ax < 1.0 ? 1.0 - ax : 0.0;
    }
    in = (1.5 * ax - 2.5) * ax * ax + 1.0;
    out = ((-0.5 * ax + 2.5) * ax - 4.0) * ax + 2.0;
    if (!WIDE)
        return j == 1 || j == 2 ? in : out;
    if (j == 3 || j == 4)
        return in;
    if (j == 2 || j == 5)
        return ax < 1.0 ? in : out;
    return ax < 2.0 ? out : 0.0;
}

/* A batch's weights: w[j][q] for candidate j of output q, 1 / their sum,
 * floor(p), and whether none is 0. */
typedef struct batch_w {
    double w[8][RPI_BATCH];
    double inv[RPI_BATCH], base[RPI_BATCH], full[RPI_BATCH];
} batch_w;

static RPI_SPECIALIZE void weights_body(const double *P, const double *H, size_t n,
                                       batch_w *b, const int LINEAR, const int WIDE)
{
    const int T = LINEAR ? (WIDE ? 4 : 2) : (WIDE ? 8 : 4);
    const int OFF = LINEAR ? (WIDE ? -1 : 0) : (WIDE ? -3 : -1);
    double iwv[RPI_BATCH];
    size_t q, same = 0;
    int j;
    if (WIDE) {
        /* 1 / w once for a batch of one speed: a division per output cost
         * as much as the rest of the weights */
        for (q = 0; q < n; q++)
            same += H[q] == H[0];
        if (same == n) {
            double iw0 = 1.0 / H[0];
            for (q = 0; q < n; q++)
                iwv[q] = iw0;
        } else {
            for (q = 0; q < n; q++)
                iwv[q] = 1.0 / H[q];
        }
    }
    for (q = 0; q < n; q++) {
        double p = P[q], i0 = floor(p), iw = WIDE ? iwv[q] : 1.0, ws = -0.0, all = 1.0;
        for (j = 0; j < T; j++) {
            double d = (i0 + (double)(j + OFF)) - p;
            double kw = tap_weight(fabs(WIDE ? d * iw : d), LINEAR, WIDE, j);
            b->w[j][q] = kw;
            ws += kw; /* a zero changes only a -0.0 start, which a later
                       * nonzero weight replaces: the same as leaving it out */
            all = kw != 0.0 ? all : 0.0;
        }
        b->inv[q] = 1.0 / ws;
        b->base[q] = i0;
        b->full[q] = all;
    }
}

/* One function per kernel and class: out of line, so that GCC vectorizes
 * each on its own (inlined into the big loops, it did not, depending on
 * what else they held). */
#define RPI_WEIGHTS(NAME, L, W)                                                          \
    RPI_NOINLINE static void NAME(const double *P, const double *H, size_t n, batch_w *b) \
    {                                                                                   \
        weights_body(P, H, n, b, L, W);                                                 \
    }
RPI_WEIGHTS(weights_t2, 1, 1)
RPI_WEIGHTS(weights_k1, 0, 0)
RPI_WEIGHTS(weights_k2, 0, 1)
#undef RPI_WEIGHTS

/* Whether every output of a batch has output 0's fraction p - floor(p) and
 * step h, as at integer speeds. Then they all have output 0's weights: each
 * i - p is computed exactly as (i - i0) - f, i0 + j being an exact integer.
 * base[q] gets floor(p) for the sums. Out of line for the same reason as
 * the weights. */
static RPI_INLINE int same_body(const double *P, const double *H, size_t n, double *base)
{
    double f0 = P[0] - floor(P[0]);
    size_t q, same = 0;
    for (q = 0; q < n; q++) {
        double i0 = floor(P[q]);
        base[q] = i0;
        same += (P[q] - i0 == f0) & (H[q] == H[0]);
    }
    return same == n;
}

RPI_NOINLINE static int same_fraction(const double *P, const double *H, size_t n,
                                      double *base)
{
    return same_body(P, H, n, base);
}

/* A batch's weights, through the function for its kernel and class. The
 * tent at w = 1 has none: batch_class computes its 2 candidates inline. */
static RPI_SPECIALIZE void batch_weights(const double *P, const double *H, size_t n,
                                        batch_w *b, const int LINEAR, const int WIDE)
{
    if (LINEAR)
        weights_t2(P, H, n, b);
    else
        (WIDE ? weights_k2 : weights_k1)(P, H, n, b);
}

/* A batch output's sums times 1 / the sum of its weights, into frame f. */
static RPI_SPECIALIZE void put_frame(void *out, size_t f, const double *s, double inv,
                                    const int IS_FLOAT, const int CH)
{
    int c;
    for (c = 0; c < CH; c++) {
        double v = s[c] * inv;
        if (IS_FLOAT)
            ((float *)out)[f * (size_t)CH + (size_t)c] = (float)v;
        else
            ((double *)out)[f * (size_t)CH + (size_t)c] = v;
    }
}

/* Outputs k .. k + n - 1 (positions P, steps H) of one class into out at
 * frame m, for n as large as the class, the window and `avail` allow.
 * Returns n; 0 when output k cannot go this way. */
static RPI_SPECIALIZE size_t batch_class(const double *P, const double *H, size_t avail,
                                        const void *src, long long buf_first,
                                        long long last_in, void *out, size_t m,
                                        const int LINEAR, const int WIDE, const int IS_FLOAT,
                                        const int CH, const int SRC_FLOAT)
{
    const char *buf = (const char *)src;
    const size_t fsize = (size_t)CH * (SRC_FLOAT ? sizeof(float) : sizeof(double));
    /* candidates i0 + OFF .. i0 + OFF + T - 1 */
    const int T = LINEAR ? (WIDE ? 4 : 2) : (WIDE ? 8 : 4);
    const int OFF = LINEAR ? (WIDE ? -1 : 0) : (WIDE ? -3 : -1);
    batch_w b;
    double plo = (double)(buf_first - OFF), phi = (double)(last_in - OFF - T + 2);
    size_t n = 0, q;
    int j, c;
    if (phi > RPI_BATCH_MAX_P)
        phi = RPI_BATCH_MAX_P;
    /* floor(p) + OFF >= buf_first and floor(p) + OFF + T - 1 <= last_in;
     * counted branch-free first, as the whole batch usually qualifies */
    for (q = 0; q < avail; q++)
        n += (P[q] >= plo) & (P[q] < phi) & (WIDE ? (H[q] > 1.0) & (H[q] <= 2.0) : H[q] <= 1.0);
    if (n != avail) {
        n = 0;
        while (n < avail && P[n] >= plo && P[n] < phi &&
               (WIDE ? H[n] > 1.0 && H[n] <= 2.0 : H[n] <= 1.0))
            n++;
    }
    if (n == 0)
        return 0;
    if (WIDE && (
        same_fraction(P, H, n, b.base))) {
        /* one set of weights: computed once, only its nonzero taps summed,
         * with the weights in registers */
        double wk[8], ws = -0.0, inv, iw = 1.0 / H[0], i00 = b.base[0];
        int off[8], nk = 0, u;
        for (j = 0; j < T; j++) {
            double d = (i00 + (double)(j + OFF)) - P[0];
            double kw = tap_weight(fabs(d * iw), LINEAR, 1, j);
            ws += kw;
            if (kw != 0.0) {
                wk[nk] = kw;
                off[nk++] = j * CH;
            }
        }
        inv = 1.0 / ws;
        for (q = 0; q < n; q++) {
            const char *a = buf + (size_t)((long long)b.base[q] + OFF - buf_first) * fsize;
            double s[2];
            for (c = 0; c < CH; c++)
                s[c] = wk[0] * RPI_SAMPLE(a, off[0] + c);
            for (u = 1; u < nk; u++) {
                double wu = wk[u];
                for (c = 0; c < CH; c++)
                    s[c] += wu * RPI_SAMPLE(a, off[u] + c);
            }
            put_frame(out, m + q, s, inv, IS_FLOAT, CH);
        }
        return n;
    }
    if (LINEAR) {
        /* the tent: weights inline (measured faster than the call for its
         * 2 or 4 candidates), its sure taps without the select */
        for (q = 0; q < n; q++) {
            double p = P[q], i0 = floor(p), iw = WIDE ? 1.0 / H[q] : 1.0, ws = -0.0;
            for (j = 0; j < T; j++) {
                double d = (i0 + (double)(j + OFF)) - p;
                double kw = tap_weight(fabs(WIDE ? d * iw : d), 1, WIDE, j);
                b.w[j][q] = kw;
                ws += kw;
            }
            b.inv[q] = 1.0 / ws;
            b.base[q] = i0;
        }
        for (q = 0; q < n; q++) {
            const char *a = buf + (size_t)((long long)b.base[q] + OFF - buf_first) * fsize;
            double s[2] = { -0.0, -0.0 };
            RPI_PREFETCH_AHEAD(a);
            for (j = 0; j < T; j++) {
                double wj = b.w[j][q];
                int sure = WIDE ? (j == 1 || j == 2) : j == 0;
                for (c = 0; c < CH; c++) {
                    double pr = wj * RPI_SAMPLE(a, j * CH + c);
                    s[c] += sure || wj != 0.0 ? pr : -0.0;
                }
            }
            put_frame(out, m + q, s, b.inv[q], IS_FLOAT, CH);
        }
        return n;
    }
    batch_weights(P, H, n, &b, 0, WIDE);
    for (q = 0; q < n; q++) {
        const char *a = buf + (size_t)((long long)b.base[q] + OFF - buf_first) * fsize;
        double s[2] = { -0.0, -0.0 };
        if (b.full[q] != 0.0) {
            /* no zero weight: the plain sum */
            for (j = 0; j < T; j++)
                for (c = 0; c < CH; c++)
                    s[c] += b.w[j][q] * RPI_SAMPLE(a, j * CH + c);
        } else {
            for (j = 0; j < T; j++) {
                double wj = b.w[j][q];
                for (c = 0; c < CH; c++) {
                    double pr = wj * RPI_SAMPLE(a, j * CH + c);
                    s[c] += wj != 0.0 ? pr : -0.0;
                }
            }
        }
        put_frame(out, m + q, s, b.inv[q], IS_FLOAT, CH);
    }
    return n;
}

/* The batch for output k, whose position is at P[0]: its class decides. */
static RPI_SPECIALIZE size_t batch_small(const double *P, const double *H, size_t avail,
                                        const void *src, long long buf_first,
                                        long long last_in, void *out, size_t m,
                                        const int LINEAR, const int IS_FLOAT, const int CH,
                                        const int SRC_FLOAT)
{
    if (H[0] <= 1.0)
        return batch_class(P, H, avail, src, buf_first, last_in, out, m, LINEAR, 0,
                           IS_FLOAT, CH, SRC_FLOAT);
    if (H[0] <= 2.0)
        return batch_class(P, H, avail, src, buf_first, last_in, out, m, LINEAR, 1,
                           IS_FLOAT, CH, SRC_FLOAT);
    return 0;
}

/* Outputs from a float stream's input block itself, for one or two
 * channels (see direct()): batch after batch while they can go that way. */
static RPI_SPECIALIZE void small_direct(rp_stream *st, void *out, size_t cap, size_t *made,
                                       const src_view *v, const int LINEAR, const int CH)
{
    long long k = st->k_act, pc_k0 = st->pc_k0, pc_end = st->pc_k0 + (long long)st->pc_n;
    long long last = v->last;
    size_t m = *made;
    if (st->N >= 0 && last > st->N - 1)
        last = st->N - 1;
    if (k < pc_k0)
        return;
    while (m < cap && k < v->m_bound) {
        double p, h;
        size_t avail, nb;
        chunk_position(st, k, &pc_k0, &pc_end, &p, &h);
        avail = (size_t)(pc_end - k);
        if (avail > cap - m)
            avail = cap - m;
        if ((long long)avail > v->m_bound - k)
            avail = (size_t)(v->m_bound - k);
        if (avail > RPI_BATCH)
            avail = RPI_BATCH;
        /* only w = 1 batches: wider ones and Keys measured faster from the
         * double window (their taps are read more than once) */
        nb = st->pc_h[k - pc_k0] > 1.0 ? 0
             : batch_class(st->pc_p + (k - pc_k0), st->pc_h + (k - pc_k0), avail, v->base,
                           v->first, last, out, m, LINEAR, 0, 1, CH, 1);
        if (nb == 0)
            break;
        m += nb;
        k += (long long)nb;
    }
    st->k_out += (long long)(m - *made);
    st->k_act = k;
    *made = m;
}

/* Ask for `bytes` of a caller's block from `a` on, a cache line at a
 * time: read in place, wide frames otherwise arrive one miss after another
 * (the window's widening copy had streamed them). */
static RPI_SPECIALIZE void prefetch_frames(uintptr_t a, size_t bytes, const int SRC_FLOAT)
{
#if defined(__GNUC__)
    size_t o;
    if (SRC_FLOAT)
        for (o = 0; o < bytes; o += 64)
            __builtin_prefetch((const void *)(a + o)); /* may lie past the block */
#else
    (void)a;
    (void)bytes;
    (void)SRC_FLOAT;
#endif
}

/* A batch of the wide class (1 < h <= 2) for 3 channels and more: the
 * weights of up to RPI_BATCH outputs in one vectorized loop (the per-output
 * loop below evaluates 2 more candidates each, one at a time), then each
 * output's nonzero taps summed across channels. The same canonical sum.
 * Returns the outputs made, 0 when output k cannot go this way. */
static RPI_SPECIALIZE size_t batch_many(rp_stream *st, const src_view *v, void *out, size_t m,
                                       size_t cap, long long k, long long pc_k0,
                                       long long pc_end, const int LINEAR, const int IS_FLOAT,
                                       const int SRC_FLOAT)
{
    const int T = LINEAR ? 4 : 8, OFF = LINEAR ? -1 : -3;
    const size_t ch = (size_t)st->ch;
    const size_t osize = IS_FLOAT ? sizeof(float) : sizeof(double);
    const size_t fsize = ch * (SRC_FLOAT ? sizeof(float) : sizeof(double));
    const double *P = st->pc_p + (k - pc_k0), *H = st->pc_h + (k - pc_k0);
    long long last = v->last;
    double plo, phi;
    const void *xs[8];
    double wt[8];
    batch_w b;
    size_t avail = (size_t)(pc_end - k), n = 0, q;
    int j;
    if (st->N >= 0 && last > st->N - 1)
        last = st->N - 1;
    if (avail > cap - m)
        avail = cap - m;
    if ((long long)avail > v->m_bound - k)
        avail = (size_t)(v->m_bound - k);
    if (avail > RPI_BATCH)
        avail = RPI_BATCH;
    plo = (double)(v->first - OFF);
    phi = (double)(last - OFF - T + 2);
    if (phi > RPI_BATCH_MAX_P)
        phi = RPI_BATCH_MAX_P;
    for (q = 0; q < avail; q++)
        n += (P[q] >= plo) & (P[q] < phi) & (H[q] > 1.0) & (H[q] <= 2.0);
    if (n != avail) {
        n = 0;
        while (n < avail && P[n] >= plo && P[n] < phi && H[n] > 1.0 && H[n] <= 2.0)
            n++;
    }
    if (n == 0)
        return 0;
    if (
        same_fraction(P, H, n, b.base)) {
        /* one set of weights for the batch (see same_body); Keys measured
         * faster through the caller's cache of the last output's taps */
        double ws = -0.0, iw = 1.0 / H[0], i00 = b.base[0], inv;
        size_t off[8];
        int nk = 0, u;
        if (!LINEAR)
            return 0;
        for (j = 0; j < T; j++) {
            double d = (i00 + (double)(j + OFF)) - P[0];
            double kw = tap_weight(fabs(d * iw), LINEAR, 1, j);
            ws += kw;
            if (kw != 0.0) {
                wt[nk] = kw;
                off[nk++] = (size_t)j * fsize;
            }
        }
        inv = 1.0 / ws;
        for (q = 0; q < n; q++) {
            const char *a = v->base + (size_t)((long long)b.base[q] + OFF - v->first) * fsize;
            prefetch_frames((uintptr_t)a + 8 * fsize, 2 * fsize, SRC_FLOAT);
            for (u = 0; u < nk; u++)
                xs[u] = a + off[u];
            emit_inv((char *)out + (m + q) * ch * osize, xs, wt, nk, inv, IS_FLOAT, SRC_FLOAT,
                     st->ch, st->scratch);
        }
        return n;
    }
    batch_weights(P, H, n, &b, LINEAR, 1);
    for (q = 0; q < n; q++) {
        const char *a = v->base + (size_t)((long long)b.base[q] + OFF - v->first) * fsize;
        int nz = 0;
        prefetch_frames((uintptr_t)a + 8 * fsize, 2 * fsize, SRC_FLOAT);
        for (j = 0; j < T; j++) {
            double w = b.w[j][q];
            xs[nz] = a + (size_t)j * fsize;
            wt[nz] = w;
            nz += w != 0.0;
        }
        emit_inv((char *)out + (m + q) * ch * osize, xs, wt, nz, b.inv[q], IS_FLOAT, SRC_FLOAT,
                 st->ch, st->scratch);
    }
    return n;
}

/* The loop for 3 channels and more, written once; fast_run() calls it with
 * constant LINEAR and IS_FLOAT so that the compiler makes one lean copy per
 * case (1 and 2 channels go to small_loop). */
static RPI_SPECIALIZE void fast_loop(rp_stream *st, void *out, size_t cap, size_t *made,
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
    long long k = st->k_act, pc_k0 = st->pc_k0, pc_end = st->pc_k0 + (long long)st->pc_n;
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
        chunk_position(st, k, &pc_k0, &pc_end, &p, &h);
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
                size_t nb = batch_many(st, v, out, m, cap, k, pc_k0, pc_end, LINEAR, IS_FLOAT,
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
    st->k_out += (long long)(m - *made);
    st->k_act = k;
    *made = m;
}

/* fast_loop for one or two channels (audio): no tap lists, the sums stay
 * in registers. The same canonical sum: taps ascending, zero weights
 * left out, from -0.0, times 1 / wsum. */
static RPI_SPECIALIZE void small_loop(rp_stream *st, void *out, size_t cap, size_t *made,
                                     const int LINEAR, const int IS_FLOAT, const int CH)
{
    const double *buf = st->buf;
    const long long buf_first = st->buf_first;
    long long last_in = st->n_recv - 1;
    const double support = st->support;
    const long long m_bound = st->m_bound;
    long long k = st->k_act, pc_k0 = st->pc_k0, pc_end = st->pc_k0 + (long long)st->pc_n;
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
        chunk_position(st, k, &pc_k0, &pc_end, &p, &h);
        {
            size_t avail = (size_t)(pc_end - k);
            if (avail > cap - m)
                avail = cap - m;
            if ((long long)avail > m_bound - k)
                avail = (size_t)(m_bound - k);
            if (avail > RPI_BATCH)
                avail = RPI_BATCH;
            nb = batch_small(st->pc_p + (k - pc_k0), st->pc_h + (k - pc_k0), avail, buf,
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
                o[c] = (float)acc[c];
        } else {
            double *o = (double *)out + m * CH;
            for (c = 0; c < CH; c++)
                o[c] = acc[c];
        }
        m++;
        k++;
    }
    st->k_out += (long long)(m - *made);
    st->k_act = k;
    *made = m;
}


/* ---- this copy's entry points (fast.c's table) -------------------------- */

void FAST_NAME(run)(rp_stream *st, void *out, size_t cap, size_t *made);
void FAST_NAME(direct)(rp_stream *st, void *out, size_t cap, size_t *made, const src_view *v);
void FAST_NAME(widen)(double *restrict dst, const float *restrict src, size_t n);

/* One copy of the loops per kernel, sample type and channel shape. */
void FAST_NAME(run)(rp_stream *st, void *out, size_t cap, size_t *made)
{
    int lin = st->kernel == RP_KERNEL_LINEAR, fl = st->sample == RP_SAMPLE_FLOAT;
    src_view v;
#ifndef FAST_MANY_ONLY
    if (st->ch == 2) {
        if (lin && fl)
            small_loop(st, out, cap, made, 1, 1, 2);
        else if (lin)
            small_loop(st, out, cap, made, 1, 0, 2);
        else if (fl)
            small_loop(st, out, cap, made, 0, 1, 2);
        else
            small_loop(st, out, cap, made, 0, 0, 2);
        return;
    }
    if (st->ch == 1) {
        if (lin && fl)
            small_loop(st, out, cap, made, 1, 1, 1);
        else if (lin)
            small_loop(st, out, cap, made, 1, 0, 1);
        else if (fl)
            small_loop(st, out, cap, made, 0, 1, 1);
        else
            small_loop(st, out, cap, made, 0, 0, 1);
        return;
    }
#endif
    v = window_view(st);
    if (lin && fl)
        fast_loop(st, out, cap, made, &v, 1, 1, 0);
    else if (fl)
        fast_loop(st, out, cap, made, &v, 0, 1, 0);
    else if (lin)
        fast_loop(st, out, cap, made, &v, 1, 0, 0);
    else
        fast_loop(st, out, cap, made, &v, 0, 0, 0);
}

/* The in-place loops for the stream's kernel and channel shape. */
void FAST_NAME(direct)(rp_stream *st, void *out, size_t cap, size_t *made, const src_view *v)
{
#ifndef FAST_MANY_ONLY
    if (st->ch == 2) {
        small_direct(st, out, cap, made, v, 1, 2);
        return;
    }
    if (st->ch == 1) {
        small_direct(st, out, cap, made, v, 1, 1);
        return;
    }
#endif
    if (st->kernel == RP_KERNEL_LINEAR)
        fast_loop(st, out, cap, made, v, 1, 1, 1);
    else
        fast_loop(st, out, cap, made, v, 0, 1, 1);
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
