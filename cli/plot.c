/*
 * plot.c - what --plot draws, gathered as the run goes (doc/DESIGN.md,
 * "Pictures"): the plotted channel of every frame the pump reads and of
 * every frame it writes, as envelopes of at most ENV_CAP buckets. Memory
 * does not grow with the signal, and a pipe is read once.
 */
#include <string.h>

#include "plot.h"

void env_init(envelope *e)
{
    memset(e, 0, sizeof *e);
    e->per = 1;
}

static void push(envelope *e, double lo, double hi)
{
    size_t i;
    if (e->n == ENV_CAP) {
        /* full: each pair of buckets becomes one twice as wide */
        for (i = 0; i < ENV_CAP / 2; i++) {
            double a = e->lo[2 * i], b = e->lo[2 * i + 1];
            double c = e->hi[2 * i], d = e->hi[2 * i + 1];
            e->lo[i] = a < b ? a : b;
            e->hi[i] = c > d ? c : d;
        }
        e->n = ENV_CAP / 2;
        e->per *= 2;
    }
    e->lo[e->n] = lo;
    e->hi[e->n] = hi;
    e->n++;
}

void env_add(envelope *e, double x)
{
    if (e->in_cur == 0 || x < e->cur_lo)
        e->cur_lo = x;
    if (e->in_cur == 0 || x > e->cur_hi)
        e->cur_hi = x;
    e->in_cur++;
    e->frames++;
    if (e->in_cur == e->per) {
        push(e, e->cur_lo, e->cur_hi);
        e->in_cur = 0;
    }
}

void env_finish(envelope *e)
{
    if (e->in_cur > 0)
        push(e, e->cur_lo, e->cur_hi);
    e->in_cur = 0;
}

void plot_init(plot *p, int channel, const char *name)
{
    memset(p, 0, sizeof *p);
    p->channel = channel;
    strncpy(p->name, name, sizeof p->name - 1);
    env_init(&p->in);
    env_init(&p->out);
}

static void add_frames(envelope *e, int c, const void *buf, long n, int channels, int is_double)
{
    long i;
    if (is_double)
        for (i = 0; i < n; i++)
            env_add(e, ((const double *)buf)[(size_t)i * (size_t)channels + (size_t)c]);
    else
        for (i = 0; i < n; i++)
            env_add(e, ((const float *)buf)[(size_t)i * (size_t)channels + (size_t)c]);
}

void plot_input(plot *p, const void *buf, long n, int channels, int is_double)
{
    add_frames(&p->in, p->channel, buf, n, channels, is_double);
}

void plot_output(plot *p, const void *buf, long n, int channels, int is_double)
{
    add_frames(&p->out, p->channel, buf, n, channels, is_double);
}
