/*
 * check_smooth.c - the smooth curve (--curve smooth): the monotone cubic
 * against a PCHIP written here in long double, tau and positions against
 * a long-double quadrature (1e-9 frames, out to a million frames), the
 * shape (bounded, steps kept), block invariance, the region table, paper
 * and output mode on it.
 */
#include "testutil.h"

/* a curve with rises, falls, a flat stretch, a step and an extremum */
static const char *CURVE = "0f 1\n1000f 2.5\n3000f 0.4\n5000f 0.4\n5000f 1.5\n9000f 3\n"
                           "12000f 0.7\n";
#define NPT 7
static const long double PT[NPT] = { 0, 1000, 3000, 5000, 5000, 9000, 12000 };
static const long double PV[NPT] = { 1, 2.5, 0.4, 0.4, 1.5, 3, 0.7 };

/* ---- the reference, written from the definition ---------------------- */

/* slope at point j of a run [f, l] (runs end at steps), Fritsch-Butland */
static long double ref_slope(int f, int l, int j)
{
    long double h0, h1, d0, d1, w1, w2;
    if (j == f || j == l)
        return 0;
    h0 = PT[j] - PT[j - 1];
    h1 = PT[j + 1] - PT[j];
    d0 = (PV[j] - PV[j - 1]) / h0;
    d1 = (PV[j + 1] - PV[j]) / h1;
    if (d0 * d1 <= 0)
        return 0;
    w1 = 2 * h1 + h0;
    w2 = h1 + 2 * h0;
    return (w1 + w2) / (w1 / d0 + w2 / d1);
}

/* v on interval j (PT[j] .. PT[j+1]), its ends included */
static long double ref_v_in(int j, long double s)
{
    int f, l;
    long double h, x, t, s0, s1;
    f = j;
    while (f > 0 && PT[f - 1] != PT[f])
        f--;
    l = j + 1;
    while (l + 1 < NPT && PT[l + 1] != PT[l])
        l++;
    h = PT[j + 1] - PT[j];
    x = s - PT[j];
    t = x / h;
    s0 = ref_slope(f, l, j);
    s1 = ref_slope(f, l, j + 1);
    /* the Hermite basis, as a textbook writes it */
    return (2 * t * t * t - 3 * t * t + 1) * PV[j] + (t * t * t - 2 * t * t + t) * h * s0 +
           (-2 * t * t * t + 3 * t * t) * PV[j + 1] + (t * t * t - t * t) * h * s1;
}

static long double ref_v(long double s)
{
    int j;
    if (s <= PT[0])
        return PV[0];
    if (s >= PT[NPT - 1])
        return PV[NPT - 1];
    /* the last interval starting at or below s (after a step, the step's
     * second point) */
    for (j = NPT - 2; j > 0 && PT[j] > s; j--)
        ;
    while (j + 1 < NPT - 1 && PT[j + 1] <= s)
        j++;
    return ref_v_in(j, s);
}

/* integral of 1/v (or v) over [a, b], composite Simpson in long double
 * between the breakpoints (the integrand is smooth inside each) */
static long double simpson(int j, long double a, long double b, int inverse)
{
    long double s = 0;
    int i, n = 4000;
    long double h = (b - a) / n;
    if (b <= a)
        return 0;
    for (i = 0; i <= n; i++) {
        long double x = a + h * i, v = ref_v_in(j, x), f = inverse ? 1 / v : v;
        s += (i == 0 || i == n) ? f : (i % 2 ? 4 * f : 2 * f);
    }
    return s * h / 3;
}

static long double ref_integral(long double s, int inverse)
{
    long double acc = 0, a = 0;
    int j;
    if (s <= 0)
        return s * (inverse ? 1 / PV[0] : PV[0]);
    for (j = 0; j + 1 < NPT; j++) {
        long double b = PT[j + 1];
        if (b <= a)
            continue;
        if (s <= b)
            return acc + simpson(j, a, s, inverse);
        acc += simpson(j, a, b, inverse);
        a = b;
    }
    return acc + (s - a) * (inverse ? 1 / PV[NPT - 1] : PV[NPT - 1]);
}

static long double ref_tau(long double s)
{
    return ref_integral(s, 1);
}

/* p(k): Newton on the reference tau, inside a bracket (v <= 3 here, so
 * p(k) <= 3k) that bisection takes over where Newton would leave it */
static long double ref_position(long double k)
{
    long double lo = 0, hi = 3 * k + 1, s = k;
    int it;
    for (it = 0; it < 200; it++) {
        long double f = ref_tau(s) - k, ns;
        if (f > 0)
            hi = s;
        else
            lo = s;
        ns = s - f * ref_v(s);
        if (!(ns > lo && ns < hi))
            ns = 0.5L * (lo + hi);
        if (fabsl(ns - s) < 1e-17L * (1 + fabsl(s)))
            return ns;
        s = ns;
    }
    return s;
}

static rp_map *smooth_map(const char *text, rp_mode mode, long long frames)
{
    rp_map_config cfg;
    rp_map_config_init(&cfg);
    cfg.mode = mode;
    cfg.curve = RP_CURVE_SMOOTH;
    cfg.rate = 100;
    cfg.frames = frames;
    return tu_map_cfg(&cfg, text);
}

START_TEST(curve_is_the_pchip)
{
    rp_map *map = smooth_map(CURVE, RP_MODE_SOURCE, -1);
    double s;
    for (s = -50; s < 13000; s += 7.31) {
        double v = rp_map_velocity(map, s), r = (double)ref_v(s);
        ck_assert_msg(fabs(v - r) <= 1e-12 * r, "v(%g) = %.17g, reference %.17g", s, v, r);
    }
    rp_map_free(map);
}
END_TEST


/* never above or below the two breakpoints around it; steps kept */
START_TEST(bounded_and_steps_kept)
{
    rp_map *map = smooth_map(CURVE, RP_MODE_SOURCE, -1);
    int j;
    for (j = 0; j + 1 < NPT; j++) {
        double a = (double)PT[j], b = (double)PT[j + 1], lo, hi, s;
        if (a == b)
            continue;
        lo = fmin((double)PV[j], (double)PV[j + 1]);
        hi = fmax((double)PV[j], (double)PV[j + 1]);
        for (s = a; s < b; s += (b - a) / 997) {
            double v = rp_map_velocity(map, s);
            ck_assert_msg(v >= lo * (1 - 1e-15) && v <= hi * (1 + 1e-15), "v(%g) = %g", s, v);
        }
    }
    /* the flat stretch stays flat, and the step at 5000 jumps */
    ck_assert(rp_map_velocity(map, 4000) == 0.4);
    ck_assert_double_eq_tol(rp_map_velocity(map, 4999.999999), 0.4, 1e-12);
    ck_assert(rp_map_velocity(map, 5000) == 1.5);
    rp_map_free(map);
}
END_TEST

/* Breakpoints closer than the map's precision (a fuzzed file had them
 * 6e-125 s apart; before, its cubic's coefficients overflowed and output
 * mode gave NaN positions): in every mode a finite map whose positions
 * advance as the velocity 2 after the gap says, and a straight line (or a
 * step, where even its slope overflows) across the gap. */
START_TEST(breakpoints_closer_than_precision)
{
    static const char *files[] = { "0,11\n6e-125, 2\n", "0 11\n1e-310 2\n",
                                   "0 1\n1 3\n1.0000000000001 0.5\n" };
    static const rp_mode modes[] = { RP_MODE_SOURCE, RP_MODE_PAPER, RP_MODE_OUTPUT };
    size_t f, m;
    for (f = 0; f < sizeof files / sizeof files[0]; f++)
        for (m = 0; m < 3; m++) {
            rp_map *map = smooth_map(files[f], modes[m], 1000);
            double p[64], h[64];
            long long k, M = rp_map_output_length(map, 1000);
            ck_assert_msg(M > 0 && M < 10000, "file %zu, mode %zu: %lld frames", f, m, M);
            rp_map_positions(map, 0, 64, p, h);
            for (k = 1; k < 64; k++)
                ck_assert_msg(isfinite(p[k]) && p[k] > p[k - 1] && isfinite(h[k]),
                              "file %zu, mode %zu: p(%lld) = %g after %g", f, m, k, p[k],
                              p[k - 1]);
            if (f < 2 && modes[m] != RP_MODE_PAPER)
                ck_assert_double_eq_tol(p[63] - p[62], 2.0, 1e-9);
            rp_map_free(map);
        }
}
END_TEST

/* tau and p against the long-double reference, to 1e-9 frames, including
 * a million frames past the last breakpoint: no drift */
START_TEST(tau_and_positions_exact)
{
    rp_map *map = smooth_map(CURVE, RP_MODE_SOURCE, -1);
    static const double ss[] = { 0.5, 500, 999.5, 1000, 2200.25, 4321, 5000, 7777.7, 11999,
                                 12000, 250000, 1.0e6, 1.3e6 };
    size_t i;
    double worst = 0;
    for (i = 0; i < sizeof ss / sizeof ss[0]; i++) {
        double tau = rp_map_tau(map, ss[i]), ref = (double)ref_tau(ss[i]);
        ck_assert_msg(fabs(tau - ref) <= 1e-9, "tau(%g) = %.17g, reference %.17g", ss[i], tau,
                      ref);
        if (fabs(tau - ref) > worst)
            worst = fabs(tau - ref);
    }
    for (i = 0; i < 40; i++) {
        double k = i < 30 ? 397.0 * i + 0.25 : 1.0e6 + 1234.0 * i, p = rp_map_position(map, k),
               ref = (double)ref_position(k);
        ck_assert_msg(fabs(p - ref) <= 1e-9, "p(%g) = %.17g, reference %.17g", k, p, ref);
        /* and tau undoes p */
        ck_assert_msg(fabs(rp_map_tau(map, p) - k) <= 1e-9 * fmax(1, k / 1e6), "tau(p(%g))", k);
    }
    printf("smooth: tau within %.2g frames of the long-double reference\n", worst);
    rp_map_free(map);
}
END_TEST

START_TEST(block_invariance_and_regions)
{
    long long n = tu_light() ? 6000 : 13000;
    rp_map *map = smooth_map(CURVE, RP_MODE_SOURCE, n);
    size_t M = (size_t)rp_map_output_length(map, n), i, nr = rp_map_region_count(map);
    float *x = malloc((size_t)n * 2 * sizeof *x), *a = malloc((M + 1) * 2 * sizeof *a),
          *b = malloc((M + 1) * 2 * sizeof *b);
    tu_blocks one = { (size_t)n, M, 0, 0 }, rnd = { 0, 0, 97, 61 };
    double total = 0;
    uint64_t seed = 17;
    for (i = 0; i < (size_t)n * 2; i++)
        x[i] = (float)(tu_uniform(&seed) - 0.5);
    ck_assert_uint_eq(tu_run(map, 2, RP_KERNEL_CUBIC, RP_SAMPLE_FLOAT, x, (size_t)n, a, M + 1,
                             one), M);
    ck_assert_uint_eq(tu_run(map, 2, RP_KERNEL_CUBIC, RP_SAMPLE_FLOAT, x, (size_t)n, b, M + 1,
                             rnd), M);
    ck_assert(memcmp(a, b, M * 2 * sizeof *a) == 0);
    /* the region table sums to the output's length */
    for (i = 0; i < nr; i++) {
        rp_region r;
        ck_assert_int_eq(rp_map_region(map, i, &r), RP_OK);
        total += r.out_frames;
        ck_assert_double_eq_tol(r.delta_n, (double)(ref_integral(r.end, 0) -
                                                    ref_integral(r.start, 0)), 1e-8);
    }
    ck_assert_double_eq_tol(total, rp_map_tau(map, (double)n), 1e-6);
    ck_assert_int_eq((long long)M, (long long)floor(total + 0.5));
    free(x);
    free(a);
    free(b);
    rp_map_free(map);
}
END_TEST

START_TEST(paper_and_output_mode)
{
    rp_map *map = smooth_map(CURVE, RP_MODE_PAPER, 12000);
    size_t i, nr = rp_map_region_count(map);
    double t;
    for (i = 0; i < nr; i++) {
        rp_region r;
        rp_map_region(map, i, &r);
        /* the paper's span Delta_c * Delta_r, and the map keeps it */
        ck_assert_double_eq_tol(r.out_frames, r.delta_c * r.delta_c / r.delta_n, 1e-6);
        ck_assert_double_eq_tol(rp_map_tau(map, r.end) - rp_map_tau(map, r.start), r.out_frames,
                                1e-6);
    }
    rp_map_free(map);
    /* output mode: p(t) = integral of v over output time */
    map = smooth_map(CURVE, RP_MODE_OUTPUT, -1);
    for (t = 0; t < 15000; t += 333.3) {
        double p = rp_map_position(map, t), ref = (double)ref_integral(t, 0);
        ck_assert_msg(fabs(p - ref) <= 1e-9 * fmax(1, ref / 1e4), "p(%g) = %.17g, ref %.17g",
                      t, p, ref);
    }
    rp_map_free(map);
}
END_TEST

/* A smooth paper-mode region that crawls into its end (v from 93 down to
 * 4e-5 over 6 s): its positions may step back by an ulp or two against
 * the next (found by fuzz_velocity, tests/fuzz/seeds/velocity), never by
 * more than the map's accuracy, and stay inside the input. */
START_TEST(paper_smooth_crawl_stays_monotone)
{
    rp_map_config cfg;
    rp_map *map;
    double p[64], h[64], prev = -1;
    int k;
    rp_map_config_init(&cfg);
    cfg.mode = RP_MODE_PAPER;
    cfg.curve = RP_CURVE_SMOOTH;
    cfg.rate = 120;
    cfg.frames = 1000;
    map = tu_map_cfg(&cfg, "0 093\n6 4e-5\n");
    rp_map_positions(map, 0, 64, p, h);
    for (k = 0; k < 64; k++) {
        ck_assert_msg(p[k] >= prev - 1e-12 * (1 + fabs(prev)), "k %d: %.17g after %.17g", k,
                      p[k], prev);
        ck_assert(p[k] >= 0 && p[k] < 1000 && h[k] > 0);
        prev = p[k];
    }
    rp_map_free(map);
}
END_TEST

/* A run from 2093 down to 3e-5 over one second at 120 Hz (zero end slopes):
 * the cubic's terms about its start reach 5000 where v is 3e-5, so 1 / v
 * carries rounding that no cell can integrate below; the cells once chased
 * it until their 65536 ran out, left the last 4 frames in one cell, and
 * made tau 5x too short there, with positions stepping back (found by
 * fuzz_velocity: tests/fuzz/seeds/velocity/smooth-cancellation). tau over
 * the run against the test's own integral of the Hermite form (no
 * cancellation: (1-t)^2 (1+2t) and t^2 (3-2t)), adaptive Simpson in long
 * double. */
static long double crawl_v(long double x)
{
    long double t = x / 120.0L, u = (120.0L - x) / 120.0L;
    return 2093.0L * u * u * (1 + 2 * t) + 3e-5L * t * t * (3 - 2 * t);
}

static long double crawl_int(long double a, long double b, long double fa, long double fm,
                             long double fb, long double whole, int depth)
{
    long double m = (a + b) / 2, flm = 1 / crawl_v((a + m) / 2), frm = 1 / crawl_v((m + b) / 2);
    long double left = (m - a) / 6 * (fa + 4 * flm + fm), right = (b - m) / 6 * (fm + 4 * frm + fb);
    if (depth > 50 || fabsl(left + right - whole) <= 1e-14L * fabsl(left + right))
        return left + right + (left + right - whole) / 15;
    return crawl_int(a, m, fa, flm, fm, left, depth + 1) +
           crawl_int(m, b, fm, frm, fb, right, depth + 1);
}

START_TEST(steep_run_integrates_to_its_end)
{
    rp_map_config cfg;
    rp_map *map;
    long double f0 = 1 / crawl_v(0), f1 = 1 / crawl_v(60), f2 = 1 / crawl_v(120);
    long double want = crawl_int(0, 120, f0, f1, f2, 120.0L / 6 * (f0 + 4 * f1 + f2), 0);
    double got, p[64], h[64], prev = -1;
    int k;
    rp_map_config_init(&cfg);
    cfg.curve = RP_CURVE_SMOOTH;
    cfg.rate = 120;
    cfg.frames = 1000;
    map = tu_map_cfg(&cfg, "5 2093\n6 3e-5\n");
    got = rp_map_tau(map, 720.0) - rp_map_tau(map, 600.0);
    /* the cubic's own rounding where it is 3e-5 (terms of 5000) bounds tau
     * to about 1e-8 of itself; a position errs by that times v, 1e-10
     * frames here (the old cells were 5x short) */
    ck_assert_msg(fabsl((long double)got - want) < 3e-8L * want, "tau over the run %.12g, want %.12Lg",
                  got, want);
    rp_map_positions(map, 0, 64, p, h);
    for (k = 0; k < 64; k++) {
        ck_assert_msg(p[k] >= prev, "k %d: %.17g after %.17g", k, p[k], prev);
        prev = p[k];
    }
    rp_map_free(map);
}
END_TEST

int main(void)
{
    const tu_test tests[] = {
        { curve_is_the_pchip, 0 },
        { bounded_and_steps_kept, 0 },
        { tau_and_positions_exact, 0 },
        { block_invariance_and_regions, 0 },
        { paper_and_output_mode, 0 },
        { breakpoints_closer_than_precision, 0 },
        { paper_smooth_crawl_stays_monotone, 0 },
        { steep_run_integrates_to_its_end, 0 }
    };
    return tu_main("smooth", 120, TU_TESTS(tests));
}
