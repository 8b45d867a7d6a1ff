/*
 * check_quality.c - the kernels measured on the signal itself: float32
 * tones at 48 kHz retimed, against the analytic tone at the exact source
 * positions p(k) (no delay fitted), as doc/DESIGN.md's quality table says:
 *   SNR   = tone power / power of (y - sin(2 pi f p(k) / R)), 0.5 s trimmed
 *           at each end;
 *   fold  = the output's level in dBFS where the tone must be stopped.
 * Thresholds (the README's quality table): in float32 both sinc kernels
 * >= 145 dB on the ramped schedule (997 and 7919 Hz), at v = 0.5, 1.0595
 * and on passband-edge tones (0.95 / 0.9 of the output Nyquist), fold-back
 * at v = 2 of a tone at 0.7 of the input Nyquist <= -155 dBFS; cubic >= 90
 * dB at 997 Hz where h <= 1. In double (two_stages_in_double) the two
 * stages' own figures: 160 / 165 dB at constant speeds, on the ramp and
 * at 0.85 of the output's Nyquist, a tone past it <= -165 / -175 dBFS.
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

/* Retime a full-scale tone of `hz` (seconds of it) by `vel`, mono float32
 * (or double: the engine's own figure, past float32's floor near 151 dB),
 * and measure it. */
static figure measure_as(const char *vel, double seconds, double hz, rp_kernel kern,
                         rp_sample type)
{
    size_t n = (size_t)(seconds * RATE), M, k, trim = (size_t)(0.5 * RATE);
    const size_t sz = type == RP_SAMPLE_FLOAT ? sizeof(float) : sizeof(double);
    rp_map *map = tu_map(vel, RP_MODE_SOURCE, RATE, (long long)n);
    char *x = malloc(n * sz), *y;
    tu_blocks b = { 4096, 4096, 0, 0 };
    long double sig = 0, err = 0, pow = 0;
    figure f;
    M = (size_t)rp_map_output_length(map, (long long)n);
    y = malloc((M + 1) * sz);
    for (k = 0; k < n; k++) {
        double v = sin(2.0 * PI * hz * (double)k / RATE);
        if (type == RP_SAMPLE_FLOAT)
            ((float *)x)[k] = (float)v;
        else
            ((double *)x)[k] = v;
    }
    ck_assert_uint_eq(tu_run(map, 1, kern, type, x, n, y, M + 1, b), M);
    ck_assert_uint_gt(M, 2 * trim + 1000);
    for (k = trim; k < M - trim; k++) {
        double p = rp_map_position(map, (double)k);
        double ref = sin(2.0 * PI * hz * p / RATE);
        long double got = type == RP_SAMPLE_FLOAT ? (long double)((float *)y)[k]
                                                  : (long double)((double *)y)[k];
        sig += (long double)ref * ref;
        err += (got - ref) * (got - ref);
        pow += got * got;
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

static figure measure(const char *vel, double seconds, double hz, rp_kernel kern)
{
    return measure_as(vel, seconds, hz, kern, RP_SAMPLE_FLOAT);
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
    snr_at_least("ramp", RAMP, 997, RP_KERNEL_SINC_BEST, 145);
    snr_at_least("ramp", RAMP, 7919, RP_KERNEL_SINC_BEST, 145);
    snr_at_least("ramp", RAMP, 997, RP_KERNEL_SINC, 145);
    snr_at_least("ramp", RAMP, 7919, RP_KERNEL_SINC, 145);
}
END_TEST

START_TEST(expansion_snr)
{
    snr_at_least("v = 0.5", "0 0.5", 997, RP_KERNEL_SINC_BEST, 145);
    snr_at_least("v = 0.5", "0 0.5", 997, RP_KERNEL_SINC, 145);
    snr_at_least("v = 0.5", "0 0.5", 997, RP_KERNEL_CUBIC, 90);
}
END_TEST

/* Tones at the passband's edge: 0.95 / 0.9 of the output's Nyquist, where
 * the map interpolates (v = 0.5, w = 1) and where it compresses (v = 2,
 * w = 2: the output's Nyquist is half the input's). */
START_TEST(passband_edge_snr)
{
    snr_at_least("edge, v = 0.5", "0 0.5", 0.95 * RATE / 2, RP_KERNEL_SINC_BEST, 145);
    snr_at_least("edge, v = 2", "0 2", 0.95 * RATE / 4, RP_KERNEL_SINC_BEST, 145);
    snr_at_least("edge, v = 0.5", "0 0.5", 0.9 * RATE / 2, RP_KERNEL_SINC, 145);
    snr_at_least("edge, v = 2", "0 2", 0.9 * RATE / 4, RP_KERNEL_SINC, 145);
}
END_TEST

/* Constant speeds whose fractions never repeat (a semitone up, 33 -> 45
 * rpm): each the filter of its own width (doc/DESIGN.md, "Two stages"),
 * at 997 Hz and at the passband's edge. */
START_TEST(constant_speeds_snr)
{
    const char *semitone = "0 1.0594630943592953", *rpm = "0 1.35";
    snr_at_least("v = 1.0595", semitone, 997, RP_KERNEL_SINC_BEST, 145);
    snr_at_least("v = 1.0595", semitone, 997, RP_KERNEL_SINC, 145);
    snr_at_least("edge, v = 1.0595", semitone, 0.95 * RATE / 2 / 1.0594630943592953,
                 RP_KERNEL_SINC_BEST, 145);
    snr_at_least("edge, v = 1.0595", semitone, 0.9 * RATE / 2 / 1.0594630943592953,
                 RP_KERNEL_SINC, 145);
    snr_at_least("edge, v = 1.35", rpm, 0.95 * RATE / 2 / 1.35, RP_KERNEL_SINC_BEST, 145);
    snr_at_least("edge, v = 1.35", rpm, 0.9 * RATE / 2 / 1.35, RP_KERNEL_SINC, 145);
}
END_TEST

/* v = 2 with a tone at 0.7 of the input's Nyquist: above the output's
 * Nyquist, so all of the output is fold-back. */
START_TEST(fold_back)
{
    static const struct {
        rp_kernel k;
        double limit;
    } cases[] = { { RP_KERNEL_SINC_BEST, -155 }, { RP_KERNEL_SINC, -155 } };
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

/* The sinc kernels' two stages in double (doc/DESIGN.md, "Two stages"):
 * a constant speed, the ramp, a high tone and the fold-back, against
 * their own figures rather than float32's floor. */
START_TEST(two_stages_in_double)
{
    static const struct {
        const char *what, *vel;
        double hz, sinc, best;  /* SNR at least, or (hz < 0) fold-back at most */
    } cases[] = {
        { "v = 1.0595", "0 1.0594630943592953", 997, 160, 165 },
        { "v = 0.81", "0 0.81", 997, 160, 165 },
        { "ramp", NULL, 997, 160, 165 },
        { "ramp", NULL, 7919, 160, 165 },
        { "edge, v = 1.35", "0 1.35", 0.85 * RATE / 2 / 1.35, 160, 165 },
        { "fold-back, v = 1.0595", "0 1.0594630943592953", -23500, -165, -175 },
    };
    size_t i;
    int k;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++)
        for (k = RP_KERNEL_SINC; k <= RP_KERNEL_SINC_BEST; k++) {
            const char *vel = cases[i].vel ? cases[i].vel : RAMP;
            double want = k == RP_KERNEL_SINC ? cases[i].sinc : cases[i].best;
            figure f = measure_as(vel, tu_light() ? 2.5 : 4.0, fabs(cases[i].hz), (rp_kernel)k,
                                  RP_SAMPLE_DOUBLE);
            if (cases[i].hz < 0) {
                printf("quality: %-9s %-22s %7.0f Hz  %6.1f dBFS (<= %.0f, double)\n",
                       rp_kernel_name((rp_kernel)k), cases[i].what, -cases[i].hz, f.level, want);
                ck_assert_msg(f.level <= want, "%s, %s: %.1f dBFS > %.0f",
                              rp_kernel_name((rp_kernel)k), cases[i].what, f.level, want);
            } else {
                printf("quality: %-9s %-22s %7.0f Hz  SNR %6.1f dB (>= %.0f, double)\n",
                       rp_kernel_name((rp_kernel)k), cases[i].what, cases[i].hz, f.snr, want);
                ck_assert_msg(f.snr >= want, "%s, %s at %.0f Hz: SNR %.1f dB < %.0f dB",
                              rp_kernel_name((rp_kernel)k), cases[i].what, cases[i].hz, f.snr,
                              want);
            }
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
        { constant_speeds_snr, 0 },
        { fold_back, 0 },
        { two_stages_in_double, 0 },
        { constant_stays_constant, 0 }
    };
    return tu_main("quality", 600, TU_TESTS(tests));
}
