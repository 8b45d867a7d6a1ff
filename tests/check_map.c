/*
 * check_map.c - the time map (doc/DESIGN.md): lengths worked out by hand,
 * positions against the analytic inverse, the paper's regions for a curve
 * shaped like its Figure 3, the rescales.
 */
#include "expm1.h"
#include "time_map.h"
#include "testutil.h"

static rp_map *map_cfg(const char *text, rp_mode mode, long long frames,
                       rp_rescale rescale, long long length)
{
    rp_map_config cfg;
    rp_map *map;
    int err;
    rp_map_config_init(&cfg);
    cfg.mode = mode;
    cfg.rate = 100;
    cfg.frames = frames;
    cfg.rescale = rescale;
    cfg.length = length;
    map = rp_map_new(&cfg, &err);
    ck_assert_msg(map != NULL, "%s", rp_strerror(err));
    ck_assert_msg(rp_map_load_string(map, text, "t") == RP_OK, "%s", rp_map_error(map));
    return map;
}

static long long len_of(const char *text, long long frames)
{
    rp_map *map = map_cfg(text, RP_MODE_SOURCE, frames, RP_RESCALE_NONE, 0);
    long long m = rp_map_output_length(map, frames);
    rp_map_free(map);
    return m;
}

START_TEST(lengths_constant_speeds)
{
    /* M = floor(N / v + 1/2) */
    ck_assert_int_eq(len_of("0 1", 1000), 1000);
    ck_assert_int_eq(len_of("0 2", 1000), 500);
    ck_assert_int_eq(len_of("0 0.5", 1000), 2000);
    ck_assert_int_eq(len_of("0 3", 1000), 333);   /* 333.33 */
    ck_assert_int_eq(len_of("0 1.5", 1001), 667); /* 667.33 */
    ck_assert_int_eq(len_of("0 4", 1002), 251);   /* 250.5 rounds up */
    ck_assert_int_eq(len_of("0 0.25", 7), 28);
    ck_assert_int_eq(len_of("0 2", 1), 1);        /* 0.5 rounds up */
    ck_assert_int_eq(len_of("0 3", 1), 0);        /* 0.33 */
    ck_assert_int_eq(len_of("0 2", 0), 0);        /* N = 0 gives M = 0 */
}
END_TEST

START_TEST(lengths_ramps_steps_held_ends)
{
    /* ramp 1 -> 2 over the whole input: integral of 1000 du / (1000 + u)
     * = 1000 ln 2 = 693.147 */
    ck_assert_int_eq(len_of("0f 1\n1000f 2", 1000), 693);
    /* ramp 2 -> 1: the same area, mirrored */
    ck_assert_int_eq(len_of("0f 2\n1000f 1", 1000), 693);
    /* step at 500: 500 at v = 1, 500 at v = 2 -> 500 + 250 */
    ck_assert_int_eq(len_of("0f 1\n500f 1\n500f 2", 1000), 750);
    /* held ends: 200 at 1, ramp 1 -> 2 over 200 (200 ln 2 = 138.63), then
     * 600 held at 2 (300): 638.63 */
    ck_assert_int_eq(len_of("200f 1\n400f 2", 1000), 639);
    /* the same in seconds at 100 Hz and in percent of N = 1000 */
    ck_assert_int_eq(len_of("2 1\n4 2", 1000), 639);
    ck_assert_int_eq(len_of("20% 1\n40% 2", 1000), 639);
    /* breakpoints beyond the input: only [0, N) counts; v(1000) = 1.5,
     * ramp 1 -> 1.5 over 1000 at slope 1/2000: 2000 ln 1.5 = 810.93 */
    ck_assert_int_eq(len_of("0f 1\n2000f 2", 1000), 811);
    /* breakpoints before 0: v(0) = 1.5 on a ramp from v = 1 at -1000 */
    ck_assert_int_eq(len_of("-1000f 1\n0f 2", 1000), 500);
}
END_TEST

START_TEST(rescale_length_and_keep_ends)
{
    rp_map *map;
    int err;
    rp_map_config cfg;
    /* --length: tau(N) becomes M exactly */
    map = map_cfg("0f 1\n500f 1\n500f 2", RP_MODE_SOURCE, 1000, RP_RESCALE_LENGTH, 1234);
    ck_assert_int_eq(rp_map_output_length(map, 1000), 1234);
    ck_assert_double_eq_tol(rp_map_tau(map, 1000), 1234.0, 1e-9);
    ck_assert_double_eq_tol(rp_map_scale(map), 1234.0 / 750.0, 1e-15);
    ck_assert_double_eq_tol(rp_map_position(map, 1234.0), 1000.0, 1e-9);
    rp_map_free(map);
    /* --keep-ends at v = 2, N = 1000: tau(999) = 499.5, M = 500 + 1; output
     * frame 500 sits exactly on input frame 999 */
    map = map_cfg("0 2", RP_MODE_SOURCE, 1000, RP_RESCALE_KEEP_ENDS, 0);
    ck_assert_int_eq(rp_map_output_length(map, 1000), 501);
    ck_assert(rp_map_position(map, 0) == 0.0);
    ck_assert(rp_map_position(map, 500) == 999.0);
    ck_assert_double_eq_tol(rp_map_scale(map), 500.0 / 499.5, 1e-15);
    rp_map_free(map);
    /* --keep-ends with --length 301 */
    map = map_cfg("0f 1\n1000f 2", RP_MODE_SOURCE, 1000, RP_RESCALE_KEEP_ENDS, 301);
    ck_assert_int_eq(rp_map_output_length(map, 1000), 301);
    ck_assert(rp_map_position(map, 300) == 999.0);
    ck_assert_double_eq_tol(rp_map_tau(map, 999), 300.0, 1e-9);
    rp_map_free(map);
    /* v = 0.5 keep-ends: tau(N-1) = 2 (N - 1) exactly, M = 2N - 1 */
    map = map_cfg("0 0.5", RP_MODE_SOURCE, 100, RP_RESCALE_KEEP_ENDS, 0);
    ck_assert_int_eq(rp_map_output_length(map, 100), 199);
    ck_assert(rp_map_scale(map) == 1.0);
    rp_map_free(map);
    /* a rescale needs N */
    rp_map_config_init(&cfg);
    cfg.rescale = RP_RESCALE_LENGTH;
    cfg.length = 10;
    ck_assert(rp_map_new(&cfg, &err) == NULL);
    ck_assert_int_eq(err, RP_ERR_NEEDS_LENGTH);
    cfg.frames = 10;
    cfg.length = 0;
    ck_assert(rp_map_new(&cfg, &err) == NULL);
    ck_assert_int_eq(err, RP_ERR_ARG);
}
END_TEST

/* tau of a polygon velocity through (t[i], v[i]) (frames), held at its
 * ends, by the closed form on each piece in long double: the test's own. */
static long double ref_tau(const long double *t, const long double *v, int n, long double s)
{
    long double acc = 0;
    int i;
    if (s <= t[0])
        return s / v[0];
    acc = t[0] / v[0];
    for (i = 0; i + 1 < n && s > t[i]; i++) {
        long double b = s < t[i + 1] ? s : t[i + 1], L = t[i + 1] - t[i];
        long double m = L > 0 ? (v[i + 1] - v[i]) / L : 0, vb = v[i] + m * (b - t[i]);
        acc += fabsl(m) < 1e-18L ? (b - t[i]) / v[i] : logl(vb / v[i]) / m;
    }
    if (s > t[n - 1])
        acc += (s - t[n - 1]) / v[n - 1];
    return acc;
}

/* Companion times: label times through the map, within 1e-9 of the test's
 * own tau, back through the inverse, in frames and seconds, with rescales
 * and in paper mode (the inverse of the map's own positions). */
START_TEST(companion_times)
{
    static const long double t[4] = { 0, 200, 500, 800 }, v[4] = { 1, 2, 0.5, 0.5 };
    const char *text = "0f 1\n200f 2\n500f 0.5\n800f 0.5\n";
    double s[7] = { 0, 12.5, 199.99, 250, 640.25, 999, 1500 }, o[7], back[7], sec[7];
    rp_map *map = map_cfg(text, RP_MODE_SOURCE, 1000, RP_RESCALE_NONE, 0);
    int i, mode, rescale;
    ck_assert_int_eq(rp_map_to_output(map, s, 7, o, RP_UNIT_FRAMES), RP_OK);
    for (i = 0; i < 7; i++)
        ck_assert_msg(fabsl((long double)o[i] - ref_tau(t, v, 4, s[i])) < 1e-9L,
                      "tau(%g) = %.12g, expected %.12Lg", s[i], o[i], ref_tau(t, v, 4, s[i]));
    /* seconds at the config's 100 Hz: the same numbers / 100 */
    for (i = 0; i < 7; i++)
        sec[i] = s[i] / 100;
    ck_assert_int_eq(rp_map_to_output(map, sec, 7, sec, RP_UNIT_SECONDS), RP_OK);
    for (i = 0; i < 7; i++)
        ck_assert_double_eq_tol(sec[i] * 100, o[i], 1e-9);
    /* before the start: the first velocity held */
    s[0] = -10;
    ck_assert_int_eq(rp_map_to_output(map, s, 1, o, RP_UNIT_FRAMES), RP_OK);
    ck_assert_double_eq_tol(o[0], -10.0, 1e-12);
    rp_map_free(map);
    /* every mode and rescale: back through the inverse within 1e-9 frames */
    for (mode = 0; mode < 2; mode++)
        for (rescale = 0; rescale < 3; rescale++) {
            double in[6] = { -3, 0, 17.25, 333.333, 777, 1000 };
            map = map_cfg(text, mode ? RP_MODE_PAPER : RP_MODE_SOURCE, 1000,
                          (rp_rescale)rescale, rescale == 1 ? 1234 : 0);
            ck_assert_int_eq(rp_map_to_output(map, in, 6, o, RP_UNIT_FRAMES), RP_OK);
            ck_assert_int_eq(rp_map_to_source(map, o, 6, back, RP_UNIT_FRAMES), RP_OK);
            for (i = 0; i < 6; i++)
                ck_assert_msg(fabs(back[i] - in[i]) < 1e-9, "mode %d rescale %d: %g -> %g -> %g",
                              mode, rescale, in[i], o[i], back[i]);
            /* the output length is where the input's end lands */
            if (rescale != 2)
                ck_assert_int_eq((long long)floor(o[5] + 0.5), rp_map_output_length(map, 1000));
            rp_map_free(map);
        }
    /* errors: nothing written */
    map = map_cfg(text, RP_MODE_SOURCE, 1000, RP_RESCALE_NONE, 0);
    s[0] = NAN;
    o[0] = 42;
    ck_assert_int_eq(rp_map_to_output(map, s, 1, o, RP_UNIT_FRAMES), RP_ERR_VALUE);
    ck_assert(o[0] == 42);
    ck_assert_int_eq(rp_map_to_source(map, NULL, 1, o, RP_UNIT_FRAMES), RP_ERR_ARG);
    ck_assert_int_eq(rp_map_to_output(map, s, 0, o, (rp_unit)7), RP_ERR_ARG);
    rp_map_free(map);
    {
        rp_map_config cfg;
        int err;
        double x = 1;
        rp_map_config_init(&cfg);
        map = rp_map_new(&cfg, &err);
        ck_assert_int_eq(rp_map_to_output(map, &x, 1, &x, RP_UNIT_SECONDS), RP_ERR_NEEDS_RATE);
        rp_map_free(map);
    }
}
END_TEST

/* The last breakpoint in source frames, units resolved, before a rescale:
 * a host says "past the end" with it. */
START_TEST(last_breakpoint)
{
    rp_map_config cfg;
    int err;
    rp_map *map = map_cfg("0 1\n50% 2\n", RP_MODE_SOURCE, 300, RP_RESCALE_NONE, 0);
    ck_assert(rp_map_last_breakpoint(map) == 150.0);
    rp_map_free(map);
    map = map_cfg("0 1\n1.5 2\n2s 0.5\n", RP_MODE_SOURCE, 100, RP_RESCALE_LENGTH, 7);
    ck_assert(rp_map_last_breakpoint(map) == 200.0);  /* 2 s at 100 Hz, past N */
    {
        /* the breakpoints, units resolved; a failed load changes nothing */
        double t[8], v[8];
        size_t n = rp_map_breakpoints(map, t, v, 8), i;
        ck_assert_uint_gt(n, 1);
        ck_assert(t[n - 1] == 200.0);
        for (i = 1; i < n; i++)
            ck_assert(t[i] >= t[i - 1] && v[i] > 0);
        ck_assert_int_ne(rp_map_load_string(map, "0 1\n9 x\n", "bad"), RP_OK);
        ck_assert_uint_eq(rp_map_breakpoints(map, NULL, NULL, 0), n);
        ck_assert(rp_map_last_breakpoint(map) == 200.0);
        ck_assert_uint_eq(rp_map_breakpoints(NULL, t, v, 8), 0);
    }
    rp_map_free(map);
    rp_map_config_init(&cfg);
    map = rp_map_new(&cfg, &err);
    ck_assert(rp_map_last_breakpoint(map) == 0.0);     /* the identity, one point at 0 */
    rp_map_free(map);
    ck_assert(isnan(rp_map_last_breakpoint(NULL)));
}
END_TEST

START_TEST(config_errors)
{
    rp_map_config cfg;
    int err;
    rp_map_config_init(&cfg);
    cfg.curve = (rp_curve)7;
    ck_assert(rp_map_new(&cfg, &err) == NULL);
    ck_assert_int_eq(err, RP_ERR_ARG);
    rp_map_config_init(&cfg);
    cfg.rate = -1;
    ck_assert(rp_map_new(&cfg, &err) == NULL);
    ck_assert_int_eq(err, RP_ERR_ARG);
    rp_map_config_init(&cfg);
    cfg.struct_size = 8;
    ck_assert(rp_map_new(&cfg, &err) == NULL);
    ck_assert(rp_map_new(NULL, NULL) == NULL);
    rp_map_free(NULL);
    /* a new map is the identity */
    rp_map_config_init(&cfg);
    {
        rp_map *map = rp_map_new(&cfg, &err);
        ck_assert(map != NULL && err == RP_OK);
        ck_assert(rp_map_position(map, 12345.0) == 12345.0);
        ck_assert_int_eq(rp_map_output_length(map, 77), 77);
        rp_map_free(map);
    }
}
END_TEST

/* Analytic inverse of a ramp v(s) = v0 + g s on [0, L] then held at
 * v1 = v0 + g L, in long double: p(k) = (v0/g) expm1(g k) on the ramp. */
static long double ref_position(long double v0, long double v1, long double L, long double k)
{
    long double g = (v1 - v0) / L;
    long double T = logl(v1 / v0) / g;
    if (k <= T)
        return v0 / g * expm1l(g * k);
    return L + v1 * (k - T);
}

START_TEST(positions_match_analytic_inverse)
{
    /* a ramp 0.5 -> 3 over the first million frames, then held at 3 */
    rp_map *map = map_cfg("0f 0.5\n1000000f 3", RP_MODE_SOURCE, -1, RP_RESCALE_NONE, 0);
    double worst = 0;
    long long k;
    double T = rp_map_tau(map, 1e6);
    ck_assert_double_eq_tol(T, (double)(1e6L / 2.5L * logl(6.0L)), 1e-8);
    for (k = 0; k <= 1000000; k += 997) {
        double p = rp_map_position(map, (double)k);
        double e = fabs(p - (double)ref_position(0.5L, 3.0L, 1e6L, (long double)k));
        if (e > worst)
            worst = e;
        /* tau is p's inverse */
        ck_assert_double_eq_tol(rp_map_tau(map, p), (double)k, 1e-9 * (1 + (double)k) );
    }
    ck_assert_msg(worst < 1e-9, "worst error %g frames", worst);
    /* the run evaluation the stream uses (a vector loop on ramps) too */
    {
        static double p[4096], h[4096];
        long long k0;
        worst = 0;
        for (k0 = 0; k0 < 900000; k0 += 99991) {
            size_t i;
            rp_map_positions(map, k0, 4096, p, h);
            for (i = 0; i < 4096; i++) {
                double e = fabs(p[i] - (double)ref_position(0.5L, 3.0L, 1e6L,
                                                            (long double)(k0 + (long long)i)));
                if (e > worst)
                    worst = e;
            }
        }
        ck_assert_msg(worst < 1e-9, "runs: worst error %g frames", worst);
    }
    /* far out, near 1e10: within a few ulps of p, no error growing with k */
    for (k = 9999999000LL; k < 10000000000LL + 1000; k += 37) {
        double p = rp_map_position(map, (double)k);
        long double r = ref_position(0.5L, 3.0L, 1e6L, (long double)k);
        double ulp = nextafter(p, INFINITY) - p;
        ck_assert_msg(fabsl((long double)p - r) <= 4 * ulp, "k %lld: error %Lg, ulp %g", k,
                      fabsl((long double)p - r), ulp);
    }
    rp_map_free(map);
}
END_TEST

/* expm1.h's exponential against long double expm1l: within 2.5 ulps over
 * the reduction's ranges, tiny arguments, and out to its limit. */
START_TEST(expm1_is_accurate)
{
    uint64_t seed = 12345;
    double worst = 0, at = 0;
    int i;
    for (i = 0; i < 400000; i++) {
        double u = 2 * tu_uniform(&seed) - 1, y, got, ulp;
        long double want;
        switch (i % 4) {
        case 0: y = 0.8 * u; break;                           /* n = -1, 0, 1 */
        case 1: y = 40 * u; break;
        case 2: y = ldexp(u, -(int)(tu_rand(&seed) % 80)); break; /* tiny */
        default: y = RPI_EXPM1_MAX * u; break;
        }
        got = rpi_expm1(y);
        want = expm1l((long double)y);
        ulp = nextafter(fabs((double)want), INFINITY) - fabs((double)want);
        if ((double)(fabsl((long double)got - want) / ulp) > worst) {
            worst = (double)(fabsl((long double)got - want) / ulp);
            at = y;
        }
    }
    ck_assert_msg(worst <= 2.5, "worst %.2f ulp at y = %.17g", worst, at);
    ck_assert(rpi_expm1(0.0) == 0.0);
    ck_assert(rpi_expm1(1000.0) == expm1(1000.0)); /* beyond the limit: libm's */
}
END_TEST

START_TEST(positions_batch_equals_single)
{
    rp_map *map = map_cfg("0f 1\n100f 2\n200f 2\n300f 0.5\n400f 0.5\n500f 1", RP_MODE_SOURCE,
                          -1, RP_RESCALE_NONE, 0);
    double p[300], h[300];
    size_t i;
    rp_map_positions(map, 100, 300, p, h);
    for (i = 0; i < 300; i++) {
        double k = 100.0 + (double)i;
        ck_assert(p[i] == rp_map_position(map, k));
        ck_assert(h[i] == rp_map_step(map, k));
        /* in source mode h(k) = v(p(k)) */
        ck_assert_double_eq_tol(h[i], rp_map_velocity(map, p[i]), 1e-12);
    }
    rp_map_free(map);
    /* gentle ramps take the anchored exponential (map.c): runs that start
     * between anchors, and single positions, give the same values */
    map = map_cfg("0f 1\n100000f 2\n200000f 0.7", RP_MODE_SOURCE, -1, RP_RESCALE_NONE, 0);
    {
        const long long starts[] = { 0, 17, 31, 32, 50001, 99990, 140007 };
        size_t si;
        for (si = 0; si < sizeof starts / sizeof starts[0]; si++) {
            rp_map_positions(map, starts[si], 300, p, h);
            for (i = 0; i < 300; i++) {
                double k = (double)(starts[si] + (long long)i);
                ck_assert_msg(p[i] == rp_map_position(map, k), "k = %.0f", k);
                ck_assert(h[i] == rp_map_step(map, k));
            }
        }
    }
    rp_map_free(map);
}
END_TEST

/* Every copy of the map's loops (map_loops_core.h: plain, and AVX2 where
 * the CPU has it) gives the same positions and steps, bit for bit: flat
 * pieces, anchored ramps, steep ramps, a rescale. */
START_TEST(loop_copies_agree)
{
    static const char *maps[] = { "0f 1\n100f 2\n200f 2\n300f 0.5\n400f 0.5\n500f 1",
                                  "0f 1\n100000f 2\n200000f 0.7", "0f 0.01\n50f 40\n90f 3" };
    double p0[4000], h0[4000], p1[4000], h1[4000];
    size_t mi;
    int level;
    for (mi = 0; mi < sizeof maps / sizeof maps[0]; mi++) {
        rp_map *map = map_cfg(maps[mi], RP_MODE_SOURCE, 150000, mi == 2 ? RP_RESCALE_LENGTH
                                                                        : RP_RESCALE_NONE, 7777);
        ck_assert_int_eq(rpi_map_use_simd(map, RPI_SIMD_NONE), RPI_SIMD_NONE);
        rp_map_positions(map, 13, 4000, p0, h0);
        for (level = RPI_SIMD_AVX2; level <= RPI_SIMD_AVX512; level++) {
            rpi_map_use_simd(map, level);
            rp_map_positions(map, 13, 4000, p1, h1);
            ck_assert_msg(memcmp(p0, p1, sizeof p0) == 0 && memcmp(h0, h1, sizeof h0) == 0,
                          "map %zu: copy %d differs", mi, level);
        }
        rp_map_free(map);
    }
}
END_TEST

START_TEST(identity_is_exact)
{
    /* several breakpoints that all say 1 still give p(k) = k exactly */
    rp_map *map = map_cfg("0 1\n0.37 1\n25% 1\n25% 1\n777.7f 1", RP_MODE_SOURCE, 997,
                          RP_RESCALE_NONE, 0);
    long long k;
    for (k = 0; k < 2000; k++) {
        ck_assert(rp_map_position(map, (double)k) == (double)k);
        ck_assert(rp_map_step(map, (double)k) == 1.0);
    }
    ck_assert_int_eq(rp_map_output_length(map, 997), 997);
    rp_map_free(map);
}
END_TEST

/* The paper's Figure 3: flat at 1, a ramp up to 2, flat at 2, a ramp down
 * to 0.5, flat at 0.5, a ramp back to 1, flat at 1: seven regions of 100
 * frames each, N = 700. By hand, for a ramp va -> vb over L frames:
 *   delta_c = L, delta_n = (va + vb) L / 2, delta_r = 2 / (va + vb),
 *   paper span = L delta_r, source span = L ln(vb/va) / (vb - va). */
static const char *FIG3 = "0f 1\n100f 1\n200f 2\n300f 2\n400f 0.5\n500f 0.5\n600f 1\n700f 1\n";

START_TEST(paper_regions_fig3)
{
    const double dn[7] = { 100, 150, 200, 125, 50, 75, 100 };
    const double dr[7] = { 1, 2.0 / 3, 0.5, 0.8, 2, 4.0 / 3, 1 };
    const double paper[7] = { 100, 200.0 / 3, 50, 80, 200, 400.0 / 3, 100 };
    const double src[7] = { 100, 100 * 0.69314718055994531, 50, 100 / 1.5 * 1.3862943611198906,
                            200, 200 * 0.69314718055994531, 100 };
    rp_map *pm = map_cfg(FIG3, RP_MODE_PAPER, 700, RP_RESCALE_NONE, 0);
    rp_map *sm = map_cfg(FIG3, RP_MODE_SOURCE, 700, RP_RESCALE_NONE, 0);
    double t_paper = 0, t_src = 0;
    size_t i;
    ck_assert_uint_eq(rp_map_region_count(pm), 7);
    ck_assert_uint_eq(rp_map_region_count(sm), 7);
    for (i = 0; i < 7; i++) {
        rp_region r, rs;
        ck_assert_int_eq(rp_map_region(pm, i, &r), RP_OK);
        ck_assert_int_eq(rp_map_region(sm, i, &rs), RP_OK);
        ck_assert(r.start == 100.0 * (double)i && r.end == 100.0 * (double)(i + 1));
        ck_assert_int_eq(r.frames_in, 100);
        ck_assert_double_eq_tol(r.delta_c, 100, 1e-12);
        ck_assert_double_eq_tol(r.delta_n, dn[i], 1e-12);
        ck_assert_double_eq_tol(r.delta_r, dr[i], 1e-12);
        ck_assert_double_eq_tol(r.out_paper, paper[i], 1e-10);
        ck_assert_double_eq_tol(r.out_source, src[i], 1e-10);
        ck_assert_double_eq_tol(r.out_frames, paper[i], 1e-10);  /* paper mode */
        ck_assert_double_eq_tol(rs.out_frames, src[i], 1e-10);   /* source mode */
        /* region bounds map onto the cumulated spans */
        ck_assert_double_eq_tol(rp_map_tau(pm, r.start), t_paper, 1e-9);
        ck_assert_double_eq_tol(rp_map_position(pm, t_paper), r.start, 1e-9);
        ck_assert_double_eq_tol(rp_map_tau(sm, r.start), t_src, 1e-9);
        t_paper += paper[i];
        t_src += src[i];
    }
    ck_assert_int_eq(rp_map_region(pm, 7, &(rp_region){ 0 }), RP_ERR_ARG);
    /* totals: paper 730 exactly; source 750.36 */
    ck_assert_int_eq(rp_map_output_length(pm, 700), 730);
    ck_assert_int_eq(rp_map_output_length(sm, 700), 750);
    /* inside region 2 the paper mode keeps the source density stretched:
     * at paper offset u, source-rule time t = u * src/paper, p = 100 +
     * 100 expm1(t / 100) */
    {
        double u = 30, t = u * src[1] / paper[1];
        ck_assert_double_eq_tol(rp_map_position(pm, 100 + u), 100 + 100 * expm1(t / 100), 1e-9);
    }
    /* where v is flat both modes agree: region 5 (v = 0.5) */
    ck_assert_double_eq_tol(rp_map_position(pm, 296.6666666666667 + 50) -
                            rp_map_position(pm, 296.6666666666667), 25.0, 1e-9);
    rp_map_free(pm);
    rp_map_free(sm);
}
END_TEST

START_TEST(regions_held_ends_and_unknown_length)
{
    rp_map *map = map_cfg("200f 1\n400f 2", RP_MODE_SOURCE, 1000, RP_RESCALE_NONE, 0);
    rp_region r;
    ck_assert_uint_eq(rp_map_region_count(map), 3);
    rp_map_region(map, 0, &r);
    ck_assert(r.start == 0 && r.end == 200);
    rp_map_region(map, 2, &r);
    ck_assert(r.start == 400 && r.end == 1000 && r.frames_in == 600);
    ck_assert_double_eq_tol(r.out_frames, 300, 1e-12);
    rp_map_free(map);
    /* unknown N: the last region is open */
    map = map_cfg("200f 1\n400f 2", RP_MODE_SOURCE, -1, RP_RESCALE_NONE, 0);
    ck_assert_uint_eq(rp_map_region_count(map), 3);
    rp_map_region(map, 2, &r);
    ck_assert(r.start == 400 && isinf(r.end) && r.frames_in == -1);
    ck_assert_double_eq_tol(r.delta_r, 0.5, 1e-15);
    rp_map_free(map);
    /* fractional bounds: frames_in counts the sample instants inside */
    map = map_cfg("0f 1\n10.5f 1\n10.5f 2", RP_MODE_SOURCE, 20, RP_RESCALE_NONE, 0);
    rp_map_region(map, 0, &r);
    ck_assert_int_eq(r.frames_in, 11); /* 0..10 */
    rp_map_region(map, 1, &r);
    ck_assert_int_eq(r.frames_in, 9);  /* 11..19 */
    rp_map_free(map);
}
END_TEST

/* rp_map_set_output_rate: output frame k at k / out_rate s is the input-
 * rate map's frame k * rate / out_rate, its step scaled alike, the length
 * the input-rate map's tau(N) times out_rate / rate, rounded; a given
 * length is in the new frames; output mode is refused. */
START_TEST(output_rate)
{
    static const char *vels[] = { "0 4", "0 1\n20% 0.5\n60% 2\n100% 1.3\n" };
    size_t v;
    for (v = 0; v < 2; v++) {
        rp_map_config cfg;
        rp_map *base, *fast;
        int err;
        long long k, M;
        double T;
        rp_map_config_init(&cfg);
        cfg.rate = 120;
        cfg.frames = 994;
        base = tu_map_cfg(&cfg, vels[v]);
        fast = rp_map_new(&cfg, &err);
        ck_assert_int_eq(rp_map_set_output_rate(fast, 30), RP_OK);
        ck_assert_int_eq(rp_map_load_string(fast, vels[v], "v"), RP_OK);
        T = rp_map_tau(base, 994.0);
        M = rp_map_output_length(fast, 994);
        ck_assert_int_eq(M, (long long)floor(T * 0.25 + 0.5));
        for (k = 0; k < M; k++) {
            double p = rp_map_position(fast, (double)k), want = rp_map_position(base, 4.0 * k);
            ck_assert_msg(fabs(p - want) < 1e-9 * (1 + want), "%zu k %lld: %.12f vs %.12f", v, k,
                          p, want);
            ck_assert(fabs(rp_map_step(fast, (double)k) - 4 * rp_map_step(base, 4.0 * k)) < 1e-9);
        }
        rp_map_free(base);
        rp_map_free(fast);
    }
    {
        rp_map *out = tu_map("0 1", RP_MODE_OUTPUT, 120, 994);
        rp_map *norate = tu_map("0f 1", RP_MODE_SOURCE, 0, 994);
        ck_assert_int_eq(rp_map_set_output_rate(out, 30), RP_ERR_VALUE);
        ck_assert_int_eq(rp_map_set_output_rate(norate, 30), RP_ERR_NEEDS_RATE);
        rp_map_free(out);
        rp_map_free(norate);
    }
}
END_TEST

int main(void)
{
    const tu_test tests[] = {
        { lengths_constant_speeds, 0 },
        { expm1_is_accurate, 0 },
        { lengths_ramps_steps_held_ends, 0 },
        { rescale_length_and_keep_ends, 0 },
        { config_errors, 0 },
        { last_breakpoint, 0 },
        { companion_times, 0 },
        { positions_match_analytic_inverse, 0 },
        { positions_batch_equals_single, 0 },
        { loop_copies_agree, 0 },
        { identity_is_exact, 0 },
        { paper_regions_fig3, 0 },
        { regions_held_ends_and_unknown_length, 0 },
        { output_rate, 0 }
    };
    return tu_main("map", 60, TU_TESTS(tests));
}
