/*
 * fast_sinc_sums.h - the sums of one output for the sinc kernels' fast
 * loop (fast_sinc_core.h, which includes it once per instruction set):
 * the generic path's 16 lanes (tap i into lane i mod 16, each lane
 * ascending, combined pairwise), for one, two and more channels, and the
 * batches of outputs the AVX2 copy sums together for 8 channels and more.
 */
#ifndef RPI_FAST_SINC_SUMS_H
#define RPI_FAST_SINC_SUMS_H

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
static void sum_two(const double *restrict x, const double *restrict w, long long first,
                    long long n, double *acc)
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

/* combine() for `width` channels at once, in place: the lanes of channel
 * c at la[q * stride + c], level by level, each pair's sum into the first
 * of it (absolute lane l is relative lane l - rot), the channels
 * contiguous so that each level vectorizes; the result into dst. */
static RPI_INLINE void combine_lanes(double *restrict la, size_t stride, size_t width,
                                     size_t rot, double *restrict dst)
{
    size_t step, l, c;
    const double *r;
    for (step = 1; step < LANES; step *= 2)
        for (l = 0; l < LANES; l += 2 * step) {
            double *restrict d = la + ((l + LANES - rot) & (LANES - 1)) * stride;
            const double *restrict e = la + ((l + step + LANES - rot) & (LANES - 1)) * stride;
            for (c = 0; c < width; c++)
                d[c] += e[c];
        }
    r = la + ((LANES - rot) & (LANES - 1)) * stride;
    for (c = 0; c < width; c++)
        dst[c] = r[c];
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
    size_t c, q, end = 0;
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
    combine_lanes(la, ch, ch, rot, acc);
}

/* Eight channels and more on AVX2 and AVX-512: the sums of one output read
 * n frames of 8 * ch bytes, more than the first cache level holds at 64
 * channels, so every output read its frames from the second level again
 * (measured: 1.7-2 cycles a vector multiply-add, against 0.85-0.9 where
 * they fit). So outputs of w <= 2 go in batches of up to RPI_SINC_BATCH,
 * and the sums run block by block of 8 channels across the batch's
 * outputs: the block's frames are copied once into a contiguous buffer
 * (rpi_tbuf; in the window, 64-byte pieces one frame apart would fall in a
 * few sets of the cache and evict each other), where they stay in the
 * first level from one output to the next. Each output's lanes are the
 * same sums in the same order, combined by combine_lanes as sum_many's.
 * The AVX-512 copy once went without them (its blocks of 8 channels keep
 * all 16 lanes in registers); measured on an AVX-512 Xeon, 64 channels of
 * sinc, ns an output and channel: v = 0.5 31 -> 24.5, v = 1.0595 38 -> 35,
 * v = 2 57.5 -> 42, now within 5-8 % of the AVX2 copy there. */
#if defined(__AVX2__)
#define SINC_BATCH RPI_SINC_BATCH
/* the most taps of a batched output (RPI_SINC_BATCH_TAPS): 8 channels of
 * 400 frames are 25 KiB, with the weights within a 32 KiB first level
 * (sinc-best at w = 2, 770 taps, is not batched) */
#define SINC_BATCH_TAPS RPI_SINC_BATCH_TAPS

typedef struct batch_out {
    long long first;   /* the first tap's frame                         */
    const double *w;   /* the weights, in a set the batch does not lose */
    long long n;
    size_t rot;        /* first mod LANES                              */
    double wsum;
} batch_out;

/* The 16 relative lanes of a block of 8 channels (x: the block's copy
 * from the output's first tap on, 8 samples a frame) into
 * tile[q * 8 + c]: four lanes at a time, two registers each, each lane's
 * taps ascending. */
static RPI_INLINE void tile8(const double *restrict x, const double *restrict wt, long long n,
                             double *restrict tile)
{
    size_t g;
    for (g = 0; g < LANES; g += 4) {
        __m256d a0, b0, a1, b1, a2, b2, a3, b3;
        long long j;
        a0 = b0 = a1 = b1 = a2 = b2 = a3 = b3 = _mm256_set1_pd(-0.0);
#define TILE_TAP(i, a, b)                                                                   \
    do {                                                                                     \
        const __m256d wv = _mm256_broadcast_sd(wt + j + (i));                               \
        const double *restrict xf = x + (size_t)(j + (i)) * 8;                               \
        a = _mm256_add_pd(a, _mm256_mul_pd(wv, _mm256_loadu_pd(xf)));                        \
        b = _mm256_add_pd(b, _mm256_mul_pd(wv, _mm256_loadu_pd(xf + 4)));                    \
    } while (0)
        for (j = (long long)g; j + 4 <= n; j += LANES) {
            TILE_TAP(0, a0, b0);
            TILE_TAP(1, a1, b1);
            TILE_TAP(2, a2, b2);
            TILE_TAP(3, a3, b3);
        }
        /* the last row of taps, if it has fewer than four */
        if (j < n)
            TILE_TAP(0, a0, b0);
        if (j + 1 < n)
            TILE_TAP(1, a1, b1);
        if (j + 2 < n)
            TILE_TAP(2, a2, b2);
#undef TILE_TAP
        _mm256_storeu_pd(tile + g * 8, a0);
        _mm256_storeu_pd(tile + g * 8 + 4, b0);
        _mm256_storeu_pd(tile + g * 8 + 8, a1);
        _mm256_storeu_pd(tile + g * 8 + 12, b1);
        _mm256_storeu_pd(tile + g * 8 + 16, a2);
        _mm256_storeu_pd(tile + g * 8 + 20, b2);
        _mm256_storeu_pd(tile + g * 8 + 24, a3);
        _mm256_storeu_pd(tile + g * 8 + 28, b3);
    }
}

/* tile8 for the bw < 8 channels past the last block, tap by tap. */
static void tile_rest(const double *restrict x, const double *restrict wt, long long n,
                      size_t ch, size_t bw, double *restrict tile)
{
    long long j;
    size_t q, c;
    for (q = 0; q < LANES; q++)
        for (c = 0; c < bw; c++)
            tile[q * 8 + c] = -0.0;
    for (j = 0; j < n; j++) {
        const double w = wt[j], *restrict xf = x + (size_t)j * ch;
        double *restrict t = tile + (size_t)(j & (LANES - 1)) * 8;
        for (c = 0; c < bw; c++)
            t[c] += w * xf[c];
    }
}

/* The batch's sums, block by block of 8 channels, then its outputs from
 * output m0 on. Its outputs' taps lie in frames lo .. hi - 1 (at most
 * rpi_tbuf_doubles / 8 of them). */
static void batch_run(const rp_stream *st, const batch_out *b, size_t nb, long long lo,
                      long long hi, void *out, size_t m0)
{
    const size_t ch = (size_t)st->ch, rows = (size_t)(hi - lo);
    const double *x = st->buf + (size_t)(lo - st->buf_first) * ch;
    double *res = st->lane_acc; /* nb x ch: LANES x ch doubles are there */
    double *restrict tb = rpi_tbuf(st);
    double tile[LANES * 8];
    size_t cb, i, r;
    for (cb = 0; cb + 8 <= ch; cb += 8) {
        const double *restrict xs = x + cb;
        for (r = 0; r < rows; r++) {
            size_t c;
            for (c = 0; c < 8; c++)
                tb[r * 8 + c] = xs[r * ch + c];
        }
        for (i = 0; i < nb; i++) {
            tile8(tb + (size_t)(b[i].first - lo) * 8, b[i].w, b[i].n, tile);
            combine_lanes(tile, 8, 8, b[i].rot, res + i * ch + cb);
        }
    }
    if (cb < ch)
        for (i = 0; i < nb; i++) {
            tile_rest(x + (size_t)(b[i].first - lo) * ch + cb, b[i].w, b[i].n, ch, ch - cb,
                      tile);
            combine_lanes(tile, 8, ch - cb, b[i].rot, res + i * ch + cb);
        }
    for (i = 0; i < nb; i++)
        rpi_put(st, out, m0 + i, res + i * ch, b[i].wsum);
}
#endif

#endif
