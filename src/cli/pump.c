/*
 * pump.c - the one pass of every run: read a block, hand it to the
 * processor (the library's stream, or a plugin), write what it made, until
 * the processor says the output is complete. The built-in path (main.c)
 * and the plugin path (plugin_run.c) are two processors of this loop.
 * Angle channels (chan_plan.c) are unwrapped as they come in and wrapped back
 * as they go out, whatever the processor.
 */
#include <stdlib.h>

#include "cli.h"

int pump(reader *in, const processor *p, writer *w, long block, int progress,
         long long *frames_in)
{
    size_t isz = p->in_double ? sizeof(double) : sizeof(float);
    size_t osz = p->out_double ? sizeof(double) : sizeof(float);
    size_t ch = (size_t)in->channels;
    char *ibuf = malloc((size_t)block * ch * isz), *obuf = malloc((size_t)block * ch * osz);
    /* a reader of doubles for a processor of floats (the plugin ABI 1.0):
     * read into rbuf, narrow once per block into ibuf */
    int narrow = in->use_double && !p->in_double;
    double *rbuf = narrow ? malloc((size_t)block * ch * sizeof(double)) : NULL;
    long have = 0, at = 0;
    long long total = 0;
    int eof = 0, rc = 0, result = -1;
    if (!ibuf || !obuf || (narrow && !rbuf)) {
        cli_error("out of memory");
        goto done;
    }
    progress_start(progress, cli_quiet, in->frames);
    while (rc == 0) {
        size_t used = 0, made = 0;
        if (at == have && !eof) {
            have = in->read(in, narrow ? (void *)rbuf : (void *)ibuf, block);
            if (have < 0)
                goto done;
            if (in->plan)
                chan_plan_in(in->plan, narrow ? (void *)rbuf : (void *)ibuf, have,
                             in->use_double);
            if (narrow) {
                size_t i;
                for (i = 0; i < (size_t)have * ch; i++)
                    ((float *)ibuf)[i] = (float)rbuf[i];
            }
            at = 0;
            total += have;
            eof = have == 0;
            progress_update(total);
        }
        rc = p->process(p->self, ibuf + (size_t)at * ch * isz, (size_t)(have - at), &used, obuf,
                        (size_t)block, &made, eof);
        if (rc < 0)
            goto done;
        at += (long)used;
        if (made > 0 && w && in->plan)
            chan_plan_out(in->plan, obuf, (long)made, p->out_double);
        if (made > 0 && w && w->write(w, obuf, (long)made) < 0)
            goto done;
    }
    if (frames_in)
        *frames_in = total;
    result = 0;
done:
    progress_end();
    free(ibuf);
    free(obuf);
    free(rbuf);
    return result;
}
