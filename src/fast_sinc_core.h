/*
 * fast_sinc_core.h - the sinc kernels' fast loop, one source compiled once
 * per instruction set: fast_sinc_plain.c, fast_sinc_avx2.c and
 * fast_sinc_avx512.c each define FAST_SINC_NAME and include this file, and
 * the Makefile gives each its -m flags (doc/DESIGN.md, "Fast paths").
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
 * - w > 1: several taps' weights at once from the by-piece table, in two
 *   passes (where each tap falls, then the lookups);
 * - the weights are computed straight into the set that keeps them, and
 *   used from there: no copy per output (two channels double them in
 *   registers, or once in memory when a set is reused);
 * - the sums run 16 lanes at once, counted from each output's first tap
 *   (across taps for one and two channels, across channels for more, in
 *   blocks of 8 channels held in registers with AVX-512);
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

/* Tap lo + q at w > 1 (base = lo), in two passes so that the lookups do
 * not wait on the arithmetic before them. Pass 1: where the tap falls in
 * the table, by the weight function's expression (kernel_sinc.c): its
 * piece j and t (a tap outside the table gets the zero piece past its
 * end and t = 0, so that it weighs +0: a zero of either sign is left out of
 * the sum however it is signed). */
static inline void wide_where(double base, int q, double p, double inv_w, double half,
                              double scale, double limit, double *t, int *j)
{
    double pos = (((base + (double)q) - p) * inv_w + half) * scale;
    int ok = (pos >= 0.0) & (pos < limit);
    /* pc >= 0: floor is the truncation the weight function takes */
    double pc = ok ? pos : 0.0, fl = floor(pc);
    *t = pc - fl;
    *j = ok ? (int)fl : (int)limit;
}

/* Pass 2: the weight from piece j's four coefficients at t. */
static inline double wide_weight(const double *tab, int j, double t)
{
    const double *c = tab + 4 * (size_t)j;
    return c[0] + t * (c[1] + t * (c[2] + t * c[3]));
}

#ifdef __AVX2__
#include <immintrin.h>
/* wide_where for taps 0 .. 4 floor(len / 4) - 1, four at a time, the same
 * IEEE operations in the same order (no FMA), so the same bytes. Returns
 * the taps done. */
static inline int wide_where4(double base, double p, double inv_w, double half, double scale,
                              double limit, int len, double *restrict tt, int *restrict jj)
{
    const __m256d vb = _mm256_set1_pd(base), vp = _mm256_set1_pd(p);
    const __m256d vw = _mm256_set1_pd(inv_w), vh = _mm256_set1_pd(half);
    const __m256d vs = _mm256_set1_pd(scale), vl = _mm256_set1_pd(limit);
    const __m256d zero = _mm256_setzero_pd(), four = _mm256_set1_pd(4.0);
    const __m128i vend = _mm_set1_epi32((int)limit);
    __m256d vq = _mm256_set_pd(3.0, 2.0, 1.0, 0.0);
    int q;
    for (q = 0; q + 4 <= len; q += 4, vq = _mm256_add_pd(vq, four)) {
        __m256d pos = _mm256_mul_pd(
            _mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(_mm256_add_pd(vb, vq), vp), vw), vh), vs);
        __m256d ok = _mm256_and_pd(_mm256_cmp_pd(pos, zero, _CMP_GE_OQ),
                                   _mm256_cmp_pd(pos, vl, _CMP_LT_OQ));
        __m256d pc = _mm256_and_pd(pos, ok), fl = _mm256_floor_pd(pc);
        /* the mask's four 64-bit lanes narrowed to 32 bits, for the pieces */
        __m128i ok32 = _mm256_cvtpd_epi32(_mm256_and_pd(ok, _mm256_set1_pd(-1.0)));
        _mm256_storeu_pd(tt + q, _mm256_sub_pd(pc, fl));
        _mm_storeu_si128((__m128i *)(jj + q),
                         _mm_blendv_epi8(vend, _mm256_cvttpd_epi32(fl), ok32));
    }
    return q;
}

/* wide_weight four taps at a time: each tap's coefficients are two 16-byte
 * loads, paired into columns c0 .. c3 by inserts and unpacks (loads and
 * shuffles, not gathers: gathers are slow on many CPUs). Returns the taps
 * done. */
static inline int wide_weights4(const double *tab, const int *restrict jj, int len,
                                double *restrict wt)
{
    int q;
    for (q = 0; q + 4 <= len; q += 4) {
        const double *A = tab + 4 * (size_t)jj[q], *B = tab + 4 * (size_t)jj[q + 1];
        const double *C = tab + 4 * (size_t)jj[q + 2], *D = tab + 4 * (size_t)jj[q + 3];
        __m256d t = _mm256_loadu_pd(wt + q);
        __m256d x01 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(A)),
                                           _mm_loadu_pd(C), 1);
        __m256d y01 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(B)),
                                           _mm_loadu_pd(D), 1);
        __m256d x23 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(A + 2)),
                                           _mm_loadu_pd(C + 2), 1);
        __m256d y23 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(B + 2)),
                                           _mm_loadu_pd(D + 2), 1);
        __m256d c0 = _mm256_unpacklo_pd(x01, y01), c1 = _mm256_unpackhi_pd(x01, y01);
        __m256d c2 = _mm256_unpacklo_pd(x23, y23), c3 = _mm256_unpackhi_pd(x23, y23);
        _mm256_storeu_pd(
            wt + q,
            _mm256_add_pd(c0, _mm256_mul_pd(
                                  t, _mm256_add_pd(
                                         c1, _mm256_mul_pd(
                                                 t, _mm256_add_pd(c2, _mm256_mul_pd(t, c3)))))));
    }
    return q;
}
#endif

#ifdef __AVX512F__
/* The weights of taps 0 .. 8 floor(len / 8) - 1 in one pass, eight at a
 * time, for AVX-512: the coefficients by gathers (measured faster there
 * than eight loads and a transpose), a tap outside the table weighing
 * +0 by a mask. Returns the taps done. */
static inline int wide_weights8(const double *tab, double base, double p, double inv_w,
                                double half, double scale, double limit, int len,
                                double *restrict wt)
{
    const __m512d vb = _mm512_set1_pd(base), vp = _mm512_set1_pd(p);
    const __m512d vw = _mm512_set1_pd(inv_w), vh = _mm512_set1_pd(half);
    const __m512d vs = _mm512_set1_pd(scale), vl = _mm512_set1_pd(limit);
    const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0);
    const __m512d eight = _mm512_set1_pd(8.0);
    __m512d vq = _mm512_set_pd(7.0, 6.0, 5.0, 4.0, 3.0, 2.0, 1.0, 0.0);
    int q;
    for (q = 0; q + 8 <= len; q += 8, vq = _mm512_add_pd(vq, eight)) {
        __m512d pos = _mm512_mul_pd(
            _mm512_add_pd(_mm512_mul_pd(_mm512_sub_pd(_mm512_add_pd(vb, vq), vp), vw), vh), vs);
        __mmask8 ok = _mm512_cmp_pd_mask(pos, zero, _CMP_GE_OQ) &
                      _mm512_cmp_pd_mask(pos, vl, _CMP_LT_OQ);
        __m512d pc = _mm512_maskz_mov_pd(ok, pos);
        __m512d fl = _mm512_roundscale_pd(pc, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
        __m512d t = _mm512_sub_pd(pc, fl);
        __m256i j4 = _mm256_slli_epi32(_mm512_cvttpd_epi32(fl), 2);
        __m512d c0 = _mm512_i32gather_pd(j4, tab, 8);
        __m512d c1 = _mm512_i32gather_pd(j4, tab + 1, 8);
        __m512d c2 = _mm512_i32gather_pd(j4, tab + 2, 8);
        __m512d c3 = _mm512_i32gather_pd(j4, tab + 3, 8);
        __m512d w = _mm512_add_pd(
            c0, _mm512_mul_pd(t, _mm512_add_pd(
                                     c1, _mm512_mul_pd(t, _mm512_add_pd(c2, _mm512_mul_pd(t, c3))))));
        _mm512_storeu_pd(wt + q, _mm512_mul_pd(w, _mm512_maskz_mov_pd(ok, one)));
    }
    return q;
}
#endif

/* The weights of the output at p (width 1 / inv_w) over candidates lo..hi,
 * into wt[0 .. hi - lo] (jj: scratch of as many ints): *first and *n give
 * the taps that weigh anything, wt[off .. off + n) their weights. 0 when a
 * zero weight lies among them (the generic path leaves it out of the sum;
 * this loop does not try). */
static inline int weights(const kernel *k, double p, double inv_w, long long i0, long long lo,
                          long long hi, double *restrict wt, int *restrict jj, long long *first,
                          long long *n, long long *off)
{
    const size_t U = k->units;
    long long a, b, j, zeros = 0; /* 64 bits, as the weights: the test vectorizes */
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
            zeros |= (long long)(w == 0.0);
        }
        *first = f0;
        *n = (long long)U;
        *off = 0;
        return !zeros;
    }
    {
        /* each tap its own piece of the table (wide_where, wide_weight):
         * eight taps at a time in one pass in the AVX-512 copy, then four
         * at a time in two passes in the AVX2 and AVX-512 ones; 32-bit
         * pieces (the table has < 2^31 entries) */
        const double *tab = k->by_sub;
        const double half = k->half, scale = k->scale, limit = k->limit;
        const double base = (double)lo;
        const int len = (int)(hi - lo + 1);   /* taps of one output: < 2^31 */
        int q = 0, q1;
#if defined(__AVX512F__)
        q = wide_weights8(tab, base, p, inv_w, half, scale, limit, len, wt);
#endif
        q1 = q;
#ifdef __AVX2__
        q1 += wide_where4(base + (double)q, p, inv_w, half, scale, limit, len - q, wt + q, jj + q);
#endif
        for (; q1 < len; q1++)
            wide_where(base, q1, p, inv_w, half, scale, limit, wt + q1, jj + q1);
#ifdef __AVX2__
        q += wide_weights4(tab, jj + q, len - q, wt + q);
#endif
        for (; q < len; q++)
            wt[q] = wide_weight(tab, jj[q], wt[q]);
    }
    for (a = 0; a <= hi - lo && wt[a] == 0.0; a++)
        ;
    for (b = hi - lo; b >= a && wt[b] == 0.0; b--)
        ;
    if (a > b)
        return 0;
    for (j = a; j <= b; j++)
        zeros |= (long long)(wt[j] == 0.0);
    *first = lo + a;
    *n = b - a + 1;
    *off = a;
    return !zeros;
}

/* Lane l of an output whose first tap is `first` is its taps i with
 * i mod LANES == l, ascending (stream.c's gather_lanes). The loops below
 * fill lanes relative to the first tap: relative lane q holds taps
 * first + q, first + q + LANES, ..., which is absolute lane
 * (first + q) mod LANES, in the same order. So no tap goes one by one to
 * reach an aligned group; the rotation is undone when the lanes are
 * combined, pairwise in absolute order: (l0 + l1) + (l2 + l3) ...
 * `stride` apart: the lanes of one channel. Spelled out level by level so
 * that the partial sums stay in registers. */
static inline double combine(const double *r, size_t stride, size_t rot)
{
    double b[LANES / 2], c[LANES / 4];
    size_t l;
    for (l = 0; l < LANES / 2; l++)
        b[l] = r[((2 * l + LANES - rot) & (LANES - 1)) * stride] +
               r[((2 * l + 1 + LANES - rot) & (LANES - 1)) * stride];
    for (l = 0; l < LANES / 4; l++)
        c[l] = b[2 * l] + b[2 * l + 1];
    return (c[0] + c[1]) + (c[2] + c[3]);
}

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

/* The relative lanes' sums of the set's weights. */
static void wset_sums(wset *e)
{
    const double *restrict wt = e->w;
    const long long n = e->n;
    long long j;
    size_t q;
    for (q = 0; q < LANES; q++) {
        e->s[q] = -0.0;
        e->sum_at[q] = NAN;
    }
    for (j = 0; j + LANES <= n; j += LANES)
        for (q = 0; q < LANES; q++)
            e->s[q] += wt[j + q];
    for (q = 0; j < n; j++, q++)
        e->s[q] += wt[j];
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

/* One channel: tap j (relative lane j mod LANES) is x[j]. */
static RPI_INLINE void sum_one(const double *restrict x, const double *restrict w,
                               long long first, long long n, double *acc)
{
    double a[LANES];
    size_t q;
    long long j;
    for (q = 0; q < LANES; q++)
        a[q] = -0.0;
    for (j = 0; j + LANES <= n; j += LANES)
        for (q = 0; q < LANES; q++)
            a[q] += w[j + q] * x[j + q];
    for (q = 0; j < n; j++, q++)
        a[q] += w[j] * x[j];   /* the tail: less than one group */
    acc[0] = combine(a, 1, (size_t)(first & (LANES - 1)));
}

/* Two channels: the frames' samples are a flat row x[0 .. 2n), tap j's at
 * x[2j], x[2j + 1]; relative lane q of channel c accumulates at a[2q + c],
 * so that 2 LANES accumulators run along the row. AVX2: each pair of
 * weights is doubled in a register (w0 w0 w1 w1), not in memory. */
static void sum_two(const double *restrict x, const double *restrict w,
                               long long first, long long n, double *acc)
{
    double a[LANES * 2];
    const size_t rot = (size_t)(first & (LANES - 1));
    size_t q;
    long long j = 0;
#ifdef __AVX2__
    {
        __m256d a0, a1, a2, a3, a4, a5, a6, a7;
        a0 = a1 = a2 = a3 = a4 = a5 = a6 = a7 = _mm256_set1_pd(-0.0);
#define TWO_TAPS(q, acc)                                                                      \
    acc = _mm256_add_pd(                                                                      \
        acc, _mm256_mul_pd(_mm256_permute_pd(_mm256_broadcast_pd((const __m128d *)(w + j + (q))), \
                                             0xc),                                             \
                           _mm256_loadu_pd(x + 2 * (j + (q)))))
        for (; j + LANES <= n; j += LANES) {
            TWO_TAPS(0, a0);
            TWO_TAPS(2, a1);
            TWO_TAPS(4, a2);
            TWO_TAPS(6, a3);
            TWO_TAPS(8, a4);
            TWO_TAPS(10, a5);
            TWO_TAPS(12, a6);
            TWO_TAPS(14, a7);
        }
#undef TWO_TAPS
        _mm256_storeu_pd(a, a0);
        _mm256_storeu_pd(a + 4, a1);
        _mm256_storeu_pd(a + 8, a2);
        _mm256_storeu_pd(a + 12, a3);
        _mm256_storeu_pd(a + 16, a4);
        _mm256_storeu_pd(a + 20, a5);
        _mm256_storeu_pd(a + 24, a6);
        _mm256_storeu_pd(a + 28, a7);
    }
#else
    for (q = 0; q < LANES * 2; q++)
        a[q] = -0.0;
    for (; j + LANES <= n; j += LANES)
        for (q = 0; q < LANES; q++) {
            a[2 * q] += w[j + q] * x[2 * (j + q)];
            a[2 * q + 1] += w[j + q] * x[2 * (j + q) + 1];
        }
#endif
    for (q = 0; j < n; j++, q++) {   /* the tail: less than one group */
        a[2 * q] += w[j] * x[2 * j];
        a[2 * q + 1] += w[j] * x[2 * j + 1];
    }
    acc[0] = combine(a, 2, rot);
    acc[1] = combine(a + 1, 2, rot);
}

/* sum_two with the weights doubled (wset_double): sample m of the row
 * (tap m / 2, channel m mod 2) times d[m] into a[m mod 2 LANES], the same
 * products in the same order. */
static RPI_INLINE void sum_two_doubled(const double *restrict x, const double *restrict d,
                                       long long first, long long n, double *acc)
{
    double a[LANES * 2];
    const size_t rot = (size_t)(first & (LANES - 1)), len = 2 * (size_t)n;
    size_t q, m;
    for (q = 0; q < LANES * 2; q++)
        a[q] = -0.0;
    for (m = 0; m + LANES * 2 <= len; m += LANES * 2)
        for (q = 0; q < LANES * 2; q++)
            a[q] += d[m + q] * x[m + q];
    for (q = 0; m < len; m++, q++)
        a[q] += d[m] * x[m];
    acc[0] = combine(a, 2, rot);
    acc[1] = combine(a + 1, 2, rot);
}

/* Three channels and more: relative lane q of channel c at la[q * ch + c].
 * AVX-512: blocks of 8 channels with their 16 lanes in registers, so that
 * a tap costs a load and a multiply-add per vector, not a load and a store
 * of its lane too; the channels past the last block (and every channel in
 * the other copies) tap by tap across them. */
#if defined(__AVX512F__)
#define MANY_TAP(q)                                                                    \
    a##q = _mm512_add_pd(a##q, _mm512_mul_pd(_mm512_set1_pd(wt[j + q]),                \
                                             _mm512_loadu_pd(x + (size_t)(j + q) * ch + cb)))
#define MANY_PUT(q) _mm512_storeu_pd(la + (size_t)q * ch + cb, a##q)
#endif
static inline void sum_many(const double *restrict x, const double *restrict wt,
                            long long first, long long n, size_t ch, double *restrict la,
                            double *acc)
{
    const size_t rot = (size_t)(first & (LANES - 1));
    size_t c, q, step, l, end = 0;
    long long j;
#if defined(__AVX512F__)
    size_t cb;
    end = ch - ch % 8;
    for (cb = 0; cb < end; cb += 8) {
        __m512d a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11, a12, a13, a14, a15;
        a0 = a1 = a2 = a3 = a4 = a5 = a6 = a7 = _mm512_set1_pd(-0.0);
        a8 = a9 = a10 = a11 = a12 = a13 = a14 = a15 = a0;
        for (j = 0; j + LANES <= n; j += LANES) {
            MANY_TAP(0); MANY_TAP(1); MANY_TAP(2); MANY_TAP(3);
            MANY_TAP(4); MANY_TAP(5); MANY_TAP(6); MANY_TAP(7);
            MANY_TAP(8); MANY_TAP(9); MANY_TAP(10); MANY_TAP(11);
            MANY_TAP(12); MANY_TAP(13); MANY_TAP(14); MANY_TAP(15);
        }
        MANY_PUT(0); MANY_PUT(1); MANY_PUT(2); MANY_PUT(3);
        MANY_PUT(4); MANY_PUT(5); MANY_PUT(6); MANY_PUT(7);
        MANY_PUT(8); MANY_PUT(9); MANY_PUT(10); MANY_PUT(11);
        MANY_PUT(12); MANY_PUT(13); MANY_PUT(14); MANY_PUT(15);
        for (q = 0; j < n; j++, q++) {
            const double w = wt[j], *restrict xf = x + (size_t)j * ch + cb;
            double *restrict d = la + q * ch + cb;
            for (c = 0; c < 8; c++)
                d[c] += w * xf[c];
        }
    }
#endif
    if (end < ch) {
        for (q = 0; q < LANES; q++)
            for (c = end; c < ch; c++)
                la[q * ch + c] = -0.0;
        for (j = 0; j < n; j++) {
            double w = wt[j], *restrict a = la + (size_t)(j & (LANES - 1)) * ch;
            const double *restrict xf = x + (size_t)j * ch;
            for (c = end; c < ch; c++)
                a[c] += w * xf[c];
        }
    }
    /* combine() for every channel at once, in place: level by level, each
     * pair's sum into the first of it (absolute lane l is relative lane
     * l - rot), the channels contiguous so that each level vectorizes */
    for (step = 1; step < LANES; step *= 2)
        for (l = 0; l < LANES; l += 2 * step) {
            double *restrict d = la + ((l + LANES - rot) & (LANES - 1)) * ch;
            const double *restrict e = la + ((l + step + LANES - rot) & (LANES - 1)) * ch;
            for (c = 0; c < ch; c++)
                d[c] += e[c];
        }
    {
        const double *r = la + ((LANES - rot) & (LANES - 1)) * ch;
        for (c = 0; c < ch; c++)
            acc[c] = r[c];
    }
}

void FAST_SINC_NAME(const rp_stream *st, pos_chunk *pos, void *out, size_t cap, size_t *made);
void FAST_SINC_NAME(const rp_stream *st, pos_chunk *pos, void *out, size_t cap, size_t *made)
{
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
    for (e = 0; e <= RPI_SINC_SETS; e++) {
        size_t at = e < RPI_SINC_SETS ? st->wbuf_taps + e * st->wset_len : 0;
        set[e].f = NAN;
        set[e].wd = st->wbuf + at;
        /* two channels: the doubled copies after all the sets */
        set[e].dup = st->wbuf + st->wbuf_taps + RPI_SINC_SETS * st->wset_len + 2 * at;
    }
    while (m < cap && k < st->m_bound) {
        double p, h, w, inv_w, f;
        long long i0, r, lo, hi, first;
        const double *x;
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
        for (e = 0; e <= RPI_SINC_SETS; e++)
            if (set[e].f == f && set[e].inv_w == inv_w && (double)i0 >= set[e].reuse_from) {
                use = &set[e];
                break;
            }
        if (use) {
            first = i0 + use->first_off;
            if (ch == 2 && !use->doubled)
                wset_double(use);
        } else {
            long long n, off;
            /* the weights go straight into the set that will keep them:
             * the next of w <= 2 (round robin) if they fit, else the wide
             * one; what it held is gone whether or not they are usable */
            use = (size_t)(hi - lo + 1) <= st->wset_len ? &set[next] : &set[RPI_SINC_SETS];
            use->f = NAN;
            if (!weights(kn, p, inv_w, i0, lo, hi, use->wd, st->wjbuf, &first, &n, &off))
                break;
            if (use != &set[RPI_SINC_SETS])
                next = (next + 1) % RPI_SINC_SETS;
            use->w = use->wd + off;
            use->n = n;
            use->doubled = 0;
            wset_sums(use);
            /* the taps' distances i - p, hence their weights, depend on f
             * and the width alone where they are exact: p >= r + 2 (an
             * unusable set is one no output passes) */
            use->f = f;
            use->inv_w = inv_w;
            use->first_off = first - i0;
            use->reuse_from = (double)i0 >= (double)r + 2.0 && i0 < 4503599627370496LL
                                  ? (double)r + 2.0 : HUGE_VAL;
        }
        x = st->buf + (size_t)(first - st->buf_first) * ch;
        if (ch == 1)
            sum_one(x, use->w, first, use->n, acc);
        else if (ch == 2 && use->doubled)
            sum_two_doubled(x, use->dup, first, use->n, acc);
        else if (ch == 2)
            sum_two(x, use->w, first, use->n, acc);
        else
            sum_many(x, use->w, first, use->n, ch, st->lane_acc, acc);
        {
            /* the weights' sum: it depends on the set and on the lanes'
             * rotation alone, so each set keeps it per rotation */
            const size_t rot = (size_t)(first & (LANES - 1));
            if (isnan(use->sum_at[rot]))
                use->sum_at[rot] = combine(use->s, 1, rot);
            rpi_put(st, out, m, acc, use->sum_at[rot]);
        }
        m++;
        k++;
    }
    *made = m;
}
