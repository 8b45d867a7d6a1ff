/*
 * check_lfo.c - the LFO a map carries (rp_map_set_lfo, lib/map/map_lfo.c):
 * its positions against an integral the test makes itself (the closed
 * form on an exact phase where the period is whole frames, a numerical
 * integral of the speed where it is not), its step at hours of output,
 * over ramps in source and output mode; the stream, the renderer and the
 * positions call give one set of values for any blocks; its errors.
 */
#include "time_map.h"
#include "stream_impl.h"
#include "simd.h"
#include "testutil.h"

#define RATE 48000.0
#define PI_L 3.141592653589793238462643383279L

static rp_map *lfo_map(const char *vel, rp_mode mode, long long n, double hz, double depth,
                       rp_lfo_shape shape)
{
    rp_map *map = tu_map(vel, mode, RATE, n);
    int rc = rp_map_set_lfo(map, hz, depth, shape);
    ck_assert_msg(rc == RP_OK, "set_lfo: %s", rp_map_error(map));
    return map;
}

/* The triangle's integral over u cycles of a unit-depth wave, from a sum
 * of its four straight quarters (the test's own, not map_lfo.c's). */
static long double tri_area(long double u)
{
    long double a = 0, q = u < 0.25L ? u : 0.25L;
    a += 2 * q * q;                                  /* 0 -> 1 on [0, 1/4)   */
    if (u > 0.25L) {
        q = (u < 0.75L ? u : 0.75L) - 0.25L;         /* 1 -> -1 on [1/4, 3/4) */
        a += q - 2 * q * q;
    }
    if (u > 0.75L) {
        q = u - 0.75L;                               /* -1 -> 0 on [3/4, 1)  */
        a += -q + 2 * q * q;
    }
    return a;
}

/* A period of 9600 frames (5 Hz at 48 kHz): the phase of frame k is
 * (k mod 9600) / 9600 exactly, so the closed form needs no long product. */
START_TEST(positions_are_the_closed_form)
{
    static const long long ks[] = { 0, 1, 2399, 2400, 4800, 7199, 9600, 123457, 1000003,
                                    3999999 };
    const double depth = 0.3;
    int shape;
    size_t i;
    for (shape = RP_LFO_SINE; shape <= RP_LFO_TRIANGLE; shape++) {
        rp_map *map = lfo_map("0 1", RP_MODE_SOURCE, 5000000, 5.0, depth, (rp_lfo_shape)shape);
        for (i = 0; i < sizeof ks / sizeof ks[0]; i++) {
            long double u = (long double)(ks[i] % 9600) / 9600.0L, c = 5.0L / 48000.0L;
            long double want = shape == RP_LFO_SINE
                                   ? (long double)ks[i] +
                                         depth * (1 - cosl(2 * PI_L * u)) / (2 * PI_L * c)
                                   : (long double)ks[i] + depth * tri_area(u) / c;
            double got = rp_map_position(map, (double)ks[i]);
            ck_assert_msg(fabsl((long double)got - want) < 1e-9L,
                          "shape %d, k %lld: %.12f, want %.12Lf", shape, ks[i], got, want);
        }
        rp_map_free(map);
    }
}
END_TEST

/* Where the period is not whole frames (5.25 Hz: 9142.86 frames, and
 * 21/4 exactly in binary): p against a numerical integral of the speed
 * (Gauss-Legendre, 3 points a frame, long double; the sine), and the step
 * after 4 hours of output against the phase from exact integers. */
START_TEST(positions_are_the_integral)
{
    const double hz = 5.25, depth = 0.2;
    int shape;
    for (shape = RP_LFO_SINE; shape <= RP_LFO_TRIANGLE; shape++) {
        rp_map *map = lfo_map("0 1", RP_MODE_SOURCE, 800000000, hz, depth, (rp_lfo_shape)shape);
        long double sum = 0, c = (long double)hz / (long double)RATE;
        static const long double xg[3] = { -0.774596669241483377035853079956L, 0,
                                           0.774596669241483377035853079956L };
        static const long double wg[3] = { 5.0L / 9, 8.0L / 9, 5.0L / 9 };
        long long k, big = 4LL * 3600 * 48000;
        long double ub;
        for (k = 0; k < 20000; k++) {
            int g;
            if (k % 997 == 0 && shape == RP_LFO_SINE) {
                /* (the triangle's kinks fall inside frames, where the
                 * quadrature is not exact: its positions are checked on
                 * the exact phase above) */
                double got = rp_map_position(map, (double)k);
                ck_assert_msg(fabsl((long double)got - ((long double)k + sum)) < 1e-9L,
                              "shape %d, k %lld: %.12f, want %.12Lf", shape, k, got,
                              (long double)k + sum);
            }
            for (g = 0; g < 3; g++) {
                long double t = (long double)k + 0.5L + 0.5L * xg[g], u = c * t - floorl(c * t);
                long double s = shape == RP_LFO_SINE ? sinl(2 * PI_L * u)
                                : u < 0.25L ? 4 * u : u < 0.75L ? 2 - 4 * u : 4 * u - 4;
                sum += 0.5L * wg[g] * depth * s;
            }
        }
        /* 4 hours in: hz * big / RATE cycles, its fraction from exact
         * integers (5.25 * big / 48000 = 21 * big / 192000) */
        ub = (long double)((21LL * big) % 192000) / 192000.0L;
        {
            double h = rp_map_step(map, (double)big);
            long double want = 1 + depth * (shape == RP_LFO_SINE ? sinl(2 * PI_L * ub)
                                            : ub < 0.25L ? 4 * ub
                                            : ub < 0.75L ? 2 - 4 * ub : 4 * ub - 4);
            ck_assert_msg(fabsl((long double)h - want) < 1e-12L, "shape %d: h %.15f, want %.15Lf",
                          shape, h, want);
        }
        rp_map_free(map);
    }
}
END_TEST

/* Over a ramp, in source and output mode, and with a rescale: the LFO
 * adds its integral to the curve's own positions and its speed to the
 * curve's step; rp_map_positions gives rp_map_position's values. */
START_TEST(added_to_any_curve)
{
    static const struct {
        const char *vel;
        rp_mode mode;
    } curves[] = {
        { "0 1\n20% 0.5\n60% 2\n100% 1.3\n", RP_MODE_SOURCE },
        { "0 1\n20% 0.5\n60% 2\n100% 1.3\n", RP_MODE_PAPER },
        { "0 1\n0.1 1\n0.1 0\n0.2 0\n0.2 -1\n0.3 2\n", RP_MODE_OUTPUT },
    };
    const long long n = 48000;
    size_t i;
    long long k;
    for (i = 0; i < sizeof curves / sizeof curves[0]; i++) {
        rp_map *plain = tu_map(curves[i].vel, curves[i].mode, RATE, n);
        rp_map *wob = lfo_map(curves[i].vel, curves[i].mode, n, 7.0, 0.25, RP_LFO_SINE);
        long long M = rp_map_output_length(wob, n);
        double p[512], h[512];
        long double c = 7.0L / 48000.0L;
        ck_assert_int_eq(M, rp_map_output_length(plain, n));
        for (k = 0; k < M; k += 37) {
            long double u = c * (long double)k - floorl(c * (long double)k);
            long double dl = 0.25L * (1 - cosl(2 * PI_L * u)) / (2 * PI_L * c);
            double dp = rp_map_position(wob, (double)k) - rp_map_position(plain, (double)k);
            double dh = rp_map_step(wob, (double)k) - rp_map_step(plain, (double)k);
            if (curves[i].mode == RP_MODE_OUTPUT && rp_map_step(plain, (double)k) == 0 &&
                rp_map_position(plain, (double)k) == 0)
                continue; /* held at the first frame: the clamp is the curve's */
            ck_assert_msg(fabsl((long double)dp - dl) < 1e-9L, "curve %zu k %lld: %.12g vs %.12Lg",
                          i, k, dp, dl);
            ck_assert_msg(fabs(dh - 0.25 * (double)sinl(2 * PI_L * u)) < 1e-12, "curve %zu k %lld", i, k);
        }
        for (k = 0; k + 512 <= M; k += 4001) {
            size_t j;
            rp_map_positions(wob, k, 512, p, h);
            for (j = 0; j < 512; j++) {
                ck_assert(p[j] == rp_map_position(wob, (double)(k + (long long)j)));
                ck_assert(h[j] == rp_map_step(wob, (double)(k + (long long)j)));
            }
        }
        rp_map_free(plain);
        rp_map_free(wob);
    }
}
END_TEST

/* The renderer's reader over an array of doubles. */
typedef struct src {
    const double *x;
    int ch;
} src;

static int read_src(void *user, long long first, size_t count, void *frames)
{
    src *s = user;
    memcpy(frames, s->x + first * s->ch, count * (size_t)s->ch * sizeof(double));
    return 0;
}

/* One output for a map with an LFO, whatever makes it: the stream in any
 * blocks, the renderer and its generic path, every kernel (the sinc
 * loops' phase table serves only outputs of its own width; a map with an
 * LFO offers none). */
START_TEST(stream_and_renderer_agree)
{
    const long long n = tu_light() ? 6000 : 40000;
    const int ch = 2;
    size_t ki;
    uint64_t seed = 3;
    double *x = malloc((size_t)n * ch * sizeof *x);
    long long i;
    for (i = 0; i < n * ch; i++)
        x[i] = tu_uniform(&seed) * 2 - 1;
    for (ki = 0; ki < rp_kernel_count(); ki++) {
        rp_kernel k = tu_kernel_at(ki);
        rp_map *map = lfo_map("0 1.0594630943592953", RP_MODE_SOURCE, n, 6.0, 0.05, RP_LFO_SINE);
        size_t M = (size_t)rp_map_output_length(map, n), made, total = 0;
        double *a = malloc(M * ch * sizeof *a), *b = malloc(M * ch * sizeof *b);
        tu_blocks blocks = { 0, 0, 300, 11 };
        src s = { x, ch };
        int err, rc, generic;
        rp_render *r;
        if (tu_light() && tu_long_kernel(k))
            goto next;
        ck_assert_uint_eq(tu_run(map, ch, k, RP_SAMPLE_DOUBLE, x, (size_t)n, a, M,
                                 (tu_blocks){ 4096, 4096, 0, 0 }), M);
        ck_assert_uint_eq(tu_run(map, ch, k, RP_SAMPLE_DOUBLE, x, (size_t)n, b, M, blocks), M);
        ck_assert_msg(memcmp(a, b, M * ch * sizeof *a) == 0, "%s: blocks", rp_kernel_name(k));
        for (generic = 0; generic < 2; generic++) {
            r = rp_render_new(map, n, ch, k, RP_SAMPLE_DOUBLE, read_src, &s, &err);
            ck_assert_msg(r != NULL, "render: %s", rp_strerror(err));
            rpi_render_generic_only(r, generic);
            rc = RP_OK;
            total = 0;
            while (rc == RP_OK) {
                made = 0;
                rc = rp_render_process(r, b + total * ch, M - total < 777 ? M - total : 777,
                                       &made);
                ck_assert_int_ge(rc, 0);
                total += made;
            }
            rp_render_free(r);
            ck_assert_uint_eq(total, M);
            ck_assert_msg(memcmp(a, b, M * ch * sizeof *a) == 0, "%s: renderer%s",
                          rp_kernel_name(k), generic ? ", generic path" : "");
        }
    next:
        free(a);
        free(b);
        rp_map_free(map);
    }
    free(x);
}
END_TEST

START_TEST(errors)
{
    rp_map *map = tu_map("0 1\n50% 0.4\n", RP_MODE_SOURCE, RATE, 1000);
    rp_map *plain = tu_map("0 1\n50% 0.4\n", RP_MODE_SOURCE, RATE, 1000);
    double p100 = rp_map_position(plain, 100.0);
    rp_map *norate = tu_map("0f 1", RP_MODE_SOURCE, 0, 1000);
    rp_map *out = tu_map("0 1", RP_MODE_OUTPUT, RATE, 1000);
    ck_assert_int_eq(rp_map_set_lfo(NULL, 5, 0.1, RP_LFO_SINE), RP_ERR_ARG);
    ck_assert_int_eq(rp_map_set_lfo(norate, 5, 0.1, RP_LFO_SINE), RP_ERR_NEEDS_RATE);
    ck_assert_int_eq(rp_map_set_lfo(map, 0, 0.1, RP_LFO_SINE), RP_ERR_VALUE);
    ck_assert_int_eq(rp_map_set_lfo(map, 24001, 0.1, RP_LFO_SINE), RP_ERR_VALUE);
    ck_assert_int_eq(rp_map_set_lfo(map, 5, 0.1, (rp_lfo_shape)7), RP_ERR_VALUE);
    /* the curve's slowest is 0.4: a depth of 0.4 would stop it */
    ck_assert_int_eq(rp_map_set_lfo(map, 5, 0.4, RP_LFO_SINE), RP_ERR_VALUE);
    ck_assert_str_eq(rp_map_error(map),
                     "LFO: an LFO of depth 0.4 would stop or reverse the playback where the "
                     "curve runs at 0.4, its slowest: give a smaller depth, or the curve in "
                     "output mode");
    ck_assert_int_eq(rp_map_set_lfo(map, 5, 0.39, RP_LFO_SINE), RP_OK);
    ck_assert(rp_map_position(map, 100.0) != p100);
    /* depth 0 is off; a load removes it */
    ck_assert_int_eq(rp_map_set_lfo(map, 5, 0, RP_LFO_SINE), RP_OK);
    ck_assert(rp_map_position(map, 100.0) == p100);
    ck_assert_int_eq(rp_map_set_lfo(map, 5, 0.39, RP_LFO_SINE), RP_OK);
    ck_assert_int_eq(rp_map_load_string(map, "0 1\n", "v"), RP_OK);
    ck_assert(rp_map_position(map, 100.0) == 100.0);
    /* output mode plays backwards: any depth */
    ck_assert_int_eq(rp_map_set_lfo(out, 2, 3, RP_LFO_TRIANGLE), RP_OK);
    rp_map_free(map);
    rp_map_free(plain);
    rp_map_free(norate);
    rp_map_free(out);
}
END_TEST

int main(void)
{
    const tu_test tests[] = {
        { positions_are_the_closed_form, 0 },
        { positions_are_the_integral, 0 },
        { added_to_any_curve, 0 },
        { stream_and_renderer_agree, 0 },
        { errors, 0 }
    };
    return tu_main("lfo", 300, TU_TESTS(tests));
}
