/*
 * check_output.c - output mode (the curve over output time: freeze and
 * reverse) and the pull renderer that reads the input out of order.
 */
#include "time_map.h"
#include "stream_impl.h"
#include "simd.h"
#include "testutil.h"

#define RATE 48000.0
#define PI 3.14159265358979323846

/* The renderer's reader over an array, counting what it was asked for. */
typedef struct src {
    const double *x;
    const float *xf;
    int ch;
    long long n;
    long long reads, frames_read;
    int fail_after; /* reads before it fails; < 0 never */
} src;

static int read_src(void *user, long long first, size_t count, void *frames)
{
    src *s = user;
    ck_assert(first >= 0 && first + (long long)count <= s->n);
    if (s->fail_after >= 0 && s->reads >= s->fail_after)
        return 1;
    s->reads++;
    s->frames_read += (long long)count;
    if (s->xf)
        memcpy(frames, s->xf + first * s->ch, count * (size_t)s->ch * sizeof(float));
    else
        memcpy(frames, s->x + first * s->ch, count * (size_t)s->ch * sizeof(double));
    return 0;
}

#define GENERIC (-1)
#define BEST_COPY 99

/* Render all of map over x (doubles) in blocks of `block` (0: random),
 * by the loops' copy `simd` (an RPI_SIMD_* level, GENERIC: the generic
 * path alone, BEST_COPY: the default). */
static size_t render_by(const rp_map *map, rp_kernel k, const double *x, long long n, int ch,
                        double *y, size_t cap, size_t block, int simd)
{
    src s = { x, NULL, ch, n, 0, 0, -1 };
    int err, rc = RP_OK;
    uint64_t seed = 99;
    size_t made = 0;
    rp_render *r = rp_render_new(map, n, ch, k, RP_SAMPLE_DOUBLE, read_src, &s, &err);
    ck_assert_msg(r != NULL, "rp_render_new: %s", rp_strerror(err));
    if (simd == GENERIC)
        rpi_render_generic_only(r, 1);
    else if (simd != BEST_COPY)
        rpi_render_use_simd(r, simd);
    while (rc == RP_OK) {
        size_t m = 0, want = block ? block : 1 + tu_rand(&seed) % 37;
        if (want > cap - made)
            want = cap - made;
        rc = rp_render_process(r, y + made * (size_t)ch, want, &m);
        ck_assert_int_ge(rc, 0);
        made += m;
        ck_assert(m > 0 || rc == RP_END);
    }
    ck_assert_uint_eq(made, (size_t)rp_render_length(r));
    rp_render_free(r);
    return made;
}

static size_t render(const rp_map *map, rp_kernel k, const double *x, long long n, int ch,
                     double *y, size_t cap, size_t block)
{
    return render_by(map, k, x, n, ch, y, cap, block, BEST_COPY);
}

static double *noise(long long n, int ch, uint64_t seed)
{
    double *x = malloc((size_t)n * (size_t)ch * sizeof *x);
    long long i;
    for (i = 0; i < n * ch; i++)
        x[i] = tu_uniform(&seed) * 2 - 1;
    return x;
}

START_TEST(length_rule)
{
    static const struct {
        const char *vel;
        long long n, m;
    } cases[] = {
        { "0 1", 100, 100 },             /* the identity                       */
        { "0 2", 101, 51 },              /* p reaches N-1 = 100 at t = 50      */
        { "0 0.5", 100, 199 },           /* at t = 198                         */
        { "0 1\n50f 1\n50f 0\n", 100, 50 },  /* frozen for ever: the last point */
        { "0 1\n20f 1\n20f 0\n60f 0\n60f 1\n", 100, 140 }, /* 40 frozen        */
        { "0 -1\n10f -1\n", 100, 10 },   /* held at 0, up to the last point     */
        { "0 1\n100f 1\n100f -1\n300f -1\n", 1000, 300 },
        /* a curve that ends running backwards plays on until the first
         * frame: from the end of the input, and from inside it */
        { "0 1\n1000f 1\n1000f -1\n", 1000, 2001 },
        { "0 1\n100f 1\n100f -1\n", 1000, 201 },
        { "0 0\n", 100, 0 },
        { "0 3", 1, 1 },                 /* N-1 = 0 is reached at once          */
        { "0 3", 0, 0 },
    };
    size_t i;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        rp_map *map = tu_map(cases[i].vel, RP_MODE_OUTPUT, 100, cases[i].n);
        rp_map *open = tu_map(cases[i].vel, RP_MODE_OUTPUT, 100, -1);
        ck_assert_msg(rp_map_output_length(map, cases[i].n) == cases[i].m,
                      "%s N=%lld: M=%lld", cases[i].vel, cases[i].n,
                      rp_map_output_length(map, cases[i].n));
        /* a map that does not know N gives the same for it */
        ck_assert_int_eq(rp_map_output_length(open, cases[i].n), cases[i].m);
        rp_map_free(map);
        rp_map_free(open);
    }
}
END_TEST

START_TEST(positions_are_the_integral)
{
    /* v = 1 + t/100 over [0, 100): p = t + t^2/200; then held at 2 */
    rp_map *map = tu_map("0f 1\n100f 2\n", RP_MODE_OUTPUT, 100, -1);
    double t;
    for (t = 0; t < 100; t += 0.37)
        ck_assert_double_eq_tol(rp_map_position(map, t), t + t * t / 200, 1e-12);
    ck_assert_double_eq_tol(rp_map_position(map, 150), 150 + 2 * 50, 1e-9);
    ck_assert_double_eq_tol(rp_map_step(map, 50), 1.5, 1e-15);
    ck_assert_double_eq_tol(rp_map_velocity(map, 50), 1.5, 1e-15);
    /* 1e6 frames on: still the closed form, no drift */
    ck_assert_double_eq_tol(rp_map_position(map, 1e6), 150 + 2 * (1e6 - 100), 1e-9);
    /* tau: where p first passes s */
    ck_assert_double_eq_tol(rp_map_tau(map, 150.0), 100.0, 1e-9);
    ck_assert_double_eq_tol(rp_map_tau(map, 12.0), -100 + sqrt(10000 + 200 * 12.0), 1e-9);
    rp_map_free(map);
}
END_TEST

START_TEST(clamped_into_the_input)
{
    rp_map *map = tu_map("0 -1\n5f -1\n5f 3\n", RP_MODE_OUTPUT, 100, 20);
    ck_assert(rp_map_position(map, 3) == 0.0);
    ck_assert(rp_map_step(map, 3) == 0.0);
    /* p = -5 at t = 5, then +3 a frame: back at 0 at t = 20/3 */
    ck_assert_double_eq_tol(rp_map_position(map, 8), -5 + 9, 1e-12);
    ck_assert(rp_map_position(map, 50) == 19.0);
    ck_assert(rp_map_step(map, 50) == 0.0);
    rp_map_free(map);
}
END_TEST

START_TEST(identity_bit_exact)
{
    long long n = 3001;
    int k;
    double *x = noise(n, 3, 7), *y = malloc((size_t)n * 3 * sizeof *y);
    for (k = RP_KERNEL_LINEAR; k <= RP_KERNEL_CUBIC; k++) {
        rp_map *map = tu_map("0 1\n1000f 1\n", RP_MODE_OUTPUT, 100, n);
        ck_assert_uint_eq(render(map, (rp_kernel)k, x, n, 3, y, (size_t)n, 0), (size_t)n);
        ck_assert(memcmp(x, y, (size_t)n * 3 * sizeof *y) == 0);
        rp_map_free(map);
    }
    free(x);
    free(y);
}
END_TEST

/* A stretch at v = 0 repeats the frame at p exactly. */
START_TEST(freeze_repeats_one_frame)
{
    long long n = 400;
    int k;
    size_t ki;
    double *x = noise(n, 2, 11), *y = malloc(1000 * 2 * sizeof *y);
    for (ki = 0; ki < rp_kernel_count(); ki++) {
        rp_map *map;
        k = tu_kernel_at(ki);
        map = tu_map("0 1\n100f 1\n100f 0\n180f 0\n180f 1\n", RP_MODE_OUTPUT, 100, n);
        size_t M = render(map, (rp_kernel)k, x, n, 2, y, 1000, 64), j;
        ck_assert_uint_eq(M, 480);
        for (j = 100; j <= 180; j++)
            ck_assert(memcmp(y + j * 2, y + 100 * 2, 2 * sizeof *y) == 0);
        if (!tu_long_kernel((rp_kernel)k)) /* at an integer p the short kernels give the frame */
            ck_assert(memcmp(y + 100 * 2, x + 100 * 2, 2 * sizeof *y) == 0);
        rp_map_free(map);
    }
    free(x);
    free(y);
}
END_TEST

/* Forward at v = 1 to frame F, then v = -1 back: the frames after the turn
 * are the frames before it in reverse order, bit for bit. */
START_TEST(reverse_mirrors_forward)
{
    long long n = 500, F = 200;
    int k;
    double *x = noise(n, 3, 13), *y = malloc(600 * 3 * sizeof *y);
    for (k = RP_KERNEL_LINEAR; k <= RP_KERNEL_CUBIC; k++) {
        rp_map *map = tu_map("0 1\n200f 1\n200f -1\n400f -1\n", RP_MODE_OUTPUT, 100, n);
        size_t M = render(map, (rp_kernel)k, x, n, 3, y, 600, 0);
        long long j;
        ck_assert_uint_eq(M, 400);
        for (j = 1; j < F; j++) {
            ck_assert(memcmp(y + (F + j) * 3, y + (F - j) * 3, 3 * sizeof *y) == 0);
            ck_assert(memcmp(y + (F + j) * 3, x + (F - j) * 3, 3 * sizeof *y) == 0);
        }
        rp_map_free(map);
    }
    free(x);
    free(y);
}
END_TEST

/* The renderer gives the stream's bytes for a map both take, whatever
 * blocks it is asked in: the same canonical sums. Includes compression
 * past the gathered width (taps added a window at a time). */
START_TEST(render_equals_stream)
{
    static const char *vels[] = { "0 1\n20% 0.3\n50% 2.5\n70% 0.8\n100% 1.2\n",
                                  "0 40\n50% 40\n60% 0.5\n", "0 0.25" };
    long long n = tu_light() ? 3000 : 9000;
    int k, v, ch = 3;
    size_t ki;
    double *x = noise(n, ch, 5);
    for (v = 0; v < 3; v++)
        for (ki = 0; ki < rp_kernel_count() && (k = tu_kernel_at(ki), 1); ki++) {
            rp_map *map = tu_map(vels[v], RP_MODE_SOURCE, 100, n);
            size_t M = (size_t)rp_map_output_length(map, n), made;
            double *a = malloc(M * (size_t)ch * sizeof *a), *b = malloc(M * (size_t)ch * sizeof *b);
            ck_assert_int_eq(rp_retime_double(map, ch, (rp_kernel)k, x, (size_t)n, a, M, &made),
                             RP_OK);
            ck_assert_uint_eq(render(map, (rp_kernel)k, x, n, ch, b, M, 0), M);
            ck_assert_msg(memcmp(a, b, M * (size_t)ch * sizeof *a) == 0, "%s %s", vels[v],
                          rp_kernel_name((rp_kernel)k));
            ck_assert_uint_eq(render(map, (rp_kernel)k, x, n, ch, b, M, 1000), M);
            ck_assert(memcmp(a, b, M * (size_t)ch * sizeof *a) == 0);
            free(a);
            free(b);
            rp_map_free(map);
        }
    free(x);
    /* a jump to v = 30000 half a frame in: outputs far wider than the
     * input, whose taps before frame 0 and past the last are held runs of
     * 10^4 to 10^7 taps (stream_sum.c: weighed in one step), added by the
     * stream as frames come and by the renderer in its own pieces */
    n = 100000;
    x = noise(n, ch, 6);
    for (ki = 0; ki < rp_kernel_count() && (k = tu_kernel_at(ki), 1); ki++) {
        rp_map *map = tu_map("0 1\n0.5f 1\n0.5f 30000\n", RP_MODE_SOURCE, 100, n);
        size_t M = (size_t)rp_map_output_length(map, n), made;
        double a[8 * 3], b[8 * 3];
        ck_assert_uint_le(M, 8);
        ck_assert_int_eq(rp_retime_double(map, ch, (rp_kernel)k, x, (size_t)n, a, M, &made),
                         RP_OK);
        ck_assert_uint_eq(render(map, (rp_kernel)k, x, n, ch, b, M, 0), M);
        ck_assert_msg(memcmp(a, b, M * (size_t)ch * sizeof *a) == 0, "steep: %s",
                      rp_kernel_name((rp_kernel)k));
        rp_map_free(map);
    }
    free(x);
}
END_TEST

/* The renderer runs the sinc kernels' fast loop wherever its window holds
 * an output's taps (render.c): the generic path's bytes on every copy of
 * the loop, on output-mode curves that stop like tape, hold, play
 * backwards and run at a constant speed above 1 long enough for the phase
 * table, for one, two, three and eleven channels (the one-pass loop, the
 * general sums, the batches of 8 channels). */
START_TEST(render_fast_equals_generic)
{
    static const char *vels[] = {
        "0 1.5\n3000f 1.5\n4500f 0\n5500f 0\n5500f -1.3\n7000f -1.3\n8500f 0.6\n10000f 1\n",
        "0 1.0594630943592953\n",
    };
    const int chans[] = { 1, 2, 3, 11 };
    size_t vi, ci;
    int k, level;
    for (vi = 0; vi < 2; vi++)
        for (ci = 0; ci < sizeof chans / sizeof chans[0]; ci++)
            for (k = RP_KERNEL_SINC; k <= RP_KERNEL_SINC_BEST; k++) {
                /* the constant row needs 32768 outputs for its table */
                long long n = vi == 1 ? 36000 : (tu_light() ? 4000 : 12000);
                int ch = chans[ci];
                rp_map *map;
                size_t M;
                double *x, *a, *b;
                if (tu_light() && (k == RP_KERNEL_SINC_BEST || ch == 3 || (vi == 1 && ch != 2)))
                    continue; /* valgrind: each loop once */
                map = tu_map(vels[vi], RP_MODE_OUTPUT, 48000, n);
                M = (size_t)rp_map_output_length(map, n);
                x = noise(n, ch, 31 + vi);
                a = malloc(M * (size_t)ch * sizeof *a);
                b = malloc(M * (size_t)ch * sizeof *b);
                ck_assert_uint_eq(render_by(map, (rp_kernel)k, x, n, ch, a, M, 0, GENERIC), M);
                for (level = RPI_SIMD_NONE; level <= RPI_SIMD_AVX512; level++) {
                    ck_assert_uint_eq(render_by(map, (rp_kernel)k, x, n, ch, b, M,
                                                level == RPI_SIMD_AVX2 ? 4096 : 0, level), M);
                    ck_assert_msg(memcmp(a, b, M * (size_t)ch * sizeof *a) == 0,
                                  "curve %zu, %d channels, %s: copy %d differs", vi, ch,
                                  rp_kernel_name((rp_kernel)k), level);
                }
                free(x);
                free(a);
                free(b);
                rp_map_free(map);
            }
}
END_TEST

/* Any range of the output renders on its own (rp_render_seek) with the
 * single run's bytes: ranges that start inside a hold, a reverse and a
 * tape stop, at the first and the last frame, for every kernel, in a
 * source-mode ramp, an output-mode curve and a constant speed with its
 * phase table; and seeking past the end is refused. */
START_TEST(render_ranges_join)
{
    static const struct {
        const char *vel;
        rp_mode mode;
        long long n;
    } cases[] = {
        { "0 1.5\n3000f 1.5\n4500f 0\n5500f 0\n5500f -1.3\n7000f -1.3\n8500f 0.6\n10000f 1\n",
          RP_MODE_OUTPUT, 12000 },
        { "0 1\n20% 0.3\n50% 2.5\n70% 0.8\n100% 1.2\n", RP_MODE_SOURCE, 9000 },
        { "0 1.0594630943592953\n", RP_MODE_SOURCE, 36000 },
        /* a reverse back to near the start, then forward: the two stages'
         * first block, its frames before 0 held, read again by a range
         * that starts in the reverse (a window that had moved past frame 1) */
        { "0 1\n0.05 1\n0.08 0\n0.1 0\n0.1 -1\n0.15 -1\n0.2 1\n", RP_MODE_OUTPUT, 14400 },
    };
    const int ch = 2;
    size_t ci, ki;
    int k;
    for (ci = 0; ci < sizeof cases / sizeof cases[0]; ci++)
        for (ki = 0; ki < rp_kernel_count() && (k = tu_kernel_at(ki), 1); ki++) {
            rp_map *map = tu_map(cases[ci].vel, cases[ci].mode, 48000, cases[ci].n);
            long long n = cases[ci].n;
            size_t M = (size_t)rp_map_output_length(map, n), cut[6], c;
            double *x = noise(n, ch, 41 + ci), *whole = malloc(M * ch * sizeof *whole),
                   *part = malloc(M * ch * sizeof *part);
            if (tu_light() && (ci == 2 || tu_long_kernel((rp_kernel)k)) && k != RP_KERNEL_SINC)
                goto next; /* valgrind: sinc on each curve */
            ck_assert_uint_eq(render(map, (rp_kernel)k, x, n, ch, whole, M, 4096), M);
            /* the first frame, inside the hold (output 5000) and the
             * reverse (6000), the middle, the last */
            cut[0] = 0;
            cut[1] = 1;
            cut[2] = 5000;
            cut[3] = 6000;
            cut[4] = M / 2 > 6000 ? M / 2 : 6001;
            cut[5] = M - 1;
            for (c = 0; c < 6; c++) {
                size_t k0 = cut[c], k1 = c + 1 < 6 ? cut[c + 1] : M, got = 0;
                src s = { x, NULL, ch, n, 0, 0, -1 };
                int err, rc = RP_OK;
                rp_render *r = rp_render_new(map, n, ch, (rp_kernel)k, RP_SAMPLE_DOUBLE, read_src,
                                             &s, &err);
                ck_assert_ptr_nonnull(r);
                ck_assert_int_eq(rp_render_seek(r, (long long)k0), RP_OK);
                ck_assert_int_eq(rp_render_frames_out(r), (long long)k0);
                while (rc == RP_OK && got < k1 - k0) {
                    size_t m = 0, want = k1 - k0 - got < 777 ? k1 - k0 - got : 777;
                    rc = rp_render_process(r, part + (k0 + got) * ch, want, &m);
                    ck_assert_int_ge(rc, 0);
                    got += m;
                }
                ck_assert_uint_eq(got, k1 - k0);
                rp_render_free(r);
            }
            ck_assert_msg(memcmp(whole, part, M * ch * sizeof *whole) == 0,
                          "case %zu, %s: the ranges joined differ from the whole",
                          ci, rp_kernel_name((rp_kernel)k));
            {
                src s = { x, NULL, ch, n, 0, 0, -1 };
                int err;
                size_t m = 7;
                rp_render *r = rp_render_new(map, n, ch, (rp_kernel)k, RP_SAMPLE_DOUBLE, read_src,
                                             &s, &err);
                ck_assert_int_eq(rp_render_seek(r, -1), RP_ERR_ARG);
                ck_assert_int_eq(rp_render_seek(r, (long long)M + 1), RP_ERR_ARG);
                ck_assert_int_eq(rp_render_seek(r, (long long)M), RP_OK);
                ck_assert_int_eq(rp_render_process(r, part, 4, &m), RP_END);
                ck_assert_uint_eq(m, 0);
                ck_assert_int_eq(rp_render_seek(NULL, 0), RP_ERR_ARG);
                rp_render_free(r);
            }
        next:
            free(x);
            free(whole);
            free(part);
            rp_map_free(map);
        }
}
END_TEST

START_TEST(float_and_batch_agree)
{
    long long n = 2000, i;
    rp_map *map = tu_map("0 1\n500f 1\n700f -0.7\n900f 1.3\n", RP_MODE_OUTPUT, 100, n);
    size_t M = (size_t)rp_map_output_length(map, n), made, got = 0;
    float *x = malloc((size_t)n * 2 * sizeof *x), *a = malloc(M * 2 * sizeof *a),
          *b = malloc(M * 2 * sizeof *b);
    uint64_t seed = 3;
    src s = { NULL, NULL, 2, n, 0, 0, -1 };
    rp_render *r;
    int err;
    for (i = 0; i < n * 2; i++)
        x[i] = (float)(tu_uniform(&seed) - 0.5);
    s.xf = x;
    ck_assert_int_eq(rp_retime(map, 2, RP_KERNEL_CUBIC, x, (size_t)n, a, M, &made), RP_OK);
    ck_assert_uint_eq(made, M);
    r = rp_render_new(map, n, 2, RP_KERNEL_CUBIC, RP_SAMPLE_FLOAT, read_src, &s, &err);
    ck_assert(r != NULL);
    while (got < M) {
        size_t m;
        int rc = rp_render_process(r, b + got * 2, 7, &m);
        ck_assert_int_ge(rc, 0);
        got += m;
    }
    ck_assert(memcmp(a, b, M * 2 * sizeof *a) == 0);
    /* memory is the kernel's, not the clip's: it reads windows */
    ck_assert_uint_lt(rp_render_memory(r), 1u << 20);
    rp_render_free(r);
    free(x);
    free(a);
    free(b);
    rp_map_free(map);
}
END_TEST

/* Reverse at v = -2 on a tone above the output's Nyquist: stopped as well
 * as forward at v = 2 (the kernel follows |h|). */
START_TEST(reverse_is_anti_aliased)
{
    static const struct {
        rp_kernel k;
        double limit;
    } cases[] = { { RP_KERNEL_SINC_BEST, -140 }, { RP_KERNEL_SINC, -120 } };
    long long n = (long long)(tu_light() ? 1.5 * RATE : 3 * RATE), i;
    size_t c;
    double *x = malloc((size_t)n * sizeof *x), f = 0.7 * 0.5; /* cycles per frame */
    for (i = 0; i < n; i++)
        x[i] = sin(2 * PI * f * (double)i);
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        char vel[128];
        rp_map *map;
        double *y, level[2];
        size_t M, half, j, trim = 2000;
        snprintf(vel, sizeof vel, "0 2\n%lldf 2\n%lldf -2\n%lldf -2\n", n / 4, n / 4, n / 2);
        map = tu_map(vel, RP_MODE_OUTPUT, RATE, n);
        M = (size_t)rp_map_output_length(map, n);
        half = (size_t)(n / 4);
        ck_assert_uint_eq(M, (size_t)(n / 2));
        y = malloc(M * sizeof *y);
        ck_assert_uint_eq(render(map, cases[c].k, x, n, 1, y, M, 4096), M);
        for (j = 0; j < 2; j++) {
            long double pw = 0;
            size_t a = j ? half + trim : trim, b = j ? M - trim : half - trim, q;
            for (q = a; q < b; q++)
                pw += (long double)y[q] * y[q];
            level[j] = 10 * log10((double)(pw / (b - a)) / 0.5 + 1e-300);
        }
        printf("output: %-9s v = 2 then -2, tone at 0.7 Nyquist: %.1f / %.1f dBFS (<= %.0f)\n",
               rp_kernel_name(cases[c].k), level[0], level[1], cases[c].limit);
        ck_assert(level[0] <= cases[c].limit);
        ck_assert(level[1] <= cases[c].limit);
        free(y);
        rp_map_free(map);
    }
    free(x);
}
END_TEST

START_TEST(output_times_of_a_reversal)
{
    rp_map *map = tu_map("0 1\n100f 1\n100f -1\n150f -1\n150f 1\n", RP_MODE_OUTPUT, 100, 1000);
    double t[4];
    /* 80 is passed going forward at 80, back at 120, forward again at 180 */
    ck_assert_uint_eq(rp_map_output_times(map, 80.0, t, 4), 3);
    ck_assert_double_eq_tol(t[0], 80.0, 1e-9);
    ck_assert_double_eq_tol(t[1], 120.0, 1e-9);
    ck_assert_double_eq_tol(t[2], 180.0, 1e-9);
    /* 40 never comes back: the reversal turns at 50 */
    ck_assert_uint_eq(rp_map_output_times(map, 40.0, t, 4), 1);
    /* the count without storage */
    ck_assert_uint_eq(rp_map_output_times(map, 80.0, NULL, 0), 3);
    rp_map_free(map);
    /* source mode: tau alone */
    map = tu_map("0 2", RP_MODE_SOURCE, 100, 1000);
    ck_assert_uint_eq(rp_map_output_times(map, 80.0, t, 4), 1);
    ck_assert_double_eq_tol(t[0], 40.0, 1e-12);
    rp_map_free(map);
}
END_TEST

START_TEST(errors)
{
    rp_map_config cfg;
    rp_map *map;
    int err;
    src s = { NULL, NULL, 1, 10, 0, 0, -1 };
    double x[10] = { 0 }, y[64];
    rp_render *r;
    size_t m;
    rp_map_config_init(&cfg);
    cfg.mode = RP_MODE_OUTPUT;
    cfg.rate = 100;
    cfg.frames = 10;
    map = rp_map_new(&cfg, &err);
    ck_assert(map != NULL);
    /* output time has no known length: no % */
    ck_assert_int_eq(rp_map_load_string(map, "0 1\n50% 2\n", "o.vel"), RP_ERR_VALUE);
    ck_assert(strstr(rp_map_error(map), "o.vel:2:") != NULL);
    ck_assert_int_eq(rp_map_load_string(map, "0 1e7\n", "o.vel"), RP_ERR_VALUE);
    ck_assert_int_eq(rp_map_load_string(map, "0 -3\n1 0\n", "o.vel"), RP_OK);
    /* the forward stream does not take it */
    ck_assert(rp_stream_new(map, 1, RP_KERNEL_CUBIC, RP_SAMPLE_FLOAT, &err) == NULL);
    ck_assert_int_eq(err, RP_ERR_UNSUPPORTED);
    /* a renderer for another N, and a reader that fails */
    ck_assert(rp_render_new(map, 11, 1, RP_KERNEL_CUBIC, RP_SAMPLE_DOUBLE, read_src, &s,
                            &err) == NULL);
    ck_assert_int_eq(err, RP_ERR_LENGTH);
    rp_map_free(map);
    map = tu_map("0 1", RP_MODE_OUTPUT, 100, 10);
    s.x = x;
    s.fail_after = 0;
    r = rp_render_new(map, 10, 1, RP_KERNEL_CUBIC, RP_SAMPLE_DOUBLE, read_src, &s, &err);
    ck_assert(r != NULL);
    ck_assert_int_eq(rp_render_process(r, y, 64, &m), RP_ERR_IO);
    ck_assert_int_eq(rp_render_process(r, y, 64, &m), RP_ERR_IO); /* it stays */
    rp_render_free(r);
    rp_map_free(map);
    /* source mode keeps its range; keep-ends has no meaning in output time */
    map = tu_map(NULL, RP_MODE_SOURCE, 100, 10);
    ck_assert_int_eq(rp_map_load_string(map, "0 -1\n", "s.vel"), RP_ERR_VALUE);
    rp_map_free(map);
    cfg.rescale = RP_RESCALE_KEEP_ENDS;
    ck_assert(rp_map_new(&cfg, &err) == NULL);
    ck_assert_int_eq(err, RP_ERR_ARG);
    /* --length cuts or extends; the curve is not rescaled */
    cfg.rescale = RP_RESCALE_LENGTH;
    cfg.length = 25;
    map = rp_map_new(&cfg, &err);
    ck_assert(map != NULL);
    ck_assert_int_eq(rp_map_load_string(map, "0 0.5\n", "o.vel"), RP_OK);
    ck_assert_int_eq(rp_map_output_length(map, 10), 25);
    ck_assert(rp_map_position(map, 24) == 9.0);
    ck_assert(rp_map_position(map, 6) == 3.0);
    rp_map_free(map);
}
END_TEST

int main(void)
{
    const tu_test tests[] = {
        { length_rule, 0 },
        { positions_are_the_integral, 0 },
        { clamped_into_the_input, 0 },
        { identity_bit_exact, 0 },
        { freeze_repeats_one_frame, 0 },
        { reverse_mirrors_forward, 0 },
        { render_equals_stream, 0 },
        { render_fast_equals_generic, 0 },
        { render_ranges_join, 0 },
        { float_and_batch_agree, 0 },
        { reverse_is_anti_aliased, 0 },
        { output_times_of_a_reversal, 0 },
        { errors, 0 }
    };
    return tu_main("output", 120, TU_TESTS(tests));
}
