/*
 * check_kernel.c - the kernels' shapes: interpolating zeros, partition of
 * unity at w = 1 (so normalization changes nothing there), names.
 */
#include "kernel.h"
#include "testutil.h"

START_TEST(tent_and_keys_values)
{
    ck_assert(rp_tent(0) == 1.0 && rp_tent(1) == 0.0 && rp_tent(-1) == 0.0);
    ck_assert(rp_tent(0.25) == 0.75 && rp_tent(-0.25) == 0.75 && rp_tent(3) == 0.0);
    ck_assert(rp_keys(0) == 1.0);
    ck_assert(rp_keys(1) == 0.0 && rp_keys(-1) == 0.0);
    ck_assert(rp_keys(2) == 0.0 && rp_keys(-2) == 0.0 && rp_keys(2.5) == 0.0);
    /* Catmull-Rom at 1/2: 0.5625 inside, -0.0625 outside */
    ck_assert(rp_keys(0.5) == 0.5625 && rp_keys(1.5) == -0.0625);
    ck_assert(rp_keys(-1.5) == -0.0625);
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
            st += rp_tent((double)i - f);
            sk += rp_keys((double)i - f);
        }
        ck_assert_double_eq_tol(st, 1.0, 1e-15);
        ck_assert_double_eq_tol(sk, 1.0, 1e-14);
    }
}
END_TEST

START_TEST(names_and_supports)
{
    rp_kernel k;
    ck_assert_str_eq(rp_kernel_name(RP_KERNEL_LINEAR), "linear");
    ck_assert_str_eq(rp_kernel_name(RP_KERNEL_CUBIC), "cubic");
    ck_assert(rp_kernel_name((rp_kernel)99) == NULL);
    ck_assert_int_eq(rp_kernel_from_name("cubic", &k), RP_OK);
    ck_assert_int_eq(k, RP_KERNEL_CUBIC);
    ck_assert_int_eq(rp_kernel_from_name("sinc", &k), RP_ERR_UNSUPPORTED);
    ck_assert_int_eq(k, RP_KERNEL_SINC);
    ck_assert_int_eq(rp_kernel_from_name("nearest", &k), RP_ERR_ARG);
    ck_assert(rpi_kernel_support(RP_KERNEL_LINEAR) == 1.0);
    ck_assert(rpi_kernel_support(RP_KERNEL_CUBIC) == 2.0);
    ck_assert(rpi_kernel_support(RP_KERNEL_SINC) == 0.0);
    ck_assert_str_eq(rp_strerror(RP_ERR_UNSUPPORTED), "not available yet");
    ck_assert_str_eq(rp_strerror(12345), "unknown error");
    ck_assert_str_eq(rp_version(), RP_VERSION_STRING);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("kernel");
    TCase *tc = tcase_create("kernel");
    tcase_add_test(tc, tent_and_keys_values);
    tcase_add_test(tc, partition_of_unity);
    tcase_add_test(tc, names_and_supports);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
