/*
 * sinc.c - the sinc kernels against libsamplerate's sinc converters and
 * soxr's variable-rate mode, in one run: throughput on the inputs and
 * schedules of bench.c, the stream's memory, and the quality figures of
 * tests/check_quality.c for every engine, side by side; a table on stdout
 * and the same rows as CSV (argv[2], default build/bench-sinc.csv).
 *
 *   sinc [ramp.vel [out.csv]]
 *
 * The peers are driven as a varispeed host drives them: libsamplerate's
 * ratio (1 / h at the middle of the block, from our exact map, computed
 * outside the timing) set every 16 or every 256 output frames; soxr
 * created with SOXR_VR and soxr_set_io_ratio(h) at the same points. Their
 * output is measured as it comes: no delay is fitted.
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <samplerate.h>
#include <soxr.h>

#include "reparam.h"
#include "inputs.h"

#define REPEAT 3
#define BLOCK 4096
#define RATE 48000.0

typedef enum { E_SINC, E_BEST, E_SRC_MED, E_SRC_BEST, E_SOXR, E_LANCZOS } engine_kind;

typedef struct engine {
    const char *name;
    engine_kind kind;
    size_t step;        /* peers: output frames between ratio updates      */
} engine;

static const engine engines[] = {
    { "sinc", E_SINC, 0 },          { "sinc-best", E_BEST, 0 },
    { "SRC_MED/16", E_SRC_MED, 16 }, { "SRC_MED/256", E_SRC_MED, 256 },
    { "SRC_BEST/16", E_SRC_BEST, 16 }, { "SRC_BEST/256", E_SRC_BEST, 256 },
    { "soxr_VR/16", E_SOXR, 16 },   { "soxr_VR/256", E_SOXR, 256 },
    /* a short kernel for scale: where its quality stands beside the sinc's */
    { "lanczos3", E_LANCZOS, 0 },
};
#define N_ENGINES (sizeof engines / sizeof engines[0])

static void die(const char *what, const char *why)
{
    fprintf(stderr, "bench: %s: %s\n", what, why);
    exit(1);
}

static input make_tone(double hz, double seconds)
{
    input in = { "tone", NULL, (size_t)(seconds * RATE), 1, RATE };
    size_t i;
    in.x = xmalloc(in.frames * sizeof *in.x);
    for (i = 0; i < in.frames; i++)
        in.x[i] = (float)sin(TWO_PI * hz * (double)i / RATE);
    return in;
}

/* One run of one engine over the whole input; returns CPU seconds. */
static double run(const engine *e, const input *in, const rp_map *map, float *out,
                  size_t cap, size_t *made_total, size_t *memory)
{
    size_t pos = 0, total = 0, ch = (size_t)in->channels;
    double t0;
    *memory = 0;
    if (e->kind == E_SINC || e->kind == E_BEST || e->kind == E_LANCZOS) {
        int err, rc = RP_OK;
        rp_stream *st = rp_stream_new(map, in->channels,
                                      e->kind == E_SINC   ? RP_KERNEL_SINC
                                      : e->kind == E_BEST ? RP_KERNEL_SINC_BEST
                                                          : RP_KERNEL_LANCZOS3,
                                      RP_SAMPLE_FLOAT, &err);
        if (!st)
            die("stream", rp_strerror(err));
        t0 = now();
        while (rc == RP_OK) {
            size_t used = 0, made = 0, nin = in->frames - pos < BLOCK ? in->frames - pos : BLOCK;
            size_t room = cap - total < BLOCK ? cap - total : BLOCK;
            rc = rp_stream_process(st, in->x + pos * ch, nin, &used, out + total * ch, room,
                                   &made, pos + nin == in->frames);
            pos += used;
            total += made;
        }
        t0 = now() - t0;
        if (rc < 0)
            die("stream", rp_strerror(rc));
        *memory = rp_stream_memory(st);
        rp_stream_free(st);
    } else if (e->kind == E_SOXR) {
        soxr_error_t err;
        soxr_quality_spec_t q = soxr_quality_spec(SOXR_HQ, SOXR_VR);
        double h_max = 1.0, r;
        soxr_t s;
        size_t k;
        for (k = 0; k < cap; k += e->step)
            if ((r = rp_map_step(map, (double)k)) > h_max)
                h_max = r;
        s = soxr_create(h_max, 1.0, ch, &err, NULL, &q, NULL);
        if (!s)
            die("soxr", err);
        t0 = now();
        for (;;) {
            size_t idone = 0, odone = 0, nin = in->frames - pos < BLOCK ? in->frames - pos : BLOCK;
            size_t room = cap - total < e->step ? cap - total : e->step;
            soxr_set_io_ratio(s, rp_map_step(map, (double)total + 0.5 * (double)e->step), 0);
            err = soxr_process(s, nin ? in->x + pos * ch : NULL, nin, &idone, out + total * ch,
                               room, &odone);
            if (err)
                die("soxr", err);
            pos += idone;
            total += odone;
            if ((nin == 0 && odone == 0) || total == cap)
                break;
        }
        t0 = now() - t0;
        soxr_delete(s);
    } else {
        int err;
        SRC_STATE *s = src_new(e->kind == E_SRC_MED ? SRC_SINC_MEDIUM_QUALITY
                                                    : SRC_SINC_BEST_QUALITY,
                               in->channels, &err);
        SRC_DATA d;
        if (!s)
            die("libsamplerate", src_strerror(err));
        memset(&d, 0, sizeof d);
        t0 = now();
        for (;;) {
            size_t nin = in->frames - pos < BLOCK ? in->frames - pos : BLOCK;
            d.data_in = in->x + pos * ch;
            d.input_frames = (long)nin;
            d.data_out = out + total * ch;
            d.output_frames = (long)(cap - total < e->step ? cap - total : e->step);
            d.src_ratio = 1.0 / rp_map_step(map, (double)total + 0.5 * (double)e->step);
            d.end_of_input = pos + nin == in->frames;
            if ((err = src_process(s, &d)) != 0)
                die("libsamplerate", src_strerror(err));
            pos += (size_t)d.input_frames_used;
            total += (size_t)d.output_frames_gen;
            if ((d.end_of_input && d.output_frames_gen == 0) || total == cap)
                break;
        }
        t0 = now() - t0;
        src_delete(s);
    }
    *made_total = total;
    return t0;
}

/* The quality figures of tests/check_quality.c, for one engine: the
 * passband-edge tones at both edges the kernels are built for (0.9 of the
 * output's Nyquist for sinc, 0.95 for sinc-best), at v = 0.5 and v = 2,
 * so that each peer is measured at the edge of the kernel it is set
 * against. */
typedef struct quality {
    double ramp997, ramp7919, fold, slow997;
    double edge90_slow, edge90_fast, edge95_slow, edge95_fast;
} quality;

static double tone_figure(const engine *e, const char *vel, const char *file, double hz,
                          int level)
{
    input in = make_tone(hz, 6.0);
    rp_map *map = schedule(vel, file, &in);
    size_t M = (size_t)rp_map_output_length(map, (long long)in.frames), made, mem, k;
    size_t trim = (size_t)(0.5 * RATE);
    float *y = xmalloc((M + M / 4 + 64) * sizeof *y);
    long double sig = 0, err = 0, pow = 0;
    run(e, &in, map, y, M, &made, &mem);
    for (k = trim; k + trim < M && k < made; k++) {
        double ref = sin(TWO_PI * hz * rp_map_position(map, (double)k) / RATE);
        sig += (long double)ref * ref;
        err += ((long double)y[k] - ref) * ((long double)y[k] - ref);
        pow += (long double)y[k] * y[k];
    }
    if (made < M)  /* what a peer did not deliver counts as error */
        err += (long double)(M - made) / 2;
    free(y);
    free(in.x);
    rp_map_free(map);
    if (level)
        return (double)(10.0L * log10l(2.0L * pow / (long double)(M - 2 * trim)));
    return err > 0 ? (double)(10.0L * log10l(sig / err)) : 400.0;
}

static quality measure(const engine *e, const char *ramp)
{
    quality q;
    q.ramp997 = tone_figure(e, NULL, ramp, 997, 0);
    q.ramp7919 = tone_figure(e, NULL, ramp, 7919, 0);
    q.fold = tone_figure(e, "0 2", NULL, 0.7 * RATE / 2, 1);
    q.slow997 = tone_figure(e, "0 0.5", NULL, 997, 0);
    q.edge90_slow = tone_figure(e, "0 0.5", NULL, 0.9 * RATE / 2, 0);
    q.edge90_fast = tone_figure(e, "0 2", NULL, 0.9 * RATE / 4, 0);
    q.edge95_slow = tone_figure(e, "0 0.5", NULL, 0.95 * RATE / 2, 0);
    q.edge95_fast = tone_figure(e, "0 2", NULL, 0.95 * RATE / 4, 0);
    return q;
}

int main(int argc, char **argv)
{
    const char *ramp = argc > 1 ? argv[1] : "bench/ramp.vel";
    const char *csv_path = argc > 2 ? argv[2] : "build/bench-sinc.csv";
    static const char *sched_name[3] = { "ramp", "v=2", "v=0.5" };
    static const char *sched_text[3] = { NULL, "0 2\n", "0 0.5\n" };
    input inputs[2];
    quality q[N_ENGINES];
    double tput[2][3][N_ENGINES];
    size_t mem[2][3][2];
    FILE *csv = fopen(csv_path, "w");
    size_t e;
    int i, j;
    if (!csv)
        die(csv_path, "cannot write");
    printf("reparam %s sinc bench: M input samples/s (frames x channels / CPU s), best of "
           "%d;\nquality on 6 s float32 tones at 48 kHz against x(p(k)), no delay fitted\n\n",
           rp_version(), REPEAT);
    for (e = 0; e < N_ENGINES; e++)
        q[e] = measure(&engines[e], ramp);
    inputs[0] = make_audio();
    inputs[1] = make_mocap();
    for (i = 0; i < 2; i++)
        for (j = 0; j < 3; j++) {
            rp_map *map = schedule(sched_text[j], j ? NULL : ramp, &inputs[i]);
            size_t M = (size_t)rp_map_output_length(map, (long long)inputs[i].frames), made, m;
            float *out = xmalloc((M + 64) * (size_t)inputs[i].channels * sizeof *out);
            int rep;
            for (e = 0; e < N_ENGINES; e++)
                tput[i][j][e] = 1e300;
            for (rep = 0; rep < REPEAT; rep++)
                for (e = 0; e < N_ENGINES; e++) {
                    double t = run(&engines[e], &inputs[i], map, out, M, &made, &m);
                    if (t < tput[i][j][e])
                        tput[i][j][e] = t;
                    if (e < 2)
                        mem[i][j][e] = m;
                }
            for (e = 0; e < N_ENGINES; e++)
                tput[i][j][e] = (double)inputs[i].frames * inputs[i].channels / 1e6 /
                                tput[i][j][e];
            free(out);
            rp_map_free(map);
        }
    fprintf(csv, "engine,ramp_997_snr_db,ramp_7919_snr_db,fold_v2_dbfs,v0.5_997_snr_db,"
                 "edge0.9_v0.5_snr_db,edge0.9_v2_snr_db,edge0.95_v0.5_snr_db,edge0.95_v2_snr_db");
    for (i = 0; i < 2; i++)
        for (j = 0; j < 3; j++)
            fprintf(csv, ",%s %s Msamples/s", i ? "mocap" : "audio", sched_name[j]);
    fprintf(csv, "\n");
    printf("%-13s %8s %8s %8s %8s %8s %8s %8s %8s |", "engine", "ramp997", "ramp7919", "fold",
           "v.5 997", "e.9 v.5", "e.9 v2", "e.95 v.5", "e.95 v2");
    for (i = 0; i < 2; i++)
        for (j = 0; j < 3; j++)
            printf(" %5s:%-5s", i ? "mocap" : "audio", sched_name[j]);
    printf("\n");
    for (e = 0; e < N_ENGINES; e++) {
        printf("%-13s %8.1f %8.1f %8.1f %8.1f %8.1f %8.1f %8.1f %8.1f |", engines[e].name,
               q[e].ramp997, q[e].ramp7919, q[e].fold, q[e].slow997, q[e].edge90_slow,
               q[e].edge90_fast, q[e].edge95_slow, q[e].edge95_fast);
        fprintf(csv, "%s,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f", engines[e].name, q[e].ramp997,
                q[e].ramp7919, q[e].fold, q[e].slow997, q[e].edge90_slow, q[e].edge90_fast,
                q[e].edge95_slow, q[e].edge95_fast);
        for (i = 0; i < 2; i++)
            for (j = 0; j < 3; j++) {
                printf(" %11.2f", tput[i][j][e]);
                fprintf(csv, ",%.3f", tput[i][j][e]);
            }
        printf("\n");
        fprintf(csv, "\n");
    }
    printf("\nthroughput ratios (ours / peer), per input and schedule:\n");
    for (i = 0; i < 2; i++)
        for (j = 0; j < 3; j++)
            printf("  %-26s %-6s sinc/SRC_MED %5.2fx %5.2fx  sinc-best/SRC_BEST %5.2fx %5.2fx"
                   "  (/16, /256)  stream %zu / %zu KiB\n",
                   inputs[i].name, sched_name[j], tput[i][j][0] / tput[i][j][2],
                   tput[i][j][0] / tput[i][j][3], tput[i][j][1] / tput[i][j][4],
                   tput[i][j][1] / tput[i][j][5], mem[i][j][0] / 1024, mem[i][j][1] / 1024);
    printf("\nCSV: %s\n", csv_path);
    fclose(csv);
    free(inputs[0].x);
    free(inputs[1].x);
    return 0;
}
