/*
 * check_channels.c - channel kinds (rp_channels, lib/chan/channels.c):
 * quaternion channels kept on one hemisphere as read and written unit,
 * against the test's own model; angles wrapped back into their range, or
 * not past an unbounded side; held values bit for bit; the argument rules.
 * The command line's BVH runs (tests/cli/bvh.sh) and Python's
 * (tests/python) test the same code on real clips.
 */
#include <math.h>
#include <string.h>

#include "reparam.h"
#include "testutil.h"

#define RATE 100.0
#define N 200

static rp_map *half_speed(long long n)
{
    rp_map_config cfg;
    rp_map *map;
    int err;
    rp_map_config_init(&cfg);
    cfg.rate = RATE;
    cfg.frames = n;
    map = rp_map_new(&cfg, &err);
    ck_assert(map != NULL);
    ck_assert_int_eq(rp_map_load_string(map, "0 0.5\n", "v"), RP_OK);
    return map;
}

/* A turn about a tilted axis, written with its sign flipped on every
 * third frame (q and -q are one rotation: files do this), in channels 1..4
 * of 6 (w, x, y, z); channels 0 and 5 plain. */
static void turning(double *x, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        double h = 0.02 * (double)i, s = i % 3 == 2 ? -1 : 1;
        x[i * 6 + 0] = (double)i;
        x[i * 6 + 1] = s * cos(h);
        x[i * 6 + 2] = s * 0.6 * sin(h);
        x[i * 6 + 3] = s * 0.0 * sin(h);
        x[i * 6 + 4] = s * 0.8 * sin(h);
        x[i * 6 + 5] = 1.5;
    }
}

START_TEST(quaternions_short_way_and_unit)
{
    static const int idx[] = { 1, 2, 3, 4 };
    double x[N * 6], model[N * 6], y[2 * N * 6], want[2 * N * 6];
    rp_channels *p = rp_channels_new(6);
    rp_map *map = half_speed(N);
    size_t i, m, made, M;
    ck_assert_ptr_nonnull(p);
    ck_assert_int_eq(rp_channels_set_quaternions(p, 1, idx), RP_OK);
    ck_assert_int_eq(rp_channels_kind(p, 2), RP_CHANNEL_QUATERNION);
    ck_assert_int_eq(rp_channels_kind(p, 0), RP_CHANNEL_PLAIN);
    ck_assert_int_eq(rp_channels_wide(p), 6);
    turning(x, N);
    /* the model: every frame on the side of the one before, by negation */
    memcpy(model, x, sizeof x);
    for (i = 1; i < N; i++) {
        double dot = 0;
        for (m = 1; m <= 4; m++)
            dot += model[i * 6 + m] * model[(i - 1) * 6 + m];
        if (dot < 0)
            for (m = 1; m <= 4; m++)
                model[i * 6 + m] = -model[i * 6 + m];
    }
    /* in two pieces: the state carries over */
    rp_channels_in(p, x, 77, RP_SAMPLE_DOUBLE);
    rp_channels_in(p, x + 77 * 6, N - 77, RP_SAMPLE_DOUBLE);
    ck_assert(memcmp(x, model, sizeof x) == 0);
    M = (size_t)rp_map_output_length(map, N);
    ck_assert_uint_le(M, 2 * N);
    ck_assert_int_eq(rp_retime_double(map, 6, RP_KERNEL_CUBIC, x, N, y, 2 * N, &made), RP_OK);
    ck_assert_uint_eq(made, M);
    memcpy(want, y, M * 6 * sizeof *y);
    rp_channels_out(p, y, (long)M, RP_SAMPLE_DOUBLE);
    for (i = 0; i < M; i++) {
        double norm = 0, n2 = 0;
        for (m = 1; m <= 4; m++)
            norm += want[i * 6 + m] * want[i * 6 + m];
        norm = sqrt(norm);
        /* blended the short way: no blend of q with -q passes near 0 */
        ck_assert_msg(norm > 0.99, "frame %zu: |q| %.6g before normalizing", i, norm);
        for (m = 1; m <= 4; m++) {
            ck_assert_double_eq(y[i * 6 + m], want[i * 6 + m] / norm);
            n2 += y[i * 6 + m] * y[i * 6 + m];
        }
        ck_assert_double_eq_tol(n2, 1.0, 1e-15);
        /* plain channels untouched */
        ck_assert(y[i * 6 + 0] == want[i * 6 + 0] && y[i * 6 + 5] == want[i * 6 + 5]);
    }
    rp_channels_free(p);
    rp_map_free(map);
}
END_TEST

START_TEST(float_quaternions_negate_exactly)
{
    static const int idx[] = { 3, 2, 1, 0 };   /* any order of the four */
    float x[3 * 4] = { 0.5f, 0.5f, 0.5f, 0.5f, -0.5f, -0.5f, -0.5f, -0.49f, 0, 0, 0, 0 };
    float y[4] = { 0.3f, 0.4f, 0, 0 };
    rp_channels *p = rp_channels_new(4);
    ck_assert_int_eq(rp_channels_set_quaternions(p, 1, idx), RP_OK);
    rp_channels_in(p, x, 3, RP_SAMPLE_FLOAT);
    ck_assert(x[4] == 0.5f && x[5] == 0.5f && x[6] == 0.5f && x[7] == 0.49f);
    /* a zero quaternion: no direction, not flipped, not divided by 0 */
    ck_assert(x[8] == 0 && x[11] == 0 && !signbit(x[8]));
    rp_channels_out(p, x + 8, 1, RP_SAMPLE_FLOAT);
    ck_assert(x[8] == 0 && x[9] == 0);
    rp_channels_out(p, y, 1, RP_SAMPLE_FLOAT);
    ck_assert(fabsf(y[0] - 0.6f) < 1e-7f && fabsf(y[1] - 0.8f) < 1e-7f && y[2] == 0);
    rp_channels_free(p);
}
END_TEST

START_TEST(angles_wrap_back_or_stay_unwrapped)
{
    /* a turn through +-180, read wrapped */
    double a[8] = { 170, 175, 179, -179, -175, -170, -165, -160 }, b[8], c[8];
    double out[4] = { 185, 200, -190, 10 };
    rp_channels *p = rp_channels_new(1), *q = rp_channels_new(1), *r = rp_channels_new(1);
    int i;
    memcpy(b, a, sizeof a);
    memcpy(c, a, sizeof a);
    ck_assert_int_eq(rp_channels_set_angle(p, 0, 360, -179, 179), RP_OK);
    ck_assert_int_eq(rp_channels_set_angle(q, 0, 360, -HUGE_VAL, HUGE_VAL), RP_OK);
    ck_assert_int_eq(rp_channels_set_angle(r, 0, 360, 0, HUGE_VAL), RP_OK);
    ck_assert_int_eq(rp_channels_kind(q, 0), RP_CHANNEL_ANGLE);
    rp_channels_in(p, a, 8, RP_SAMPLE_DOUBLE);
    rp_channels_in(q, b, 8, RP_SAMPLE_DOUBLE);
    {
        static const double unwrapped[8] = { 170, 175, 179, 181, 185, 190, 195, 200 };
        for (i = 0; i < 8; i++)
            ck_assert_double_eq(a[i], unwrapped[i]);
        ck_assert(memcmp(a, b, sizeof a) == 0);
    }
    /* written: into [-179, 179]'s turn, untouched (both sides open), or
     * into [0, 360) below an open top */
    memcpy(a, out, sizeof out);
    memcpy(b, out, sizeof out);
    memcpy(c, out, sizeof out);
    rp_channels_out(p, a, 4, RP_SAMPLE_DOUBLE);
    rp_channels_out(q, b, 4, RP_SAMPLE_DOUBLE);
    rp_channels_out(r, c, 4, RP_SAMPLE_DOUBLE);
    ck_assert(a[0] == -175 && a[1] == -160 && a[2] == 170 && a[3] == 10);
    ck_assert(memcmp(b, out, sizeof out) == 0);
    ck_assert(c[0] == 185 && c[1] == 200 && c[2] == 170 && c[3] == 10);
    rp_channels_free(p);
    rp_channels_free(q);
    rp_channels_free(r);
}
END_TEST

START_TEST(held_bit_for_bit)
{
    double y[3] = { 1e-17, -0.0, 3 };
    rp_channels *p = rp_channels_new(1);
    ck_assert_int_eq(rp_channels_set_held(p, 0, -0.0), RP_OK);
    ck_assert_int_eq(rp_channels_kind(p, 0), RP_CHANNEL_HELD);
    rp_channels_out(p, y, 3, RP_SAMPLE_DOUBLE);
    ck_assert(y[0] == 0 && signbit(y[0]) && signbit(y[2]));
    rp_channels_free(p);
}
END_TEST

START_TEST(arguments)
{
    static const int twice[] = { 0, 1, 2, 0 }, out[] = { 0, 1, 2, 9 }, ok[] = { 2, 3, 4, 5 };
    static const int euler[] = { 3, 0, 1 };
    rp_channels *p = rp_channels_new(6);
    ck_assert_ptr_null(rp_channels_new(0));
    ck_assert_int_eq(rp_channels_set_angle(p, 0, 360, 1, 0), RP_ERR_ARG);
    ck_assert_int_eq(rp_channels_set_angle(p, 0, 360, NAN, 0), RP_ERR_ARG);
    ck_assert_int_eq(rp_channels_set_angle(p, 0, 360, HUGE_VAL, HUGE_VAL), RP_ERR_ARG);
    ck_assert_int_eq(rp_channels_set_angle(p, 0, 0, 0, 1), RP_ERR_ARG);
    ck_assert_int_eq(rp_channels_set_quaternions(p, 1, twice), RP_ERR_ARG);
    ck_assert_int_eq(rp_channels_set_quaternions(p, 1, out), RP_ERR_ARG);
    ck_assert_int_eq(rp_channels_set_quaternions(p, -1, ok), RP_ERR_ARG);
    ck_assert_int_eq(rp_channels_set_held(p, 1, 0), RP_OK);
    ck_assert_int_eq(rp_channels_set_quaternions(p, 1, (const int[]){ 1, 2, 3, 4 }), RP_ERR_ARG);
    ck_assert_int_eq(rp_channels_set_angle(p, 0, 360, -180, 180), RP_OK);
    ck_assert_int_eq(rp_channels_set_quaternions(p, 1, (const int[]){ 0, 2, 3, 4 }), RP_ERR_ARG);
    ck_assert_int_eq(rp_channels_set_quaternions(p, 1, ok), RP_OK);
    ck_assert_int_eq(rp_channels_set_quaternions(p, 1, ok), RP_ERR_ARG);   /* once */
    /* a quaternion channel is not an angle, held, or an Euler joint's */
    ck_assert_int_eq(rp_channels_set_angle(p, 3, 360, -180, 180), RP_ERR_ARG);
    ck_assert_int_eq(rp_channels_set_held(p, 3, 0), RP_ERR_ARG);
    ck_assert_int_eq(rp_channels_set_rotations(p, 1, euler, "XYZ"), RP_ERR_ARG);
    rp_channels_in(p, (double[6]){ 0 }, 1, RP_SAMPLE_DOUBLE);
    /* after the first frame, the plan is fixed */
    ck_assert_int_eq(rp_channels_set_angle(p, 0, 360, -180, 180), RP_ERR_ARG);
    rp_channels_free(p);
    rp_channels_free(NULL);
}
END_TEST

int main(void)
{
    const tu_test tests[] = {
        { quaternions_short_way_and_unit, 0 },
        { float_quaternions_negate_exactly, 0 },
        { angles_wrap_back_or_stay_unwrapped, 0 },
        { held_bit_for_bit, 0 },
        { arguments, 0 }
    };
    return tu_main("channels", 300, TU_TESTS(tests));
}
