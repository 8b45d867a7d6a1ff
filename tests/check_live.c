/*
 * check_live.c - the live stream (rp_live, doc/DESIGN.md "The live
 * stream"): at pace it is the input delayed by its latency; the same
 * control events give the same bytes for any blocks; the head's position
 * is the exact integral of the speed over long runs; it is held between
 * the buffer's ends with memory fixed; a speed step ramps without a click;
 * --tape's level ends a stop in silence; the LFO moves the head by its
 * integral; bad arguments are refused.
 */
#include "kernel.h"
#include "testutil.h"
/* the plugins' ports, for plugin_ports_take_anything */
#include "../plugins/live_ports.c"

#define RATE 48000.0
#define PI 3.14159265358979323846

static float *tone(size_t n, int ch, double hz)
{
    float *x = malloc(n * (size_t)ch * sizeof *x);
    size_t i;
    int c;
    for (i = 0; i < n; i++)
        for (c = 0; c < ch; c++)
            x[i * (size_t)ch + (size_t)c] = (float)(0.5 * sin(2 * PI * hz * (c + 1) * (double)i / RATE));
    return x;
}

/* At pace the output is the input `latency` frames later: exactly for the
 * kernels that interpolate (tent, Keys: weight 1 on the frame), within the
 * sinc kernels' own ripple for them; silence before. */
START_TEST(pace_is_a_delay)
{
    size_t ki;
    const size_t n = 6000;
    for (ki = 0; ki < rp_kernel_count(); ki++) {
        rp_kernel k = tu_kernel_at(ki);
        int err;
        rp_live *L = rp_live_new(2, k, RATE, 300, 2000, &err);
        float *x = tone(n, 2, 440), *y = malloc(n * 2 * sizeof *y);
        long long d;
        size_t i;
        double worst = 0;
        ck_assert_ptr_nonnull(L);
        d = rp_live_latency(L);
        ck_assert_int_eq(d, 300 > (long long)ceil(rpi_kernel_find(k)->support) + 1
                                ? 300 : (long long)ceil(rpi_kernel_find(k)->support) + 1);
        ck_assert_int_eq(rp_live_process(L, x, y, n), RP_OK);
        /* silence until the kernel's first tap reaches frame 0 */
        for (i = 0; i < (size_t)(d - (long long)ceil(rpi_kernel_find(k)->support) - 1) * 2; i++)
            ck_assert(y[i] == 0.0f);
        for (i = (size_t)d + 200; i < n - 200; i++) {
            double e = fabs((double)y[2 * i] - (double)x[2 * (i - (size_t)d)]);
            worst = e > worst ? e : worst;
        }
        if (k == RP_KERNEL_LINEAR || k == RP_KERNEL_CUBIC)
            ck_assert_msg(worst == 0.0, "%s at pace: %g off the delayed input",
                          rp_kernel_name(k), worst);
        else
            ck_assert_msg(worst < 1e-5, "%s at pace: %g off the delayed input",
                          rp_kernel_name(k), worst);
        free(x);
        free(y);
        rp_live_free(L);
    }
}
END_TEST

/* Run n frames in blocks of at most `maxb` (random when > 0) with the
 * control events at fixed frames: slow down, stop, back, on with an LFO. */
static void run_events(rp_live *L, const float *x, float *y, size_t n, int ch, size_t maxb,
                       uint64_t seed)
{
    static const struct {
        size_t at;
        double speed;
        long long ramp;
    } ev[] = { { 1000, 0.5, 2400 }, { 5000, 0.0, 3000 }, { 9000, -0.7, 1000 },
               { 12000, 2.5, 4000 }, { 20000, 1.0, 0 } };
    size_t pos = 0, e = 0;
    while (pos < n) {
        size_t b = maxb ? 1 + tu_rand(&seed) % maxb : n - pos;
        if (e < sizeof ev / sizeof ev[0] && pos == ev[e].at) {
            ck_assert_int_eq(rp_live_set_speed(L, ev[e].speed, ev[e].ramp), RP_OK);
            if (e == 3)
                ck_assert_int_eq(rp_live_set_lfo(L, 5.5, 0.05, RP_LFO_SINE), RP_OK);
            e++;
        }
        if (e < sizeof ev / sizeof ev[0] && pos + b > ev[e].at)
            b = ev[e].at - pos;
        if (pos + b > n)
            b = n - pos;
        ck_assert_int_eq(rp_live_process(L, x + pos * (size_t)ch, y + pos * (size_t)ch, b),
                         RP_OK);
        pos += b;
    }
}

START_TEST(blocks_do_not_matter)
{
    const int ch = 3;
    const size_t n = tu_light() ? 16000 : 26000;
    size_t ki;
    for (ki = 0; ki < rp_kernel_count(); ki++) {
        rp_kernel k = tu_kernel_at(ki);
        float *x, *a, *b;
        int err, t;
        if (tu_light() && k == RP_KERNEL_SINC_BEST)
            continue; /* valgrind: the sinc kernels once */
        x = tone(n, ch, 700);
        a = malloc(n * ch * sizeof *a);
        b = malloc(n * ch * sizeof *b);
        for (t = 0; t < 3; t++) {
            rp_live *L = rp_live_new(ch, k, RATE, 4000, 30000, &err);
            ck_assert_ptr_nonnull(L);
            rp_live_set_tape(L, 1);
            run_events(L, x, t == 0 ? a : b, n, ch, t == 0 ? 0 : t == 1 ? 1 : 997, 5 + t);
            rp_live_free(L);
            if (t)
                ck_assert_msg(memcmp(a, b, n * ch * sizeof *a) == 0,
                              "%s: blocks %d give other bytes", rp_kernel_name(k), t);
        }
        free(x);
        free(a);
        free(b);
    }
}
END_TEST

/* The position after a slow-down, a ramp and the LFO, against the
 * closed forms here, and over an hour at a speed just under pace (the lag
 * grows by 1e-7 a frame: 17 frames an hour) within 1e-9 frames. */
START_TEST(position_is_the_integral)
{
    int err;
    rp_live *L = rp_live_new(1, RP_KERNEL_CUBIC, RATE, 100, 1 << 20, &err);
    const size_t blk = 4096;
    float *x = calloc(blk, sizeof *x), *y = malloc(blk * sizeof *y);
    long long k = 0, hour = tu_light() ? 4800000 : 172800000;
    long double want;
    ck_assert_ptr_nonnull(L);
    ck_assert_double_eq_tol(rp_live_position(L), -100.0, 1e-12);
    /* a ramp from 1 to 0.5 over 1000 frames: -100 + 750 + 0.5 (t - 1000) */
    ck_assert_int_eq(rp_live_set_speed(L, 0.5, 1000), RP_OK);
    ck_assert_int_eq(rp_live_process(L, x, y, 1000), RP_OK);
    ck_assert_double_eq_tol(rp_live_position(L), -100.0 + 750.0, 1e-9);
    ck_assert_double_eq_tol(rp_live_speed(L), 0.5, 1e-15);
    ck_assert_int_eq(rp_live_process(L, x, y, 500), RP_OK);
    ck_assert_double_eq_tol(rp_live_position(L), -100.0 + 750.0 + 250.0, 1e-9);
    /* the LFO at 2 Hz, depth 0.1: + 0.1 (1 - cos(2 pi 2 t / R)) / (2 pi 2 / R) */
    ck_assert_int_eq(rp_live_set_lfo(L, 2.0, 0.1, RP_LFO_SINE), RP_OK);
    {
        long double base = rp_live_position(L);
        long long t0 = 1500, t = 1500 + 3000, q;
        for (q = t0; q < t; q += 1000)
            ck_assert_int_eq(rp_live_process(L, x, y, 1000), RP_OK);
        want = base + 0.5L * 3000 +
               0.1L * (cosl(2 * 3.14159265358979323846L * 2 * t0 / 48000.0L) -
                       cosl(2 * 3.14159265358979323846L * 2 * t / 48000.0L)) /
                   (2 * 3.14159265358979323846L * 2 / 48000.0L);
        ck_assert_double_eq_tol(rp_live_position(L), (double)want, 1e-9);
    }
    rp_live_free(L);
    /* an hour just under pace */
    L = rp_live_new(1, RP_KERNEL_LINEAR, RATE, 100, 1 << 20, &err);
    ck_assert_int_eq(rp_live_set_speed(L, 1.0 - 1e-7, 0), RP_OK);
    for (k = 0; k < hour; k += (long long)blk)
        ck_assert_int_eq(rp_live_process(L, x, y, blk), RP_OK);
    {
        long long whole;
        double frac;
        long double err;
        want = -100.0L + (long double)(1.0 - 1e-7) * (long double)k; /* the speed given, a double */
        ck_assert_int_eq(rp_live_head(L, &whole, &frac), RP_OK);
        err = ((long double)whole + (long double)frac) - want;
        printf("live: after %lld frames (%.2f h at 48 kHz) the head is %.2Le frames off the "
               "integral\n", k, (double)k / RATE / 3600, err);
        ck_assert_msg(fabsl(err) < 1e-9L, "after %lld frames the head is %.3Le frames off", k,
                      err);
    }
    free(x);
    free(y);
    rp_live_free(L);
}
END_TEST

/* Slowed down the head falls behind until the buffer's far end, then is
 * pulled along at pace (max_lag behind); sped up it eats the lag and
 * waits at the newest frame. The memory is fixed at creation. */
/* The live stream's LFO is the map's (map_lfo.c): a live head at pace
 * under an LFO moves as a map at v = 1 under the same LFO places its
 * outputs, sine and triangle, to 1e-9 frames over a minute. */
START_TEST(lfo_is_the_maps)
{
    static const rp_lfo_shape shapes[] = { RP_LFO_SINE, RP_LFO_TRIANGLE };
    size_t i;
    for (i = 0; i < 2; i++) {
        int err;
        /* a latency the LFO's swing (206 frames) stays inside */
        rp_live *L = rp_live_new(1, RP_KERNEL_LINEAR, RATE, 1000, 1 << 20, &err);
        rp_map *map = tu_map("0 1", RP_MODE_SOURCE, RATE, -1);
        float x[4800], y[4800];
        double p0;
        long long t;
        memset(x, 0, sizeof x);
        ck_assert_ptr_nonnull(L);
        ck_assert_int_eq(rp_live_set_lfo(L, 3.7, 0.05, shapes[i]), RP_OK);
        ck_assert_int_eq(rp_map_set_lfo(map, 3.7, 0.05, shapes[i]), RP_OK);
        p0 = rp_live_position(L);
        for (t = 4800; t <= 60 * (long long)RATE; t += 4800) {
            ck_assert_int_eq(rp_live_process(L, x, y, 4800), RP_OK);
            ck_assert_msg(fabs((rp_live_position(L) - p0) - rp_map_position(map, (double)t)) <=
                              1e-9, "shape %d at frame %lld: live %.12f, map %.12f", (int)i, t,
                          rp_live_position(L) - p0, rp_map_position(map, (double)t));
        }
        ck_assert_int_eq(rp_live_set_lfo(L, 3.7, 0.05, (rp_lfo_shape)7), RP_ERR_ARG);
        rp_live_free(L);
        rp_map_free(map);
    }
}
END_TEST

START_TEST(held_between_the_ends)
{
    int err;
    const size_t blk = 1000;
    rp_live *L = rp_live_new(2, RP_KERNEL_SINC, RATE, 500, 6000, &err);
    float *x = tone(blk, 2, 300), *y = malloc(blk * 2 * sizeof *y);
    size_t mem;
    int i;
    ck_assert_ptr_nonnull(L);
    mem = rp_live_memory(L);
    ck_assert_int_eq(rp_live_set_speed(L, 0.25, 0), RP_OK);
    for (i = 0; i < 40; i++)
        ck_assert_int_eq(rp_live_process(L, x, y, blk), RP_OK);
    /* lag 6000 at 40000 frames: the head glided to pace a frame short of
     * the buffer's far end, and stays there at pace */
    ck_assert_double_ge(rp_live_position(L), 40000.0 - 6000.0);
    ck_assert_double_le(rp_live_position(L), 40000.0 - 6000.0 + 2.0);
    ck_assert_double_eq(rp_live_speed(L), 1.0);
    ck_assert_int_eq(rp_live_set_speed(L, 3.0, 0), RP_OK);
    for (i = 0; i < 40; i++)
        ck_assert_int_eq(rp_live_process(L, x, y, blk), RP_OK);
    /* the lag eaten: at pace, short of the newest frame the kernel at
     * speed 3 can use (ceil(82 x 3) + 1 behind), and never past r1 + 1 */
    ck_assert_double_le(rp_live_position(L), 80000.0 - 83.0);
    ck_assert_double_ge(rp_live_position(L), 80000.0 - 260.0);
    ck_assert_double_eq(rp_live_speed(L), 1.0);
    ck_assert_uint_eq(rp_live_memory(L), mem);
    ck_assert_uint_lt(mem, 6000 * 2 * 2 * sizeof(float) + (4u << 20));
    free(x);
    free(y);
    rp_live_free(L);
}
END_TEST

/* A speed step from 1 to 0.5 ramped over 100 ms makes no jump on a tone:
 * no sample-to-sample step larger than the tone's own slope allows; and
 * with the tape level a stop ends in silence (exact zeros), without it in
 * a held value. */
START_TEST(ramps_do_not_click)
{
    const size_t n = 30000;
    const double hz = 1000, amp = 0.5;
    float *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
    int err;
    size_t i;
    double worst = 0, bound = amp * 2 * PI * hz / RATE * 1.02;
    rp_live *L = rp_live_new(1, RP_KERNEL_SINC, RATE, 200, 20000, &err);
    for (i = 0; i < n; i++)
        x[i] = (float)(amp * sin(2 * PI * hz * (double)i / RATE));
    ck_assert_int_eq(rp_live_process(L, x, y, 10000), RP_OK);
    ck_assert_int_eq(rp_live_set_speed(L, 0.5, 4800), RP_OK);
    ck_assert_int_eq(rp_live_process(L, x + 10000, y + 10000, n - 10000), RP_OK);
    for (i = 1000; i + 1 < n; i++) {
        double d = fabs((double)y[i + 1] - (double)y[i]);
        worst = d > worst ? d : worst;
    }
    ck_assert_msg(worst <= bound, "a step of %g where the slope allows %g", worst, bound);
    rp_live_free(L);
    for (i = 0; i < 2; i++) {
        size_t j;
        L = rp_live_new(1, RP_KERNEL_CUBIC, RATE, 200, 20000, &err);
        rp_live_set_tape(L, (int)i);
        ck_assert_int_eq(rp_live_set_speed(L, 0.0, 2000), RP_OK);
        ck_assert_int_eq(rp_live_process(L, x, y, 8000), RP_OK);
        for (j = 3000; j < 8000; j++) {
            if (i)
                ck_assert(y[j] == 0.0f);
            else
                ck_assert(y[j] == y[3000]);
        }
        ck_assert(i || y[3000] != 0.0f);
        rp_live_free(L);
    }
    free(x);
    free(y);
}
END_TEST

/* A host's automation at random (ramps of 10 to 300 ms between speeds of
 * -0.5 to 2.5, tape stops, under a vibrato), with a lag of 0.4 s
 * that it runs out of and fills up again and again: the head never jumps
 * (each frame's step of position lies between the two speeds around it),
 * its speed never jumps (the glides to pace are smooth in speed and slope,
 * as the control's ramps are), and on a 1 kHz tone no sample-to-sample
 * step is larger than the tone's slope at that step of position allows.
 * 0.9.0 jumped 17 frames where a sinc head caught up. */
START_TEST(catch_ups_do_not_click)
{
    static const rp_kernel kernels[] = { RP_KERNEL_CUBIC, RP_KERNEL_SINC, RP_KERNEL_SINC_BEST };
    const double hz = 1000, amp = 0.5, slope = amp * 2 * PI * hz / RATE;
    const size_t n = (size_t)((tu_light() ? 3 : 12) * RATE);
    float *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
    size_t ki, k;
    for (k = 0; k < n; k++)
        x[k] = (float)(amp * sin(2 * PI * hz * (double)k / RATE));
    for (ki = 0; ki < sizeof kernels / sizeof kernels[0]; ki++) {
        int err, paces = 0;
        unsigned long long s = 20261223ULL + ki;
        rp_live *L = rp_live_new(1, kernels[ki], RATE, 0, (long long)(0.4 * RATE), &err);
        long long next = 2400;
        double p0, u0, worst = 0, dp_last = 0;
        ck_assert_ptr_nonnull(L);
        rp_live_set_tape(L, 1);
        /* a vibrato throughout (an LFO switched on or off is a step of
         * the speed, as the host asks: not what this test is about) */
        ck_assert_int_eq(rp_live_set_lfo(L, 4.5, 0.05, RP_LFO_SINE), RP_OK);
        p0 = rp_live_position(L);
        u0 = rp_live_speed(L);
        for (k = 0; k < n; k++) {
            double p1, u1, dp;
            if ((long long)k == next) {
                double r1, r2, r3;
                s = s * 6364136223846793005ULL + 1442695040888963407ULL;
                r1 = (double)(s >> 11) / 9007199254740992.0;
                s = s * 6364136223846793005ULL + 1442695040888963407ULL;
                r2 = (double)(s >> 11) / 9007199254740992.0;
                s = s * 6364136223846793005ULL + 1442695040888963407ULL;
                r3 = (double)(s >> 11) / 9007199254740992.0;
                ck_assert_int_eq(rp_live_set_speed(L, r1 < 0.1 ? 0.0 : -0.5 + 3.0 * r2,
                                                   (long long)((0.01 + 0.29 * r3) * RATE)),
                                 RP_OK);
                next += (long long)((0.05 + 0.6 * r2) * RATE);
            }
            ck_assert_int_eq(rp_live_process(L, x + k, y + k, 1), RP_OK);
            p1 = rp_live_position(L);
            u1 = rp_live_speed(L);
            dp = p1 - p0;
            /* no jump of the head: its step lies between the speeds */
            ck_assert_msg(dp >= fmin(u0, u1) - 1e-6 && dp <= fmax(u0, u1) + 1e-6,
                          "kernel %d, frame %zu: the head moved %.9g between speeds %.9g and "
                          "%.9g", (int)kernels[ki], k, dp, u0, u1);
            ck_assert_msg(fabs(u1 - u0) <= 0.01, "kernel %d, frame %zu: the speed jumped "
                          "%.9g -> %.9g", (int)kernels[ki], k, u0, u1);
            paces += u0 != 1.0 && u1 == 1.0;
            /* the tone's step from frame k - 1 to k (the head's step before
             * this one), where the kernel reads real frames only */
            if (k > 0 && p0 > 1000) {
                double d = fabs((double)y[k] - (double)y[k - 1]);
                /* cubic widened past w = 1 weighs unevenly by the fraction
                 * (its steps scatter by 3 %); the sincs are clean */
                double allow = kernels[ki] == RP_KERNEL_CUBIC
                                   ? slope * fmax(fabs(dp_last), 0.02) * 1.06 + 2e-4
                                   : slope * fmax(fabs(dp_last), 0.02) * 1.002 + 2e-5;
                if (d - allow > worst)
                    worst = d - allow;
                ck_assert_msg(d <= allow, "kernel %d, frame %zu: a step of %.6g where the "
                              "tone allows %.6g (the head moved %.6g)", (int)kernels[ki], k,
                              d, allow, dp_last);
            }
            dp_last = dp;
            p0 = p1;
            u0 = u1;
        }
        /* it did reach pace again (3 s of the light run: at least once) */
        ck_assert_int_gt(paces, tu_light() ? 0 : 3);
        rp_live_free(L);
    }
    free(x);
    free(y);
}
END_TEST

/* The plugins' ports (plugins/live_ports.c, included here) take whatever
 * a host sends: every control at random among inf, -inf, NaN, +-1e30,
 * the ends of its range and values inside, changed every block, with the
 * kernel and the lag reread at activate; the output stays finite and no
 * cast is undefined (make check-asan runs this under UBSan: 0.9.0's
 * (long long)(ramp + 0.5) of Ramp = inf was undefined). */
START_TEST(plugin_ports_take_anything)
{
    static const float odd[] = { INFINITY, -INFINITY, NAN, 1e30f, -1e30f, 0, -1, 0.5f, 4, 100 };
    float ctl[LP_CONTROLS], in[2 * 300], out[2 * 300];
    unsigned long long s = 99;
    size_t i;
    int round, p;
    live_ports *lp = live_ports_new(2, 48000);
    ck_assert_ptr_nonnull(lp);
    for (p = 0; p < LP_CONTROLS; p++) {
        ctl[p] = 0;
        live_ports_connect(lp, (unsigned long)p, &ctl[p]);
    }
    live_ports_connect(lp, LP_CONTROLS, in);
    live_ports_connect(lp, LP_CONTROLS + 1, in + 300);
    live_ports_connect(lp, LP_CONTROLS + 2, out);
    live_ports_connect(lp, LP_CONTROLS + 3, out + 300);
    for (i = 0; i < 600; i++)
        in[i] = (float)sin(0.05 * (double)i);
    for (round = 0; round < (tu_light() ? 60 : 400); round++) {
        for (p = 0; p < LP_CONTROLS - 1; p++) {
            s = s * 6364136223846793005ULL + 1442695040888963407ULL;
            ctl[p] = (s >> 60) < 10 ? odd[(s >> 60)] : (float)((s >> 11) % 1000) / 100.0f;
        }
        if (round % 50 == 0)
            live_ports_activate(lp);
        live_ports_run(lp, 300);
        for (i = 0; i < 600; i++)
            ck_assert_msg(isfinite(out[i]), "round %d: output %zu is %g", round, i,
                          (double)out[i]);
    }
    live_ports_free(lp);
}
END_TEST

START_TEST(bad_arguments)
{
    int err;
    rp_live *L;
    float f[2];
    ck_assert_ptr_null(rp_live_new(0, RP_KERNEL_CUBIC, RATE, 10, 100, &err));
    ck_assert_int_eq(err, RP_ERR_ARG);
    ck_assert_ptr_null(rp_live_new(1, RP_KERNEL_CUBIC, 0, 10, 100, &err));
    ck_assert_ptr_null(rp_live_new(1, RP_KERNEL_CUBIC, RATE, 100, 10, &err));
    ck_assert_ptr_null(rp_live_new(1, (rp_kernel)99, RATE, 10, 100, &err));
    ck_assert_ptr_null(rp_live_new(1, RP_KERNEL_CUBIC, RATE, -1, 100, &err));
    L = rp_live_new(1, RP_KERNEL_DEFAULT, RATE, 0, 100, &err);
    ck_assert_ptr_nonnull(L);
    ck_assert_int_eq(rp_live_latency(L), 83); /* sinc at 48 kHz: 82 + 1 */
    ck_assert_int_eq(rp_live_set_speed(L, 4.5, 0), RP_ERR_ARG);
    ck_assert_int_eq(rp_live_set_speed(L, NAN, 0), RP_ERR_ARG);
    ck_assert_int_eq(rp_live_set_speed(L, 1, -1), RP_ERR_ARG);
    ck_assert_int_eq(rp_live_set_lfo(L, -1, 0.1, RP_LFO_SINE), RP_ERR_ARG);
    ck_assert_int_eq(rp_live_set_lfo(L, 5, 1.5, RP_LFO_SINE), RP_ERR_ARG);
    ck_assert_int_eq(rp_live_process(L, NULL, f, 1), RP_ERR_ARG);
    ck_assert_int_eq(rp_live_process(L, NULL, NULL, 0), RP_OK);
    ck_assert_int_eq(rp_live_process(NULL, f, f, 1), RP_ERR_ARG);
    ck_assert_int_eq(rp_live_latency(NULL), -1);
    rp_live_free(L);
    rp_live_free(NULL);
}
END_TEST

int main(void)
{
    const tu_test tests[] = {
        { pace_is_a_delay, 0 },
        { blocks_do_not_matter, 0 },
        { position_is_the_integral, 0 },
        { lfo_is_the_maps, 0 },
        { held_between_the_ends, 0 },
        { ramps_do_not_click, 0 },
        { catch_ups_do_not_click, 0 },
        { plugin_ports_take_anything, 0 },
        { bad_arguments, 0 }
    };
    return tu_main("live", 600, TU_TESTS(tests));
}
