/*
 * pump.c - the one pass of every run: read a block, hand it to the
 * processor (the library's stream, or a plugin), write what it made, until
 * the processor says the output is complete. The built-in path (run_one.c)
 * and the plugin path (plugin_run.c) are two processors of this loop.
 * The reader's channel plan (rp_channels, the library's) applies on both sides, whatever
 * the processor: angles unwrapped as they come in and wrapped back as they
 * go out, held channels restored, and quaternion joints expanded into 4
 * channels each for the processor and turned back into angles for the
 * writer.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "plot.h"

int pump_channels(const reader *in)
{
    return in->plan ? rp_channels_wide(in->plan) : in->channels;
}

int pump_bufs_init(pump_bufs *b, const reader *in, int in_double, int out_double, long block,
                   const pass_extras *x)
{
    size_t isz = in_double ? sizeof(double) : sizeof(float);
    size_t osz = out_double ? sizeof(double) : sizeof(float);
    size_t ch = (size_t)in->channels, pch = (size_t)pump_channels(in), n = (size_t)block;
    memset(b, 0, sizeof *b);
    if (x)
        b->x = *x;
    b->in_double = in_double;
    b->out_double = out_double;
    b->expand = pch != ch;
    /* a reader of doubles for a processor of floats (the plugin ABI 1.0),
     * or quaternion joints: read into rbuf, convert once per block */
    b->narrow = in->use_double && !in_double;
    b->staged = b->narrow || b->expand;
    b->ibuf = malloc(n * pch * isz);
    b->obuf = malloc(n * pch * osz);
    b->rbuf = b->staged ? malloc(n * ch * sizeof(double)) : NULL;
    b->xbuf = b->expand && b->narrow ? malloc(n * pch * sizeof(double)) : NULL;
    b->wbuf = b->expand ? malloc(n * ch * osz) : NULL;
    if (!b->ibuf || !b->obuf || (b->staged && !b->rbuf) || (b->expand && b->narrow && !b->xbuf) ||
        (b->expand && !b->wbuf)) {
        pump_bufs_free(b);
        cli_error("out of memory");
        return -1;
    }
    return 0;
}

void pump_bufs_free(pump_bufs *b)
{
    free(b->ibuf);
    free(b->obuf);
    free(b->rbuf);
    free(b->xbuf);
    free(b->wbuf);
    memset(b, 0, sizeof *b);
}

long pump_read(reader *in, pump_bufs *b, long block)
{
    size_t pch = (size_t)pump_channels(in);
    long have = in->read(in, b->staged ? (void *)b->rbuf : (void *)b->ibuf, block);
    if (have < 0)
        return -1;
    if (in->use_double) {
        /* the library holds finite doubles past +-2^1000 there, so that
         * no sum overflows (doc/DESIGN.md, "The canonical sum"): said */
        const double *v = b->staged ? b->rbuf : (const double *)b->ibuf;
        size_t i;
        for (i = 0; i < (size_t)have * (size_t)in->channels; i++)
            b->held_in += fabs(v[i]) > 0x1p1000 && fabs(v[i]) <= DBL_MAX;
    }
    if (b->x.plot) /* as read: angles as the file has them */
        plot_input(b->x.plot, b->staged ? (void *)b->rbuf : (void *)b->ibuf, have, in->channels,
                   in->use_double);
    if (in->plan)
        rp_channels_in(in->plan, b->staged ? (void *)b->rbuf : (void *)b->ibuf, have,
                       (rp_sample)in->use_double);
    if (b->staged) {
        double *wide = b->rbuf;
        size_t i;
        if (b->expand) {
            wide = b->narrow ? b->xbuf : (double *)b->ibuf;
            rp_channels_expand(in->plan, b->rbuf, wide, have);
        }
        if (b->narrow)
            for (i = 0; i < (size_t)have * pch; i++)
                ((float *)b->ibuf)[i] = (float)wide[i];
    }
    return have;
}

/* Values past the format's range made finite, as integer formats clip:
 * a kernel's overshoot on a square wave at +-3.4e38 exceeds a float, two
 * poses at 1.7e308 a double, and nothing we write may be what our readers
 * refuse. Clamped to +-max and counted; a NaN (the sums of a block that
 * overflowed both ways) fails the run, naming the frame. 0, or -1 after a
 * message. */
static int make_finite(void *buf, long made, int channels, int is_double, double max,
                       long long first, const char *name, long long *clipped)
{
    size_t i, n = (size_t)made * (size_t)channels;
    long long clip = 0;
    for (i = 0; i < n; i++) {
        double x = is_double ? ((double *)buf)[i] : (double)((float *)buf)[i];
        if (x > -max && x < max)
            continue;
        if (x == max || x == -max) {
            /* at the edge: the library holds a float sum past FLT_MAX
             * there (rpi_to_float), so it counts as clipped */
            clip++;
            continue;
        }
        if (isnan(x)) {
            cli_error("%s: output frame %lld (from 0), channel %d: the kernel's sum overflowed "
                      "(the input's values are near the largest a double holds: scale them "
                      "down)", name, first + (long long)(i / (size_t)channels),
                      (int)(i % (size_t)channels) + 1);
            return -1;
        }
        x = x > 0 ? max : -max;
        if (is_double)
            ((double *)buf)[i] = x;
        else
            ((float *)buf)[i] = (float)x;
        clip++;
    }
    *clipped += clip;
    return 0;
}

/* --tape: a tape's playback level falls with its speed, so below speed 1
 * each output frame k is scaled by |h(k)|, the source frames it moves
 * (a stop ends in silence, not on a held sample); at 1 and above the
 * frame is left as it is, to the bit. */
static void follow_speed(const rp_map *map, void *buf, long made, int channels, int is_double,
                         long long first)
{
    long i;
    int c;
    for (i = 0; i < made; i++) {
        double g = fabs(rp_map_step(map, (double)(first + i)));
        if (!(g < 1.0))
            continue;
        for (c = 0; c < channels; c++) {
            size_t at = (size_t)i * (size_t)channels + (size_t)c;
            if (is_double)
                ((double *)buf)[at] *= g;
            else
                ((float *)buf)[at] = (float)(((float *)buf)[at] * g);
        }
    }
}

void pump_note_held(const reader *in, long long n)
{
    if (n > 0)
        cli_note("%s: %lld input values past +-1.07e301 (2^1000) taken as +-1.07e301, so "
                 "that the kernel's sums stay finite", in->name, n);
}

int pump_emit(reader *in, pump_bufs *b, long made, writer *w)
{
    void *out = b->obuf;
    long long clipped = 0;
    double max;
    if (made <= 0 || (!w && !b->x.plot))
        return 0;
    if (b->expand) {
        rp_channels_reduce(in->plan, b->obuf, b->wbuf, made, (rp_sample)b->out_double);
        out = b->wbuf;
    }
    if (in->plan)
        rp_channels_out(in->plan, out, made, (rp_sample)b->out_double);
    max = w ? w->finite_max : b->out_double ? DBL_MAX : FLT_MAX;
    if (!b->out_double && max > FLT_MAX)
        max = FLT_MAX;
    if (b->x.tape)
        follow_speed(b->x.tape, out, made, in->channels, b->out_double, b->emitted);
    if (make_finite(out, made, in->channels, b->out_double, max, b->emitted,
                    w ? w->name : in->name, &clipped) < 0)
        return -1;
    b->emitted += made;
    if (w)
        w->clipped += clipped;
    if (b->x.plot)
        plot_output(b->x.plot, out, made, in->channels, b->out_double);
    return w && w->write(w, out, made) < 0 ? -1 : 0;
}

int pump(reader *in, const processor *p, writer *w, long block, int progress,
         long long *frames_in, const pass_extras *x)
{
    size_t isz = p->in_double ? sizeof(double) : sizeof(float);
    size_t pch = (size_t)pump_channels(in);
    pump_bufs b;
    progress_bar bar;
    long have = 0, at = 0;
    long long total = 0;
    int eof = 0, rc = 0, result = -1;
    if (pump_bufs_init(&b, in, p->in_double, p->out_double, block, x) < 0)
        return -1;
    progress_start(&bar, progress, cli_quiet, in->frames);
    while (rc == 0) {
        size_t used = 0, made = 0;
        if (at == have && !eof) {
            have = pump_read(in, &b, block);
            if (have < 0)
                goto done;
            at = 0;
            total += have;
            eof = have == 0;
            progress_update(&bar, total);
        }
        rc = p->process(p->self, b.ibuf + (size_t)at * pch * isz, (size_t)(have - at), &used,
                        b.obuf, (size_t)block, &made, eof);
        if (rc < 0)
            goto done;
        at += (long)used;
        if (pump_emit(in, &b, (long)made, w) < 0)
            goto done;
    }
    if (frames_in)
        *frames_in = total;
    progress_done(&bar, total);
    pump_note_held(in, b.held_in);
    result = 0;
done:
    progress_end(&bar);
    pump_bufs_free(&b);
    return result;
}
