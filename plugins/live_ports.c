/*
 * live_ports.c - the live stream behind the plugins' ports (live_ports.h):
 * the LADSPA plugin (ladspa.c) and the LV2 plugin (lv2.c) are this, each
 * behind its host's interface. Every control takes effect from the next
 * block on; the kernel and the maximum lag when the host activates the
 * plugin.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "live_ports.h"

/* The kernels the Kernel port chooses, by its value: 0, what a host that
 * ignores the declared defaults fills in (ecasound does), is sinc, and so
 * is 1 (sinc's value before 0.10.0, in saved sessions); 2 sinc-best, 3
 * cubic (the low-CPU choice; it was 0). */
#define KERNELS 4
static const rp_kernel kernel_of[KERNELS] = { RP_KERNEL_SINC, RP_KERNEL_SINC,
                                              RP_KERNEL_SINC_BEST, RP_KERNEL_CUBIC };


/* The defaults the hints say, for a host that runs before it sets a port. */
static const float defaults[LP_CONTROLS] = { 1, 100, 0, 0, 0, 1, 0, 0, 10, 0 };

live_ports *live_ports_new(int ch, double rate)
{
    live_ports *in = calloc(1, sizeof *in);
    if (!in)
        return NULL;
    in->rate = rate;
    in->ch = ch;
    return in;
}

void live_ports_connect(live_ports *in, unsigned long port, float *data)
{
    if (port < LP_CONTROLS + 2 * (unsigned long)in->ch)
        in->port[port] = data;
}

/* The ranges the ports declare (ladspa.c's hints, the TTL's minimum and
 * maximum): a host may send anything, inf and NaN included. */
static const float lo[LP_CONTROLS] = { -RP_LIVE_MAX_SPEED, 0, 0, 0, 0, 0, 0, 0, 0, 0 };
static const float hi[LP_CONTROLS] = { RP_LIVE_MAX_SPEED, 10000, 20, 0.5f, 1, 10, 1,
                                       KERNELS - 1, 100, 0 };

/* A control's value held inside its declared range; NaN, or a port not
 * connected, is its default (0 for the maximum lag: a host's fill, read
 * as the default in sizing()). */
static double control(const live_ports *in, int p)
{
    double v = in->port[p] ? (double)*in->port[p] : (double)defaults[p];
    if (v != v)
        return defaults[p];
    if (p == LP_MAX_LAG && v <= 0)
        return 0;
    return v < lo[p] ? lo[p] : v > hi[p] ? hi[p] : v;
}

/* The kernel's index and the maximum lag (frames) the ports say now. */
static void sizing(const live_ports *in, int *kidx, long long *lag_frames)
{
    double lag = control(in, LP_MAX_LAG);
    *kidx = (int)lrint(control(in, LP_KERNEL));
    if (*kidx < 0 || *kidx >= KERNELS)
        *kidx = 0;
    if (!(lag > 0.0))
        lag = defaults[LP_MAX_LAG];   /* 0: a host that fills in 0 (ecasound) */
    else if (lag < 1.0)
        lag = 1.0;
    if (lag > 100.0)
        lag = 100.0;
    {
        /* a host's rate may be anything: past 2^31 frames the live stream
         * refuses the lag (silence), and the cast stays defined */
        double f = lag * in->rate;
        *lag_frames = f >= 1.0 && f < 2147483648.0 ? (long long)f : 2147483648LL;
    }
}

/* The live stream for the ports' kernel and lag. */
static void make_live(live_ports *in)
{
    int err;
    sizing(in, &in->kidx, &in->lag_frames);
    rp_live_free(in->live);
    in->live = rp_live_new(in->ch, kernel_of[in->kidx], in->rate, 0, in->lag_frames, &err);
    in->target = 1.0;
    in->ramp_frames = 0;
    in->lfo_rate = in->lfo_depth = 0;
}

void live_ports_activate(live_ports *in)
{
    make_live(in);
    in->fresh = 1;
}

/* The controls into the live stream where they changed. */
static void apply_controls(live_ports *in)
{
    int stop = control(in, LP_STOP) > 0.5;
    double target = stop ? 0.0 : control(in, LP_SPEED);
    double ramp = (stop ? control(in, LP_STOP_TIME) : control(in, LP_RAMP) / 1000.0) *
                  in->rate;
    double lr = control(in, LP_LFO_RATE), ld = control(in, LP_LFO_DEPTH);
    if (!(fabs(target) <= RP_LIVE_MAX_SPEED))
        target = target < 0 ? -RP_LIVE_MAX_SPEED : target > 0 ? RP_LIVE_MAX_SPEED : 1.0;
    if (!(ramp >= 0))
        ramp = 0;
    if (target != in->target || ramp != in->ramp_frames) {
        rp_live_set_speed(in->live, target, (long long)(ramp + 0.5));
        in->target = target;
        in->ramp_frames = ramp;
    }
    if (lr != in->lfo_rate || ld != in->lfo_depth) {
        if (rp_live_set_lfo(in->live, lr, ld, RP_LFO_SINE) == RP_OK) {
            in->lfo_rate = lr;
            in->lfo_depth = ld;
        }
    }
    rp_live_set_tape(in->live, control(in, LP_TAPE) > 0.5);
}

void live_ports_run(live_ports *in, unsigned long n)
{
    unsigned long done, i;
    if (in->fresh) {
        /* hosts may set the controls only after activate (lv2apply does,
         * and LV2 allows it): where the first block's kernel or lag
         * differ from activate's, the stream is made again, here, once */
        int kidx;
        long long lag;
        sizing(in, &kidx, &lag);
        if (kidx != in->kidx || lag != in->lag_frames)
            make_live(in);
        in->fresh = 0;
    }
    if (!in->live) {
        /* not activated, or out of memory there: silence, never a crash */
        for (i = 0; i < (unsigned long)in->ch; i++)
            if (in->port[LP_CONTROLS + in->ch + (int)i])
                memset(in->port[LP_CONTROLS + in->ch + (int)i], 0, n * sizeof(float));
        return;
    }
    apply_controls(in);
    if (in->ch == 1) {
        rp_live_process(in->live, in->port[LP_CONTROLS], in->port[LP_CONTROLS + 1], n);
    } else {
        const float *l = in->port[LP_CONTROLS], *r = in->port[LP_CONTROLS + 1];
        float *ol = in->port[LP_CONTROLS + 2], *orr = in->port[LP_CONTROLS + 3];
        for (done = 0; done < n; done += LP_CHUNK) {
            unsigned long m = n - done < LP_CHUNK ? n - done : LP_CHUNK;
            for (i = 0; i < m; i++) {
                in->buf[2 * i] = l[done + i];
                in->buf[2 * i + 1] = r[done + i];
            }
            rp_live_process(in->live, in->buf, in->buf, m);
            for (i = 0; i < m; i++) {
                ol[done + i] = in->buf[2 * i];
                orr[done + i] = in->buf[2 * i + 1];
            }
        }
    }
    if (in->port[LP_LATENCY])
        *in->port[LP_LATENCY] = (float)rp_live_latency(in->live);
}

void live_ports_free(live_ports *in)
{
    if (!in)
        return;
    rp_live_free(in->live);
    free(in);
}
