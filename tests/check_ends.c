/*
 * check_ends.c - the output past the input's end (doc/DESIGN.md, "The
 * ends"): an output whose position lies past the last frame is that frame
 * bit for bit, for every kernel, in doubles and floats, whether the length
 * was known from the start or only at the end (a pipe), for any blocks,
 * and through the pull renderer as through the stream; in output mode a
 * freeze on the first frame and a hold on the last.
 */
#include "testutil.h"

#define N 994
#define CH 3

/* A signal that extrapolation would not keep: each channel still rising
 * at its last frame, the third an unwrapped angle (0 .. 720). */
static void signal(double *x, float *xf)
{
    size_t i;
    int c;
    for (i = 0; i < N; i++)
        for (c = 0; c < CH; c++) {
            double v = c == 2 ? 720.0 * (double)i / (N - 1)
                              : sin((double)i / (7.0 + c)) + 0.001 * (double)i;
            x[i * CH + (size_t)c] = v;
            xf[i * CH + (size_t)c] = (float)v;
        }
}

static int read_x(void *user, long long first, size_t count, void *frames)
{
    memcpy(frames, (const double *)user + first * CH, count * CH * sizeof(double));
    return 0;
}

static size_t render_all(const rp_map *map, rp_kernel k, const double *x, double *y,
                         size_t cap)
{
    int err, rc = RP_OK;
    size_t made = 0;
    rp_render *r = rp_render_new(map, N, CH, k, RP_SAMPLE_DOUBLE, read_x, (void *)x, &err);
    ck_assert_msg(r != NULL, "rp_render_new: %s", rp_strerror(err));
    while (rc == RP_OK) {
        size_t m = 0, want = 23 < cap - made ? 23 : cap - made;
        rc = rp_render_process(r, y + made * CH, want, &m);
        ck_assert_int_ge(rc, 0);
        made += m;
    }
    rp_render_free(r);
    return made;
}

/* -v 0.25 on N frames: 4N outputs, the last four at N-1 .. N - 0.25, the
 * first at 0 */
START_TEST(held_past_the_end)
{
    static double x[N * CH], y[4 * N * CH + CH], yp[4 * N * CH + CH], yr[4 * N * CH + CH];
    static float xf[N * CH], yf[4 * N * CH + CH];
    size_t i, M, held;
    rp_kernel k = tu_kernel_at((size_t)_i);
    rp_map *known = tu_map("0 0.25\n", RP_MODE_SOURCE, 120, N);
    rp_map *pipe = tu_map("0 0.25\n", RP_MODE_SOURCE, 120, -1);
    tu_blocks b1 = { 61, 17, 0, 0 }, b2 = { 0, 0, 300, 7 }, big = { 5000, 5000, 0, 0 };
    signal(x, xf);
    M = tu_run(known, CH, k, RP_SAMPLE_DOUBLE, x, N, y, 4 * N + 1, b1);
    ck_assert_uint_eq(M, 4 * N);
    ck_assert_uint_eq(tu_run(pipe, CH, k, RP_SAMPLE_DOUBLE, x, N, yp, 4 * N + 1, b2), M);
    ck_assert_msg(!memcmp(y, yp, M * CH * sizeof *y), "%s: a pipe's bytes differ",
                  rp_kernel_name(k));
    ck_assert_uint_eq(render_all(known, k, x, yr, 4 * N + 1), M);
    ck_assert_msg(!memcmp(y, yr, M * CH * sizeof *y), "%s: the renderer's bytes differ",
                  rp_kernel_name(k));
    for (i = 0, held = 0; i < M; i++) {
        double p = rp_map_position(known, (double)i);
        if (p >= N - 1) {
            held++;
            ck_assert_msg(!memcmp(y + i * CH, x + (N - 1) * CH, CH * sizeof *y),
                          "%s: output %zu at %g is not the last frame (%.17g)",
                          rp_kernel_name(k), i, p, y[i * CH + 2]);
        } else {
            /* before it, the sums: the angle stays inside its range */
            ck_assert(y[i * CH + 2] <= 720.0 + 1e-9 || k != RP_KERNEL_LINEAR);
        }
    }
    ck_assert_uint_eq(held, 4);
    ck_assert(!memcmp(y, x, CH * sizeof *y));
    /* floats, in long blocks (the direct path reads them in place) */
    ck_assert_uint_eq(tu_run(known, CH, k, RP_SAMPLE_FLOAT, xf, N, yf, 4 * N + 1, big), M);
    for (i = M - 4; i < M; i++)
        ck_assert(!memcmp(yf + i * CH, xf + (N - 1) * CH, CH * sizeof *yf));
    ck_assert(!memcmp(yf, xf, CH * sizeof *yf));
    rp_map_free(known);
    rp_map_free(pipe);
}
END_TEST

/* One frame: every output is it, bit for bit (a sum of repeats would
 * round where a kernel's weights are not 0 at the integers). */
START_TEST(one_frame)
{
    double x[CH] = { 0.1, -1.0 / 3.0, 1e-300 }, y[8 * CH];
    rp_kernel k = tu_kernel_at((size_t)_i);
    rp_map *map = tu_map("0 0.3\n", RP_MODE_SOURCE, 100, 1);
    tu_blocks b = { 1, 1, 0, 0 };
    size_t i, M = tu_run(map, CH, k, RP_SAMPLE_DOUBLE, x, 1, y, 8, b);
    ck_assert_uint_eq(M, 3);
    for (i = 0; i < M; i++)
        ck_assert(!memcmp(y + i * CH, x, sizeof x));
    rp_map_free(map);
}
END_TEST

/* Where the output ends on the last frame (keep-ends) the last output is
 * the last pose, for every kernel, and a slow curve's outputs past N-1
 * are held however many. */
START_TEST(keep_ends_last_pose)
{
    static double x[N * CH], y[40 * N * CH];
    static float xf[N * CH];
    rp_map_config cfg;
    rp_map *map;
    size_t M, i;
    tu_blocks b = { 100, 100, 0, 0 };
    signal(x, xf);
    rp_map_config_init(&cfg);
    cfg.rate = 120;
    cfg.frames = N;
    cfg.rescale = RP_RESCALE_KEEP_ENDS;
    map = tu_map_cfg(&cfg, "0 0.25\n");
    for (i = 0; i < rp_kernel_count(); i++) {
        M = tu_run(map, CH, tu_kernel_at(i), RP_SAMPLE_DOUBLE, x, N, y, 40 * N, b);
        ck_assert_uint_eq(M, 4 * (N - 1) + 1);
        ck_assert(rp_map_position(map, (double)(M - 1)) == N - 1);
        ck_assert(!memcmp(y + (M - 1) * CH, x + (N - 1) * CH, CH * sizeof *y));
        ck_assert(!memcmp(y, x, CH * sizeof *y));
    }
    rp_map_free(map);
    /* -v 0.03: 33 outputs past N-1 */
    map = tu_map("0 0.03\n", RP_MODE_SOURCE, 120, N);
    M = tu_run(map, CH, RP_KERNEL_CUBIC, RP_SAMPLE_DOUBLE, x, N, y, 40 * N, b);
    for (i = 0; rp_map_position(map, (double)(M - 1 - i)) >= N - 1; i++)
        ck_assert(!memcmp(y + (M - 1 - i) * CH, x + (N - 1) * CH, CH * sizeof *y));
    ck_assert_uint_ge(i, 32);   /* 0.03 k >= 993 from k = 33100 (or one later, rounded) */
    rp_map_free(map);
}
END_TEST

/* Output mode (the renderer): a freeze on the first frame and a hold on
 * the last are those frames bit for bit, for every kernel. */
START_TEST(output_mode_holds)
{
    static double x[N * CH], y[3 * N * CH];
    static float xf[N * CH];
    rp_kernel k = tu_kernel_at((size_t)_i);
    /* 100 outputs frozen at 0, then forwards at 2, held at the end; and
     * forwards, back past the start (held there) with an LFO on top, whose
     * wobble brings the position back to 0 again and again */
    const char *curves[] = { "0 0\n100f 0\n100f 2\n", "0 1\n400f 1\n400f -1\n1200f -1\n" };
    size_t i, c, M, at_ends;
    signal(x, xf);
    for (c = 0; c < 2; c++) {
        rp_map *map = tu_map(curves[c], RP_MODE_OUTPUT, 120, N);
        if (c == 1)
            ck_assert_int_eq(rp_map_set_lfo(map, 3.0, 0.9, RP_LFO_SINE), RP_OK);
        M = render_all(map, k, x, y, 3 * N);
        ck_assert_uint_ge(M, c ? 1200 : 100 + (N - 1) / 2);
        for (i = 0, at_ends = 0; i < M; i++) {
            double p = rp_map_position(map, (double)i);
            if (p <= 0 || p >= N - 1) {
                at_ends++;
                ck_assert_msg(!memcmp(y + i * CH, x + (p <= 0 ? 0 : (N - 1) * CH), CH * sizeof *y),
                              "%s: output %zu at %g is not the end frame", rp_kernel_name(k), i, p);
            }
        }
        ck_assert_uint_ge(at_ends, c ? 300 : 101);
        rp_map_free(map);
    }
}
END_TEST

int main(void)
{
    int kernels = (int)rp_kernel_count();
    const tu_test tests[] = {
        { held_past_the_end, kernels },
        { one_frame, kernels },
        { keep_ends_last_pose, 0 },
        { output_mode_holds, kernels }
    };
    return tu_main("ends", 120, TU_TESTS(tests));
}
