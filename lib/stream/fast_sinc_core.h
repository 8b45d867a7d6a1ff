/*
 * fast_sinc_core.h - the sinc kernels' fast loop, one source compiled once
 * per instruction set: fast_sinc_plain.c, fast_sinc_avx2.c and
 * fast_sinc_avx512.c each define RPI_ISA and include this file, and the
 * Makefile gives each its -m flags; simd.c holds the table of the copies
 * (doc/DESIGN.md, "Fast paths").
 * This file holds the loop and its sets of weights; fast_sinc_weights.h
 * the weights of one output, fast_sinc_sums.h the sums, fast_sinc_phase.h
 * the one pass of weights and sums where all taps share a cell.
 *
 * It computes the generic path's bytes: the weights by kernel_sinc.c's
 * expression, the sum in the lanes of stream.c's gather_lanes (tap i into
 * lane i mod 16, each lane ascending, combined pairwise). The copies
 * differ only in the instructions that carry out the same IEEE operations
 * in the same order (the compiler's, and intrinsics under __AVX2__ and
 * __AVX512F__; no FMA: -ffp-contract=off), so they give the same bytes;
 * the tests compare them with the generic path.
 *
 * Where it is faster than the generic path:
 * - w = 1 and p far enough from 0 (see phase_exact): every tap shares the
 *   sub-interval and t, so the weights are a Horner step over contiguous
 *   table rows, which vectorizes;
 * - w > 1 where the stream has a phase table for that width (kernel.h):
 *   the same Horner step over a cell's contiguous rows; for one and two
 *   channels, as at w = 1, in one pass with the sums (fast_sinc_phase.h);
 * - other w > 1: several taps' weights at once from the by-piece table, in
 *   two passes (where each tap falls, then the lookups);
 * - the weights are computed straight into the set that keeps them, and
 *   used from there: no copy per output (two channels double them in
 *   registers, or once in memory when a set is reused);
 * - the sums run 16 lanes at once, counted from each output's first tap
 *   (across taps for one and two channels, across channels for more, in
 *   blocks of 8 channels held in registers with AVX-512; in batches of
 *   outputs, 8 channels at a time from a contiguous copy, with AVX2 and
 *   AVX-512);
 * - outputs that share the fraction p - floor(p) and the width (constant
 *   speeds) share their weights and the weights' sum: a few recent sets are
 *   kept (wset).
 * It stops at the first output it cannot take: one whose taps reach past
 * the window or the signal's ends, a scatter-class output (w > GATHER_W),
 * or one with a zero weight inside its taps.
 */
#include <math.h>

#include "kernel.h"
#include "stream_impl.h"
#ifdef __AVX2__
#include <immintrin.h>
#endif

#define LANES 16   /* the sinc descriptors' lanes (kernel_sinc.c) */

#include "fast_sinc_weights.h"
#include "fast_sinc_sums.h"
#include "fast_sinc_phase.h"

/* What one set of weights keeps for the outputs that share it: the
 * weights (computed into its storage wd, from w on), their relative
 * lanes' sums, and where and while they hold. */
typedef struct wset {
    double f, inv_w;        /* the outputs' fraction p - floor(p) and 1 / w */
    double reuse_from;      /* valid for floor(p) >= this                  */
    long long first_off, n; /* taps floor(p) + first_off .. + n - 1         */
    double s[LANES];        /* relative lanes of the weights' sum           */
    double *wd;             /* storage: the candidates' weights             */
    const double *w;        /* the n that weigh: wd + the first's offset    */
    double *dup;            /* two channels: storage for each weight twice  */
    int doubled;            /* whether dup holds this set's weights         */
    double sum_at[LANES];   /* s combined for first mod LANES; NaN: not yet */
} wset;

/* The relative lanes' sums of the set's weights (in a local array: the
 * compiler cannot tell e->s from the weights, and would not keep the
 * sums in registers). */
static RPI_INLINE void wset_sums(wset *e)
{
    const double *restrict wt = e->w;
    const long long n = e->n;
    double s[LANES];
    long long j;
    size_t q;
    for (q = 0; q < LANES; q++)
        s[q] = -0.0;
    for (j = 0; j + LANES <= n; j += LANES)
        for (q = 0; q < LANES; q++)
            s[q] += wt[j + q];
    for (q = 0; j < n; j++, q++)
        s[q] += wt[j];
    for (q = 0; q < LANES; q++)
        e->s[q] = s[q];
}

/* A set's new weights w[0 .. n) in place, for the outputs of fraction f
 * and width 1 / inv_w whose first tap is floor(p) + first_off; its lanes'
 * sums (e->s) are the caller's. The taps' distances i - p, hence their
 * weights, depend on f and the width alone where they are exact:
 * p >= r + 2 (an unusable set is one no output passes). */
static RPI_INLINE void wset_keep(wset *e, const double *w, long long n, double f, double inv_w,
                                 long long first_off, long long i0, long long r)
{
    size_t q;
    e->w = w;
    e->n = n;
    e->doubled = 0;
    for (q = 0; q < LANES; q++)
        e->sum_at[q] = NAN;
    e->f = f;
    e->inv_w = inv_w;
    e->first_off = first_off;
    e->reuse_from = (double)i0 >= (double)r + 2.0 && i0 < 4503599627370496LL ? (double)r + 2.0
                                                                             : HUGE_VAL;
}

/* The weights' sum of an output whose first tap is at rotation rot: it
 * depends on the set and on the rotation alone, so each set keeps it per
 * rotation. */
static RPI_INLINE double wset_sum_at(wset *e, size_t rot)
{
    if (isnan(e->sum_at[rot]))
        e->sum_at[rot] = combine(e->s, 1, rot);
    return e->sum_at[rot];
}

/* Two channels, once a set is reused: each of its weights twice in a row
 * (dup), so that the sum runs along the frames' flat row as it does for
 * one channel; made once, it saves a shuffle per pair of taps in every
 * output that reuses the set. */
static void wset_double(wset *e)
{
    const double *restrict wt = e->w;
    double *restrict d = e->dup;
    long long j;
    for (j = 0; j < e->n; j++)
        d[2 * j] = d[2 * j + 1] = wt[j];
    e->doubled = 1;
}


/* The loop, written once and made twice (BATCHED constant): with the
 * batches of fast_sinc_sums.h for 8 channels and more, and without them,
 * so that one and two channels carry none of their tests (measured 5 %
 * on their ramps). */
static RPI_INLINE void sinc_loop(const rp_stream *st, pos_chunk *pos, void *out, size_t cap,
                                 size_t *made, const int BATCHED)
{
    (void)BATCHED;   /* the copies without batches */
    const kernel *kn = &st->kern;
    const size_t ch = (size_t)st->ch;
    long long k = st->k_act;
    size_t m = *made, e;
    double *acc = st->scratch;
    /* The weights of recent outputs, while valid for reuse: constant
     * speeds repeat a few fractions (v = 0.5: two; v = 1 and 2: one).
     * Sets 0 .. RPI_SINC_SETS-1 take outputs of w <= 2 (round robin); the
     * last takes any width. They live for this call only: a stream keeps
     * no weights between calls, so its bytes cannot depend on the blocks.
     * An empty set's fraction is NaN, which no output matches. */
    wset set[RPI_SINC_SETS + 1];
    size_t next = 0;
#ifdef SINC_BATCH
    /* the outputs waiting in a batch, and which sets hold their weights */
    batch_out bq[SINC_BATCH];
    size_t nb = 0;
    unsigned held = 0;
    long long b_lo = 0, b_hi = 0; /* the frames the waiting outputs read */
    int in_batch;
    const long long b_rows = (long long)(rpi_tbuf_doubles(st) / 8);
#define BATCH_FLUSH()                                                                     \
    do {                                                                                   \
        batch_run(st, bq, nb, b_lo, b_hi, out, m - nb);                                    \
        nb = 0;                                                                            \
        held = 0;                                                                          \
    } while (0)
#endif
    for (e = 0; e <= RPI_SINC_SETS; e++) {
        size_t at = e < RPI_SINC_SETS ? st->wbuf_taps + e * st->wset_len : 0;
        set[e].f = NAN;
        set[e].wd = st->wbuf + at;
        /* two channels: the doubled copies after all the sets (the
         * others have no room for them) */
        set[e].dup = ch == 2 ? st->wbuf + st->wbuf_taps + RPI_SINC_SETS * st->wset_len + 2 * at
                             : NULL;
    }
    while (m < cap && k < st->m_bound) {
        double p, h, w, inv_w, f;
        long long i0, r, lo, hi, first;
        const double *x, *cell;
        size_t cell_T;
        double cell_t;
        long long cell_ua, cell_n;
        int cell_rc;
        wset *use = NULL;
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
        for (e = 0; e < RPI_SINC_SETS; e++)
            if (set[e].f == f && set[e].inv_w == inv_w && (double)i0 >= set[e].reuse_from) {
                use = &set[e];
                break;
            }
        e = RPI_SINC_SETS;
        if (!use && set[e].f == f && set[e].inv_w == inv_w && (double)i0 >= set[e].reuse_from)
            use = &set[e];
        if (use) {
            first = i0 + use->first_off;
            if (ch == 2 && !use->doubled)
                wset_double(use);
        } else if (ch <= 2 && (cell_rc = shared_cell(kn, p, inv_w, i0, lo, &cell, &cell_T,
                                                      &cell_t, &cell_ua, &cell_n)) != 0) {
            /* rows of cubics shared by all taps (the table at w = 1, the
             * phase table wider): weights and sums in one pass
             * (fast_sinc_phase.h), the weights kept as any set's (one and
             * two channels never batch: no waiting output holds a set) */
            size_t rot;
            if (cell_rc < 0)
                break;
            use = (size_t)(hi - lo + 1) <= st->wset_len ? &set[next] : &set[RPI_SINC_SETS];
            use->f = NAN;
            first = lo + cell_ua;
            rot = (size_t)(first & (LANES - 1));
            x = st->buf + (size_t)(first - st->buf_first) * ch;
            if (!phase_one_pass(cell, cell_T, cell_n, cell_t, x, ch, rot, use->wd, use->s, acc))
                break;
            if (use != &set[RPI_SINC_SETS])
                next = (next + 1) % RPI_SINC_SETS;
            wset_keep(use, use->wd, cell_n, f, inv_w, first - i0, i0, r);
            rpi_put(st, out, m, acc, wset_sum_at(use, rot));
            m++;
            k++;
            continue;
        } else {
            long long n, off;
            /* the weights go straight into the set that will keep them:
             * the next of w <= 2 (round robin) if they fit, else the wide
             * one; what it held is gone whether or not they are usable */
            use = (size_t)(hi - lo + 1) <= st->wset_len ? &set[next] : &set[RPI_SINC_SETS];
#ifdef SINC_BATCH
            if (held >> (use - set) & 1u)
                BATCH_FLUSH();   /* that set holds weights a waiting output needs */
#endif
            use->f = NAN;
            if (!weights(kn, p, inv_w, i0, lo, hi, use->wd, st->wjbuf, &first, &n, &off))
                break;
            if (use != &set[RPI_SINC_SETS])
                next = (next + 1) % RPI_SINC_SETS;
            wset_keep(use, use->wd + off, n, f, inv_w, first - i0, i0, r);
            wset_sums(use);
        }
        x = st->buf + (size_t)(first - st->buf_first) * ch;
#ifdef SINC_BATCH
        /* a batch takes outputs whose frames fit the first cache level
         * (SINC_BATCH_TAPS) within its buffer */
        in_batch = BATCHED && use != &set[RPI_SINC_SETS] && use->n <= SINC_BATCH_TAPS;
        if (nb && (!in_batch || (first + use->n > b_hi ? first + use->n : b_hi) -
                                        (first < b_lo ? first : b_lo) > b_rows))
            BATCH_FLUSH();
        if (in_batch) {
            batch_out *o = &bq[nb++];
            if (nb == 1 || first < b_lo)
                b_lo = first;
            if (nb == 1 || first + use->n > b_hi)
                b_hi = first + use->n;
            o->first = first;
            o->w = use->w;
            o->n = use->n;
            o->rot = (size_t)(first & (LANES - 1));
            o->wsum = wset_sum_at(use, o->rot);
            held |= 1u << (use - set);
            m++;
            k++;
            if (nb == SINC_BATCH)
                BATCH_FLUSH();
            continue;
        }
#endif
        if (ch == 1)
            sum_one(x, use->w, first, use->n, acc);
        else if (ch == 2 && use->doubled)
            sum_two_doubled(x, use->dup, first, use->n, acc);
        else if (ch == 2)
            sum_two(x, use->w, first, use->n, acc);
        else
            sum_many(x, use->w, first, use->n, ch, st->lane_acc, acc);
        rpi_put(st, out, m, acc, wset_sum_at(use, (size_t)(first & (LANES - 1))));
        m++;
        k++;
    }
#ifdef SINC_BATCH
    if (nb)
        BATCH_FLUSH();
#undef BATCH_FLUSH
#endif
    *made = m;
}

/* this copy's entry point, rpi_sinc_run_plain, _avx2 or _avx512 (simd.h) */
#define SINC_NAME(x) RPI_ISA_NAME(rpi_sinc_##x)
void SINC_NAME(run)(const rp_stream *st, pos_chunk *pos, void *out, size_t cap, size_t *made);
void SINC_NAME(run)(const rp_stream *st, pos_chunk *pos, void *out, size_t cap, size_t *made)
{
#ifdef SINC_BATCH
    if (st->ch >= 8)
        sinc_loop(st, pos, out, cap, made, 1);
    else
#endif
        sinc_loop(st, pos, out, cap, made, 0);
}
