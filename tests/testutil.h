/*
 * testutil.h - helpers shared by the Check suites: maps from text, a
 * stream driver with chosen block sizes, a small deterministic RNG.
 */
#ifndef TESTUTIL_H
#define TESTUTIL_H

#include <check.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "reparam.h"

/* The kernels as the library lists them: tests loop over the list, so a
 * new kernel is tested with no line here. */
static inline rp_kernel tu_kernel_at(size_t i)
{
    rp_kernel_info k;
    ck_assert_int_eq(rp_kernel_info_at(i, &k), RP_OK);
    return k.id;
}

/* A long kernel (the sinc family: dozens of taps), whose loops the slow
 * runs (valgrind) take fewer times. */
static inline int tu_long_kernel(rp_kernel id)
{
    size_t i;
    rp_kernel_info k;
    for (i = 0; rp_kernel_info_at(i, &k) == RP_OK; i++)
        if (k.id == id)
            return k.support > 8.0;
    return 0;
}

/* xorshift64*: the same numbers on every machine */
static inline uint64_t tu_rand(uint64_t *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return *s * 2685821657736338717ULL;
}

static inline double tu_uniform(uint64_t *s)
{
    return (double)(tu_rand(s) >> 11) * (1.0 / 9007199254740992.0);
}

/* Whether the suites run under valgrind (make check-valgrind sets
 * REPARAM_TEST_LIGHT): the long signals of the measuring tests are cut
 * short there, the code paths they take stay the same. */
static inline int tu_light(void)
{
    return getenv("REPARAM_TEST_LIGHT") != NULL;
}

/* A map of a config from velocity text (none: the identity); fails the
 * test if it does not load. */
static inline rp_map *tu_map_cfg(const rp_map_config *cfg, const char *text)
{
    int err;
    rp_map *map = rp_map_new(cfg, &err);
    ck_assert_msg(map != NULL, "rp_map_new: %s", rp_strerror(err));
    if (text) {
        int rc = rp_map_load_string(map, text, "test");
        ck_assert_msg(rc == RP_OK, "load: %s", rp_map_error(map));
    }
    return map;
}

/* The same for a mode, rate and input length, the linear curve. */
static inline rp_map *tu_map(const char *text, rp_mode mode, double rate, long long frames)
{
    rp_map_config cfg;
    rp_map_config_init(&cfg);
    cfg.mode = mode;
    cfg.rate = rate;
    cfg.frames = frames;
    return tu_map_cfg(&cfg, text);
}

/* Block sizes: a fixed size, or 0 for random sizes in 1..max_random. */
typedef struct tu_blocks {
    size_t in, out;
    size_t max_random;
    uint64_t seed;
} tu_blocks;

static inline size_t tu_next_block(size_t fixed, size_t max_random, uint64_t *seed)
{
    if (fixed)
        return fixed;
    return 1 + (size_t)(tu_rand(seed) % max_random);
}

/* Run a whole signal through a stream in the given blocks. Returns the
 * number of output frames (the buffer `out` holds cap frames). */
static inline size_t tu_run(const rp_map *map, int ch, rp_kernel kernel, rp_sample type,
                            const void *in, size_t n, void *out, size_t cap,
                            tu_blocks b)
{
    int err, rc = RP_OK;
    rp_stream *st = rp_stream_new(map, ch, kernel, type, &err);
    size_t pos = 0, made_total = 0;
    int guard = 0, eoi = 0;
    ck_assert_msg(st != NULL, "rp_stream_new: %s", rp_strerror(err));
    while (rc != RP_END) {
        size_t nin = tu_next_block(b.in, b.max_random, &b.seed);
        size_t nout = tu_next_block(b.out, b.max_random, &b.seed);
        size_t used = 0, made = 0;
        /* once end of input is said, it stays said, with all the rest */
        if (nin > n - pos || eoi)
            nin = n - pos;
        eoi = pos + nin == n;
        if (nout > cap - made_total)
            nout = cap - made_total;
        if (type == RP_SAMPLE_FLOAT)
            rc = rp_stream_process(st, (const float *)in + pos * (size_t)ch, nin, &used,
                                   (float *)out + made_total * (size_t)ch, nout, &made,
                                   eoi);
        else
            rc = rp_stream_process_double(st, (const double *)in + pos * (size_t)ch, nin,
                                          &used, (double *)out + made_total * (size_t)ch,
                                          nout, &made, eoi);
        ck_assert_msg(rc >= 0, "process: %s", rp_strerror(rc));
        ck_assert(used <= nin && made <= nout);
        pos += used;
        made_total += made;
        if (used == 0 && made == 0 && rc != RP_END)
            ck_assert_msg(++guard < 4, "no progress at in %zu out %zu", pos, made_total);
        else
            guard = 0;
    }
    ck_assert_uint_eq(pos, n);
    rp_stream_free(st);
    return made_total;
}

/* Run a suite; the exit status of a test program. */
/* One test of a suite: a Check test, run once (loop 0) or for each
 * i in [0, loop) (tcase_add_loop_test: _i in the test). */
typedef struct tu_test {
    const TTest *test;
    int loop;
} tu_test;

/* The one runner of every suite: the tests of `name` in one case under
 * a time limit of `timeout` seconds each (Check's default of 4 s is too
 * short under the sanitizers on a busy machine), run in Check's normal
 * mode; EXIT_SUCCESS when all passed. */
static inline int tu_main(const char *name, double timeout, const tu_test *tests, size_t n)
{
    Suite *s = suite_create(name);
    TCase *tc = tcase_create(name);
    SRunner *sr;
    size_t i;
    int failed;
    tcase_set_timeout(tc, timeout);
    for (i = 0; i < n; i++) {
        if (tests[i].loop > 0)
            tcase_add_loop_test(tc, tests[i].test, 0, tests[i].loop);
        else
            tcase_add_test(tc, tests[i].test);
    }
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}

#define TU_TESTS(list) (list), sizeof(list) / sizeof((list)[0])

#endif
