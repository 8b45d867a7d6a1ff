/*
 * check_warp.c - warp keys (rp_map_load_warp_*, rp_map_set_warp;
 * lib/map/map_warp.c): the positions against the test's own models (a
 * straight line and a monotone cubic between keys), the last key the last
 * frame, holds and reverses, no overshoot, a --map table replayed bit for
 * bit (positions, steps, samples), the units, the errors.
 */
#include "time_map.h"
#include "testutil.h"

#define RATE 100.0

static rp_map *warp(const char *keys, rp_curve curve, long long n)
{
    rp_map_config cfg;
    rp_map *map;
    int err, rc;
    rp_map_config_init(&cfg);
    cfg.mode = RP_MODE_OUTPUT;
    cfg.curve = curve;
    cfg.rate = RATE;
    cfg.frames = n;
    map = rp_map_new(&cfg, &err);
    ck_assert(map != NULL);
    rc = rp_map_load_warp_string(map, keys, "w");
    ck_assert_msg(rc == RP_OK, "warp: %s", rp_map_error(map));
    return map;
}

/* The test's own models: the key interval of output frame k, a straight
 * line, and Fritsch-Carlson's monotone Hermite cubic (weighted harmonic
 * mean slopes inside a rise or fall, 0 at a turn, the secant at the two
 * ends). */
static size_t interval(const double *t, size_t n, double k)
{
    size_t j = 0;
    while (j + 2 < n && k >= t[j + 1])
        j++;
    return j;
}

static double model_slope(const double *t, const double *s, size_t n, size_t j)
{
    double d0, d1, h0, h1;
    if (j == 0 || j == n - 1)
        return j == 0 ? (s[1] - s[0]) / (t[1] - t[0]) : (s[n - 1] - s[n - 2]) / (t[n - 1] - t[n - 2]);
    h0 = t[j] - t[j - 1], h1 = t[j + 1] - t[j];
    d0 = (s[j] - s[j - 1]) / h0, d1 = (s[j + 1] - s[j]) / h1;
    if (d0 * d1 <= 0)
        return 0;
    return 3 * (h0 + h1) / ((2 * h1 + h0) / d0 + (h1 + 2 * h0) / d1);
}

static double model(const double *t, const double *s, size_t n, double k, int smooth)
{
    size_t j;
    double H, u, m0, m1, x;
    if (k <= t[0])
        return s[0];
    if (k >= t[n - 1])
        return s[n - 1];
    j = interval(t, n, k);
    H = t[j + 1] - t[j];
    x = (k - t[j]) / H;
    if (!smooth)
        return s[j] + x * (s[j + 1] - s[j]);
    m0 = model_slope(t, s, n, j) * H;
    m1 = model_slope(t, s, n, j + 1) * H;
    u = 1 - x;
    /* the Hermite basis */
    return s[j] * (1 + 2 * x) * u * u + m0 * x * u * u + s[j + 1] * x * x * (3 - 2 * x) -
           m1 * x * x * u;
}

START_TEST(positions_are_the_models)
{
    /* output s -> source s at 100 Hz: a rise, a hold, a fall, a rise */
    static const double t[] = { 0, 150, 230, 400, 520 }, s[] = { 0, 400, 400, 90, 300 };
    const char *keys = "0 0\n150f 400f\n230f 400f\n400f 90f\n520f 300f\n";
    int smooth;
    for (smooth = 0; smooth < 2; smooth++) {
        rp_map *map = warp(keys, smooth ? RP_CURVE_SMOOTH : RP_CURVE_LINEAR, 1000);
        long long k, M = rp_map_output_length(map, 1000);
        ck_assert_int_eq(M, 521);   /* the last key is the last frame */
        for (k = 0; k < M; k++) {
            double p = rp_map_position(map, (double)k), want = model(t, s, 5, (double)k, smooth);
            size_t j = interval(t, 5, (double)k);
            ck_assert_msg(fabs(p - want) < 1e-9, "smooth %d k %lld: %.12f, want %.12f", smooth,
                          k, p, want);
            /* no overshoot: between its two keys' source frames */
            ck_assert(p >= fmin(s[j], s[j + 1]) - 1e-9 && p <= fmax(s[j], s[j + 1]) + 1e-9);
        }
        for (k = 0; k < 5; k++)   /* on a key: its source frame, exactly */
            ck_assert(rp_map_position(map, t[k]) == s[k]);
        for (k = 151; k < 230; k++)   /* the hold */
            ck_assert(rp_map_step(map, (double)k) == 0.0);
        ck_assert(rp_map_step(map, 300.0) < 0.0);   /* the fall plays backwards */
        rp_map_free(map);
    }
}
END_TEST

/* A map's --map table (k, p, h at %.17g, under its header) read back as
 * keys gives its positions and steps bit for bit inside the input, and so
 * the samples of a kernel of one stage (the sinc kernels' two stages also
 * choose their filters by the map's constant pieces, which a table does
 * not carry: doc/DESIGN.md, "Two stages"). */
START_TEST(map_table_replays)
{
    const long long n = 3000;
    rp_map *src = tu_map("0 1\n20% 0.4\n50% 2.5\n80% 0.7\n", RP_MODE_SOURCE, RATE, n);
    long long M = rp_map_output_length(src, n), k;
    size_t len = 0, cap = (size_t)M * 80 + 64, inside = (size_t)M;
    char *text = malloc(cap);
    double *p = malloc((size_t)M * sizeof *p), *h = malloc((size_t)M * sizeof *h);
    rp_map *w;
    len += (size_t)snprintf(text, cap, "k,position,step\n");
    rp_map_positions(src, 0, (size_t)M, p, h);
    for (k = 0; k < M; k++)
        len += (size_t)snprintf(text + len, cap - len, "%lld,%.17g,%.17g\n", k, p[k], h[k]);
    w = warp(text, RP_CURVE_LINEAR, n);
    ck_assert_int_eq(rp_map_output_length(w, n), M);
    /* inside the input, bit for bit; past its end (a source-mode run's
     * last frame may reach past N-1) a warp holds the last frame, as
     * output mode does */
    for (k = 0; k < M; k++) {
        double pw = rp_map_position(w, (double)k), hw = rp_map_step(w, (double)k);
        if (p[k] <= (double)(n - 1)) {
            ck_assert_msg(pw == p[k], "k %lld: %.17g vs %.17g", k, pw, p[k]);
            ck_assert(hw == h[k]);
        } else {
            ck_assert(pw == (double)(n - 1) && hw == 0.0);
            inside = (size_t)k < inside ? (size_t)k : inside;
        }
    }
    {
        /* the samples: the stream's over the curve, the renderer's over
         * the keys */
        double *x = malloc((size_t)n * sizeof *x), *a = malloc((size_t)M * sizeof *a);
        double *b = malloc((size_t)M * sizeof *b);
        size_t made;
        uint64_t seed = 5;
        for (k = 0; k < n; k++)
            x[k] = tu_uniform(&seed) - 0.5;
        ck_assert_int_eq(rp_retime_double(src, 1, RP_KERNEL_LANCZOS3, x, (size_t)n, a, (size_t)M,
                                          &made), RP_OK);
        ck_assert_int_eq(rp_retime_double(w, 1, RP_KERNEL_LANCZOS3, x, (size_t)n, b, (size_t)M,
                                          &made), RP_OK);
        ck_assert(memcmp(a, b, inside * sizeof *a) == 0);
        free(x);
        free(a);
        free(b);
    }
    free(text);
    free(p);
    free(h);
    rp_map_free(src);
    rp_map_free(w);
}
END_TEST

/* Units as the velocity file takes them: seconds, ms, frames, % and end-
 * of the input for source times, clock times; arrays in frames. */
START_TEST(units_and_arrays)
{
    static const char *same[] = { "0 0\n2 5\n", "0f 0f\n200f 500f\n", "0 0%\n2000ms 50%\n",
                                  "0:00 0\n0:02 end-5s\n" };
    static const double t[] = { 0, 200 }, s[] = { 0, 500 };
    size_t i;
    rp_map_config cfg;
    rp_map *a;
    int err;
    for (i = 0; i < sizeof same / sizeof same[0]; i++) {
        rp_map *m = warp(same[i], RP_CURVE_LINEAR, 1000);
        ck_assert_msg(rp_map_position(m, 100.0) == 250.0, "%s", same[i]);
        ck_assert_int_eq(rp_map_output_length(m, 1000), 201);
        rp_map_free(m);
    }
    rp_map_config_init(&cfg);
    cfg.mode = RP_MODE_OUTPUT;
    cfg.rate = RATE;
    cfg.frames = 1000;
    a = rp_map_new(&cfg, &err);
    ck_assert_int_eq(rp_map_set_warp(a, t, s, 2), RP_OK);
    ck_assert(rp_map_position(a, 100.0) == 250.0);
    rp_map_free(a);
}
END_TEST

START_TEST(errors)
{
    rp_map *src = tu_map("0 1", RP_MODE_SOURCE, RATE, 1000);
    rp_map *out = tu_map("0 1", RP_MODE_OUTPUT, RATE, 1000);
    ck_assert_int_eq(rp_map_load_warp_string(src, "0 0\n1 1\n", "w"), RP_ERR_ARG);
    ck_assert_str_eq(rp_map_error(src), "w: warp keys make an output-mode map: create it in output mode");
    ck_assert_int_eq(rp_map_load_warp_string(out, "0 0\n1 1\n1 2\n", "w"), RP_ERR_VALUE);
    ck_assert_str_eq(rp_map_error(out), "w:3: output time 1 is not after the key before (1): a "
                                        "warp's output times rise (a hold is two keys of one "
                                        "source time)");
    ck_assert_int_eq(rp_map_load_warp_string(out, "0 0\n1\n", "w"), RP_ERR_SYNTAX);
    ck_assert_str_eq(rp_map_error(out), "w:2: missing source time after output time '1'");
    ck_assert_int_eq(rp_map_load_warp_string(out, "-1 0\n1 1\n", "w"), RP_ERR_VALUE);
    ck_assert_int_eq(rp_map_load_warp_string(out, "0 0\n1 x\n", "w"), RP_ERR_SYNTAX);
    ck_assert_int_eq(rp_map_load_warp_string(out, "", "w"), RP_ERR_SYNTAX);
    ck_assert_str_eq(rp_map_error(out), "w: no keys (expected lines of OUTPUT_TIME SOURCE_TIME)");
    /* a failed load leaves the map as it was: v = 1 */
    ck_assert(rp_map_position(out, 10.0) == 10.0);
    /* a slope is a velocity: past 1e6 source frames an output frame it is
     * refused where the key is (an unbounded kernel width otherwise) */
    ck_assert_int_eq(rp_map_load_warp_string(out, "0f 0f\n1f 1000000f\n", "w"), RP_OK);
    ck_assert_int_eq(rp_map_load_warp_string(out, "0f 0f\n1f 1000001f\n", "w"), RP_ERR_VALUE);
    ck_assert_str_eq(rp_map_error(out), "w:2: the warp's slope 1e+06 source frames an output "
                                        "frame is out of range (a velocity: it must be in "
                                        "[-1e6, 1e6])");
    ck_assert_int_eq(rp_map_load_warp_string(out, "0 0\n0.5 0\n0.500000001 0.9\n1 1\n", "w"),
                     RP_ERR_VALUE);
    ck_assert(strncmp(rp_map_error(out), "w:3: the warp's slope", 21) == 0);
    ck_assert_int_eq(rp_map_load_warp_string(out, "0f 5000000f\n2f 0f\n", "w"), RP_ERR_VALUE);
    ck_assert_int_eq(rp_map_load_warp_string(out, "k,position,step\n0,0,2e6\n1,1,1\n", "w"),
                     RP_ERR_VALUE);
    {
        static const double t[] = { 0, 1e-12 * RATE }, s[] = { 0, RATE };
        ck_assert_int_eq(rp_map_set_warp(out, t, s, 2), RP_ERR_VALUE);
    }
    rp_map_free(src);
    rp_map_free(out);
}
END_TEST

int main(void)
{
    const tu_test tests[] = {
        { positions_are_the_models, 0 },
        { map_table_replays, 0 },
        { units_and_arrays, 0 },
        { errors, 0 }
    };
    return tu_main("warp", 300, TU_TESTS(tests));
}
