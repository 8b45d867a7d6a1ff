/*
 * bench.c - throughput and memory of the stream's kernels against
 * libsamplerate, on the same generated inputs, in one run (README, "Performance").
 *
 *   bench [ramp.vel [audio|mocap [ramp|v=2|v=0.5]]]
 *
 * Inputs: (a) 60 s of 48 kHz stereo float, a log sweep 20 Hz - 20 kHz plus
 * noise; (b) 10 min of 64 channels at 120 Hz, smooth mocap-like curves.
 * Schedules: the ramp file, constant v = 2, constant v = 0.5.
 * Each engine runs the whole input in 4096-frame blocks, best of REPEAT
 * interleaved runs timed in thread CPU time; the figure is input samples
 * (frames x channels) per second.
 * libsamplerate's SRC_LINEAR gets its ratio (1 / h at the current output
 * frame, from our exact map, precomputed outside the timing) updated every
 * 16 output frames, as a varispeed host would drive it.
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include <samplerate.h>

#include "reparam.h"

#define TWO_PI 6.283185307179586
#define REPEAT 7
#define BLOCK 4096
#define SRC_STEP 16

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

/* One run of our stream; returns seconds, stores the output length. */
static double run_reparam(const input *in, const rp_map *map, rp_kernel k, float *out,
                          size_t *made_total, size_t *memory)
{
    int err, rc = RP_OK;
    rp_stream *st = rp_stream_new(map, in->channels, k, RP_SAMPLE_FLOAT, &err);
    size_t pos = 0, total = 0, ch = (size_t)in->channels;
    double t0;
    if (!st) {
        fprintf(stderr, "bench: %s\n", rp_strerror(err));
        exit(1);
    }
    t0 = now();
    while (rc == RP_OK) {
        size_t used = 0, made = 0, nin = in->frames - pos < BLOCK ? in->frames - pos : BLOCK;
        rc = rp_stream_process(st, in->x + pos * ch, nin, &used, out + total * ch, BLOCK,
                               &made, pos + nin == in->frames);
        pos += used;
        total += made;
    }
    t0 = now() - t0;
    if (rc < 0) {
        fprintf(stderr, "bench: %s\n", rp_strerror(rc));
        exit(1);
    }
    *made_total = total;
    *memory = rp_stream_memory(st);
    rp_stream_free(st);
    return t0;
}

/* One run of libsamplerate, ratio from the table every SRC_STEP outputs. */
static double run_src(const input *in, const double *ratio, size_t n_ratio, int type,
                      float *out, size_t cap, size_t *made_total)
{
    int err;
    SRC_STATE *s = src_new(type, in->channels, &err);
    SRC_DATA d;
    size_t pos = 0, total = 0, ch = (size_t)in->channels;
    double t0;
    if (!s) {
        fprintf(stderr, "bench: %s\n", src_strerror(err));
        exit(1);
    }
    memset(&d, 0, sizeof d);
    t0 = now();
    for (;;) {
        size_t r = total / SRC_STEP;
        size_t nin = in->frames - pos < BLOCK ? in->frames - pos : BLOCK;
        d.data_in = in->x + pos * ch;
        d.input_frames = (long)nin;
        d.data_out = out + total * ch;
        d.output_frames = (long)(cap - total < SRC_STEP ? cap - total : SRC_STEP);
        d.src_ratio = ratio[r < n_ratio ? r : n_ratio - 1];
        d.end_of_input = pos + nin == in->frames;
        if ((err = src_process(s, &d)) != 0) {
            fprintf(stderr, "bench: %s\n", src_strerror(err));
            exit(1);
        }
        pos += (size_t)d.input_frames_used;
        total += (size_t)d.output_frames_gen;
        if (d.end_of_input && d.output_frames_gen == 0)
            break;
        if (total == cap)
            break;
    }
    t0 = now() - t0;
    src_delete(s);
    *made_total = total;
    return t0;
}

int main(int argc, char **argv)
{
    const char *ramp = argc > 1 ? argv[1] : "bench/ramp.vel";
    const char *only = argc > 2 ? argv[2] : NULL;  /* "audio" or "mocap" */
    const char *only_s = argc > 3 ? argv[3] : NULL; /* "ramp", "v=2", "v=0.5" */
    input inputs[2];
    struct {
        const char *name, *text, *file;
    } sched[3];
    int i, j, failed = 0;
    struct rusage ru;
    double worst_lin = 1e300, worst_cub = 1e300;

    sched[0].name = "ramp";
    sched[0].text = NULL;
    sched[0].file = ramp;
    sched[1].name = "v=2";
    sched[1].text = "0 2\n";
    sched[1].file = NULL;
    sched[2].name = "v=0.5";
    sched[2].text = "0 0.5\n";
    sched[2].file = NULL;

    inputs[0] = make_audio();
    inputs[1] = make_mocap();
    printf("reparam %s bench: M input samples/s (frames x channels / CPU s), best of %d,\n"
           "blocks of %d frames; SRC_LINEAR ratio updated every %d output frames\n\n",
           rp_version(), REPEAT, BLOCK, SRC_STEP);
    printf("%-26s %-6s %10s %10s %10s %8s %8s %9s\n", "input", "sched", "linear", "cubic",
           "SRC_LIN", "lin/SRC", "cub/SRC", "stream");
    for (i = 0; i < 2; i++) {
        const input *in = &inputs[i];
        if (only && strncmp(in->name, only, strlen(only)) != 0)
            continue;
        for (j = 0; j < 3; j++) {
            if (only_s && strcmp(sched[j].name, only_s) != 0)
                continue;
            {
            rp_map *map = schedule(sched[j].text, sched[j].file, in);
            size_t M = (size_t)rp_map_output_length(map, (long long)in->frames);
            size_t cap = M + M / 8 + 64, n_ratio = cap / SRC_STEP + 1, r, made, mem = 0;
            float *out = xmalloc(cap * (size_t)in->channels * sizeof *out);
            double *ratio = xmalloc(n_ratio * sizeof *ratio);
            double best[3] = { 1e300, 1e300, 1e300 }, samples;
            int rep;
            for (r = 0; r < n_ratio; r++)
                ratio[r] = 1.0 / rp_map_step(map, (double)(r * SRC_STEP) + 0.5 * SRC_STEP);
            for (rep = 0; rep < REPEAT; rep++) {
                double t = run_reparam(in, map, RP_KERNEL_LINEAR, out, &made, &mem);
                if (made != M) {
                    fprintf(stderr, "bench: linear made %zu of %zu frames\n", made, M);
                    failed = 1;
                }
                best[0] = t < best[0] ? t : best[0];
                t = run_reparam(in, map, RP_KERNEL_CUBIC, out, &made, &mem);
                best[1] = t < best[1] ? t : best[1];
                t = run_src(in, ratio, n_ratio, SRC_LINEAR, out, cap, &made);
                best[2] = t < best[2] ? t : best[2];
            }
            samples = (double)in->frames * in->channels / 1e6;
            printf("%-26s %-6s %10.1f %10.1f %10.1f %7.2fx %7.2fx %6zu KiB\n", in->name,
                   sched[j].name, samples / best[0], samples / best[1], samples / best[2],
                   best[2] / best[0], best[2] / best[1], mem / 1024);
            if (best[2] / best[0] < worst_lin)
                worst_lin = best[2] / best[0];
            if (best[2] / best[1] < worst_cub)
                worst_cub = best[2] / best[1];
            free(out);
            free(ratio);
            rp_map_free(map);
            }
        }
    }
    getrusage(RUSAGE_SELF, &ru);
    printf("\nworst ratios: linear %.2fx SRC_LINEAR (target >= 2), cubic %.2fx (target >= 1)\n",
           worst_lin, worst_cub);
    printf("peak RSS of the whole bench (inputs and outputs in memory): %ld KiB\n",
           ru.ru_maxrss);
    free(inputs[0].x);
    free(inputs[1].x);
    return failed;
}
