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

/* this copy's entry point, rpi_fft_plain, _avx2 or _avx512 (simd.h) */
#define FFT_NAME(x) RPI_ISA_NAME(rpi_fft_##x)

/* One radix-2 pass: sub-transforms of n points, stride s (n s = the size). */
static void pass2(size_t n, size_t s, double sign, const double *restrict xr,
                  const double *restrict xi, double *restrict yr, double *restrict yi,
                  const double *tw_re, const double *tw_im, size_t tw_step)
{
    const size_t h = n / 2;
    size_t p, q;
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
static void pass4(size_t n, size_t s, double sign, const double *restrict xr,
                  const double *restrict xi, double *restrict yr, double *restrict yi,
                  const double *tw_re, const double *tw_im, size_t tw_step)
{
    const size_t h = n / 4;
    size_t p, q;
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
