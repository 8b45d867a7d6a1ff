/*
 * two_b_core.h - stage B's sum (doc/DESIGN.md, "Two stages"), one source
 * compiled once per instruction set: two_b_plain.c, two_b_avx2.c and
 * two_b_avx512.c each define RPI_ISA and include this file.
 *
 * An output's T weights from its cell of stage B's table, then each
 * channel's sum over the T rows of z in 4 lanes, tap i into lane i mod 4,
 * each lane ascending, combined (l0 + l1) + (l2 + l3), times 1 / W. The
 * loops for one channel, two, and more are the same operations in the same
 * order (no FMA: -ffp-contract=off), laid out so that a compiler may run
 * lanes of them side by side: every copy gives the plain copy's bytes.
 */
#include <stddef.h>
#if defined(__AVX2__) || defined(__AVX512F__)
#include <immintrin.h>
#endif

/* this copy's entry point, rpi_two_b_plain, _avx2 or _avx512 (simd.h) */
#define TWOB_NAME(x) RPI_ISA_NAME(rpi_two_b_##x)

#define TWOB_MAX_TAPS 64

void TWOB_NAME(sum)(const double *cell, size_t T, double u, const double *rows, size_t ch,
                    double inv, double *y);
void TWOB_NAME(sum)(const double *cell, size_t T, double u, const double *rows, size_t ch,
                    double inv, double *y)
{
    double wt[TWOB_MAX_TAPS], wd[2 * TWOB_MAX_TAPS];
    const double *restrict c0 = cell, *restrict c1 = cell + T, *restrict c2 = cell + 2 * T;
    const double *restrict c3 = cell + 3 * T;
    size_t i, c;
#ifdef __AVX512F__
    if (ch == 2 && T % 8 == 0) {
        /* eight weights a vector, and four taps of both channels a vector:
         * lane (i mod 4) of channel c at 2 (i mod 4) + c, as below */
        const __m512d uu = _mm512_set1_pd(u);
        const __m512i lo = _mm512_set_epi64(3, 3, 2, 2, 1, 1, 0, 0);
        const __m512i hi = _mm512_set_epi64(7, 7, 6, 6, 5, 5, 4, 4);
        __m512d A = _mm512_set1_pd(-0.0);
        double a[8];
        for (i = 0; i < T; i += 8) {
            __m512d v = _mm512_add_pd(_mm512_loadu_pd(c2 + i),
                                      _mm512_mul_pd(uu, _mm512_loadu_pd(c3 + i)));
            v = _mm512_add_pd(_mm512_loadu_pd(c1 + i), _mm512_mul_pd(uu, v));
            v = _mm512_add_pd(_mm512_loadu_pd(c0 + i), _mm512_mul_pd(uu, v));
            A = _mm512_add_pd(A, _mm512_mul_pd(_mm512_permutexvar_pd(lo, v),
                                               _mm512_loadu_pd(rows + 2 * i)));
            A = _mm512_add_pd(A, _mm512_mul_pd(_mm512_permutexvar_pd(hi, v),
                                               _mm512_loadu_pd(rows + 2 * i + 8)));
        }
        _mm512_storeu_pd(a, A);
        y[0] = ((a[0] + a[2]) + (a[4] + a[6])) * inv;
        y[1] = ((a[1] + a[3]) + (a[5] + a[7])) * inv;
        return;
    }
#endif
#ifdef __AVX2__
    {
        const __m256d uu = _mm256_set1_pd(u);
        for (i = 0; i + 4 <= T; i += 4) {
            __m256d v = _mm256_add_pd(_mm256_loadu_pd(c2 + i),
                                      _mm256_mul_pd(uu, _mm256_loadu_pd(c3 + i)));
            v = _mm256_add_pd(_mm256_loadu_pd(c1 + i), _mm256_mul_pd(uu, v));
            v = _mm256_add_pd(_mm256_loadu_pd(c0 + i), _mm256_mul_pd(uu, v));
            _mm256_storeu_pd(wt + i, v);
        }
        for (; i < T; i++)
            wt[i] = c0[i] + u * (c1[i] + u * (c2[i] + u * c3[i]));
    }
#else
    for (i = 0; i < T; i++)
        wt[i] = c0[i] + u * (c1[i] + u * (c2[i] + u * c3[i]));
#endif
    if (ch == 1) {
        double l[4] = { -0.0, -0.0, -0.0, -0.0 };
        size_t j;
        for (i = 0; i + 4 <= T; i += 4)
            for (j = 0; j < 4; j++)
                l[j] += wt[i + j] * rows[i + j];
        for (j = 0; i < T; i++, j++)
            l[j] += wt[i] * rows[i];
        y[0] = ((l[0] + l[1]) + (l[2] + l[3])) * inv;
        return;
    }
    if (ch == 2) {
        /* lane (i mod 4) of channel c at a[2 (i mod 4) + c]: the rows'
         * pairs against each weight twice */
        double a[8] = { -0.0, -0.0, -0.0, -0.0, -0.0, -0.0, -0.0, -0.0 };
        size_t j;
#ifdef __AVX2__
        {
            /* the same products and sums, four at a time: lanes 0 and 1
             * of both channels in A, lanes 2 and 3 in B */
            __m256d A = _mm256_set1_pd(-0.0), B = A;
            for (i = 0; i + 4 <= T; i += 4) {
                __m256d w4 = _mm256_loadu_pd(wt + i);
                __m256d wa = _mm256_permute4x64_pd(w4, 0x50), wb = _mm256_permute4x64_pd(w4, 0xFA);
                A = _mm256_add_pd(A, _mm256_mul_pd(wa, _mm256_loadu_pd(rows + 2 * i)));
                B = _mm256_add_pd(B, _mm256_mul_pd(wb, _mm256_loadu_pd(rows + 2 * i + 4)));
            }
            _mm256_storeu_pd(a, A);
            _mm256_storeu_pd(a + 4, B);
            for (j = 0; i < T; i++, j += 2) {
                a[j] += wt[i] * rows[2 * i];
                a[j + 1] += wt[i] * rows[2 * i + 1];
            }
            y[0] = ((a[0] + a[2]) + (a[4] + a[6])) * inv;
            y[1] = ((a[1] + a[3]) + (a[5] + a[7])) * inv;
            return;
        }
#endif
        for (i = 0; i < T; i++)
            wd[2 * i] = wd[2 * i + 1] = wt[i];
        for (i = 0; i + 4 <= T; i += 4)
            for (j = 0; j < 8; j++)
                a[j] += wd[2 * i + j] * rows[2 * i + j];
        for (j = 0; i < T; i++, j += 2) {
            a[j] += wt[i] * rows[2 * i];
            a[j + 1] += wt[i] * rows[2 * i + 1];
        }
        y[0] = ((a[0] + a[2]) + (a[4] + a[6])) * inv;
        y[1] = ((a[1] + a[3]) + (a[5] + a[7])) * inv;
        return;
    }
    {
        /* across the channels: lane (i mod 4) of every channel at once */
        double acc[4][64];
        size_t c_at;
        for (c_at = 0; c_at < ch; c_at += 64) {
            size_t n = ch - c_at < 64 ? ch - c_at : 64, j;
            for (j = 0; j < 4; j++)
                for (c = 0; c < n; c++)
                    acc[j][c] = -0.0;
            for (i = 0; i < T; i++) {
                const double wi = wt[i];
                const double *restrict r = rows + i * ch + c_at;
                double *restrict a = acc[i & 3];
                for (c = 0; c < n; c++)
                    a[c] += wi * r[c];
            }
            for (c = 0; c < n; c++)
                y[c_at + c] = ((acc[0][c] + acc[1][c]) + (acc[2][c] + acc[3][c])) * inv;
        }
    }
}

/* The gathered sum over K's taps (stream_sum.c, doc/DESIGN.md "The
 * canonical sum"), where an output does not take the two stages: tap j,
 * of weight wt[j] and frame xs[j], into lane (lane0 + j) mod L of every
 * channel (la: L rows of ch), zero weights left out, each lane ascending,
 * the lanes combined pairwise, lane 0 into acc. The same operations
 * whatever the copy: across the channels a vector holds the same lane of
 * neighbouring channels. */
void TWOB_NAME(lanes)(const double *wt, const double *const *xs, size_t n, size_t lane0,
                      int L, size_t ch, double *la, double *acc);
void TWOB_NAME(lanes)(const double *wt, const double *const *xs, size_t n, size_t lane0,
                      int L, size_t ch, double *la, double *acc)
{
    const size_t mask = (size_t)L - 1;
    size_t j, c;
    int l, step;
    for (c = 0; c < (size_t)L * ch; c++)
        la[c] = -0.0;
    for (j = 0; j < n; j++) {
        const double w = wt[j];
        const double *restrict x = xs[j];
        double *restrict a = la + ((lane0 + j) & mask) * ch;
        if (w == 0.0)
            continue;
        for (c = 0; c < ch; c++)
            a[c] += w * x[c];
    }
    for (step = 1; step < L; step *= 2)
        for (l = 0; l + step < L; l += 2 * step) {
            double *restrict a = la + (size_t)l * ch;
            const double *restrict b = la + (size_t)(l + step) * ch;
            for (c = 0; c < ch; c++)
                a[c] += b[c];
        }
    for (c = 0; c < ch; c++)
        acc[c] = la[c];
}
