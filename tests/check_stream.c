/*
 * check_stream.c - the streaming resampler (doc/DESIGN.md): identity, block
 * invariance, the formula against a naive evaluation, ramps and constants,
 * lengths, memory, and misuse.
 */
#include <float.h>
#include <limits.h>

#include "time_map.h"
#include "kernel.h"
#include "stream_impl.h"
#include "testutil.h"

/* a map shaped like the paper's Figure 3, over 3000 frames */
static const char *RAMPED = "0f 1\n400f 1\n800f 2\n1200f 2\n1600f 0.5\n2000f 0.5\n2400f 1\n";
/* steps and speeds wide enough for the scatter path (w > 16), a drop from
 * 40 to 0.3 and a rise from 0.05 to 25 */
static const char *WILD = "0f 1\n300f 1\n300f 40\n900f 40\n1000f 0.3\n1300f 0.3\n1300f 25\n"
                          "2000f 25\n2000f 0.05\n2040f 0.05\n2100f 3\n";

/* K(x) of a kernel, for the tests' own sums: an instance built per call
 * site (the sinc kernels build tables). */
static double kern_w(const kernel *kn, double x)
{
    return kernel_weight(kn, x);
}

static kernel kern_make(rp_kernel id)
{
    kernel kn;
    ck_assert_int_eq(rpi_kernel_init(&kn, rpi_kernel_find(id)), RP_OK);
    return kn;
}

static float *noise_f(size_t n, int ch, uint64_t seed)
{
    float *x = malloc(n * (size_t)ch * sizeof *x);
    size_t i;
    for (i = 0; i < n * (size_t)ch; i++)
        x[i] = (float)(2 * tu_uniform(&seed) - 1);
    return x;
}

static double *smooth_d(size_t n, int ch)
{
    double *x = malloc(n * (size_t)ch * sizeof *x);
    size_t i;
    int c;
    for (i = 0; i < n; i++)
        for (c = 0; c < ch; c++)
            x[i * (size_t)ch + (size_t)c] = sin(0.01 * (double)i * (c + 1)) + 0.1 * c;
    return x;
}

START_TEST(identity_bit_exact)
{
    const int chans[] = { 1, 2, 3, 8, 64 };
    const tu_blocks blocks[] = { { 1u << 20, 1u << 20, 0, 0 }, { 1, 1, 0, 0 }, { 7, 3, 0, 0 },
                                 { 0, 0, 100, 9 } };
    const char *ones[] = { NULL, "0 1\n33f 1\n50% 1\n50% 1\n" };
    const size_t n = 1001;
    size_t ci, bi, oi;
    for (oi = 0; oi < 2; oi++)
        for (ci = 0; ci < sizeof chans / sizeof chans[0]; ci++) {
            int ch = chans[ci];
            rp_map *map = tu_map(ones[oi], RP_MODE_SOURCE, 100, (long long)n);
            float *xf = noise_f(n, ch, 7 + (uint64_t)ch), *yf = malloc((n + 1) * (size_t)ch * sizeof *yf);
            double *xd = malloc(n * (size_t)ch * sizeof *xd), *yd = malloc((n + 1) * (size_t)ch * sizeof *yd);
            size_t i;
            xf[0] = -0.0f;               /* signs of zero survive */
            xf[1] = 1e-42f;              /* and subnormals */
            for (i = 0; i < n * (size_t)ch; i++)
                xd[i] = (double)xf[i] * 1.0000001 + 1e-300;
            xd[0] = -0.0;
            for (bi = 0; bi < sizeof blocks / sizeof blocks[0]; bi++) {
                int k;
                for (k = 0; k < 2; k++) {
                    rp_kernel kern = k ? RP_KERNEL_CUBIC : RP_KERNEL_LINEAR;
                    ck_assert_uint_eq(tu_run(map, ch, kern, RP_SAMPLE_FLOAT, xf, n, yf, n + 1,
                                             blocks[bi]), n);
                    ck_assert_msg(memcmp(xf, yf, n * (size_t)ch * sizeof *xf) == 0,
                                  "float, %d channels, kernel %d", ch, k);
                    ck_assert_uint_eq(tu_run(map, ch, kern, RP_SAMPLE_DOUBLE, xd, n, yd, n + 1,
                                             blocks[bi]), n);
                    ck_assert_msg(memcmp(xd, yd, n * (size_t)ch * sizeof *xd) == 0,
                                  "double, %d channels, kernel %d", ch, k);
                }
            }
            free(xf);
            free(yf);
            free(xd);
            free(yd);
            rp_map_free(map);
        }
}
END_TEST

/* Every way of cutting input and output gives the bytes of one call. */
static void check_blocks_ch(const char *text, long long frames_known, rp_kernel kern, int ch)
{
    const size_t n = 3000;
    const size_t sizes[] = { 1, 2, 7, 64, 4096, 0, 1u << 20 };
    const size_t ns = sizeof sizes / sizeof sizes[0];
    rp_map *map = tu_map(text, RP_MODE_SOURCE, 100, frames_known);
    long long M = rp_map_output_length(map, (long long)n);
    size_t cap = (size_t)M + 16, i, j;
    float *x = noise_f(n, ch, 99), *ref = malloc(cap * ch * sizeof *ref),
          *y = malloc(cap * ch * sizeof *y);
    tu_blocks whole = { 1u << 20, 1u << 20, 0, 0 };
    ck_assert_uint_eq(tu_run(map, ch, kern, RP_SAMPLE_FLOAT, x, n, ref, cap, whole), (size_t)M);
    for (i = 0; i < ns; i++)
        for (j = 0; j < ns; j++) {
            tu_blocks b = { sizes[i], sizes[(j + i) % ns], 97, 1000 + i * 10 + j };
            ck_assert_uint_eq(tu_run(map, ch, kern, RP_SAMPLE_FLOAT, x, n, y, cap, b), (size_t)M);
            ck_assert_msg(memcmp(ref, y, (size_t)M * ch * sizeof *y) == 0,
                          "blocks in %zu out %zu differ (map %.20s, kernel %d)", b.in, b.out,
                          text, (int)kern);
        }
    free(x);
    free(ref);
    free(y);
    rp_map_free(map);
}

/* 5 channels take the general paths; 1 and 2 have loops of their own */
static void check_blocks(const char *text, long long frames_known, rp_kernel kern)
{
    check_blocks_ch(text, frames_known, kern, 5);
    check_blocks_ch(text, frames_known, kern, 2);
    check_blocks_ch(text, frames_known, kern, 1);
}

/* A channel's output does not depend on how many channels travel with it:
 * the 1- and 2-channel loops, the general one and the slow paths give the
 * same bytes for the same column. */
static void check_columns(const char *text, rp_kernel kern, rp_sample type, int ch)
{
    const size_t n = 2500, sz = type == RP_SAMPLE_FLOAT ? sizeof(float) : sizeof(double);
    rp_map *map = tu_map(text, RP_MODE_SOURCE, 100, (long long)n);
    size_t M = (size_t)rp_map_output_length(map, (long long)n), i, k;
    float *xf = noise_f(n, ch, 7);
    char *x = malloc(n * ch * sz), *y = malloc((M + 1) * ch * sz);
    char *x1 = malloc(n * 2 * sz), *y1 = malloc((M + 1) * 2 * sz);
    tu_blocks b = { 300, 41, 0, 0 };
    int c, sub;
    for (i = 0; i < n * ch; i++) {
        if (type == RP_SAMPLE_FLOAT)
            ((float *)x)[i] = xf[i];
        else
            ((double *)x)[i] = (double)xf[i] * 1.000000001;
    }
    ck_assert_uint_eq(tu_run(map, ch, kern, type, x, n, y, M + 1, b), M);
    for (sub = 1; sub <= 2; sub++)
        for (c = 0; c + sub <= ch; c += sub) {
            for (i = 0; i < n; i++)
                memcpy(x1 + (i * (size_t)sub) * sz, x + (i * ch + (size_t)c) * sz, sub * sz);
            ck_assert_uint_eq(tu_run(map, sub, kern, type, x1, n, y1, M + 1, b), M);
            for (k = 0; k < M; k++)
                ck_assert_msg(memcmp(y1 + k * (size_t)sub * sz, y + (k * ch + (size_t)c) * sz,
                                     (size_t)sub * sz) == 0,
                              "frame %zu, channels %d..%d alone differ (kernel %d, type %d)",
                              k, c, c + sub - 1, (int)kern, (int)type);
        }
    free(xf);
    free(x);
    free(y);
    free(x1);
    free(y1);
    rp_map_free(map);
}

START_TEST(channel_counts_agree)
{
    int k, t;
    size_t ki;
    for (ki = 0; ki < rp_kernel_count(); ki++)
        for (k = tu_kernel_at(ki), t = 0; t < 2; t++) {
            /* 5: the general loop's tail only; 13: its blocks of 8 and a tail */
            check_columns(RAMPED, (rp_kernel)k, (rp_sample)t, 5);
            if (tu_light() && tu_long_kernel((rp_kernel)k))
                continue; /* valgrind: the sinc kernels' loops once */
            check_columns(WILD, (rp_kernel)k, (rp_sample)t, 5);
            check_columns(RAMPED, (rp_kernel)k, (rp_sample)t, 13);
        }
}
END_TEST

/* A whole signal through one stream, its fast loops' copy chosen by
 * `simd` (an RPI_SIMD_* level), in uneven blocks; long ones, so that
 * float streams with many channels also read them in place. Returns the
 * frames made. */
static size_t run_copy(const rp_map *map, int ch, rp_kernel kern, rp_sample type,
                       const void *x, size_t n, void *y, size_t cap, int simd)
{
    const size_t sz = type == RP_SAMPLE_FLOAT ? sizeof(float) : sizeof(double);
    int err, rc = RP_OK;
    rp_stream *st = rp_stream_new(map, ch, kern, type, &err);
    size_t pos = 0, made_total = 0;
    ck_assert_ptr_nonnull(st);
    if (simd < 0)
        rpi_stream_generic_only(st, 1);
    else
        rpi_stream_use_simd(st, simd);
    while (rc != RP_END) {
        size_t nin = n - pos < 1300 ? n - pos : 1300, used = 0, made = 0;
        size_t nout = cap - made_total < 997 ? cap - made_total : 997;
        const char *in = (const char *)x + pos * (size_t)ch * sz;
        char *out = (char *)y + made_total * (size_t)ch * sz;
        rc = type == RP_SAMPLE_FLOAT
                 ? rp_stream_process(st, (const float *)in, nin, &used, (float *)out, nout,
                                     &made, pos + nin == n)
                 : rp_stream_process_double(st, (const double *)in, nin, &used,
                                            (double *)out, nout, &made, pos + nin == n);
        ck_assert_int_ge(rc, 0);
        pos += used;
        made_total += made;
    }
    rp_stream_free(st);
    return made_total;
}

/* The plain, AVX2 and AVX-512 copies of the fast loops (where the CPU has
 * them) give the bytes of the generic path, the reference (doc/DESIGN.md):
 * constant speeds on and between frames, both batch classes (w = 1 and
 * 1 < w <= 2), wider kernels and steps, with signed zeros, an infinity and
 * subnormals in the signal; every kernel. The sinc loop keeps a few sets
 * of weights for reuse: v = 0.25 fills all of them (four fractions) and
 * comes back to each, v = 2.5 is wider than they take. With 8 channels
 * and more the AVX2 copy sums batches of outputs: 11 channels (a block of
 * 8 and 3 past it) on the ramps, on jumps of the width within a batch
 * (1 -> 2 -> 0.5), and where wider outputs (2.5, and WILD's 40 and 25) cut
 * a batch short. */
#define GENERIC (-1)
START_TEST(simd_copy_agrees)
{
    const char *maps[] = { RAMPED, WILD, "0 2\n", "0 0.5\n", "0 1.7\n", "0 0.37\n",
                           "0 1\n1000f 2\n2000f 0.5\n", "0 0.25\n", "0 2.5\n",
                           "0f 1\n1000f 1\n1000f 2\n1500f 2\n1500f 0.5\n" };
    const int chans[] = { 1, 2, 3, 8, 11 };
    const size_t n = 2600;
    size_t mi, ci, i, ki;
    int k, t, level;
    for (mi = 0; mi < sizeof maps / sizeof maps[0]; mi++)
        for (ci = 0; ci < sizeof chans / sizeof chans[0]; ci++)
            for (ki = 0; ki < rp_kernel_count(); ki++)
                for (k = tu_kernel_at(ki), t = 0; t < 2; t++) {
                    int ch = chans[ci];
                    rp_sample type = (rp_sample)t;
                    size_t sz = type == RP_SAMPLE_FLOAT ? sizeof(float) : sizeof(double);
                    rp_kernel kern = (rp_kernel)k;
                    /* the sinc kernels' loop has three sums (one, two, more
                     * channels) and two weight paths (w = 1, wider): fewer
                     * maps cover them, and keep valgrind's run short */
                    /* 11 channels: the sinc loop's blocks of 8 and the
                     * channels past them */
                    if (ch == 11 && (!tu_long_kernel(kern) ||
                                     (mi != 0 && mi != 1 && mi != 3 && mi != 8 && mi != 9)))
                        continue;
                    if (tu_long_kernel(kern) && (ch == 8 || mi == 4 || mi == 6 ||
                                                (k == RP_KERNEL_SINC_BEST && mi > 2) ||
                                                (tu_light() && (mi == 1 || mi > 3))))
                        continue;
                    rp_map *map = tu_map(maps[mi], RP_MODE_SOURCE, 100, (long long)n);
                    size_t M = (size_t)rp_map_output_length(map, (long long)n);
                    float *xf = noise_f(n, ch, 5 + mi);
                    char *x = malloc(n * ch * sz), *y0 = malloc((M + 1) * ch * sz),
                         *y1 = malloc((M + 1) * ch * sz);
                    for (i = 0; i < 40 * (size_t)ch; i++)
                        xf[500 * ch + i] = (i % 3) ? -0.0f : 0.0f;
                    xf[1200 * ch] = INFINITY;
                    xf[1700 * ch + ch - 1] = 1e-40f;
                    for (i = 0; i < n * ch; i++) {
                        if (type == RP_SAMPLE_FLOAT)
                            ((float *)x)[i] = xf[i];
                        else
                            ((double *)x)[i] = (double)xf[i];
                    }
                    ck_assert_uint_eq(run_copy(map, ch, kern, type, x, n, y0, M + 1,
                                               GENERIC), M);
                    for (level = RPI_SIMD_NONE; level <= RPI_SIMD_AVX512; level++) {
                        ck_assert_uint_eq(run_copy(map, ch, kern, type, x, n, y1, M + 1,
                                                   level), M);
                        ck_assert_msg(memcmp(y0, y1, M * ch * sz) == 0,
                                      "map %zu, %d channels, kernel %d, type %d: copy %d "
                                      "differs", mi, ch, k, t, level);
                    }
                    free(xf);
                    free(x);
                    free(y0);
                    free(y1);
                    rp_map_free(map);
                }
}
END_TEST

/* The two stages (two_stage.c) give the same bytes on every copy of the
 * loops (the FFT's), for any blocks, with the generic path, for one, two
 * and three channels (a pair through one transform, and a lone channel),
 * at constant speeds below and above 2 (the oversampled grid and the
 * decimated one), where a ramp runs into a constant piece (the blend of
 * the grid's filters meets that piece's own) and where steep ramps hand
 * outputs to the sum over K and back. */
START_TEST(two_stages_agree)
{
    /* the last: ramps steep enough for the sum over K (two_stage.c's
     * STEEP_OUTPUTS), and a slow one for the two stages, in turn */
    const char *maps[] = { "0 1.0594630943592953\n", "0 2.3\n",
                           "0 0.7\n2000f 1.35\n",
                           "0 0.7\n3000f 2.6\n3100f 0.8\n9000f 1.5\n12000f 1.5\n12300f 3\n" };
    const size_t lengths[] = { 36000, 78000, 47000, 20000 };
    const int chans[] = { 1, 2, 3 };
    size_t mi, ci;
    int t, level, k;
    for (mi = 0; mi < sizeof maps / sizeof maps[0]; mi++)
        for (ci = 0; ci < sizeof chans / sizeof chans[0]; ci++)
            for (k = RP_KERNEL_SINC; k <= RP_KERNEL_SINC_BEST; k++)
                for (t = 0; t < 2; t++) {
                    int ch = chans[ci], err;
                    const size_t n = lengths[mi];
                    rp_sample type = (rp_sample)t;
                    rp_kernel kern = (rp_kernel)k;
                    size_t sz = type == RP_SAMPLE_FLOAT ? sizeof(float) : sizeof(double), i, M;
                    rp_map *map;
                    rp_stream *st;
                    float *xf;
                    char *x, *y0, *y1;
                    tu_blocks b = { 0, 0, 3000, 17 + mi };
                    if (tu_light() && (k == RP_KERNEL_SINC_BEST || ch != 2 || t == 1 || mi == 1))
                        continue; /* valgrind: the one-pass loop, twice */
                    map = tu_map(maps[mi], RP_MODE_SOURCE, 48000, (long long)n);
                    M = (size_t)rp_map_output_length(map, (long long)n);
                    st = rp_stream_new(map, ch, kern, type, &err);
                    ck_assert_ptr_nonnull(st);
                    ck_assert_msg(st->two != NULL, "map %zu: no two stages", mi);
                    rp_stream_free(st);
                    xf = noise_f(n, ch, 23 + mi);
                    x = malloc(n * ch * sz);
                    y0 = malloc((M + 1) * ch * sz);
                    y1 = malloc((M + 1) * ch * sz);
                    for (i = 0; i < n * ch; i++) {
                        if (type == RP_SAMPLE_FLOAT)
                            ((float *)x)[i] = xf[i];
                        else
                            ((double *)x)[i] = (double)xf[i];
                    }
                    ck_assert_uint_eq(run_copy(map, ch, kern, type, x, n, y0, M + 1, GENERIC), M);
                    for (level = RPI_SIMD_NONE; level <= RPI_SIMD_AVX512; level++) {
                        ck_assert_uint_eq(run_copy(map, ch, kern, type, x, n, y1, M + 1, level),
                                          M);
                        ck_assert_msg(memcmp(y0, y1, M * ch * sz) == 0,
                                      "map %zu, %d channels, kernel %d, type %d: copy %d differs",
                                      mi, ch, k, t, level);
                    }
                    ck_assert_uint_eq(tu_run(map, ch, kern, type, x, n, y1, M + 1, b), M);
                    ck_assert_msg(memcmp(y0, y1, M * ch * sz) == 0,
                                  "map %zu, %d channels, kernel %d, type %d: random blocks differ",
                                  mi, ch, k, t);
                    free(xf);
                    free(x);
                    free(y0);
                    free(y1);
                    rp_map_free(map);
                }
}
END_TEST

/* An infinity reaches only the outputs whose kernel weighs its frame: a
 * zero weight leaves the tap out, it does not multiply it (0 * Inf would be
 * NaN). Checked against the weights worked out here for every output; for
 * the two stages, no output whose blocks do not hold the frame. */
START_TEST(infinity_stays_in_its_taps)
{
    const char *maps[] = { "0 0.5\n", "0 2\n", "0 1.5\n", RAMPED };
    const size_t n = 2600, bad = 1201;
    size_t mi, ki;
    int k, ch;
    for (mi = 0; mi < sizeof maps / sizeof maps[0]; mi++)
        for (ki = 0; ki < rp_kernel_count(); ki++)
            for (k = tu_kernel_at(ki), ch = 1; ch <= 3; ch++) {
                rp_kernel kern = (rp_kernel)k;
                kernel kn = kern_make(kern);
                double S = kn.d->support;
                rp_map *map = tu_map(maps[mi], RP_MODE_SOURCE, 100, (long long)n);
                size_t M = (size_t)rp_map_output_length(map, (long long)n), q, touched = 0;
                float *x = noise_f(n, ch, 3), *y = malloc((M + 1) * ch * sizeof *y);
                int c;
                for (c = 0; c < ch; c++)
                    x[bad * ch + c] = INFINITY;
                ck_assert_uint_eq(run_copy(map, ch, kern, RP_SAMPLE_FLOAT, x, n, y, M + 1,
                                           RPI_SIMD_AVX512), M);
                {
                    int err;
                    rp_stream *st = rp_stream_new(map, ch, kern, RP_SAMPLE_FLOAT, &err);
                    for (q = 0; q < M; q++) {
                        double p = rp_map_position(map, (double)q), h = rp_map_step(map, (double)q);
                        double w = h > 1 ? h : 1, iw = w == 1.0 ? 1.0 : 1.0 / w;
                        int hits = fabs((double)bad - p) < S * w + 1 &&
                                   kern_w(&kn, ((double)bad - p) * iw) != 0.0, may = hits;
                        double hn = rp_map_step(map, (double)(q + 1)), wn = hn > 1 ? hn : 1;
                        two_plan pl = { 0, { 0, 0 }, 0 };
                        if (st->two && rpi_two_takes(st->two, w, wn))
                            rpi_two_plan(st->two, w, &pl);
                        if (pl.n > 0) {
                            /* the two stages: stage A's transform spreads it
                             * over the blocks that hold it, no further */
                            long long lo, hi;
                            rpi_two_span(st->two, &pl, p, &lo, &hi);
                            may = lo <= (long long)bad && (long long)bad <= hi;
                            hits = fabs((double)bad - p) < 2.0;
                        }
                        touched += hits;
                        for (c = 0; c < ch; c++) {
                            if (hits)
                                ck_assert_msg(!isfinite(y[q * ch + c]),
                                              "map %zu kernel %d: output %zu at p = %.17g lost "
                                              "the infinity", mi, k, q, p);
                            if (!may)
                                ck_assert_msg(isfinite(y[q * ch + c]),
                                              "map %zu kernel %d: output %zu at p = %.17g caught "
                                              "the infinity", mi, k, q, p);
                        }
                    }
                    rp_stream_free(st);
                }
                ck_assert_uint_gt(touched, 0);
                rpi_kernel_fini(&kn);
                free(x);
                free(y);
                rp_map_free(map);
            }
}
END_TEST

START_TEST(block_invariance_ramped)
{
    check_blocks(RAMPED, 3000, RP_KERNEL_LINEAR);
    check_blocks(RAMPED, 3000, RP_KERNEL_CUBIC);
}
END_TEST

START_TEST(block_invariance_wild_and_unknown_length)
{
    check_blocks(WILD, 3000, RP_KERNEL_LINEAR);
    check_blocks(WILD, 3000, RP_KERNEL_CUBIC);
    check_blocks(WILD, -1, RP_KERNEL_CUBIC);
}
END_TEST

/* the sinc loop's three sums: one channel, two, more */
START_TEST(block_invariance_sinc)
{
    check_blocks_ch(RAMPED, 3000, RP_KERNEL_SINC, 2);
    if (tu_light())
        return; /* valgrind: one is enough for memory errors */
    check_blocks_ch(WILD, -1, RP_KERNEL_SINC, 5);
    check_blocks_ch(RAMPED, 3000, RP_KERNEL_SINC_BEST, 1);
}
END_TEST

/* Frame i of x (n frames of ch), the ends held. */
static double held(const double *x, size_t n, int ch, long long i, int c)
{
    long long ii = i < 0 ? 0 : (i >= (long long)n ? (long long)n - 1 : i);
    return x[(size_t)ii * (size_t)ch + (size_t)c];
}

/* The two stages' output at p by filter w, naively (doc/DESIGN.md "Two
 * stages"): z[m] = sum_q taps[q] x_up[m dec - q] in long double, by
 * direct convolution, x_up the input at up samples a frame (zero
 * between), then stage B's weights from the kernel's table over the
 * 2 b_half taps around p up / dec, normalized by their sum. */
static long double two_naive(const kernel *kn, double w, const double *x, size_t n, int ch,
                             int c, double p)
{
    int D = 1, up, dec, T = kn->btaps, half = kn->d->two->b_half, t;
    long long m, j0, q;
    double zpos, f, u, *taps;
    long double acc = 0, ws = 0;
    const double *cell;
    while (D < 64 && 2.0 * D <= w)
        D *= 2;
    up = D == 1 ? 2 : 1;
    dec = D == 1 ? 1 : D / 2;
    m = rpi_two_half(kn, w, up);
    taps = malloc((size_t)(2 * m + 1) * sizeof *taps);
    rpi_two_stage_a(kn, w, up, taps);
    zpos = p * up / dec;
    j0 = (long long)floor(zpos);
    f = zpos - (double)j0;
    u = f * kn->bscale;
    cell = kn->btab + (size_t)(int)u * 4 * (size_t)T;
    u -= (double)(int)u;
    for (t = 0; t < T; t++) {
        long long zm = j0 - half + 1 + t;
        long double z = 0;
        double wt = cell[t] + u * (cell[T + t] + u * (cell[2 * T + t] + u * cell[3 * T + t]));
        for (q = -m; q <= m; q++) {
            long long at = zm * dec - q;   /* a sample at up a frame */
            if (((at % up) + up) % up == 0)
                z += (long double)taps[q + m] * held(x, n, ch, at / up, c);
        }
        acc += (long double)wt * z;
        ws += wt;
    }
    free(taps);
    return acc / ws;
}

/* y[k] by the formula, naively: all taps, ends held, in long double; an
 * output at or before the first frame is that frame, one at or past the
 * last the last frame (doc/DESIGN.md, "The ends"). A kernel in two stages
 * is their model above where they take the output (not on a ramp that
 * crosses a grid cell in a few outputs; the plan, the filters and the blend
 * as the stream's). */
static void naive(const rp_map *map, rp_kernel kern, const double *x, size_t n, int ch,
                  double *y, size_t M)
{
    kernel kn = kern_make(kern);
    double S = kn.d->support;
    size_t k;
    int err;
    rp_stream *st = rp_stream_new(map, ch, kern, RP_SAMPLE_DOUBLE, &err);
    ck_assert_ptr_nonnull(st);
    for (k = 0; k < M; k++) {
        double p = rp_map_position(map, (double)k), h = rp_map_step(map, (double)k);
        double w = h > 1 ? h : 1;
        long long lo = (long long)floor(p - S * w) - 1, hi = (long long)ceil(p + S * w) + 1, i;
        long double ws = 0, acc[8] = { 0 };
        int c;
        two_plan pl = { 0, { 0, 0 }, 0 };
        if (p <= 0 || p >= (double)(n - 1)) {
            size_t e = p <= 0 ? 0 : n - 1;
            for (c = 0; c < ch; c++)
                y[k * (size_t)ch + (size_t)c] = x[e * (size_t)ch + (size_t)c];
            continue;
        }
        if (st->two) {
            double hn = rp_map_step(map, (double)(k + 1)), wn = hn > 1 ? hn : 1;
            if (rpi_two_takes(st->two, w, wn))
                rpi_two_plan(st->two, w, &pl);
        }
        if (pl.n > 0) {
            for (c = 0; c < ch; c++) {
                long double y0 = two_naive(&kn, pl.w[0], x, n, ch, c, p);
                if (pl.n == 2 && pl.alpha > 0)
                    y0 += pl.alpha * (two_naive(&kn, pl.w[1], x, n, ch, c, p) - y0);
                y[k * (size_t)ch + (size_t)c] = (double)y0;
            }
            continue;
        }
        for (i = lo; i <= hi; i++) {
            double wt = kern_w(&kn, ((double)i - p) / w);
            ws += wt;
            for (c = 0; c < ch; c++)
                acc[c] += (long double)wt * held(x, n, ch, i, c);
        }
        for (c = 0; c < ch; c++)
            y[k * (size_t)ch + (size_t)c] = (double)(acc[c] / ws);
    }
    rp_stream_free(st);
    rpi_kernel_fini(&kn);
}

static void check_naive_ch(const char *text, size_t n, rp_kernel kern, double tol, int ch)
{
    rp_map *map = tu_map(text, RP_MODE_SOURCE, 100, (long long)n);
    size_t M = (size_t)rp_map_output_length(map, (long long)n), i;
    double *x = smooth_d(n, ch), *y = malloc((M + 1) * ch * sizeof *y),
           *r = malloc((M + 1) * ch * sizeof *r);
    tu_blocks b = { 61, 17, 0, 0 };
    ck_assert_uint_eq(tu_run(map, ch, kern, RP_SAMPLE_DOUBLE, x, n, y, M + 1, b), M);
    naive(map, kern, x, n, ch, r, M);
    for (i = 0; i < M * ch; i++)
        ck_assert_msg(fabs(y[i] - r[i]) <= tol, "frame %zu: %.17g vs %.17g (map %.12s)", i / ch,
                      y[i], r[i], text);
    free(x);
    free(y);
    free(r);
    rp_map_free(map);
}

static void check_naive(const char *text, size_t n, rp_kernel kern, double tol)
{
    check_naive_ch(text, n, kern, tol, 3);
    check_naive_ch(text, n, kern, tol, 2);
    check_naive_ch(text, n, kern, tol, 1);
}

START_TEST(formula_against_naive)
{
    int k;
    size_t ki;
    for (k = 0; k < 2; k++) {
        rp_kernel kern = k ? RP_KERNEL_CUBIC : RP_KERNEL_LINEAR;
        check_naive(RAMPED, 3000, kern, 1e-12);
        check_naive(WILD, 3000, kern, 1e-12);
        check_naive("0 100", 20000, kern, 1e-12);          /* scatter, constant */
        check_naive("0 7\n1000f 300\n", 40000, kern, 1e-12);  /* scatter on a ramp */
        check_naive("0 0.01\n", 50, kern, 1e-12);          /* deep slow motion */
    }
    /* every other kernel of the list (the sinc kernels: the sums in lanes,
     * the table, the scatter path; Lanczos: the generic path alone) */
    for (ki = 0; ki < rp_kernel_count(); ki++) {
        k = tu_kernel_at(ki);
        if (k == RP_KERNEL_LINEAR || k == RP_KERNEL_CUBIC)
            continue;
        check_naive(RAMPED, 3000, (rp_kernel)k, 1e-12);
        check_naive("0 0.01\n", 50, (rp_kernel)k, 1e-12);
        if (tu_light())
            continue; /* valgrind: the naive sums of wide kernels take minutes */
        check_naive(WILD, 3000, (rp_kernel)k, 1e-12);
        check_naive("0 30", 20000, (rp_kernel)k, 1e-12);
    }
}
END_TEST

START_TEST(ramp_signal_gives_positions)
{
    /* x[i] = i through the tent wherever h <= 1 gives y[k] = p(k) */
    const char *maps[] = { "0f 1\n300f 0.25\n600f 0.5\n900f 1\n", "0 0.3", "0 1\n500f 0.999\n" };
    const size_t n = 1000;
    double *x = malloc(n * sizeof *x);
    size_t i, m;
    for (i = 0; i < n; i++)
        x[i] = (double)i;
    for (m = 0; m < 3; m++) {
        rp_map *map = tu_map(maps[m], RP_MODE_SOURCE, 100, (long long)n);
        size_t M = (size_t)rp_map_output_length(map, (long long)n), k;
        double *y = malloc((M + 1) * sizeof *y);
        tu_blocks b = { 0, 0, 50, 3 };
        ck_assert_uint_eq(tu_run(map, 1, RP_KERNEL_LINEAR, RP_SAMPLE_DOUBLE, x, n, y, M + 1, b), M);
        for (k = 0; k < M; k++) {
            double p = rp_map_position(map, (double)k);
            ck_assert(rp_map_step(map, (double)k) <= 1.0);
            if (p <= (double)(n - 1))
                ck_assert_msg(fabs(y[k] - p) < 1e-9, "k %zu: y %.17g p %.17g", k, y[k], p);
            else
                ck_assert(y[k] == (double)(n - 1)); /* held end */
        }
        free(y);
        rp_map_free(map);
    }
    free(x);
}
END_TEST

START_TEST(constant_stays_constant)
{
    const char *maps[] = { RAMPED, WILD, "0 0.07\n100f 50\n", "0 2000" };
    const int ch = 3;
    const size_t n = 3000;
    const float cf[3] = { 0.3f, -1234.5f, 1e-3f };
    float *x = malloc(n * ch * sizeof *x);
    size_t i, m;
    int k;
    for (i = 0; i < n * ch; i++)
        x[i] = cf[i % ch];
    for (m = 0; m < 4; m++)
        for (k = 0; k < 2; k++) {
            rp_map *map = tu_map(maps[m], RP_MODE_SOURCE, 100, (long long)n);
            size_t M = (size_t)rp_map_output_length(map, (long long)n);
            float *y = malloc((M + 1) * ch * sizeof *y);
            tu_blocks b = { 333, 77, 0, 0 };
            ck_assert_uint_eq(tu_run(map, ch, k ? RP_KERNEL_CUBIC : RP_KERNEL_LINEAR,
                                     RP_SAMPLE_FLOAT, x, n, y, M + 1, b), M);
            ck_assert_uint_gt(M, 0);
            for (i = 0; i < M * ch; i++)
                ck_assert_msg(fabsf(y[i] - cf[i % ch]) <= 1e-6f * fabsf(cf[i % ch]),
                              "map %zu kernel %d frame %zu: %.9g", m, k, i / ch, y[i]);
            free(y);
            rp_map_free(map);
        }
    free(x);
}
END_TEST

START_TEST(lengths_follow_the_map)
{
    const char *maps[] = { "0 2", "0 0.5", RAMPED, WILD, "0 3" };
    const size_t lens[] = { 0, 1, 2, 3, 10, 1001 };
    size_t m, l;
    for (m = 0; m < 5; m++)
        for (l = 0; l < 6; l++) {
            int known;
            for (known = 0; known < 2; known++) {
                size_t n = lens[l];
                rp_map *map = tu_map(maps[m], RP_MODE_SOURCE, 100, known ? (long long)n : -1);
                size_t M = (size_t)rp_map_output_length(map, (long long)n);
                float *x = noise_f(n ? n : 1, 2, 5), *y = malloc((M + 1) * 2 * sizeof *y);
                tu_blocks b = { 4, 3, 0, 0 };
                ck_assert_uint_eq(tu_run(map, 2, RP_KERNEL_CUBIC, RP_SAMPLE_FLOAT, x, n, y, M + 1, b),
                                  M);
                free(x);
                free(y);
                rp_map_free(map);
            }
        }
}
END_TEST

START_TEST(keep_ends_keeps_poses)
{
    rp_map_config cfg;
    rp_map *map;
    int err;
    const size_t n = 500;
    double *x = smooth_d(n, 4), *y;
    size_t M, made;
    rp_map_config_init(&cfg);
    cfg.frames = (long long)n;
    cfg.rescale = RP_RESCALE_KEEP_ENDS;
    map = rp_map_new(&cfg, &err);
    /* ends at v <= 1, where the kernel is not widened: the poses are the
     * input's own, bit for bit (with v > 1 at an end, the end sits on the
     * frame but the widened kernel averages its neighbours, as everywhere) */
    ck_assert_int_eq(rp_map_load_string(map, "0f 0.8\n200f 2.4\n400f 0.6\n", "k"), RP_OK);
    M = (size_t)rp_map_output_length(map, (long long)n);
    y = malloc(M * 4 * sizeof *y);
    ck_assert_int_eq(rp_retime_double(map, 4, RP_KERNEL_CUBIC, x, n, y, M, &made), RP_OK);
    ck_assert_uint_eq(made, M);
    ck_assert(memcmp(y, x, 4 * sizeof *y) == 0);
    ck_assert(memcmp(y + (M - 1) * 4, x + (n - 1) * 4, 4 * sizeof *y) == 0);
    free(x);
    free(y);
    rp_map_free(map);
}
END_TEST

START_TEST(memory_is_bounded)
{
    const char *maps[] = { "0 1e6", "0 1e-6", "0 1", RAMPED, "0 1\n100f 0.25\n200f 4\n" };
    size_t m;
    for (m = 0; m < 5; m++) {
        rp_map *map = tu_map(maps[m], RP_MODE_SOURCE, 100, -1);
        int err;
        rp_stream *st = rp_stream_new(map, 64, RP_KERNEL_CUBIC, RP_SAMPLE_FLOAT, &err);
        ck_assert(st != NULL);
        ck_assert_msg(rp_stream_memory(st) < 4u << 20, "map %zu: %zu bytes", m,
                      rp_stream_memory(st));
        rp_stream_free(st);
        rp_map_free(map);
    }
    /* a huge change of h on a short clip holds the clip, not the change's
     * reach (found by fuzz_stream: 64 channels, v = 1e6 then 1, 63 frames) */
    {
        rp_map *map = tu_map("0 1e6\n100f 1\n", RP_MODE_SOURCE, 100, 63);
        int err;
        rp_stream *st = rp_stream_new(map, 64, RP_KERNEL_CUBIC, RP_SAMPLE_FLOAT, &err);
        ck_assert(st != NULL);
        ck_assert_uint_lt(rp_stream_memory(st), 1u << 20);
        rp_stream_free(st);
        rp_map_free(map);
    }
    /* 1024 channels work and stay modest */
    {
        rp_map *map = tu_map(RAMPED, RP_MODE_SOURCE, 100, 3000);
        int err;
        rp_stream *st = rp_stream_new(map, 1024, RP_KERNEL_CUBIC, RP_SAMPLE_FLOAT, &err);
        ck_assert(st != NULL);
        ck_assert_uint_lt(rp_stream_memory(st), 16u << 20);
        rp_stream_free(st);
        rp_map_free(map);
    }
}
END_TEST

START_TEST(extreme_compression_is_exact)
{
    /* v = 1e5 over 400000 frames: 4 output frames, each the weighted mean
     * of ~4e5 inputs, streamed through a few slots */
    size_t ki;
    check_naive("0 1e5", 400000, RP_KERNEL_LINEAR, 1e-12);
    check_naive("0 1e5", 400000, RP_KERNEL_CUBIC, 1e-12);
    /* a jump to v = 30000 half a frame in: every kernel's outputs reach
     * 10^4 to 10^7 taps before frame 0 and past the last, each run weighed
     * in one step (stream_sum.c); Lanczos-3's pieces are cubics within
     * 2e-10 of its formula, the others' are its own */
    for (ki = 0; ki < rp_kernel_count(); ki++) {
        rp_kernel k = tu_kernel_at(ki);
        if (tu_light() && tu_long_kernel(k))
            continue; /* valgrind: the naive sums take minutes */
        check_naive("0 1\n0.5f 1\n0.5f 30000\n", 100000, k,
                    k == RP_KERNEL_LANCZOS3 ? 1e-9 : 1e-12);
    }
}
END_TEST

/* No output costs more than its taps inside the input, plus a bound of
 * the kernel's, whatever its width (doc/DESIGN.md, "Held ends"): the
 * weights are counted, through a copy of Keys' descriptor whose weight
 * function counts its calls (the table family: no loop is picked for it,
 * every tap by the generic path). At w = 1e6 one output has four million candidate taps, nearly
 * all of them past the ends; 0.9.0 weighed each. */
static long long n_weights;

static double counted_keys(const kernel *k, double x)
{
    (void)k;
    n_weights++;
    return rpi_keys(x);
}

static void count_weights(rp_stream *st, kernel_desc *copy)
{
    *copy = *st->kern.d;
    copy->family = RPI_FAMILY_TABLE; /* kernel_weight calls `weight` */
    copy->weight = counted_keys;
    st->kern.d = copy;
    n_weights = 0;
}

/* The candidate taps of the map's outputs inside [0, n), each output
 * allowed two held runs tap by tap (at most 8192 each, stream_sum.c). */
static long long taps_inside(const rp_map *map, long long n, long long M)
{
    long long k, sum = 0;
    for (k = 0; k < M; k++) {
        double p = rp_map_position(map, (double)k), h = fabs(rp_map_step(map, (double)k));
        double w = h > 1.0 ? h : 1.0;
        long long i0 = (long long)floor(p), r = (long long)ceil(2.0 * w);
        long long lo = i0 - r < 0 ? 0 : i0 - r, hi = i0 + r + 1 > n - 1 ? n - 1 : i0 + r + 1;
        sum += (hi >= lo ? hi - lo + 1 : 0) + 2 * (8192 + 4);
    }
    return sum;
}

static int read_doubles(void *user, long long first, size_t count, void *frames)
{
    memcpy(frames, (const double *)user + first, count * sizeof(double));
    return 0;
}

START_TEST(wide_outputs_cost_their_taps_inside)
{
    /* source mode: a jump to v = 1e6 half a frame in, over 1.5e6 frames */
    long long n = 1500000, M, i;
    double *x = malloc((size_t)n * sizeof *x), y[16];
    rp_map *map = tu_map("0 1\n0.5f 1\n0.5f 1e6\n", RP_MODE_SOURCE, 100, n);
    rp_map_config cfg;
    kernel_desc copy;
    int err, rc = RP_OK;
    size_t used = 0, made = 0;
    rp_stream *st = rp_stream_new(map, 1, RP_KERNEL_CUBIC, RP_SAMPLE_DOUBLE, &err);
    rp_render *r;
    for (i = 0; i < n; i++)
        x[i] = sin(1e-5 * (double)i);
    M = rp_map_output_length(map, n);
    ck_assert(M >= 2 && M <= 16);
    count_weights(st, &copy);
    while (rc != RP_END) {
        size_t u = 0, m = 0;
        rc = rp_stream_process_double(st, x + used, (size_t)n - used, &u, y + made,
                                      16 - made, &m, 1);
        ck_assert_int_ge(rc, 0);
        used += u;
        made += m;
    }
    ck_assert_int_eq((long long)made, M);
    ck_assert_msg(n_weights <= taps_inside(map, n, M), "stream: %lld weights for %lld outputs",
                  n_weights, M);
    rp_stream_free(st);
    rp_map_free(map);
    /* output mode through the renderer: 1e6 and -1e6 in turn, a frame
     * each, over 1000 frames, cut to 8 outputs */
    rp_map_config_init(&cfg);
    cfg.mode = RP_MODE_OUTPUT;
    cfg.rate = 100;
    cfg.frames = 1000;
    cfg.rescale = RP_RESCALE_LENGTH;
    cfg.length = 8;
    map = tu_map_cfg(&cfg, "0f 1e6\n1f 1e6\n1f -1e6\n2f -1e6\n2f 1e6\n3f 1e6\n3f -1e6\n");
    r = rp_render_new(map, 1000, 1, RP_KERNEL_CUBIC, RP_SAMPLE_DOUBLE, read_doubles, x, &err);
    ck_assert_ptr_nonnull(r);
    count_weights(rpi_render_core(r), &copy);
    rpi_render_generic_only(r, 1);
    made = 0;
    rc = RP_OK;
    while (rc != RP_END) {
        size_t m = 0;
        rc = rp_render_process(r, y + made, 16 - made, &m);
        ck_assert_int_ge(rc, 0);
        made += m;
    }
    ck_assert_uint_eq(made, 8);
    ck_assert_msg(n_weights <= taps_inside(map, 1000, 8), "renderer: %lld weights", n_weights);
    rp_render_free(r);
    rp_map_free(map);
    free(x);
}
END_TEST

/* rp_map_set_antialias(map, 0): no kernel widens, so at v = 4 output k
 * reads input frame 4k exactly with the kernels that interpolate (weight
 * 1 on the frame), bit for bit; every copy of the loops and the generic
 * path agree, the sinc kernels' too (their two stages at w = 1); the
 * default widens (the output is not the frames). */
START_TEST(no_antialias_reads_frames)
{
    const size_t n = 4001;
    size_t ki, k;
    int level;
    for (ki = 0; ki < rp_kernel_count(); ki++) {
        rp_kernel kern = (rp_kernel)tu_kernel_at(ki);
        rp_map *map = tu_map("0 4", RP_MODE_SOURCE, 48000, (long long)n);
        size_t M = (size_t)rp_map_output_length(map, (long long)n);
        double *x = smooth_d(n, 2), *y0 = malloc((M + 1) * 2 * sizeof *y0),
               *y1 = malloc((M + 1) * 2 * sizeof *y1);
        int exact = kern == RP_KERNEL_LINEAR || kern == RP_KERNEL_CUBIC ||
                    kern == RP_KERNEL_LANCZOS3;
        ck_assert_int_eq(rp_map_antialias(map), 1);
        if (exact) {
            /* anti-aliased: the widened kernel averages the neighbours */
            ck_assert_uint_eq(run_copy(map, 2, kern, RP_SAMPLE_DOUBLE, x, n, y0, M + 1, GENERIC),
                              M);
            ck_assert(memcmp(&y0[2 * 10], &x[2 * 40], 2 * sizeof *x) != 0);
        }
        ck_assert_int_eq(rp_map_set_antialias(map, 0), RP_OK);
        ck_assert_int_eq(rp_map_antialias(map), 0);
        ck_assert_uint_eq(run_copy(map, 2, kern, RP_SAMPLE_DOUBLE, x, n, y0, M + 1, GENERIC), M);
        for (level = RPI_SIMD_NONE; level <= RPI_SIMD_AVX512; level++) {
            ck_assert_uint_eq(run_copy(map, 2, kern, RP_SAMPLE_DOUBLE, x, n, y1, M + 1, level),
                              M);
            ck_assert_msg(memcmp(y0, y1, M * 2 * sizeof *y0) == 0,
                          "kernel %d: copy %d differs without anti-aliasing", (int)kern, level);
        }
        if (exact)
            for (k = 0; k < M; k++)
                ck_assert_msg(memcmp(&y0[2 * k], &x[2 * 4 * k], 2 * sizeof *x) == 0,
                              "kernel %d: output %zu is not input frame %zu", (int)kern, k,
                              4 * k);
        free(x);
        free(y0);
        free(y1);
        rp_map_free(map);
    }
    ck_assert_int_eq(rp_map_set_antialias(NULL, 0), RP_ERR_ARG);
    ck_assert_int_eq(rp_map_antialias(NULL), -1);
}
END_TEST

/* Finite float input gives finite float output (doc/DESIGN.md, "The
 * canonical sum"): a square wave at +-FLT_MAX, whose Keys and sinc
 * overshoots pass float's range in the double sums, comes out held at
 * +-FLT_MAX, through every kernel, the stream and the live stream. 0.9.0
 * wrote 33168 infinities of 68571 outputs for sinc at 0.7. */
START_TEST(finite_input_gives_finite_output)
{
    const char *maps[] = { "0 0.7\n", "0 1.3\n", RAMPED };
    const size_t n = 6000;
    float *x = malloc(n * sizeof *x), *y;
    size_t mi, ki, i;
    for (i = 0; i < n; i++)
        x[i] = (i / 37) % 2 ? FLT_MAX : -FLT_MAX;
    for (mi = 0; mi < sizeof maps / sizeof maps[0]; mi++)
        for (ki = 0; ki < rp_kernel_count(); ki++) {
            rp_kernel kern = (rp_kernel)tu_kernel_at(ki);
            rp_map *map = tu_map(maps[mi], RP_MODE_SOURCE, 48000, (long long)n);
            size_t M = (size_t)rp_map_output_length(map, (long long)n), bad = 0;
            y = malloc((M + 1) * sizeof *y);
            ck_assert_uint_eq(run_copy(map, 1, kern, RP_SAMPLE_FLOAT, x, n, y, M + 1,
                                       RPI_SIMD_AVX512), M);
            for (i = 0; i < M; i++)
                bad += !isfinite(y[i]);
            ck_assert_msg(bad == 0, "map %zu, kernel %d: %zu of %zu outputs not finite", mi,
                          (int)kern, bad, M);
            free(y);
            rp_map_free(map);
        }
    /* double samples: a square wave at +-DBL_MAX (held at +-2^1000 as it
     * is read: no sum overflows), streamed and rendered (output mode) */
    {
        const char *out_maps[] = { "0 0.7\n1 -1.3\n", "0 2.5\n" };
        double *dx = malloc(n * sizeof *dx), *dy;
        for (i = 0; i < n; i++)
            dx[i] = (i / 37) % 2 ? DBL_MAX : -DBL_MAX;
        for (mi = 0; mi < 5; mi++)
            for (ki = 0; ki < rp_kernel_count(); ki++) {
                rp_kernel kern = (rp_kernel)tu_kernel_at(ki);
                rp_map *map = mi < 3 ? tu_map(maps[mi], RP_MODE_SOURCE, 48000, (long long)n)
                                     : tu_map(out_maps[mi - 3], RP_MODE_OUTPUT, 48000,
                                              (long long)n);
                size_t M = (size_t)rp_map_output_length(map, (long long)n), bad = 0, made;
                dy = malloc((M + 1) * sizeof *dy);
                if (mi < 3)
                    ck_assert_uint_eq(run_copy(map, 1, kern, RP_SAMPLE_DOUBLE, dx, n, dy, M + 1,
                                               RPI_SIMD_AVX512), M);
                else
                    ck_assert_int_eq(rp_retime_double(map, 1, kern, dx, n, dy, M + 1, &made),
                                     RP_OK);
                for (i = 0; i < M; i++)
                    bad += !isfinite(dy[i]);
                ck_assert_msg(bad == 0, "double, map %zu, kernel %d: %zu of %zu outputs not "
                              "finite", mi, (int)kern, bad, M);
                /* and the wave is there, not flattened */
                ck_assert(dy[M / 2] != 0 && fabs(dy[M / 2]) > 0x1p999);
                free(dy);
                rp_map_free(map);
            }
        free(dx);
    }
    {
        int err;
        rp_live *L = rp_live_new(1, RP_KERNEL_SINC, 48000, 0, 48000, &err);
        y = malloc(n * sizeof *y);
        ck_assert_int_eq(rp_live_set_speed(L, 0.7, 0), RP_OK);
        ck_assert_int_eq(rp_live_process(L, x, y, n), RP_OK);
        for (i = 0; i < n; i++)
            ck_assert_msg(isfinite(y[i]), "live: output %zu is %g", i, (double)y[i]);
        rp_live_free(L);
        free(y);
    }
    free(x);
}
END_TEST

START_TEST(misuse_gives_errors)
{
    rp_map *map = tu_map("0 0.5", RP_MODE_SOURCE, 100, 10);
    int err;
    rp_stream *st = rp_stream_new(map, 2, RP_KERNEL_LINEAR, RP_SAMPLE_FLOAT, &err);
    float in[40] = { 0 }, out[100];
    double din[4] = { 0 }, dout[4];
    size_t used, made;
    ck_assert(st != NULL);
    ck_assert(rp_stream_new(NULL, 2, RP_KERNEL_LINEAR, RP_SAMPLE_FLOAT, &err) == NULL);
    ck_assert_int_eq(err, RP_ERR_ARG);
    ck_assert(rp_stream_new(map, 0, RP_KERNEL_LINEAR, RP_SAMPLE_FLOAT, &err) == NULL);
    ck_assert_int_eq(err, RP_ERR_ARG);
    ck_assert(rp_stream_new(map, 2, (rp_kernel)77, RP_SAMPLE_FLOAT, &err) == NULL);
    ck_assert_int_eq(err, RP_ERR_ARG);
    ck_assert_int_eq(rp_stream_process(NULL, in, 1, &used, out, 1, &made, 0), RP_ERR_ARG);
    ck_assert_int_eq(rp_stream_process(st, NULL, 1, &used, out, 1, &made, 0), RP_ERR_ARG);
    ck_assert_int_eq(rp_stream_process(st, in, 1, NULL, out, 1, &made, 0), RP_ERR_ARG);
    ck_assert_int_eq(rp_stream_process(st, in, 1, &used, NULL, 1, &made, 0), RP_ERR_ARG);
    ck_assert_int_eq(rp_stream_process_double(st, din, 1, &used, dout, 1, &made, 0), RP_ERR_TYPE);
    /* nothing to do is fine */
    ck_assert_int_eq(rp_stream_process(st, NULL, 0, &used, NULL, 0, &made, 0), RP_OK);
    /* longer than the map's N */
    ck_assert_int_eq(rp_stream_process(st, in, 20, &used, out, 50, &made, 1), RP_ERR_LENGTH);
    /* the error sticks until reset */
    ck_assert_int_eq(rp_stream_process(st, in, 1, &used, out, 1, &made, 0), RP_ERR_LENGTH);
    ck_assert_int_eq(rp_stream_reset(st), RP_OK);
    /* shorter than N */
    ck_assert_int_eq(rp_stream_process(st, in, 5, &used, out, 50, &made, 1), RP_ERR_LENGTH);
    rp_stream_reset(st);
    /* right length: 20 frames out, then the end */
    ck_assert_int_eq(rp_stream_process(st, in, 10, &used, out, 50, &made, 1), RP_END);
    ck_assert_uint_eq(used, 10);
    ck_assert_uint_eq(made, 20);
    ck_assert_int_eq(rp_stream_frames_in(st), 10);
    ck_assert_int_eq(rp_stream_frames_out(st), 20);
    ck_assert_int_eq(rp_stream_process(st, NULL, 0, &used, out, 50, &made, 1), RP_END);
    ck_assert_uint_eq(made, 0);
    /* input after the end */
    ck_assert_int_eq(rp_stream_process(st, in, 1, &used, out, 50, &made, 1), RP_ERR_STATE);
    ck_assert_int_eq(rp_stream_reset(NULL), RP_ERR_ARG);
    rp_stream_free(st);
    rp_stream_free(NULL);
    rp_map_free(map);
}
END_TEST

START_TEST(backpressure_and_map_copy)
{
    /* the stream copies the map: freeing the map after creation is fine;
     * a full output stops the stream without consuming all input */
    rp_map *map = tu_map("0 0.25", RP_MODE_SOURCE, 100, -1);
    int err;
    rp_stream *st = rp_stream_new(map, 1, RP_KERNEL_CUBIC, RP_SAMPLE_FLOAT, &err);
    float *in = malloc(100000 * sizeof *in), out[8];
    size_t used, made, i;
    for (i = 0; i < 100000; i++)
        in[i] = (float)i;
    rp_map_free(map);
    ck_assert_int_eq(rp_stream_process(st, in, 100000, &used, out, 8, &made, 0), RP_OK);
    ck_assert_uint_eq(made, 8);
    ck_assert_uint_lt(used, 100000);
    ck_assert(out[0] == 0.0f && out[4] == 1.0f);
    /* the rest goes on where it stopped */
    ck_assert_int_eq(rp_stream_process(st, in + used, 0, &used, out, 8, &made, 0), RP_OK);
    ck_assert_uint_eq(made, 8);
    ck_assert(out[0] == 2.0f);
    rp_stream_free(st);
    free(in);
}
END_TEST

/* end of input, once passed, is latched: a later call with 0 (after one
 * cut short by a full output) is RP_ERR_STATE, and the error sticks; a
 * wrong-type call is refused and changes nothing (issue 25, item 8) */
START_TEST(end_of_input_is_latched)
{
    rp_map *map = tu_map("0 0.25", RP_MODE_SOURCE, 100, -1);
    int err;
    rp_stream *st = rp_stream_new(map, 1, RP_KERNEL_LINEAR, RP_SAMPLE_FLOAT, &err);
    float *in = calloc(100000, sizeof *in), out[8];
    double din[4] = { 0 }, dout[4];
    size_t used, made;
    ck_assert(st != NULL);
    /* the output fills before the input is used up */
    ck_assert_int_eq(rp_stream_process(st, in, 100000, &used, out, 8, &made, 1), RP_OK);
    ck_assert_uint_lt(used, 100000);
    /* the rest of the input, still with end_of_input = 1: no error */
    ck_assert_int_eq(rp_stream_process(st, in + used, 100000 - used, &used, out, 8, &made, 1),
                     RP_OK);
    /* taking the end back is out of order, and stays an error */
    ck_assert_int_eq(rp_stream_process(st, in, 10, &used, out, 8, &made, 0), RP_ERR_STATE);
    ck_assert_uint_eq(used, 0);
    ck_assert_int_eq(rp_stream_process(st, NULL, 0, &used, out, 8, &made, 1), RP_ERR_STATE);
    ck_assert_int_eq(rp_stream_reset(st), RP_OK);
    /* a double call on a float stream is refused, and the stream goes on */
    ck_assert_int_eq(rp_stream_process_double(st, din, 4, &used, dout, 4, &made, 0), RP_ERR_TYPE);
    ck_assert_int_eq(rp_stream_process(st, in, 100, &used, out, 8, &made, 0), RP_OK);
    ck_assert_uint_eq(made, 8);
    rp_stream_free(st);
    rp_map_free(map);
    free(in);
}
END_TEST

/* an output length past 2^63 is an error, not an undefined conversion
 * (it gave LLONG_MIN; issue 25, item 7) */
START_TEST(output_length_past_long_long)
{
    rp_map *map = tu_map("0 1e-6", RP_MODE_SOURCE, 100, -1);
    rp_map *ke, *big;
    rp_map_config cfg;
    ck_assert_int_eq(rp_map_output_length(map, 1000000), 1000000000000LL);
    ck_assert_int_eq(rp_map_output_length(map, 9000000000000LL), 9000000000000000000LL);
    ck_assert_int_eq(rp_map_output_length(map, 10000000000000LL), RP_ERR_VALUE);
    ck_assert_int_eq(rp_map_output_length(map, LLONG_MAX), RP_ERR_VALUE);
    ck_assert_int_eq(rp_map_output_length(map, -5), -1);
    rp_map_config_init(&cfg);
    cfg.rate = 100;
    cfg.frames = 1000;
    cfg.rescale = RP_RESCALE_KEEP_ENDS;
    ke = tu_map_cfg(&cfg, "0 1e-6");
    ck_assert_int_eq(rp_map_output_length(ke, 20000000000000LL), RP_ERR_VALUE);
    /* a map made for such an N is refused as too long when it loads */
    cfg.frames = 20000000000000LL;
    big = tu_map_cfg(&cfg, NULL);
    ck_assert_int_eq(rp_map_load_string(big, "0 1e-6", "test"), RP_ERR_VALUE);
    rp_map_free(big);
    rp_map_free(ke);
    rp_map_free(map);
}
END_TEST

int main(void)
{
    const tu_test tests[] = {
        { identity_bit_exact, 0 },
        { block_invariance_ramped, 0 },
        { channel_counts_agree, 0 },
        { simd_copy_agrees, 0 },
        { two_stages_agree, 0 },
        { infinity_stays_in_its_taps, 0 },
        { block_invariance_wild_and_unknown_length, 0 },
        { block_invariance_sinc, 0 },
        { formula_against_naive, 0 },
        { wide_outputs_cost_their_taps_inside, 0 },
        { ramp_signal_gives_positions, 0 },
        { constant_stays_constant, 0 },
        { lengths_follow_the_map, 0 },
        { keep_ends_keeps_poses, 0 },
        { memory_is_bounded, 0 },
        { extreme_compression_is_exact, 0 },
        { no_antialias_reads_frames, 0 },
        { finite_input_gives_finite_output, 0 },
        { misuse_gives_errors, 0 },
        { backpressure_and_map_copy, 0 },
        { end_of_input_is_latched, 0 },
        { output_length_past_long_long, 0 }
    };
    return tu_main("stream", 600, TU_TESTS(tests));
}
