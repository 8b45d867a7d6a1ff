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

/* The phase table of a width (kernel.h, doc/DESIGN.md "The phase
 * table"): at every width it may be built for, each weight inside the
 * support is the analytic kernel at ((u - r) - f) / w within -160 dB of
 * its peak, the inside is the one run rpi_phase_span gives, and the cells
 * join where they meet. */
START_TEST(phase_tables_match_kaiser)
{
    static const struct {
        rp_kernel id;
        double beta, fc;
    } designs[] = { { RP_KERNEL_SINC, 12.8, 0.475 }, { RP_KERNEL_SINC_BEST, 14.8, 0.4875 } };
    const double widths[] = { 1.0594630943592953, 1.35, 1.9999999999, 2.0, 3.1, 7.9, 16.0 };
    double worst_of[2] = { 0, 0 };
    size_t d, wi;
    for (d = 0; d < 2; d++)
        for (wi = 0; wi < sizeof widths / sizeof widths[0]; wi++) {
            kernel kn;
            uint64_t seed = 11 + wi;
            const double w = widths[wi];
            double S, peak, worst = 0;
            int n;
            ck_assert_int_eq(rpi_kernel_init(&kn, rpi_kernel_find(designs[d].id)), RP_OK);
            ck_assert_int_eq(rpi_kernel_phase(&kn, w), RP_OK);
            S = kn.d->support;
            peak = (double)kaiser_sinc_ref(0, S, designs[d].beta, designs[d].fc);
            ck_assert(kn.phase_w == w && kn.phase_r == (long long)ceil(S * kn.phase_w) &&
                      kn.ptaps == 2 * (size_t)kn.phase_r + 2);
            ck_assert(rpi_phase_serves(&kn, 1.0 / w, kn.phase_r));
            ck_assert(!rpi_phase_serves(&kn, 1.0 / w, kn.phase_r + 1));
            /* a cell is no wider in x than the base table's sub-interval */
            ck_assert((double)kn.psub * w >= (double)kn.sub);
            for (n = 0; n < (tu_light() ? 100 : 1000); n++) {
                double f = tu_uniform(&seed), t;
                const double *cell = rpi_phase_cell(&kn, f, &t);
                long long ua, ub, u, pick[6], wrong = 0;
                int q;
                rpi_phase_span(&kn, f, &ua, &ub);
                ck_assert(ua <= ub);
                for (u = 0; u < (long long)kn.ptaps; u++)
                    wrong += rpi_phase_inside(&kn, u, f) != (u >= ua && u <= ub);
                ck_assert_msg(wrong == 0, "%s at w = %g, f = %.17g: the inside is not ua .. ub",
                              kn.d->name, w, f);
                /* the weights at the support's ends, the middle, and three more */
                pick[0] = ua;
                pick[1] = ub;
                pick[2] = kn.phase_r;
                for (q = 3; q < 6; q++)
                    pick[q] = ua + (long long)(tu_uniform(&seed) * (double)(ub - ua));
                for (q = 0; q < 6; q++) {
                    long double x = ((long double)(pick[q] - kn.phase_r) - f) / w;
                    double e = fabs(rpi_phase_weight(cell, kn.ptaps, pick[q], t) -
                                    (double)kaiser_sinc_ref(x, S, designs[d].beta,
                                                            designs[d].fc));
                    worst = e > worst ? e : worst;
                }
            }
            ck_assert_msg(worst <= 1e-8 * peak, "%s at w = %g: worst phase error %.3g of the peak",
                          kn.d->name, w, worst / peak);
            /* either side of a cell's boundary */
            for (n = 1; n < kn.psub; n++) {
                double f = (double)n / kn.pscale, fb = nextafter(f, 0.0), t, tb;
                const double *c = rpi_phase_cell(&kn, f, &t), *cb = rpi_phase_cell(&kn, fb, &tb);
                long long u = kn.phase_r;
                ck_assert(t == 0.0 && c != cb);
                ck_assert_double_eq_tol(rpi_phase_weight(c, kn.ptaps, u, t),
                                        rpi_phase_weight(cb, kn.ptaps, u, tb), 1e-13 * peak);
            }
            if (worst / peak > worst_of[d])
                worst_of[d] = worst / peak;
            rpi_kernel_fini(&kn);
        }
    printf("kernel: phase tables within %.2f (sinc) and %.2f dB (sinc-best) of the Kaiser "
           "sinc's peak\n", 20 * log10(worst_of[0]), 20 * log10(worst_of[1]));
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
        { phase_tables_match_kaiser, 0 },
        { run_sums_match_taps, 0 }
    };
    return tu_main("kernel", 300, TU_TESTS(tests));
}
