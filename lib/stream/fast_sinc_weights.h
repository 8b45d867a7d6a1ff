/*
 * fast_sinc_weights.h - the weights of one output for the sinc kernels'
 * fast loop (fast_sinc_core.h, which includes it once per instruction
 * set): the weight function's expression (kernel_sinc.c), evaluated for
 * all of an output's taps at once, in the same IEEE operations in the same
 * order as the generic path.
 */
#ifndef RPI_FAST_SINC_WEIGHTS_H
#define RPI_FAST_SINC_WEIGHTS_H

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

/* Where all of an output's taps share one cell of a table of cubics, its
 * weights are a Horner step over that cell's four contiguous rows
 * (rpi_phase_weight): at w = 1 where phase_exact holds (the table, every
 * tap at the same t), and at the phase table's width (kernel.h). Returns 1
 * with *c the rows at the first tap that weighs (T apart), t, that tap's
 * place ua from lo and the taps' count n; 0 where no such cell serves the
 * output; -1 where one does but no tap weighs (the generic path takes it). */
static RPI_INLINE int shared_cell(const kernel *k, double p, double inv_w, long long i0,
                              long long lo, const double **c, size_t *T, double *t,
                              long long *ua, long long *n)
{
    if (inv_w == 1.0 && phase_exact(k, i0)) {
        /* p > i0: tap lo is left of the support, lo + 1 .. lo + 2S weigh;
         * p == i0: lo .. lo + 2S - 1 */
        long long f0 = p > (double)i0 ? lo + 1 : lo;
        double q = (((double)f0 - p) * inv_w + k->half) * k->scale;
        long long j = (long long)q;
        *t = q - (double)j;
        *T = k->units;
        *c = k->table + (size_t)j * 4 * k->units;
        *ua = f0 - lo;
        *n = (long long)k->units;
        return 1;
    }
    if (rpi_phase_serves(k, inv_w, i0 - lo)) {
        long long ub;
        double f = p - (double)i0;
        const double *cell = rpi_phase_cell(k, f, t);
        rpi_phase_span(k, f, ua, &ub);
        if (*ua > ub)
            return -1;
        *T = k->ptaps;
        *c = cell + *ua;
        *n = ub - *ua + 1;
        return 1;
    }
    return 0;
}

/* The weights of the output at p (width 1 / inv_w) over candidates lo..hi,
 * into wt[0 .. hi - lo] (jj: scratch of as many ints): *first and *n give
 * the taps that weigh anything, wt[off .. off + n) their weights. 0 when a
 * zero weight lies among them (the generic path leaves it out of the sum;
 * this loop does not try). */
static RPI_INLINE int weights(const kernel *k, double p, double inv_w, long long i0, long long lo,
                          long long hi, double *restrict wt, int *restrict jj, long long *first,
                          long long *n, long long *off)
{
    long long a, b, j, zeros = 0; /* 64 bits, as the weights: the test vectorizes */
    {
        const double *c;
        size_t T;
        double t;
        long long ua, u, cn;
        int rc = shared_cell(k, p, inv_w, i0, lo, &c, &T, &t, &ua, &cn);
        if (rc < 0)
            return 0;
        if (rc > 0) {
            for (u = 0; u < cn; u++) {
                double w = rpi_phase_weight(c, T, u, t);
                wt[u] = w;
                zeros |= (long long)(w == 0.0);
            }
            *first = lo + ua;
            *n = cn;
            *off = 0;
            return !zeros;
        }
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


#endif
