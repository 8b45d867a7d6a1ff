/*
 * check_fft.c - the two stages' transform (lib/stream/fft_core.h): against
 * the discrete Fourier transform in long double at every size the stages
 * use, forward and inverse, and every copy of it (plain, AVX2, AVX-512,
 * those the CPU has) giving the plain copy's bytes.
 */
#include "simd.h"
#include "testutil.h"

#define PI_L 3.14159265358979323846264338327950288L

/* The twiddles as the stream makes them, here in long double: the test
 * of the transform is of its passes, not of the table. */
static void twiddles(size_t N, double *re, double *im)
{
    size_t j;
    for (j = 0; j < N; j++) {
        re[j] = (double)cosl(2 * PI_L * (long double)j / (long double)N);
        im[j] = (double)-sinl(2 * PI_L * (long double)j / (long double)N);
    }
}

START_TEST(transform_is_the_dft)
{
    const size_t N = 16384;
    double *twr = malloc(N * sizeof *twr), *twi = malloc(N * sizeof *twi);
    double *xr = malloc(N * sizeof *xr), *xi = malloc(N * sizeof *xi);
    double *ar = malloc(N * sizeof *ar), *ai = malloc(N * sizeof *ai);
    double *br = malloc(N * sizeof *br), *bi = malloc(N * sizeof *bi);
    double *pr = malloc(N * sizeof *pr), *pi = malloc(N * sizeof *pi);
    uint64_t seed = 11;
    size_t n, i, k;
    int inv, level;
    twiddles(N, twr, twi);
    for (n = 2; n <= (tu_light() ? 1024u : N); n *= 2)
        for (inv = 0; inv < 2; inv++) {
            double worst = 0, scale = 0, *r, *im;
            for (i = 0; i < n; i++) {
                xr[i] = tu_uniform(&seed) - 0.5;
                xi[i] = tu_uniform(&seed) - 0.5;
            }
            memcpy(ar, xr, n * sizeof *ar);
            memcpy(ai, xi, n * sizeof *ai);
            r = rpi_simd_row(RPI_SIMD_NONE)->fft(n, inv, ar, ai, br, bi, twr, twi, N);
            im = r == ar ? ai : bi;
            memcpy(pr, r, n * sizeof *pr);
            memcpy(pi, im, n * sizeof *pi);
            /* the DFT at a few bins (all of them for the small sizes) */
            for (k = 0; k < n; k += n <= 256 ? 1 : n / 64 + 1) {
                long double sr = 0, si = 0, sg = inv ? 1 : -1;
                for (i = 0; i < n; i++) {
                    long double a = sg * 2 * PI_L * (long double)((i * k) % n) / (long double)n;
                    sr += xr[i] * cosl(a) - xi[i] * sinl(a);
                    si += xr[i] * sinl(a) + xi[i] * cosl(a);
                }
                worst = fmax(worst, fmax(fabs(pr[k] - (double)sr), fabs(pi[k] - (double)si)));
                scale = fmax(scale, (double)sqrtl(sr * sr + si * si));
            }
            ck_assert_msg(worst <= 1e-14 * sqrt((double)n) * (scale > 1 ? scale : 1),
                          "n %zu, %s: off by %.3g", n, inv ? "inverse" : "forward", worst);
            /* every copy the CPU has: the plain copy's bytes */
            for (level = RPI_SIMD_AVX2; level < RPI_SIMD_LEVELS; level++) {
                if (rpi_simd_best(level) != level)
                    continue;
                memcpy(ar, xr, n * sizeof *ar);
                memcpy(ai, xi, n * sizeof *ai);
                r = rpi_simd_row(level)->fft(n, inv, ar, ai, br, bi, twr, twi, N);
                im = r == ar ? ai : bi;
                ck_assert_msg(memcmp(r, pr, n * sizeof *pr) == 0 &&
                                  memcmp(im, pi, n * sizeof *pi) == 0,
                              "n %zu: copy %d differs from plain", n, level);
            }
        }
    free(twr);
    free(twi);
    free(xr);
    free(xi);
    free(ar);
    free(ai);
    free(br);
    free(bi);
    free(pr);
    free(pi);
}
END_TEST

int main(void)
{
    const tu_test tests[] = {
        { transform_is_the_dft, 0 }
    };
    return tu_main("fft", 300, TU_TESTS(tests));
}
