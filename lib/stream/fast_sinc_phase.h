/*
 * fast_sinc_phase.h - one output of the phase table (kernel.h,
 * doc/DESIGN.md "The phase table") for one and two channels, in one pass
 * over its taps: each weight from its cell's four rows, stored for the set
 * that keeps it, added into the weights' lanes and, times the frame, into
 * the samples' lanes. Included once per instruction set by
 * fast_sinc_core.h, after fast_sinc_sums.h (combine).
 *
 * The same IEEE operations in the same order as the generic path: the
 * weight by rpi_phase_weight's Horner step, tap j (counted from the
 * output's first tap) into relative lane j mod LANES of each sum, each
 * lane ascending from -0.0, as wset_sums, sum_one and sum_two do in their
 * separate passes. The rows are read once, in the pass that sums the
 * samples; the weights' own sum and the zero test read the stored weights
 * again from the first cache level.
 */
#ifndef RPI_FAST_SINC_PHASE_H
#define RPI_FAST_SINC_PHASE_H

/* The weight of tap j from the rows c0 .. c3 (already at the first tap):
 * rpi_phase_weight's expression, from four restrict row pointers that stay
 * in registers (rpi_phase_weight's c + k T indexing in the tail loop
 * measured 5 % slower on two-channel sinc at v = 1.0595). */
static inline double phase_w(const double *restrict c0, const double *restrict c1,
                             const double *restrict c2, const double *restrict c3, long long j,
                             double t)
{
    return c0[j] + t * (c1[j] + t * (c2[j] + t * c3[j]));
}

/* Taps 0 .. n - 1 of an output from rows of cubics T apart, `c` at its
 * first tap's coefficient c0 (a cell of the phase table, or of the table
 * at w = 1), at t; x: the first tap's frame, `ch` (1 or 2) channels. Writes the weights to wd, the weights' relative lanes to s
 * (wset's), the output's sums to acc (combined for the first tap's
 * rotation rot). Returns 0 if some weight is 0 (the generic path leaves
 * it out of the sum: the caller takes that path instead). */
static RPI_INLINE int phase_one_pass(const double *c, size_t T, long long n, double t, const double *restrict x, size_t ch,
                                     size_t rot, double *restrict wd, double *restrict s,
                                     double *acc)
{
    const double *restrict c0 = c, *restrict c1 = c + T;
    const double *restrict c2 = c + 2 * T, *restrict c3 = c + 3 * T;
    double a[LANES * 2], sl[LANES];
    long long j = 0, zeros = 0;
    size_t q;
#ifdef __AVX2__
    {
        const __m256d vt = _mm256_set1_pd(t), zero = _mm256_setzero_pd();
        __m256d s0, s1, s2, s3, z = _mm256_setzero_pd();
        __m256d a0, a1, a2, a3, a4, a5, a6, a7;
        s0 = s1 = s2 = s3 = _mm256_set1_pd(-0.0);
        a0 = a1 = a2 = a3 = a4 = a5 = a6 = a7 = _mm256_set1_pd(-0.0);
#define PHASE_W4(o)                                                                            \
    _mm256_add_pd(_mm256_loadu_pd(c0 + j + (o)),                                               \
                  _mm256_mul_pd(vt, _mm256_add_pd(                                             \
                                        _mm256_loadu_pd(c1 + j + (o)),                         \
                                        _mm256_mul_pd(vt, _mm256_add_pd(                       \
                                                              _mm256_loadu_pd(c2 + j + (o)),   \
                                                              _mm256_mul_pd(vt, _mm256_loadu_pd( \
                                                                                    c3 + j + (o))))))))
#define PHASE_KEEP(w, o, sacc)                                                                 \
    do {                                                                                       \
        _mm256_storeu_pd(wd + j + (o), w);                                                     \
        sacc = _mm256_add_pd(sacc, w);                                                         \
        z = _mm256_or_pd(z, _mm256_cmp_pd(w, zero, _CMP_EQ_OQ));                               \
    } while (0)
        if (ch == 1) {
            for (; j + LANES <= n; j += LANES) {
                __m256d w0 = PHASE_W4(0), w1 = PHASE_W4(4), w2 = PHASE_W4(8), w3 = PHASE_W4(12);
                PHASE_KEEP(w0, 0, s0);
                PHASE_KEEP(w1, 4, s1);
                PHASE_KEEP(w2, 8, s2);
                PHASE_KEEP(w3, 12, s3);
                a0 = _mm256_add_pd(a0, _mm256_mul_pd(w0, _mm256_loadu_pd(x + j)));
                a1 = _mm256_add_pd(a1, _mm256_mul_pd(w1, _mm256_loadu_pd(x + j + 4)));
                a2 = _mm256_add_pd(a2, _mm256_mul_pd(w2, _mm256_loadu_pd(x + j + 8)));
                a3 = _mm256_add_pd(a3, _mm256_mul_pd(w3, _mm256_loadu_pd(x + j + 12)));
            }
            _mm256_storeu_pd(a, a0);
            _mm256_storeu_pd(a + 4, a1);
            _mm256_storeu_pd(a + 8, a2);
            _mm256_storeu_pd(a + 12, a3);
        } else {
            /* two channels: tap j's samples x[2j], x[2j + 1], relative
             * lane q of channel c at a[2q + c]; each weight doubled in a
             * register (w0 w0 w1 w1) */
#define PHASE_TWO(w, o, lo, hi)                                                                \
    do {                                                                                       \
        lo = _mm256_add_pd(lo, _mm256_mul_pd(_mm256_permute4x64_pd(w, 0x50),                   \
                                             _mm256_loadu_pd(x + 2 * (j + (o)))));             \
        hi = _mm256_add_pd(hi, _mm256_mul_pd(_mm256_permute4x64_pd(w, 0xfa),                   \
                                             _mm256_loadu_pd(x + 2 * (j + (o)) + 4)));         \
    } while (0)
            for (; j + LANES <= n; j += LANES) {
                __m256d w0 = PHASE_W4(0), w1 = PHASE_W4(4), w2 = PHASE_W4(8), w3 = PHASE_W4(12);
                PHASE_KEEP(w0, 0, s0);
                PHASE_KEEP(w1, 4, s1);
                PHASE_KEEP(w2, 8, s2);
                PHASE_KEEP(w3, 12, s3);
                PHASE_TWO(w0, 0, a0, a1);
                PHASE_TWO(w1, 4, a2, a3);
                PHASE_TWO(w2, 8, a4, a5);
                PHASE_TWO(w3, 12, a6, a7);
            }
#undef PHASE_TWO
            _mm256_storeu_pd(a, a0);
            _mm256_storeu_pd(a + 4, a1);
            _mm256_storeu_pd(a + 8, a2);
            _mm256_storeu_pd(a + 12, a3);
            _mm256_storeu_pd(a + 16, a4);
            _mm256_storeu_pd(a + 20, a5);
            _mm256_storeu_pd(a + 24, a6);
            _mm256_storeu_pd(a + 28, a7);
        }
#undef PHASE_W4
#undef PHASE_KEEP
        _mm256_storeu_pd(sl, s0);
        _mm256_storeu_pd(sl + 4, s1);
        _mm256_storeu_pd(sl + 8, s2);
        _mm256_storeu_pd(sl + 12, s3);
        zeros = _mm256_movemask_pd(z) != 0;
    }
#else
    for (q = 0; q < LANES; q++)
        sl[q] = -0.0;
    for (q = 0; q < LANES * 2; q++)
        a[q] = -0.0;
    for (; j + LANES <= n; j += LANES)
        for (q = 0; q < LANES; q++) {
            double w = phase_w(c0, c1, c2, c3, j + (long long)q, t);
            wd[j + (long long)q] = w;
            sl[q] += w;
            zeros |= (long long)(w == 0.0);
            if (ch == 1) {
                a[q] += w * x[j + (long long)q];
            } else {
                a[2 * q] += w * x[2 * (j + (long long)q)];
                a[2 * q + 1] += w * x[2 * (j + (long long)q) + 1];
            }
        }
#endif
    for (q = 0; j < n; j++, q++) {   /* the tail: less than one group */
        double w = phase_w(c0, c1, c2, c3, j, t);
        wd[j] = w;
        if (ch == 1) {
            a[q] += w * x[j];
        } else {
            a[2 * q] += w * x[2 * j];
            a[2 * q + 1] += w * x[2 * j + 1];
        }
    }
    for (j = n - n % LANES, q = 0; j < n; j++, q++) {
        sl[q] += wd[j];
        zeros |= (long long)(wd[j] == 0.0);
    }
    if (zeros)
        return 0;
    for (q = 0; q < LANES; q++)
        s[q] = sl[q];
    if (ch == 1) {
        acc[0] = combine(a, 1, rot);
    } else {
        acc[0] = combine(a, 2, rot);
        acc[1] = combine(a + 1, 2, rot);
    }
    return 1;
}

#endif
