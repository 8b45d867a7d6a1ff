/*
 * bench.c - throughput and memory of the stream's kernels against
 * libsamplerate, on the same generated inputs, in one run (doc/PERFORMANCE.md).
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

#define REPEAT 7
#define BLOCK 4096
#define SRC_STEP 16

#include "inputs.h"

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
