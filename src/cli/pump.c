/*
 * pump.c - the one pass of every run: read a block, hand it to the
 * processor (the library's stream, or a plugin), write what it made, until
 * the processor says the output is complete. The built-in path (main.c)
 * and the plugin path (plugin_run.c) are two processors of this loop.
 * The reader's channel plan (chan_plan.c) applies on both sides, whatever
 * the processor: angles unwrapped as they come in and wrapped back as they
 * go out, held channels restored, and quaternion joints expanded into 4
 * channels each for the processor and turned back into angles for the
 * writer.
 */
#include <stdlib.h>

#include "cli.h"

int pump_channels(const reader *in)
{
    return in->plan ? chan_plan_proc_channels(in->plan) : in->channels;
}

int pump(reader *in, const processor *p, writer *w, long block, int progress,
         long long *frames_in)
{
    size_t isz = p->in_double ? sizeof(double) : sizeof(float);
    size_t osz = p->out_double ? sizeof(double) : sizeof(float);
    size_t ch = (size_t)in->channels, pch = (size_t)pump_channels(in), b = (size_t)block;
    int expand = pch != ch;
    /* a reader of doubles for a processor of floats (the plugin ABI 1.0),
     * or quaternion joints: read into rbuf, convert once per block */
    int narrow = in->use_double && !p->in_double;
    int staged = narrow || expand;
    char *ibuf = malloc(b * pch * isz), *obuf = malloc(b * pch * osz);
    double *rbuf = staged ? malloc(b * ch * sizeof(double)) : NULL;
    double *xbuf = expand && narrow ? malloc(b * pch * sizeof(double)) : NULL;
    char *wbuf = expand ? malloc(b * ch * osz) : NULL;
    long have = 0, at = 0;
    long long total = 0;
    int eof = 0, rc = 0, result = -1;
    if (!ibuf || !obuf || (staged && !rbuf) || (expand && narrow && !xbuf) ||
        (expand && !wbuf)) {
        cli_error("out of memory");
        goto done;
    }
    progress_start(progress, cli_quiet, in->frames);
    while (rc == 0) {
        size_t used = 0, made = 0;
        if (at == have && !eof) {
            have = in->read(in, staged ? (void *)rbuf : (void *)ibuf, block);
            if (have < 0)
                goto done;
            if (in->plan)
                chan_plan_in(in->plan, staged ? (void *)rbuf : (void *)ibuf, have,
                             in->use_double);
            if (staged) {
                double *wide = rbuf;
                size_t i;
                if (expand) {
                    wide = narrow ? xbuf : (double *)ibuf;
                    chan_plan_expand(in->plan, rbuf, wide, have);
                }
                if (narrow)
                    for (i = 0; i < (size_t)have * pch; i++)
                        ((float *)ibuf)[i] = (float)wide[i];
            }
            at = 0;
            total += have;
            eof = have == 0;
            progress_update(total);
        }
        rc = p->process(p->self, ibuf + (size_t)at * pch * isz, (size_t)(have - at), &used,
                        obuf, (size_t)block, &made, eof);
        if (rc < 0)
            goto done;
        at += (long)used;
        if (made > 0 && w) {
            void *out = obuf;
            if (expand) {
                chan_plan_reduce(in->plan, obuf, wbuf, (long)made, p->out_double);
                out = wbuf;
            }
            if (in->plan)
                chan_plan_out(in->plan, out, (long)made, p->out_double);
            if (w->write(w, out, (long)made) < 0)
                goto done;
        }
    }
    if (frames_in)
        *frames_in = total;
    progress_done(total);
    result = 0;
done:
    progress_end();
    free(ibuf);
    free(obuf);
    free(rbuf);
    free(xbuf);
    free(wbuf);
    return result;
}
