/*
 * inputs.h - what both benchmarks (bench.c, sinc.c) run on: the generated
 * inputs (60 s of a 48 kHz stereo log sweep with noise; 10 min of 64
 * mocap-like channels at 120 Hz), a schedule as a map, and the clock
 * (thread CPU time). A header of static functions: each benchmark is one
 * file of its own.
 */
#ifndef BENCH_INPUTS_H
#define BENCH_INPUTS_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "reparam.h"

#ifndef TWO_PI
#define TWO_PI 6.283185307179586
#endif

typedef struct input {
    const char *name;
    float *x;
    size_t frames;
    int channels;
    double rate;
} input;

static double now(void)
{
    struct timespec t;
    /* the thread's CPU time: on a shared (virtual) machine the wall clock
     * of the same loop varied 1.5x from run to run; every engine is timed
     * the same way */
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void *xmalloc(size_t n)
{
    void *p = malloc(n ? n : 1);
    if (!p) {
        fprintf(stderr, "bench: out of memory\n");
        exit(1);
    }
    return p;
}

static unsigned long long rng = 0x9e3779b97f4a7c15ULL;
static double noise(void)
{
    rng ^= rng >> 12;
    rng ^= rng << 25;
    rng ^= rng >> 27;
    return (double)((rng * 2685821657736338717ULL) >> 11) / 9007199254740992.0 * 2.0 - 1.0;
}

static input make_audio(void)
{
    input in = { "audio 48k x2, 60 s", NULL, 60 * 48000, 2, 48000 };
    double T = 60.0, f0 = 20.0, f1 = 20000.0, K = T / log(f1 / f0);
    size_t i;
    in.x = xmalloc(in.frames * 2 * sizeof *in.x);
    for (i = 0; i < in.frames; i++) {
        double t = (double)i / in.rate;
        double s = 0.5 * sin(TWO_PI * f0 * K * (exp(t / K) - 1.0));
        in.x[2 * i] = (float)(s + 0.01 * noise());
        in.x[2 * i + 1] = (float)(0.8 * s + 0.01 * noise());
    }
    return in;
}

static input make_mocap(void)
{
    input in = { "mocap 120 Hz x64, 10 min", NULL, 10 * 60 * 120, 64, 120 };
    size_t i;
    int c;
    in.x = xmalloc(in.frames * 64 * sizeof *in.x);
    for (i = 0; i < in.frames; i++) {
        double t = (double)i / in.rate;
        for (c = 0; c < 64; c++) {
            /* a gait-like joint angle: a fundamental near 1 Hz, harmonics */
            double f = 0.8 + 0.01 * c;
            in.x[i * 64 + (size_t)c] =
                (float)(30.0 * sin(TWO_PI * f * t + c) + 8.0 * sin(2 * TWO_PI * f * t + 0.5 * c)
                        + 2.0 * sin(3 * TWO_PI * f * t) + 0.05 * noise());
        }
    }
    return in;
}

static rp_map *schedule(const char *text, const char *file, const input *in)
{
    rp_map_config cfg;
    rp_map *map;
    int err, rc;
    rp_map_config_init(&cfg);
    cfg.rate = in->rate;
    cfg.frames = (long long)in->frames;
    map = rp_map_new(&cfg, &err);
    if (!map) {
        fprintf(stderr, "bench: %s\n", rp_strerror(err));
        exit(1);
    }
    rc = file ? rp_map_load_file(map, file) : rp_map_load_string(map, text, "schedule");
    if (rc != RP_OK) {
        fprintf(stderr, "bench: %s\n", rp_map_error(map));
        exit(1);
    }
    return map;
}


#endif
