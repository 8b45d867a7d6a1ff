/*
 * check_batch.c - the batch helpers rp_retime / rp_retime_double, on the
 * real CMU motion-capture clip (96 channels, 994 frames at 120 Hz): they
 * give the stream's bytes, the right length, and refuse bad arguments.
 */
#include "testutil.h"

#define CLIP TEST_DATA "/mocap/cmu_131_01.bvh"

typedef struct clip {
    double *x;   /* frames * channels, interleaved */
    size_t frames;
    int channels;
} clip;

/* Just enough BVH for a test: the frame count and the motion rows after
 * "Frame Time:". The CLI's BVH reader is tested on its own. */
static clip load_clip(void)
{
    clip c = { NULL, 0, 0 };
    FILE *f = fopen(CLIP, "rb");
    char line[8192];
    size_t declared = 0, cap = 0, n = 0;
    ck_assert_msg(f != NULL, "cannot open %s", CLIP);
    while (fgets(line, sizeof line, f)) {
        if (sscanf(line, "Frames: %zu", &declared) == 1)
            continue;
        if (strncmp(line, "Frame Time:", 11) == 0)
            break;
    }
    ck_assert_uint_eq(declared, 994);
    while (fgets(line, sizeof line, f)) {
        char *s = line, *end;
        int ch = 0;
        for (;;) {
            double v = strtod(s, &end);
            if (end == s)
                break;
            if (n == cap) {
                cap = cap ? 2 * cap : 4096;
                c.x = realloc(c.x, cap * sizeof *c.x);
                ck_assert(c.x != NULL);
            }
            c.x[n++] = v;
            s = end;
            ch++;
        }
        if (ch == 0)
            continue;
        if (c.channels == 0)
            c.channels = ch;
        ck_assert_int_eq(ch, c.channels);
        c.frames++;
    }
    fclose(f);
    ck_assert_int_eq(c.channels, 96);
    ck_assert_uint_eq(c.frames, declared);
    return c;
}

/* A walk slowed, sped up and slowed again, in seconds at 120 Hz. */
static const char *RAMP = "0 1\n1.5 1\n2.5 3\n4 3\n5 0.25\n6.5 0.25\n8.2 1\n";

START_TEST(identity_is_bit_exact)
{
    clip c = load_clip();
    rp_map *map = tu_map("0 1\n", RP_MODE_SOURCE, 120, (long long)c.frames);
    double *out = malloc(c.frames * 96 * sizeof *out);
    size_t made = 0;
    int k;
    /* at 120 Hz the default kernel is cubic: the identity too */
    ck_assert_int_eq(rp_kernel_default(120), RP_KERNEL_CUBIC);
    ck_assert_int_eq(rp_kernel_default(0), RP_KERNEL_CUBIC);
    ck_assert_int_eq(rp_kernel_default(8000), RP_KERNEL_SINC);
    ck_assert_int_eq(rp_kernel_default(48000), RP_KERNEL_SINC);
    ck_assert_int_eq(rp_retime_double(map, 96, RP_KERNEL_DEFAULT, c.x, c.frames, out,
                                      c.frames, &made), RP_OK);
    ck_assert(memcmp(out, c.x, c.frames * 96 * sizeof *out) == 0);
    for (k = RP_KERNEL_LINEAR; k <= RP_KERNEL_CUBIC; k++) {
        ck_assert_int_eq(rp_retime_double(map, 96, k, c.x, c.frames, out, c.frames, &made),
                         RP_OK);
        ck_assert_uint_eq(made, c.frames);
        ck_assert(memcmp(out, c.x, c.frames * 96 * sizeof *out) == 0);
    }
    free(out);
    rp_map_free(map);
    free(c.x);
}
END_TEST

/* The batch helper is the stream in one call: same bytes as any blocking. */
START_TEST(batch_equals_stream)
{
    clip c = load_clip();
    rp_map *map = tu_map(RAMP, RP_MODE_SOURCE, 120, (long long)c.frames);
    size_t M = (size_t)rp_map_output_length(map, (long long)c.frames);
    double *a = malloc(M * 96 * sizeof *a), *b = malloc(M * 96 * sizeof *b);
    float *xf = malloc(c.frames * 96 * sizeof *xf);
    float *af = malloc(M * 96 * sizeof *af), *bf = malloc(M * 96 * sizeof *bf);
    tu_blocks blocks = { 0, 0, 50, 131 };
    size_t made = 0, i;
    int k;
    for (i = 0; i < c.frames * 96; i++)
        xf[i] = (float)c.x[i];
    for (k = RP_KERNEL_LINEAR; k <= RP_KERNEL_CUBIC; k++) {
        ck_assert_int_eq(rp_retime_double(map, 96, k, c.x, c.frames, a, M, &made), RP_OK);
        ck_assert_uint_eq(made, M);
        ck_assert_uint_eq(tu_run(map, 96, k, RP_SAMPLE_DOUBLE, c.x, c.frames, b, M, blocks),
                          M);
        ck_assert(memcmp(a, b, M * 96 * sizeof *a) == 0);

        ck_assert_int_eq(rp_retime(map, 96, k, xf, c.frames, af, M, &made), RP_OK);
        ck_assert_uint_eq(made, M);
        ck_assert_uint_eq(tu_run(map, 96, k, RP_SAMPLE_FLOAT, xf, c.frames, bf, M, blocks), M);
        ck_assert(memcmp(af, bf, M * 96 * sizeof *af) == 0);
    }
    free(a);
    free(b);
    free(xf);
    free(af);
    free(bf);
    rp_map_free(map);
    free(c.x);
}
END_TEST

/* v = 0.5 doubles the clip: M = floor(2 * 994 + 1/2) = 1988; every even
 * output frame k sits on input frame k/2 (h = 0.5 < 1: plain
 * interpolation), so it reproduces that pose exactly. */
START_TEST(half_speed_doubles_the_clip)
{
    clip c = load_clip();
    rp_map *map = tu_map("0 0.5\n", RP_MODE_SOURCE, 120, (long long)c.frames);
    double *out = malloc(1988 * 96 * sizeof *out);
    size_t made = 0, k;
    ck_assert_int_eq(rp_map_output_length(map, (long long)c.frames), 1988);
    ck_assert_int_eq(rp_retime_double(map, 96, RP_KERNEL_CUBIC, c.x, c.frames, out, 1988,
                                      &made), RP_OK);
    ck_assert_uint_eq(made, 1988);
    for (k = 0; k < 1988; k += 2)
        ck_assert(memcmp(out + k * 96, c.x + k / 2 * 96, 96 * sizeof *out) == 0);
    /* p(1987) = 993.5: past the last frame the held edge makes the tent
     * give the last pose exactly (the cubic blends in frame 992 there) */
    ck_assert_int_eq(rp_retime_double(map, 96, RP_KERNEL_LINEAR, c.x, c.frames, out, 1988,
                                      &made), RP_OK);
    ck_assert(memcmp(out + 1987 * 96, c.x + 993 * 96, 96 * sizeof *out) == 0);
    free(out);
    rp_map_free(map);
    free(c.x);
}
END_TEST

/* keep-ends: the first and last poses are the input's, bit for bit. */
START_TEST(keep_ends_keeps_the_poses)
{
    clip c = load_clip();
    rp_map_config cfg;
    rp_map *map;
    double *out;
    size_t M, made = 0;
    int err, k;
    rp_map_config_init(&cfg);
    cfg.rate = 120;
    cfg.frames = (long long)c.frames;
    cfg.rescale = RP_RESCALE_KEEP_ENDS;
    cfg.length = 1500;
    map = rp_map_new(&cfg, &err);
    ck_assert(map != NULL);
    ck_assert_int_eq(rp_map_load_string(map, "0 0.5\n50% 1\n100% 0.7\n", "ends"), RP_OK);
    M = (size_t)rp_map_output_length(map, (long long)c.frames);
    ck_assert_uint_eq(M, 1500);
    out = malloc(M * 96 * sizeof *out);
    for (k = RP_KERNEL_LINEAR; k <= RP_KERNEL_CUBIC; k++) {
        ck_assert_int_eq(rp_retime_double(map, 96, k, c.x, c.frames, out, M, &made), RP_OK);
        ck_assert(memcmp(out, c.x, 96 * sizeof *out) == 0);
        ck_assert(memcmp(out + (M - 1) * 96, c.x + (c.frames - 1) * 96, 96 * sizeof *out)
                  == 0);
    }
    free(out);
    rp_map_free(map);
    free(c.x);
}
END_TEST

START_TEST(bad_arguments)
{
    float in[8 * 2] = { 0 }, out[32 * 2];
    size_t made = 99;
    rp_map *known = tu_map("0f 0.5\n", RP_MODE_SOURCE, 0, 8);
    rp_map *open = tu_map("0f 0.5\n", RP_MODE_SOURCE, 0, -1);
    /* output too small: M = 16 */
    ck_assert_int_eq(rp_retime(open, 2, RP_KERNEL_LINEAR, in, 8, out, 15, &made),
                     RP_ERR_ARG);
    ck_assert_uint_eq(made, 0);
    ck_assert_int_eq(rp_retime(open, 2, RP_KERNEL_LINEAR, in, 8, out, 16, &made), RP_OK);
    ck_assert_uint_eq(made, 16);
    /* the map was made for 8 frames */
    ck_assert_int_eq(rp_retime(known, 2, RP_KERNEL_LINEAR, in, 7, out, 32, &made),
                     RP_ERR_LENGTH);
    ck_assert_int_eq(rp_retime(known, 2, RP_KERNEL_LINEAR, in, 8, out, 32, &made), RP_OK);
    /* NULLs and bad counts */
    ck_assert_int_eq(rp_retime(NULL, 2, RP_KERNEL_LINEAR, in, 8, out, 32, &made), RP_ERR_ARG);
    ck_assert_int_eq(rp_retime(open, 2, RP_KERNEL_LINEAR, NULL, 8, out, 32, &made),
                     RP_ERR_ARG);
    ck_assert_int_eq(rp_retime(open, 2, RP_KERNEL_LINEAR, in, 8, NULL, 32, &made),
                     RP_ERR_ARG);
    ck_assert_int_eq(rp_retime(open, 2, RP_KERNEL_LINEAR, in, 8, out, 32, NULL), RP_ERR_ARG);
    ck_assert_int_eq(rp_retime(open, 0, RP_KERNEL_LINEAR, in, 8, out, 32, &made), RP_ERR_ARG);
    ck_assert_int_eq(rp_retime(open, 2, (rp_kernel)77, in, 8, out, 32, &made), RP_ERR_ARG);
    /* an empty input gives an empty output */
    ck_assert_int_eq(rp_retime(open, 2, RP_KERNEL_LINEAR, NULL, 0, NULL, 0, &made), RP_OK);
    ck_assert_uint_eq(made, 0);
    rp_map_free(known);
    rp_map_free(open);
}
END_TEST

int main(void)
{
    const tu_test tests[] = {
        { identity_is_bit_exact, 0 },
        { batch_equals_stream, 0 },
        { half_speed_doubles_the_clip, 0 },
        { keep_ends_keeps_the_poses, 0 },
        { bad_arguments, 0 }
    };
    return tu_main("batch", 120, TU_TESTS(tests));
}
