/*
 * fft_core.h - the complex FFT of the sinc kernels' first stage
 * (doc/DESIGN.md, "Two stages"), one source compiled once per instruction
 * set: fft_plain.c, fft_avx2.c and fft_avx512.c each define RPI_ISA and
 * include this file, and the Makefile gives each its -m flags.
 *
 * Stockham's self-sorting form (no bit reversal), radix 4 and a last
 * radix-2 pass where the size is an odd power of 2, real and imaginary
 * parts in separate arrays, out of place between two pairs of arrays. Every butterfly is the same IEEE operations in the same order in
 * every copy: the loops run over independent butterflies, which a compiler
 * may carry out several at once in vector lanes, each lane doing what the
 * scalar code does (no FMA: -ffp-contract=off; no reassociation). So each
 * copy gives the plain copy's bytes, on every CPU: an FFT library whose
 * plans differ by CPU (FFTW's) could not keep that promise.
 *
 * A radix-2 pass of length n and stride s (Stockham's recursion
 * unrolled): for p < n/2, q < s,
 *     a = x[q + s p],  b = x[q + s (p + n/2)],
 *     y[q + s 2p] = a + b,  y[q + s (2p + 1)] = (a - b) w^p,
 * w = exp(-+2 pi i / n) from the table of the largest size (tw, of tw_n
 * points: tw[j] = exp(-2 pi i j / tw_n)); a radix-4 pass likewise (below).
 */
#include <stddef.h>
#ifdef __AVX2__
#include <immintrin.h>
#endif

/* this copy's entry point, rpi_fft_plain, _avx2 or _avx512 (simd.h) */
#define FFT_NAME(x) RPI_ISA_NAME(rpi_fft_##x)

/* One radix-2 pass: sub-transforms of n points, stride s (n s = the size). */
static void pass2(size_t n, size_t s, double sign, const double *restrict xr,
                  const double *restrict xi, double *restrict yr, double *restrict yi,
                  const double *tw_re, const double *tw_im, size_t tw_step)
{
    const size_t h = n / 2;
    size_t p, q;
#ifdef __AVX2__
    if (s % 4 == 0) {
        for (p = 0; p < h; p++) {
            const __m256d wr = _mm256_set1_pd(tw_re[p * tw_step]);
            const __m256d wi = _mm256_set1_pd(sign * tw_im[p * tw_step]);
            const double *a_r = xr + s * p, *a_i = xi + s * p;
            const double *b_r = xr + s * (p + h), *b_i = xi + s * (p + h);
            double *y0r = yr + s * 2 * p, *y0i = yi + s * 2 * p;
            for (q = 0; q < s; q += 4) {
                const __m256d ar = _mm256_loadu_pd(a_r + q), ai = _mm256_loadu_pd(a_i + q);
                const __m256d br = _mm256_loadu_pd(b_r + q), bi = _mm256_loadu_pd(b_i + q);
                const __m256d dr = _mm256_sub_pd(ar, br), di = _mm256_sub_pd(ai, bi);
                _mm256_storeu_pd(y0r + q, _mm256_add_pd(ar, br));
                _mm256_storeu_pd(y0i + q, _mm256_add_pd(ai, bi));
                _mm256_storeu_pd(y0r + s + q,
                                 _mm256_sub_pd(_mm256_mul_pd(dr, wr), _mm256_mul_pd(di, wi)));
                _mm256_storeu_pd(y0i + s + q,
                                 _mm256_add_pd(_mm256_mul_pd(dr, wi), _mm256_mul_pd(di, wr)));
            }
        }
        return;
    }
#endif
    for (p = 0; p < h; p++) {
        const double wr = tw_re[p * tw_step], wi = sign * tw_im[p * tw_step];
        const double *restrict ar = xr + s * p, *restrict ai = xi + s * p;
        const double *restrict br = xr + s * (p + h), *restrict bi = xi + s * (p + h);
        double *restrict y0r = yr + s * 2 * p, *restrict y0i = yi + s * 2 * p;
        double *restrict y1r = y0r + s, *restrict y1i = y0i + s;
        for (q = 0; q < s; q++) {
            const double dr = ar[q] - br[q], di = ai[q] - bi[q];
            y0r[q] = ar[q] + br[q];
            y0i[q] = ai[q] + bi[q];
            y1r[q] = dr * wr - di * wi;
            y1i[q] = dr * wi + di * wr;
        }
    }
}

/* One radix-4 pass: sub-transforms of n points, stride s. With a, b, c, d
 * the points p, p + n/4, p + n/2, p + 3n/4 and j = -sign i (-i forward):
 *   y[4p] = (a + c) + (b + d),          y[4p + 1] = ((a - c) + j (b - d)) w^p,
 *   y[4p + 2] = ((a + c) - (b + d)) w^2p, y[4p + 3] = ((a - c) - j (b - d)) w^3p. */
#ifdef __AVX2__
/* The radix-4 butterfly on four lanes: the scalar loop's operations, in
 * its order, each lane one butterfly. */
#define BFLY4(ar, ai, br, bi, cr, ci, dr, di, w1r, w1i, w2r, w2i, w3r, w3i, vs, OUT)            \
    do {                                                                                   \
        const __m256d t0r = _mm256_add_pd(ar, cr), t0i = _mm256_add_pd(ai, ci);            \
        const __m256d t1r = _mm256_sub_pd(ar, cr), t1i = _mm256_sub_pd(ai, ci);            \
        const __m256d t2r = _mm256_add_pd(br, dr), t2i = _mm256_add_pd(bi, di);            \
        const __m256d t3r = _mm256_mul_pd(vs, _mm256_sub_pd(bi, di));                      \
        const __m256d t3i = _mm256_mul_pd(vs, _mm256_sub_pd(dr, br));                      \
        const __m256d u1r = _mm256_add_pd(t1r, t3r), u1i = _mm256_add_pd(t1i, t3i);        \
        const __m256d u2r = _mm256_sub_pd(t0r, t2r), u2i = _mm256_sub_pd(t0i, t2i);        \
        const __m256d u3r = _mm256_sub_pd(t1r, t3r), u3i = _mm256_sub_pd(t1i, t3i);        \
        const __m256d o0r = _mm256_add_pd(t0r, t2r), o0i = _mm256_add_pd(t0i, t2i);        \
        const __m256d o1r = _mm256_sub_pd(_mm256_mul_pd(u1r, w1r), _mm256_mul_pd(u1i, w1i)); \
        const __m256d o1i = _mm256_add_pd(_mm256_mul_pd(u1r, w1i), _mm256_mul_pd(u1i, w1r)); \
        const __m256d o2r = _mm256_sub_pd(_mm256_mul_pd(u2r, w2r), _mm256_mul_pd(u2i, w2i)); \
        const __m256d o2i = _mm256_add_pd(_mm256_mul_pd(u2r, w2i), _mm256_mul_pd(u2i, w2r)); \
        const __m256d o3r = _mm256_sub_pd(_mm256_mul_pd(u3r, w3r), _mm256_mul_pd(u3i, w3i)); \
        const __m256d o3i = _mm256_add_pd(_mm256_mul_pd(u3r, w3i), _mm256_mul_pd(u3i, w3r)); \
        OUT;                                                                               \
    } while (0)

/* The four rows (r = 0 .. 3) of four butterflies (p0 .. p0 + 3) stored as
 * y[4 p + r]: a 4 x 4 transpose. */
static RPI_INLINE void store_t(double *y, __m256d a, __m256d b, __m256d c, __m256d d)
{
    const __m256d t0 = _mm256_unpacklo_pd(a, b), t1 = _mm256_unpackhi_pd(a, b);
    const __m256d t2 = _mm256_unpacklo_pd(c, d), t3 = _mm256_unpackhi_pd(c, d);
    _mm256_storeu_pd(y, _mm256_permute2f128_pd(t0, t2, 0x20));
    _mm256_storeu_pd(y + 4, _mm256_permute2f128_pd(t1, t3, 0x20));
    _mm256_storeu_pd(y + 8, _mm256_permute2f128_pd(t0, t2, 0x31));
    _mm256_storeu_pd(y + 12, _mm256_permute2f128_pd(t1, t3, 0x31));
}

/* Twiddle j * step of four consecutive j (the first pass reads them
 * spaced). */
static RPI_INLINE __m256d tw4(const double *tw, size_t j, size_t step)
{
    return _mm256_set_pd(tw[(j + 3) * step], tw[(j + 2) * step], tw[(j + 1) * step],
                         tw[j * step]);
}
#endif

static void pass4(size_t n, size_t s, double sign, const double *restrict xr,
                  const double *restrict xi, double *restrict yr, double *restrict yi,
                  const double *tw_re, const double *tw_im, size_t tw_step)
{
    const size_t h = n / 4;
    size_t p, q;
#ifdef __AVX2__
    const __m256d vs = _mm256_set1_pd(sign);
    if (s == 1 && h % 4 == 0) {
        /* the first pass: four butterflies side by side, p .. p + 3 */
        for (p = 0; p < h; p += 4) {
            const __m256d ar = _mm256_loadu_pd(xr + p), ai = _mm256_loadu_pd(xi + p);
            const __m256d br = _mm256_loadu_pd(xr + p + h), bi = _mm256_loadu_pd(xi + p + h);
            const __m256d cr = _mm256_loadu_pd(xr + p + 2 * h);
            const __m256d ci = _mm256_loadu_pd(xi + p + 2 * h);
            const __m256d dr = _mm256_loadu_pd(xr + p + 3 * h);
            const __m256d di = _mm256_loadu_pd(xi + p + 3 * h);
            const __m256d w1r = tw4(tw_re, p, tw_step);
            const __m256d w1i = _mm256_mul_pd(vs, tw4(tw_im, p, tw_step));
            const __m256d w2r = tw4(tw_re, p, 2 * tw_step);
            const __m256d w2i = _mm256_mul_pd(vs, tw4(tw_im, p, 2 * tw_step));
            const __m256d w3r = tw4(tw_re, p, 3 * tw_step);
            const __m256d w3i = _mm256_mul_pd(vs, tw4(tw_im, p, 3 * tw_step));
            BFLY4(ar, ai, br, bi, cr, ci, dr, di, w1r, w1i, w2r, w2i, w3r, w3i, vs,
                  (store_t(yr + 4 * p, o0r, o1r, o2r, o3r),
                   store_t(yi + 4 * p, o0i, o1i, o2i, o3i)));
        }
        return;
    }
    if (s % 4 == 0) {
        for (p = 0; p < h; p++) {
            const __m256d w1r = _mm256_set1_pd(tw_re[p * tw_step]);
            const __m256d w1i = _mm256_set1_pd(sign * tw_im[p * tw_step]);
            const __m256d w2r = _mm256_set1_pd(tw_re[2 * p * tw_step]);
            const __m256d w2i = _mm256_set1_pd(sign * tw_im[2 * p * tw_step]);
            const __m256d w3r = _mm256_set1_pd(tw_re[3 * p * tw_step]);
            const __m256d w3i = _mm256_set1_pd(sign * tw_im[3 * p * tw_step]);
            const double *a_r = xr + s * p, *a_i = xi + s * p;
            const double *b_r = xr + s * (p + h), *b_i = xi + s * (p + h);
            const double *c_r = xr + s * (p + 2 * h), *c_i = xi + s * (p + 2 * h);
            const double *d_r = xr + s * (p + 3 * h), *d_i = xi + s * (p + 3 * h);
            double *y0r = yr + s * 4 * p, *y0i = yi + s * 4 * p;
            for (q = 0; q < s; q += 4) {
                const __m256d ar = _mm256_loadu_pd(a_r + q), ai = _mm256_loadu_pd(a_i + q);
                const __m256d br = _mm256_loadu_pd(b_r + q), bi = _mm256_loadu_pd(b_i + q);
                const __m256d cr = _mm256_loadu_pd(c_r + q), ci = _mm256_loadu_pd(c_i + q);
                const __m256d dr = _mm256_loadu_pd(d_r + q), di = _mm256_loadu_pd(d_i + q);
                BFLY4(ar, ai, br, bi, cr, ci, dr, di, w1r, w1i, w2r, w2i, w3r, w3i, vs,
                      (_mm256_storeu_pd(y0r + q, o0r), _mm256_storeu_pd(y0i + q, o0i),
                       _mm256_storeu_pd(y0r + s + q, o1r), _mm256_storeu_pd(y0i + s + q, o1i),
                       _mm256_storeu_pd(y0r + 2 * s + q, o2r),
                       _mm256_storeu_pd(y0i + 2 * s + q, o2i),
                       _mm256_storeu_pd(y0r + 3 * s + q, o3r),
                       _mm256_storeu_pd(y0i + 3 * s + q, o3i)));
            }
        }
        return;
    }
#endif
    for (p = 0; p < h; p++) {
        const double w1r = tw_re[p * tw_step], w1i = sign * tw_im[p * tw_step];
        const double w2r = tw_re[2 * p * tw_step], w2i = sign * tw_im[2 * p * tw_step];
        const double w3r = tw_re[3 * p * tw_step], w3i = sign * tw_im[3 * p * tw_step];
        const double *restrict ar = xr + s * p, *restrict ai = xi + s * p;
        const double *restrict br = xr + s * (p + h), *restrict bi = xi + s * (p + h);
        const double *restrict cr = xr + s * (p + 2 * h), *restrict ci = xi + s * (p + 2 * h);
        const double *restrict dr = xr + s * (p + 3 * h), *restrict di = xi + s * (p + 3 * h);
        double *restrict y0r = yr + s * 4 * p, *restrict y0i = yi + s * 4 * p;
        double *restrict y1r = y0r + s, *restrict y1i = y0i + s;
        double *restrict y2r = y0r + 2 * s, *restrict y2i = y0i + 2 * s;
        double *restrict y3r = y0r + 3 * s, *restrict y3i = y0i + 3 * s;
        for (q = 0; q < s; q++) {
            const double t0r = ar[q] + cr[q], t0i = ai[q] + ci[q];
            const double t1r = ar[q] - cr[q], t1i = ai[q] - ci[q];
            const double t2r = br[q] + dr[q], t2i = bi[q] + di[q];
            /* j (b - d): forward -i (b - d) = (bi - di, -(br - dr)) */
            const double t3r = sign * (bi[q] - di[q]), t3i = sign * (dr[q] - br[q]);
            const double u1r = t1r + t3r, u1i = t1i + t3i;
            const double u2r = t0r - t2r, u2i = t0i - t2i;
            const double u3r = t1r - t3r, u3i = t1i - t3i;
            y0r[q] = t0r + t2r;
            y0i[q] = t0i + t2i;
            y1r[q] = u1r * w1r - u1i * w1i;
            y1i[q] = u1r * w1i + u1i * w1r;
            y2r[q] = u2r * w2r - u2i * w2i;
            y2i[q] = u2r * w2i + u2i * w2r;
            y3r[q] = u3r * w3r - u3i * w3i;
            y3i[q] = u3r * w3i + u3i * w3r;
        }
    }
}

/* The transform of the n = 2^k points (re, im), forward (inverse = 0:
 * exp(-2 pi i ...)) or inverse (exp(+2 pi i ...), unnormalized), with
 * (wre, wim) of n points as the other pair; returns the pair that holds
 * the result (re or wre). n <= tw_n, both powers of 2. */
double *FFT_NAME(run)(size_t n, int inverse, double *re, double *im, double *wre, double *wim,
                      const double *tw_re, const double *tw_im, size_t tw_n);
double *FFT_NAME(run)(size_t n, int inverse, double *re, double *im, double *wre, double *wim,
                      const double *tw_re, const double *tw_im, size_t tw_n)
{
    double *xr = re, *xi = im, *yr = wre, *yi = wim, *t;
    const double sign = inverse ? -1.0 : 1.0;
    size_t len = n, s = 1;
    while (len > 1) {
        if (len >= 4) {
            pass4(len, s, sign, xr, xi, yr, yi, tw_re, tw_im, tw_n / len);
            len /= 4;
            s *= 4;
        } else {
            pass2(len, s, sign, xr, xi, yr, yi, tw_re, tw_im, tw_n / len);
            len /= 2;
            s *= 2;
        }
        t = xr, xr = yr, yr = t;
        t = xi, xi = yi, yi = t;
    }
    return xr;
}
