/*
 * check_quality.c - the kernels measured on the signal itself: float32
 * tones at 48 kHz retimed, against the analytic tone at the exact source
 * positions p(k) (no delay fitted), as doc/DESIGN.md's quality table says:
 *   SNR   = tone power / power of (y - sin(2 pi f p(k) / R)), 0.5 s trimmed
 *           at each end;
 *   fold  = the output's level in dBFS where the tone must be stopped.
 * Thresholds (the README's quality table): on the ramped schedule sinc-best
 * >= 140 / 135 dB at 997 / 7919 Hz, sinc >= 110 / 100; fold-back at v = 2
 * of a tone at 0.7 of the input Nyquist <= -140 / -120 dBFS; v = 0.5 at
 * 997 Hz >= 140 / 120 dB; passband-edge tones (0.95 / 0.9 of the output
 * Nyquist) >= 135 / 100 dB; cubic >= 90 dB at 997 Hz where h <= 1.
 * The tones last 4 s (2.5 s under valgrind: tu_light()).
 */
#include "testutil.h"

#define RATE 48000.0
#define PI 3.14159265358979323846

/* The benchmark's ramp (bench/ramp.vel), over a 4 s signal. */
static const char *RAMP = "0% 1\n25% 1\n40% 2\n55% 2\n70% 0.5\n85% 0.5\n100% 1\n";

typedef struct figure {
    double snr;      /* dB against the exact tone                           */
    double level;    /* output power in dBFS                                */
} figure;

/* Retime a full-scale tone of `hz` (seconds of it) by `vel`, mono float32,
 * and measure it. */
static figure measure(const char *vel, double seconds, double hz, rp_kernel kern)
{
    size_t n = (size_t)(seconds * RATE), M, k, trim = (size_t)(0.5 * RATE);
    rp_map *map = tu_map(vel, RP_MODE_SOURCE, RATE, (long long)n);
    float *x = malloc(n * sizeof *x), *y;
    tu_blocks b = { 4096, 4096, 0, 0 };
    long double sig = 0, err = 0, pow = 0;
    figure f;
    M = (size_t)rp_map_output_length(map, (long long)n);
    y = malloc((M + 1) * sizeof *y);
    for (k = 0; k < n; k++)
        x[k] = (float)sin(2.0 * PI * hz * (double)k / RATE);
    ck_assert_uint_eq(tu_run(map, 1, kern, RP_SAMPLE_FLOAT, x, n, y, M + 1, b), M);
    ck_assert_uint_gt(M, 2 * trim + 1000);
    for (k = trim; k < M - trim; k++) {
        double p = rp_map_position(map, (double)k);
        double ref = sin(2.0 * PI * hz * p / RATE);
        sig += (long double)ref * ref;
        err += ((long double)y[k] - ref) * ((long double)y[k] - ref);
        pow += (long double)y[k] * y[k];
    }
    f.snr = err > 0 ? (double)(10.0L * log10l(sig / err)) : 400.0;
    /* a full-scale sine has mean square 1/2: 0 dBFS */
    f.level = pow > 0 ? (double)(10.0L * log10l(2.0L * pow / (long double)(M - 2 * trim)))
                      : -400.0;
    free(x);
    free(y);
    rp_map_free(map);
    return f;
}

static void snr_at_least(const char *what, const char *vel, double hz, rp_kernel kern,
                         double want)
{
    figure f = measure(vel, tu_light() ? 2.5 : 4.0, hz, kern);
    printf("quality: %-9s %-22s %7.0f Hz  SNR %6.1f dB (>= %.0f)\n", rp_kernel_name(kern),
           what, hz, f.snr, want);
    ck_assert_msg(f.snr >= want, "%s, %s at %.0f Hz: SNR %.1f dB < %.0f dB",
                  rp_kernel_name(kern), what, hz, f.snr, want);
}

START_TEST(ramp_snr)
{
    snr_at_least("ramp", RAMP, 997, RP_KERNEL_SINC_BEST, 140);
    snr_at_least("ramp", RAMP, 7919, RP_KERNEL_SINC_BEST, 135);
    snr_at_least("ramp", RAMP, 997, RP_KERNEL_SINC, 110);
    snr_at_least("ramp", RAMP, 7919, RP_KERNEL_SINC, 100);
}
END_TEST

START_TEST(expansion_snr)
{
    snr_at_least("v = 0.5", "0 0.5", 997, RP_KERNEL_SINC_BEST, 140);
    snr_at_least("v = 0.5", "0 0.5", 997, RP_KERNEL_SINC, 120);
    snr_at_least("v = 0.5", "0 0.5", 997, RP_KERNEL_CUBIC, 90);
}
END_TEST

/* Tones at the passband's edge: 0.95 / 0.9 of the output's Nyquist, where
 * the map interpolates (v = 0.5, w = 1) and where it compresses (v = 2,
 * w = 2: the output's Nyquist is half the input's). */
START_TEST(passband_edge_snr)
{
    snr_at_least("edge, v = 0.5", "0 0.5", 0.95 * RATE / 2, RP_KERNEL_SINC_BEST, 135);
    snr_at_least("edge, v = 2", "0 2", 0.95 * RATE / 4, RP_KERNEL_SINC_BEST, 135);
    snr_at_least("edge, v = 0.5", "0 0.5", 0.9 * RATE / 2, RP_KERNEL_SINC, 100);
    snr_at_least("edge, v = 2", "0 2", 0.9 * RATE / 4, RP_KERNEL_SINC, 100);
}
END_TEST

/* Constant speeds whose fractions never repeat (a semitone up, 33 -> 45
 * rpm): every output's weights from the phase table (doc/DESIGN.md, "The
 * phase table"), at 997 Hz and at the passband's edge. */
START_TEST(phase_table_snr)
{
    const char *semitone = "0 1.0594630943592953", *rpm = "0 1.35";
    snr_at_least("v = 1.0595", semitone, 997, RP_KERNEL_SINC_BEST, 140);
    snr_at_least("v = 1.0595", semitone, 997, RP_KERNEL_SINC, 120);
    snr_at_least("edge, v = 1.0595", semitone, 0.95 * RATE / 2 / 1.0594630943592953,
                 RP_KERNEL_SINC_BEST, 135);
    snr_at_least("edge, v = 1.0595", semitone, 0.9 * RATE / 2 / 1.0594630943592953,
                 RP_KERNEL_SINC, 100);
    snr_at_least("edge, v = 1.35", rpm, 0.95 * RATE / 2 / 1.35, RP_KERNEL_SINC_BEST, 135);
    snr_at_least("edge, v = 1.35", rpm, 0.9 * RATE / 2 / 1.35, RP_KERNEL_SINC, 100);
}
END_TEST

/* v = 2 with a tone at 0.7 of the input's Nyquist: above the output's
 * Nyquist, so all of the output is fold-back. */
START_TEST(fold_back)
{
    static const struct {
        rp_kernel k;
        double limit;
    } cases[] = { { RP_KERNEL_SINC_BEST, -140 }, { RP_KERNEL_SINC, -120 } };
    size_t i;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        figure f = measure("0 2", tu_light() ? 2.5 : 4.0, 0.7 * RATE / 2, cases[i].k);
        printf("quality: %-9s fold-back at v = 2      %7.0f Hz  %6.1f dBFS (<= %.0f)\n",
               rp_kernel_name(cases[i].k), 0.7 * RATE / 2, f.level, cases[i].limit);
        ck_assert_msg(f.level <= cases[i].limit, "%s: fold-back %.1f dBFS > %.0f",
                      rp_kernel_name(cases[i].k), f.level, cases[i].limit);
    }
}
END_TEST

/* A constant stays constant, to float rounding, under every kernel and at
 * every speed (the weights are normalized by their sum). */
START_TEST(constant_stays_constant)
{
    static const char *vels[] = { "0 1", "0 0.37", "0 2", "0 5.5", "0 40", NULL };
    size_t n = tu_light() ? 6000 : 20000, k, M;
    float *x = malloc(n * sizeof *x), *y;
    int kern, v;
    for (k = 0; k < n; k++)
        x[k] = 0.3f;
    for (kern = RP_KERNEL_LINEAR; kern <= RP_KERNEL_SINC_BEST; kern++)
        for (v = 0; vels[v]; v++) {
            rp_map *map = tu_map(vels[v], RP_MODE_SOURCE, RATE, (long long)n);
            tu_blocks b = { 777, 1000, 0, 0 };
            M = (size_t)rp_map_output_length(map, (long long)n);
            y = malloc((M + 1) * sizeof *y);
            ck_assert_uint_eq(tu_run(map, 1, (rp_kernel)kern, RP_SAMPLE_FLOAT, x, n, y, M + 1, b),
                              M);
            for (k = 0; k < M; k++)
                ck_assert_msg(fabsf(y[k] - 0.3f) <= 2e-7f, "%s at %s: frame %zu is %.9g",
                              rp_kernel_name((rp_kernel)kern), vels[v], k, (double)y[k]);
            free(y);
            rp_map_free(map);
        }
    free(x);
}
END_TEST

int main(void)
{
    const tu_test tests[] = {
        { ramp_snr, 0 },
        { expansion_snr, 0 },
        { passband_edge_snr, 0 },
        { phase_table_snr, 0 },
        { fold_back, 0 },
        { constant_stays_constant, 0 }
    };
    return tu_main("quality", 600, TU_TESTS(tests));
}
