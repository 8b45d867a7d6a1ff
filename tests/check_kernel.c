/*
 * check_kernel.c - the kernels' shapes: interpolating zeros, partition of
 * unity at w = 1 (so normalization changes nothing there), the sinc
 * kernels' tables against the analytic Kaiser sinc, names.
 */
#include "kernel.h"
#include "testutil.h"

START_TEST(tent_and_keys_values)
{
    ck_assert(rpi_tent(0) == 1.0 && rpi_tent(1) == 0.0 && rpi_tent(-1) == 0.0);
    ck_assert(rpi_tent(0.25) == 0.75 && rpi_tent(-0.25) == 0.75 && rpi_tent(3) == 0.0);
    ck_assert(rpi_keys(0) == 1.0);
    ck_assert(rpi_keys(1) == 0.0 && rpi_keys(-1) == 0.0);
    ck_assert(rpi_keys(2) == 0.0 && rpi_keys(-2) == 0.0 && rpi_keys(2.5) == 0.0);
    /* Catmull-Rom at 1/2: 0.5625 inside, -0.0625 outside */
    ck_assert(rpi_keys(0.5) == 0.5625 && rpi_keys(1.5) == -0.0625);
    ck_assert(rpi_keys(-1.5) == -0.0625);
}
END_TEST

START_TEST(partition_of_unity)
{
    uint64_t seed = 42;
    int n;
    for (n = 0; n < 10000; n++) {
        double f = tu_uniform(&seed), st = 0, sk = 0;
        int i;
        for (i = -3; i <= 3; i++) {
            st += rpi_tent((double)i - f);
            sk += rpi_keys((double)i - f);
        }
        ck_assert_double_eq_tol(st, 1.0, 1e-15);
        ck_assert_double_eq_tol(sk, 1.0, 1e-14);
    }
}
END_TEST

/* The list is the one place a kernel is known: every entry has a name that
 * reads back, a summary that fits --help's line, a descriptor with the
 * same support; RP_KERNEL_DEFAULT is none of them. */
START_TEST(the_list_of_kernels)
{
    size_t i, j, n = rp_kernel_count();
    rp_kernel_info k, other;
    ck_assert_uint_ge(n, 5);
    for (i = 0; i < n; i++) {
        rp_kernel id;
        ck_assert_int_eq(rp_kernel_info_at(i, &k), RP_OK);
        ck_assert(k.id != RP_KERNEL_DEFAULT);
        ck_assert_str_eq(rp_kernel_name(k.id), k.name);
        ck_assert_int_eq(rp_kernel_from_name(k.name, &id), RP_OK);
        ck_assert_int_eq(id, k.id);
        ck_assert(k.summary && strlen(k.summary) > 10 && strlen(k.summary) <= 64);
        ck_assert(rpi_kernel_find(k.id)->support == k.support);
        for (j = 0; j < i; j++) {
            ck_assert_int_eq(rp_kernel_info_at(j, &other), RP_OK);
            ck_assert(other.id != k.id && strcmp(other.name, k.name) != 0);
        }
    }
    ck_assert_int_eq(rp_kernel_info_at(n, &k), RP_ERR_ARG);
    ck_assert_int_eq(rp_kernel_info_at(0, NULL), RP_ERR_ARG);
    ck_assert(rp_kernel_name(RP_KERNEL_DEFAULT) == NULL);
}
END_TEST

/* Lanczos-3: 1 at 0, exactly 0 at the other integers (so integer positions
 * give the sample: the identity), even, 0 from 3 on, and against the
 * formula sinc(x) sinc(x/3) in long double; its weights at w = 1 sum to
 * about 1 (the stream normalizes them anyway). */
START_TEST(lanczos3_weights)
{
    kernel kn;
    int i;
    ck_assert_int_eq(rpi_kernel_init(&kn, rpi_kernel_find(RP_KERNEL_LANCZOS3)), RP_OK);
    ck_assert(kernel_weight(&kn, 0.0) == 1.0);
    for (i = 1; i <= 4; i++) {
        ck_assert(kernel_weight(&kn, (double)i) == 0.0);
        ck_assert(kernel_weight(&kn, (double)-i) == 0.0);
    }
    ck_assert(kernel_weight(&kn, 3.0001) == 0.0);
    for (i = 1; i < 600; i++) {
        double x = i * 0.005, w = kernel_weight(&kn, x);
        long double px = 3.14159265358979323846264338327950288L * (long double)x;
        long double want = 3.0L * sinl(px) * sinl(px / 3.0L) / (px * px);
        ck_assert(w == kernel_weight(&kn, -x));
        ck_assert_msg(fabsl((long double)w - want) < 1e-15L, "x %g: %.17g, want %.17Lg", x, w, want);
    }
    for (i = 0; i < 100; i++) {
        double f = i / 100.0, sum = 0.0;
        int t;
        for (t = -3; t <= 3; t++)
            sum += kernel_weight(&kn, (double)t - f);
        ck_assert_double_eq_tol(sum, 1.0, 0.02);
    }
    rpi_kernel_fini(&kn);
}
END_TEST

START_TEST(names_and_supports)
{
    rp_kernel k;
    ck_assert_str_eq(rp_kernel_name(RP_KERNEL_LINEAR), "linear");
    ck_assert_str_eq(rp_kernel_name(RP_KERNEL_CUBIC), "cubic");
    ck_assert_str_eq(rp_kernel_name(RP_KERNEL_SINC), "sinc");
    ck_assert_str_eq(rp_kernel_name(RP_KERNEL_SINC_BEST), "sinc-best");
    ck_assert(rp_kernel_name((rp_kernel)99) == NULL);
    ck_assert_int_eq(rp_kernel_from_name("cubic", &k), RP_OK);
    ck_assert_int_eq(k, RP_KERNEL_CUBIC);
    ck_assert_int_eq(rp_kernel_from_name("sinc-best", &k), RP_OK);
    ck_assert_int_eq(k, RP_KERNEL_SINC_BEST);
    ck_assert_int_eq(rp_kernel_from_name("nearest", &k), RP_ERR_ARG);
    ck_assert(rpi_kernel_find(RP_KERNEL_LINEAR)->support == 1.0);
    ck_assert(rpi_kernel_find(RP_KERNEL_CUBIC)->support == 2.0);
    ck_assert(rpi_kernel_find(RP_KERNEL_SINC)->support == 82.0);
    ck_assert(rpi_kernel_find(RP_KERNEL_SINC_BEST)->support == 192.0);
    ck_assert(rpi_kernel_find((rp_kernel)99) == NULL);
    ck_assert_int_eq(rpi_kernel_max_taps(rpi_kernel_find(RP_KERNEL_CUBIC), 1.0), 6);
    ck_assert_int_eq(rpi_kernel_max_taps(rpi_kernel_find(RP_KERNEL_SINC), 2.5), 412); /* 2 ceil(82 * 2.5) + 2 */
    ck_assert_str_eq(rp_strerror(RP_ERR_UNSUPPORTED), "not available yet");
    ck_assert_str_eq(rp_strerror(12345), "unknown error");
    ck_assert_str_eq(rp_version(), RP_VERSION_STRING);
}
END_TEST

/* The Kaiser-windowed sinc, computed here independently in long double. */
static long double kaiser_sinc_ref(long double x, long double S, long double beta,
                                   long double fc)
{
    long double r = x / S, z, q, term = 1, i0 = 1, i0b = 1, y = 2 * fc * x;
    int k;
    if (fabsl(x) >= S)
        return 0;
    z = beta * sqrtl(1 - r * r);
    for (q = z * z / 4, k = 1; k < 300; k++) {
        term *= q / ((long double)k * k);
        i0 += term;
    }
    for (q = beta * beta / 4, term = 1, k = 1; k < 300; k++) {
        term *= q / ((long double)k * k);
        i0b += term;
    }
    return 2 * fc * (y == 0 ? 1 : sinl(3.14159265358979323846264338L * y) /
                                      (3.14159265358979323846264338L * y)) * i0 / i0b;
}

/* Every weight the table gives is the analytic kernel within -160 dB of
 * its peak (the cubic pieces' error), the pieces join where they meet,
 * the kernel is even, and it is 0 outside its support. */
START_TEST(sinc_tables_match_kaiser)
{
    static const struct {
        rp_kernel id;
        double beta, fc;
    } designs[] = { { RP_KERNEL_SINC, 12.8, 0.475 }, { RP_KERNEL_SINC_BEST, 14.8, 0.4875 } };
    size_t d;
    for (d = 0; d < 2; d++) {
        kernel kn;
        uint64_t seed = 7;
        double S, peak, worst = 0, x;
        int n;
        ck_assert_int_eq(rpi_kernel_init(&kn, rpi_kernel_find(designs[d].id)), RP_OK);
        S = kn.d->support;
        peak = (double)kaiser_sinc_ref(0, S, designs[d].beta, designs[d].fc);
        ck_assert_double_eq_tol(kernel_weight(&kn, 0.0), peak, 1e-15);
        for (n = 0; n < (tu_light() ? 20000 : 200000); n++) {
            double e;
            x = (2 * tu_uniform(&seed) - 1) * S;
            e = fabs(kernel_weight(&kn, x) -
                     (double)kaiser_sinc_ref(x, S, designs[d].beta, designs[d].fc));
            worst = e > worst ? e : worst;
            ck_assert_double_eq_tol(kernel_weight(&kn, x), kernel_weight(&kn, -x), 1e-14 * peak);
        }
        printf("kernel: %s table within %.1f dB of the Kaiser sinc's peak\n", kn.d->name,
               20 * log10(worst / peak));
        ck_assert_msg(worst <= 1e-8 * peak, "%s: worst table error %.3g of the peak",
                      kn.d->name, worst / peak);
        /* either side of a sub-interval's boundary */
        for (x = -S + 1.5 / kn.scale; x < S; x += 37.0 / kn.scale) {
            double b = floor((x + S) * kn.scale) / kn.scale - S;
            ck_assert_double_eq_tol(kernel_weight(&kn, nextafter(b, -INFINITY)),
                                    kernel_weight(&kn, b), 1e-15 * peak);
        }
        ck_assert(kernel_weight(&kn, S) == 0.0 && kernel_weight(&kn, -S - 1e-9) == 0.0);
        ck_assert(kernel_weight(&kn, 1e300) == 0.0 && kernel_weight(&kn, NAN) == 0.0);
        rpi_kernel_fini(&kn);
    }
}
END_TEST

/* The two stages' designs (kernel_sinc.c, doc/DESIGN.md "Two stages"):
 * stage A's taps at every width the stages serve, at both rates, have
 * each phase summing to 1 and the response the design asks, measured by
 * their transform in long double: flat to 2e-8 through the passband (0.9
 * / 0.95 of the output's Nyquist), at or below -150 / -160 dB from the
 * Nyquist of the output on; stage B's table is the Kaiser sinc within
 * -150 dB of its peak, and each cell's row sums are its weights' sum. */
static long double response(const double *taps, long long m, long double f)
{
    long double re = 0;
    long long n;
    for (n = -m; n <= m; n++)
        re += taps[n + m] * cosl(2 * 3.14159265358979323846264338L * f * (long double)n);
    return re;
}

START_TEST(two_stage_designs)
{
    static const rp_kernel ids[] = { RP_KERNEL_SINC, RP_KERNEL_SINC_BEST };
    static const double widths[] = { 1.0, 1.37, 1.999, 2.0, 3.1, 4.0, 7.9, 8.0 };
    size_t d, wi;
    for (d = 0; d < 2; d++) {
        kernel kn;
        const rpi_two_design *two;
        double pass_err = 0, stop = 0, b_err = 0, b_peak;
        uint64_t seed = 3;
        int s, i;
        ck_assert_int_eq(rpi_kernel_init(&kn, rpi_kernel_find(ids[d])), RP_OK);
        two = kn.d->two;
        ck_assert_ptr_nonnull(two);
        for (wi = 0; wi < sizeof widths / sizeof widths[0]; wi++) {
            int up = widths[wi] < 2.0 ? 2 : 1, ph, q;
            long long m = rpi_two_half(&kn, widths[wi], up), n;
            double *taps = malloc((size_t)(2 * m + 1) * sizeof *taps);
            long double nyq = 0.5L / (widths[wi] * up); /* the output's, cycles a sample */
            ck_assert_int_eq(rpi_two_stage_a(&kn, widths[wi], up, taps), m);
            for (ph = 0; ph < up; ph++) {
                long double sum = 0;
                for (n = -m; n <= m; n++)
                    if (((n % up) + up) % up == ph)
                        sum += taps[n + m];
                ck_assert_msg(fabsl(sum - 1) < 1e-14L, "phase %d sums to %.17Lg", ph, sum);
            }
            for (q = 0; q < (tu_light() ? 20 : 200); q++) {
                long double f = nyq * two->a_pass * tu_uniform(&seed);
                long double e = fabsl(response(taps, m, f) / up - 1);
                long double fs = nyq + (0.5L / up - nyq) * tu_uniform(&seed);
                long double st = fabsl(response(taps, m, fs)) / up;
                pass_err = e > pass_err ? (double)e : pass_err;
                stop = st > stop ? (double)st : stop;
            }
            free(taps);
        }
        printf("kernel: %s stage A: passband within %.2g, stopband %.1f dB\n", kn.d->name,
               pass_err, 20 * log10(stop));
        ck_assert_msg(pass_err < 2e-8, "%s: stage A passband off by %.3g", kn.d->name, pass_err);
        ck_assert_msg(20 * log10(stop) <= -two->a_db + 15, "%s: stage A stopband %.1f dB",
                      kn.d->name, 20 * log10(stop));
        /* stage B: the table against the formula, and its row sums */
        b_peak = (double)kaiser_sinc_ref(0, two->b_half, 0.1102L * (two->b_db - 8.7L),
                                         two->b_cutoff);
        for (s = 0; s < kn.bsub; s++)
            for (i = 0; i < 8; i++) {
                double u = (double)i / 8.0, f = ((double)s + u) / kn.bscale, W = 0, Wt;
                const double *c = kn.btab + (size_t)s * 4 * (size_t)kn.btaps;
                const double *bs = kn.bsum + (size_t)s * 4;
                int t, T = kn.btaps;
                for (t = 0; t < T; t++) {
                    double wt = c[t] + u * (c[T + t] + u * (c[2 * T + t] + u * c[3 * T + t]));
                    double ref = (double)kaiser_sinc_ref(f + two->b_half - 1 - t, two->b_half,
                                                         0.1102L * (two->b_db - 8.7L),
                                                         two->b_cutoff);
                    double e = fabs(wt - ref);
                    b_err = e > b_err ? e : b_err;
                    W += wt;
                }
                Wt = bs[0] + u * (bs[1] + u * (bs[2] + u * bs[3]));
                ck_assert_double_eq_tol(W, Wt, 1e-14);
            }
        printf("kernel: %s stage B table within %.1f dB of its peak\n", kn.d->name,
               20 * log10(b_err / b_peak));
        ck_assert_msg(b_err <= 3e-8 * b_peak, "%s: stage B table off by %.3g of its peak",
                      kn.d->name, b_err / b_peak);
        rpi_kernel_fini(&kn);
    }
}
END_TEST

/* The weight of a long run in one step (kernel_run.c) against the sum
 * tap by tap, in long double, for every kernel of the list: runs that
 * start before, inside and past the support, at widths up to 1e7. The
 * tent's and Keys' pieces are exact, the sinc kernels' are their own
 * table, Lanczos-3's within 2e-10 of its formula. */
START_TEST(run_sums_match_taps)
{
    static const double widths[] = { 3.0, 17.5, 1000.0, 123456.7, 1e7 };
    uint64_t seed = 7;
    size_t ki, wi;
    for (ki = 0; ki < rp_kernel_count(); ki++) {
        kernel kn;
        double S, tol;
        ck_assert_int_eq(rpi_kernel_init(&kn, rpi_kernel_find(tu_kernel_at(ki))), RP_OK);
        ck_assert_ptr_nonnull(kn.by_sub);
        S = kn.d->support;
        tol = kn.d->family == RPI_FAMILY_TABLE && !kn.table ? 1e-9 : 1e-12;
        for (wi = 0; wi < sizeof widths / sizeof widths[0]; wi++) {
            int rep;
            double dx = 1.0 / widths[wi];
            for (rep = 0; rep < (tu_light() ? 2 : 6); rep++) {
                double x0 = -S - 1.0 + (2.0 * S + 1.5) * tu_uniform(&seed);
                long long n = (long long)((2.0 * S + 2.0) * widths[wi] * tu_uniform(&seed)) + 1, m;
                long double ref = 0;
                double got;
                if (n > (tu_light() ? 200000 : 2000000))
                    n = tu_light() ? 200000 : 2000000; /* the reference's cost */
                for (m = 0; m < n; m++)
                    ref += kernel_weight(&kn, x0 + (double)m * dx);
                got = rpi_kernel_run_sum(&kn, x0, dx, n);
                ck_assert_msg(fabs(got - (double)ref) <= tol * (fabs((double)ref) + widths[wi]),
                              "%s at w = %g, x0 = %.17g, n = %lld: %.17g, taps %.17g", kn.d->name,
                              widths[wi], x0, n, got, (double)ref);
            }
        }
        /* nothing inside the support weighs nothing */
        ck_assert(rpi_kernel_run_sum(&kn, S, 0.01, 1000) == 0.0);
        ck_assert(rpi_kernel_run_sum(&kn, -S - 20.0, 0.01, 1000) == 0.0);
        rpi_kernel_fini(&kn);
    }
}
END_TEST

int main(void)
{
    const tu_test tests[] = {
        { tent_and_keys_values, 0 },
        { partition_of_unity, 0 },
        { names_and_supports, 0 },
        { the_list_of_kernels, 0 },
        { lanczos3_weights, 0 },
        { sinc_tables_match_kaiser, 0 },
        { two_stage_designs, 0 },
        { run_sums_match_taps, 0 }
    };
    return tu_main("kernel", 300, TU_TESTS(tests));
}
