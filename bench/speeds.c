/*
 * speeds.c - the sinc kernels at the speeds users ask for (make bench):
 * constant speeds whose fractions do not repeat (a semitone up, 33 -> 45
 * rpm, film to PAL, ...), a seeded random smooth ramp, the paper's mode on
 * piecewise-constant regions, and an output-mode curve with a tape stop, a
 * hold and a reverse. Beside each speed figure its quality: a 997 Hz
 * tone's SNR against x(p(k)) at the exact positions, no delay fitted, so
 * that a row that got faster by losing quality shows it.
 *
 * Peers in the same run, on the same input: libsamplerate's
 * SRC_SINC_MEDIUM and SRC_SINC_BEST on every row but the output-mode one
 * (which no peer can play: it holds and reverses), driven fairly: the
 * ratio at each 16-frame block's end, which src_process slews across the
 * block; soxr HQ and VHQ (what sox's speed and rate -v use) at the fixed
 * ratio on the constant rows. The output-mode row is set against the
 * stream on a source-mode curve of the same speeds.
 *
 * Figures: M input samples per CPU second (frames x channels / s), best
 * of REPEAT; the ratios are ours / peer's.
 */
#define _POSIX_C_SOURCE 200809L   /* clock_gettime */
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
#define STEP 16          /* peers: output frames between ratio updates */
#define RATE 48000.0

typedef enum { ROW_CONST, ROW_RAMP, ROW_PAPER, ROW_OUTPUT } row_kind;

typedef struct row {
    const char *name;
    row_kind kind;
    double v;           /* ROW_CONST */
} row;

static const row rows[] = {
    { "v=0.81", ROW_CONST, 0.81 },   { "v=0.97", ROW_CONST, 0.97 },
    { "v=1.0427", ROW_CONST, 25.0 / 23.976 }, { "v=1.0595", ROW_CONST, 1.0594630943592953 },
    { "v=1.1", ROW_CONST, 1.1 },     { "v=1.35", ROW_CONST, 45.0 / (100.0 / 3.0) },
    { "v=1.7", ROW_CONST, 1.7 },     { "v=1.9", ROW_CONST, 1.9 },
    { "v=2.3", ROW_CONST, 2.3 },     { "v=3.1", ROW_CONST, 3.1 },
    { "random ramp", ROW_RAMP, 0 },  { "paper steps", ROW_PAPER, 0 },
    { "output stop", ROW_OUTPUT, 0 },
};
#define N_ROWS (sizeof rows / sizeof rows[0])

typedef enum { E_SINC, E_BEST, E_SRC_MED, E_SRC_BEST, E_SOXR_HQ, E_SOXR_VHQ } engine_kind;
static const char *const engine_name[] = { "sinc", "sinc-best", "SRC_MED", "SRC_BEST",
                                           "SOXR_HQ", "SOXR_VHQ" };
#define N_ENGINES 6

static void die(const char *what, const char *why)
{
    fprintf(stderr, "bench-speeds: %s: %s\n", what, why);
    exit(1);
}

/* The row's velocity text for an input of D seconds (times in seconds, so
 * that the output-mode row can have them). */
static void row_text(const row *r, double D, char *buf, size_t cap)
{
    size_t at = 0;
    int i;
    buf[0] = '\0';
    switch (r->kind) {
    case ROW_CONST:
        snprintf(buf, cap, "0 %.17g\n", r->v);
        break;
    case ROW_RAMP: {
        /* 40 breakpoints between 0.6 and 2.5, the same every run */
        unsigned long long s = 20261217ULL;
        for (i = 0; i < 40 && at < cap; i++) {
            s = s * 6364136223846793005ULL + 1442695040888963407ULL;
            at += (size_t)snprintf(buf + at, cap - at, "%.6f %.4f\n", D * i / 39.0,
                                   0.6 + 1.9 * (double)(s >> 11) / 9007199254740992.0);
        }
        break;
    }
    case ROW_PAPER:
        /* piecewise constant: steps between speeds */
        snprintf(buf, cap, "0 1\n%.6f 1\n%.6f 1.5\n%.6f 1.5\n%.6f 0.7\n%.6f 0.7\n%.6f 2.2\n",
                 0.2 * D, 0.2 * D, 0.45 * D, 0.45 * D, 0.7 * D, 0.7 * D);
        break;
    case ROW_OUTPUT:
        /* over output time: play, tape stop, hold, reverse, play on */
        snprintf(buf, cap, "0 1\n%.6f 1\n%.6f 0\n%.6f 0\n%.6f -1\n%.6f -1\n%.6f 1\n",
                 0.4 * D, 0.5 * D, 0.55 * D, 0.55 * D, 0.62 * D, 0.62 * D);
        break;
    }
}

/* The source-mode curve of the same speeds as the output-mode row (for
 * the stream it is compared with). */
static void same_speeds_text(double D, char *buf, size_t cap)
{
    snprintf(buf, cap, "0 1\n%.6f 1\n%.6f 0.05\n%.6f 0.05\n%.6f 1\n", 0.4 * D, 0.5 * D,
             0.55 * D, 0.62 * D);
}

static rp_map *row_map(const row *r, const input *in, int same_speeds)
{
    char text[4096];
    rp_map_config cfg;
    rp_map *map;
    int err;
    double D = (double)in->frames / in->rate;
    rp_map_config_init(&cfg);
    cfg.rate = in->rate;
    cfg.frames = (long long)in->frames;
    cfg.mode = r->kind == ROW_PAPER ? RP_MODE_PAPER
             : r->kind == ROW_OUTPUT && !same_speeds ? RP_MODE_OUTPUT : RP_MODE_SOURCE;
    if (same_speeds)
        same_speeds_text(D, text, sizeof text);
    else
        row_text(r, D, text, sizeof text);
    map = rp_map_new(&cfg, &err);
    if (!map)
        die("map", rp_strerror(err));
    if (rp_map_load_string(map, text, r->name) != RP_OK)
        die("map", rp_map_error(map));
    return map;
}

typedef struct array {
    const float *x;
    size_t n;
    int ch;
} array;

static int read_array(void *user, long long first, size_t count, void *frames)
{
    const array *a = user;
    if (first < 0 || (size_t)first + count > a->n)
        return -1;
    memcpy(frames, a->x + (size_t)first * (size_t)a->ch, count * (size_t)a->ch * sizeof(float));
    return 0;
}

typedef struct darray {
    const double *x;
    size_t n;
} darray;

static int read_darray(void *user, long long first, size_t count, void *frames)
{
    const darray *a = user;
    if (first < 0 || (size_t)first + count > a->n)
        return -1;
    memcpy(frames, a->x + first, count * sizeof(double));
    return 0;
}

/* One run of one engine; CPU seconds, *made the frames it gave (at most cap). */
static double run(engine_kind e, const input *in, const rp_map *map, double v, float *out,
                  size_t cap, size_t *made)
{
    size_t pos = 0, total = 0, ch = (size_t)in->channels;
    double t0;
    if (e == E_SINC || e == E_BEST) {
        rp_kernel k = e == E_SINC ? RP_KERNEL_SINC : RP_KERNEL_SINC_BEST;
        int err, rc = RP_OK;
        if (rp_map_get_config(map)->mode == RP_MODE_OUTPUT) {
            array a = { in->x, in->frames, in->channels };
            rp_render *r = rp_render_new(map, (long long)in->frames, in->channels, k,
                                         RP_SAMPLE_FLOAT, read_array, &a, &err);
            if (!r)
                die("render", rp_strerror(err));
            t0 = now();
            while (rc == RP_OK && total < cap) {
                size_t m = 0;
                rc = rp_render_process(r, out + total * ch, cap - total < BLOCK ? cap - total
                                                                                : BLOCK, &m);
                total += m;
            }
            t0 = now() - t0;
            rp_render_free(r);
        } else {
            rp_stream *st = rp_stream_new(map, in->channels, k, RP_SAMPLE_FLOAT, &err);
            if (!st)
                die("stream", rp_strerror(err));
            t0 = now();
            while (rc == RP_OK) {
                size_t used = 0, m = 0, nin = in->frames - pos < BLOCK ? in->frames - pos : BLOCK;
                size_t room = cap - total < BLOCK ? cap - total : BLOCK;
                rc = rp_stream_process(st, in->x + pos * ch, nin, &used, out + total * ch, room,
                                       &m, pos + nin == in->frames);
                pos += used;
                total += m;
                if (total == cap && rc == RP_OK && m == 0 && used == 0)
                    break;
            }
            t0 = now() - t0;
            rp_stream_free(st);
        }
    } else if (e == E_SOXR_HQ || e == E_SOXR_VHQ) {
        soxr_error_t err;
        soxr_quality_spec_t q = soxr_quality_spec(e == E_SOXR_HQ ? SOXR_HQ : SOXR_VHQ, 0);
        soxr_io_spec_t io = soxr_io_spec(SOXR_FLOAT32_I, SOXR_FLOAT32_I);
        soxr_t s = soxr_create(v, 1.0, ch, &err, &io, &q, NULL);
        if (!s)
            die("soxr", err);
        t0 = now();
        for (;;) {
            size_t idone = 0, odone = 0, nin = in->frames - pos < BLOCK ? in->frames - pos : BLOCK;
            err = soxr_process(s, nin ? in->x + pos * ch : NULL, nin, &idone, out + total * ch,
                               cap - total, &odone);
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
        SRC_STATE *s = src_new(e == E_SRC_MED ? SRC_SINC_MEDIUM_QUALITY : SRC_SINC_BEST_QUALITY,
                               in->channels, &err);
        SRC_DATA d;
        if (!s)
            die("libsamplerate", src_strerror(err));
        memset(&d, 0, sizeof d);
        /* the first block at the start's ratio, then each block's end's,
         * which src_process slews to across the block */
        src_set_ratio(s, 1.0 / rp_map_step(map, 0.0));
        t0 = now();
        for (;;) {
            size_t nin = in->frames - pos < BLOCK ? in->frames - pos : BLOCK;
            size_t room = cap - total < STEP ? cap - total : STEP;
            d.data_in = in->x + pos * ch;
            d.input_frames = (long)nin;
            d.data_out = out + total * ch;
            d.output_frames = (long)room;
            d.src_ratio = 1.0 / rp_map_step(map, (double)(total + room));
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
    *made = total;
    return t0;
}

/* Whether engine e plays row r. */
static int plays(engine_kind e, const row *r)
{
    if (e == E_SOXR_HQ || e == E_SOXR_VHQ)
        return r->kind == ROW_CONST;
    if (e == E_SRC_MED || e == E_SRC_BEST)
        return r->kind != ROW_OUTPUT;
    return 1;
}

/* Engine e's output of a tone of f Hz and amplitude amp through row r's
 * map, in double: ours through the double API (what the engine can give:
 * its own figure, not float32's); soxr through its double I/O; libsamplerate
 * has float only. y: M + 64 values; returns the map (the caller frees it)
 * and the frames made in *made. */
static rp_map *tone_out(engine_kind e, const row *r, double f, double amp, double **y,
                        size_t *M, size_t *made)
{
    input in = { "tone", NULL, (size_t)(4 * RATE), 1, RATE };
    double *xd;
    rp_map *map;
    size_t i;
    in.x = xmalloc(in.frames * sizeof *in.x);
    xd = xmalloc(in.frames * sizeof *xd);
    for (i = 0; i < in.frames; i++) {
        xd[i] = amp * sin(TWO_PI * f * (double)i / RATE);
        in.x[i] = (float)xd[i];
    }
    map = row_map(r, &in, 0);
    *M = (size_t)rp_map_output_length(map, (long long)in.frames);
    *y = xmalloc((*M + 64) * sizeof **y);
    if (e == E_SINC || e == E_BEST) {
        rp_kernel k = e == E_SINC ? RP_KERNEL_SINC : RP_KERNEL_SINC_BEST;
        rp_stream *st;
        int err;
        if (rp_map_get_config(map)->mode == RP_MODE_OUTPUT) {
            darray a = { xd, in.frames };
            rp_render *rd = rp_render_new(map, (long long)in.frames, 1, k, RP_SAMPLE_DOUBLE,
                                          read_darray, &a, &err);
            size_t m = 0;
            if (!rd)
                die("render", rp_strerror(err));
            *made = 0;
            do {
                err = rp_render_process(rd, *y + *made, *M - *made, &m);
                *made += m;
            } while (err == RP_OK && m > 0 && *made < *M);
            rp_render_free(rd);
        } else {
            size_t pos = 0, used, m;
            st = rp_stream_new(map, 1, k, RP_SAMPLE_DOUBLE, &err);
            if (!st)
                die("stream", rp_strerror(err));
            *made = 0;
            do {
                used = m = 0;
                err = rp_stream_process_double(st, xd + pos, in.frames - pos, &used, *y + *made,
                                               *M + 64 - *made, &m, 1);
                pos += used;
                *made += m;
            } while (err == RP_OK && (used > 0 || m > 0));
            if (err < 0)
                die("stream", rp_strerror(err));
            rp_stream_free(st);
        }
    } else if (e == E_SOXR_HQ || e == E_SOXR_VHQ) {
        soxr_error_t err;
        soxr_quality_spec_t q = soxr_quality_spec(e == E_SOXR_HQ ? SOXR_HQ : SOXR_VHQ, 0);
        soxr_io_spec_t io = soxr_io_spec(SOXR_FLOAT64_I, SOXR_FLOAT64_I);
        size_t idone = 0, odone = 0, total = 0;
        soxr_t sx = soxr_create(r->v, 1.0, 1, &err, &io, &q, NULL);
        if (!sx)
            die("soxr", err);
        err = soxr_process(sx, xd, in.frames, &idone, *y, *M, &odone);
        total = odone;
        while (!err && total < *M) {
            err = soxr_process(sx, NULL, 0, NULL, *y + total, *M - total, &odone);
            if (odone == 0)
                break;
            total += odone;
        }
        if (err)
            die("soxr", err);
        soxr_delete(sx);
        *made = total;
    } else {
        float *yf = xmalloc((*M + 64) * sizeof *yf);
        run(e, &in, map, r->v, yf, *M, made);
        for (i = 0; i < *made; i++)
            (*y)[i] = yf[i];
        free(yf);
    }
    free(in.x);
    free(xd);
    return map;
}

/* The SNR in dB of a tone of f Hz against x(p(k)), 0.25 s trimmed at each
 * end: no delay fitted. */
static double quality(engine_kind e, const row *r, double f)
{
    double *y;
    size_t M, made, k, trim = (size_t)(0.25 * RATE);
    long double sig = 0, err = 0;
    rp_map *map = tone_out(e, r, f, 0.5, &y, &M, &made);
    for (k = trim; k + trim < M; k++) {
        double ref = 0.5 * sin(TWO_PI * f * rp_map_position(map, (double)k) / RATE);
        double got = k < made ? y[k] : 0.0;
        sig += (long double)ref * ref;
        err += ((long double)got - ref) * ((long double)got - ref);
    }
    free(y);
    rp_map_free(map);
    return err > 0 ? (double)(10.0L * log10l(sig / err)) : 400.0;
}

/* What is left, in dBFS (a full-scale sine is 0), of a full-scale tone
 * just past the output's Nyquist: f = 1.02 x 0.5 RATE / v, at most 23.5
 * kHz; the constant rows above v = 1 only (NAN elsewhere). */
static double alias(engine_kind e, const row *r)
{
    double *y, f;
    size_t M, made, k, trim = (size_t)(0.25 * RATE);
    long double e2 = 0;
    rp_map *map;
    if (r->kind != ROW_CONST || r->v <= 1.0)
        return NAN;
    f = fmin(1.02 * 0.5 * RATE / r->v, 23500.0);
    map = tone_out(e, r, f, 1.0, &y, &M, &made);
    for (k = trim; k + trim < M && k < made; k++)
        e2 += (long double)y[k] * y[k];
    free(y);
    rp_map_free(map);
    if (k <= trim)
        return NAN;
    e2 = 2.0L * e2 / (long double)(k - trim);
    return e2 > 0 ? (double)(10.0L * log10l(e2)) : -400.0;
}

/* The high tone of a row: 18 kHz, or lower where the row's widest step
 * would take it past 0.85 of the output's Nyquist (so that x(p(k)) is the
 * answer: the passband is flat to 0.9). */
static double high_tone(const row *r)
{
    double hmax = r->kind == ROW_CONST ? r->v : r->kind == ROW_RAMP ? 2.5
                : r->kind == ROW_PAPER ? 2.2 : 1.0;
    return fmin(18000.0, 0.85 * 0.5 * RATE / fmax(hmax, 1.0));
}

/* ours / peer's, or "-" where the peer does not play the row */
static void ratio(double ours, double peer, int width)
{
    if (peer > 0)
        printf(" %*.2fx", width - 1, ours / peer);
    else
        printf(" %*s", width, "-");
}

static input shorter(input in, size_t frames)
{
    in.frames = in.frames < frames ? in.frames : frames;
    return in;
}

int main(int argc, char **argv)
{
    input full[2], inputs[2];
    size_t ri, i;
    int e;
    const char *only = argc > 1 ? argv[1] : NULL;
    (void)schedule;   /* inputs.h's, for the other benches */
    full[0] = make_audio();
    full[1] = make_mocap();
    inputs[0] = shorter(full[0], 20 * 48000);  /* 20 s of stereo */
    inputs[0].name = "audio 48k x2, 20 s";
    inputs[1] = shorter(full[1], 2 * 60 * 120); /* 2 min of 64 channels */
    inputs[1].name = "mocap 120 Hz x64, 2 min";
    printf("reparam %s speeds bench: M input samples/s (frames x channels / CPU s), best of %d;"
           "\npeers' ratio updated every %d output frames (slewed)\n",
           rp_version(), REPEAT, STEP);
    for (i = 0; i < 2; i++) {
        printf("\n%s\n%-12s", inputs[i].name, "row");
        for (e = 0; e < N_ENGINES; e++)
            printf(" %9s", engine_name[e]);
        printf("   sinc/MED best/BEST sinc/HQ best/VHQ\n");
        for (ri = 0; ri < N_ROWS; ri++) {
            const row *r = &rows[ri];
            double t[N_ENGINES];
            rp_map *map;
            size_t M, made;
            float *out;
            if (only && !strstr(r->name, only))
                continue;
            map = row_map(r, &inputs[i], 0);
            M = (size_t)rp_map_output_length(map, (long long)inputs[i].frames);
            out = xmalloc((M + 64) * (size_t)inputs[i].channels * sizeof *out);
            printf("%-12s", r->name);
            for (e = 0; e < N_ENGINES; e++) {
                int rep;
                t[e] = -1;
                if (!plays((engine_kind)e, r))
                    continue;
                for (rep = 0; rep < REPEAT; rep++) {
                    double s = run((engine_kind)e, &inputs[i], map, r->v, out, M, &made);
                    t[e] = t[e] < 0 || s < t[e] ? s : t[e];
                }
                t[e] = (double)inputs[i].frames * inputs[i].channels / 1e6 / t[e];
            }
            for (e = 0; e < N_ENGINES; e++) {
                if (t[e] < 0)
                    printf(" %9s", "-");
                else
                    printf(" %9.2f", t[e]);
            }
            printf("  ");
            ratio(t[E_SINC], t[E_SRC_MED], 9);
            ratio(t[E_BEST], t[E_SRC_BEST], 9);
            ratio(t[E_SINC], t[E_SOXR_HQ], 7);
            ratio(t[E_BEST], t[E_SOXR_VHQ], 8);
            if (r->kind == ROW_OUTPUT) {
                /* the stream on a source-mode curve of the same speeds */
                rp_map *same = row_map(r, &inputs[i], 1);
                size_t Ms = (size_t)rp_map_output_length(same, (long long)inputs[i].frames);
                float *o2 = xmalloc((Ms + 64) * (size_t)inputs[i].channels * sizeof *o2);
                double ts = -1, sec;
                int rep;
                for (rep = 0; rep < REPEAT; rep++) {
                    sec = run(E_SINC, &inputs[i], same, 1, o2, Ms, &made);
                    ts = ts < 0 || sec < ts ? sec : ts;
                }
                /* per output frame: render's time over the stream's */
                printf("  render/stream per output %.2fx",
                       ((double)inputs[i].frames * inputs[i].channels / 1e6 / t[E_SINC] / (double)M) /
                           (ts / (double)Ms));
                free(o2);
                rp_map_free(same);
            }
            printf("\n");
            fflush(stdout);
            free(out);
            rp_map_free(map);
        }
    }
    /* the quality of each row, one tone at a time, 4 s at 48 kHz */
    printf("\nquality, 48 kHz: q, a 997 Hz tone's SNR in dB against x(p(k)) (no delay fitted);"
           "\nq hi, the same of a tone of the kHz shown (18, or 0.85 of the output's Nyquist "
           "at the row's widest step);\nalias, dBFS left of a full-scale tone 2%% past the "
           "output's Nyquist (constant rows above 1).\nOurs in double; soxr in double; "
           "libsamplerate in float (its only type)\n%-12s %5s", "row", "hi");
    for (e = 0; e < N_ENGINES; e++)
        printf(" %9s %5s %6s", engine_name[e], "q hi", "alias");
    printf("\n");
    for (ri = 0; ri < N_ROWS; ri++) {
        const row *r = &rows[ri];
        double fh = high_tone(r);
        if (only && !strstr(r->name, only))
            continue;
        printf("%-12s %5.1f", r->name, fh / 1000.0);
        for (e = 0; e < N_ENGINES; e++) {
            double al;
            if (!plays((engine_kind)e, r)) {
                printf(" %9s %5s %6s", "-", "-", "-");
                continue;
            }
            al = alias((engine_kind)e, r);
            printf(" %9.1f %5.1f", quality((engine_kind)e, r, 997.0),
                   quality((engine_kind)e, r, fh));
            if (isnan(al))
                printf(" %6s", "-");
            else
                printf(" %6.1f", al);
        }
        printf("\n");
        fflush(stdout);
    }
    free(full[0].x);
    free(full[1].x);
    return 0;
}
