/*
 * ladspa.c - the live stream (rp_live, doc/DESIGN.md "The live stream") as
 * a LADSPA plugin, for the hosts audio people already run: sox's
 * `ladspa` effect, ffmpeg's `-af ladspa`, Audacity, Ardour. LADSPA gives
 * as many output frames as input frames and sets its controls while it
 * runs, so this is the part of varispeed that keeps pace with its input:
 * tape stop and start, a speed knob that lags and catches up, wow and
 * vibrato (doc/guide.md, "In sox, ffmpeg and DAWs").
 *
 * One discovery function, ladspa_descriptor, and two labels:
 * reparam_live_mono and reparam_live_stereo, IDs 4242 and 4243 (below
 * LADSPA's 0x1000000; not registered centrally, as the SDK allows for
 * local plugins). Every control takes effect from the next block on; the
 * kernel and the maximum lag when the host activates the plugin (they
 * size the buffer, and run() must not allocate).
 */
#include <ladspa.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "reparam.h"

#define EXPORT __attribute__((visibility("default")))

enum {
    P_SPEED, P_RAMP, P_LFO_RATE, P_LFO_DEPTH, P_STOP, P_STOP_TIME, P_TAPE, P_KERNEL, P_MAX_LAG,
    P_LATENCY, P_CONTROLS, /* then the audio ports: in (1 or 2), out (1 or 2) */
};

#define MAX_AUDIO 2
#define CHUNK 256 /* frames interleaved at a time for two channels */

/* The kernels the Kernel port chooses, by its value 0, 1, 2. */
static const rp_kernel kernel_of[] = { RP_KERNEL_CUBIC, RP_KERNEL_SINC, RP_KERNEL_SINC_BEST };

typedef struct instance {
    unsigned long rate;
    int ch;
    LADSPA_Data *port[P_CONTROLS + 2 * MAX_AUDIO];
    rp_live *live;
    double target, ramp_frames, lfo_rate, lfo_depth; /* as last applied */
    float buf[CHUNK * MAX_AUDIO];
} instance;

/* The defaults the hints say, for a host that runs before it sets a port. */
static const LADSPA_Data defaults[P_CONTROLS] = { 1, 100, 0, 0, 0, 1, 0, 1, 10, 0 };

static LADSPA_Handle instantiate(const LADSPA_Descriptor *d, unsigned long rate)
{
    instance *in = calloc(1, sizeof *in);
    if (!in)
        return NULL;
    in->rate = rate;
    in->ch = d->UniqueID == 4243 ? 2 : 1;
    return in;
}

static void connect_port(LADSPA_Handle h, unsigned long port, LADSPA_Data *data)
{
    instance *in = h;
    if (port < P_CONTROLS + 2 * (unsigned long)in->ch)
        in->port[port] = data;
}

static double control(const instance *in, int p)
{
    return in->port[p] ? (double)*in->port[p] : (double)defaults[p];
}

static void activate(LADSPA_Handle h)
{
    instance *in = h;
    int err, kidx = (int)lrint(control(in, P_KERNEL));
    double lag = control(in, P_MAX_LAG);
    if (kidx < 0 || kidx > 2)
        kidx = 1;
    if (!(lag >= 1.0))
        lag = 1.0;
    if (lag > 100.0)
        lag = 100.0;
    rp_live_free(in->live);
    in->live = rp_live_new(in->ch, kernel_of[kidx], (double)in->rate, 0,
                           (long long)(lag * (double)in->rate), &err);
    in->target = 1.0;
    in->ramp_frames = 0;
    in->lfo_rate = in->lfo_depth = 0;
}

/* The controls into the live stream where they changed. */
static void apply_controls(instance *in)
{
    int stop = control(in, P_STOP) > 0.5;
    double target = stop ? 0.0 : control(in, P_SPEED);
    double ramp = (stop ? control(in, P_STOP_TIME) : control(in, P_RAMP) / 1000.0) *
                  (double)in->rate;
    double lr = control(in, P_LFO_RATE), ld = control(in, P_LFO_DEPTH);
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
        if (rp_live_set_lfo(in->live, lr, ld) == RP_OK) {
            in->lfo_rate = lr;
            in->lfo_depth = ld;
        }
    }
    rp_live_set_tape(in->live, control(in, P_TAPE) > 0.5);
}

static void run(LADSPA_Handle h, unsigned long n)
{
    instance *in = h;
    unsigned long done, i;
    if (!in->live) {
        /* not activated, or out of memory there: silence, never a crash */
        for (i = 0; i < (unsigned long)in->ch; i++)
            if (in->port[P_CONTROLS + in->ch + (int)i])
                memset(in->port[P_CONTROLS + in->ch + (int)i], 0, n * sizeof(LADSPA_Data));
        return;
    }
    apply_controls(in);
    if (in->ch == 1) {
        rp_live_process(in->live, in->port[P_CONTROLS], in->port[P_CONTROLS + 1], n);
    } else {
        const LADSPA_Data *l = in->port[P_CONTROLS], *r = in->port[P_CONTROLS + 1];
        LADSPA_Data *ol = in->port[P_CONTROLS + 2], *orr = in->port[P_CONTROLS + 3];
        for (done = 0; done < n; done += CHUNK) {
            unsigned long m = n - done < CHUNK ? n - done : CHUNK;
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
    if (in->port[P_LATENCY])
        *in->port[P_LATENCY] = (LADSPA_Data)rp_live_latency(in->live);
}

static void cleanup(LADSPA_Handle h)
{
    instance *in = h;
    rp_live_free(in->live);
    free(in);
}

/* The two descriptors: constant tables, nothing filled at run time. */
#define CONTROL_IN (LADSPA_PORT_CONTROL | LADSPA_PORT_INPUT)
#define CONTROLS_PD                                                                        \
    CONTROL_IN, CONTROL_IN, CONTROL_IN, CONTROL_IN, CONTROL_IN, CONTROL_IN, CONTROL_IN,     \
        CONTROL_IN, CONTROL_IN, LADSPA_PORT_CONTROL | LADSPA_PORT_OUTPUT
#define AUDIO_IN (LADSPA_PORT_AUDIO | LADSPA_PORT_INPUT)
#define AUDIO_OUT (LADSPA_PORT_AUDIO | LADSPA_PORT_OUTPUT)
#define CONTROLS_PN                                                                        \
    "Speed (1 = pace, 0 = stopped, < 0 backwards)", "Ramp (ms) to a new speed",             \
        "LFO rate (Hz)", "LFO depth (speed)", "Stop (ramp to 0 over Stop time)",           \
        "Stop time (s)", "Tape level (follows the speed below 1)",                         \
        "Kernel (0 cubic, 1 sinc, 2 sinc-best; on activate)",                              \
        "Maximum lag (s; on activate)", "latency"
#define AUDIO_HINT { 0, 0, 0 }

static const LADSPA_PortDescriptor pd_mono[] = { CONTROLS_PD, AUDIO_IN, AUDIO_OUT };
static const LADSPA_PortDescriptor pd_stereo[] = { CONTROLS_PD, AUDIO_IN, AUDIO_IN, AUDIO_OUT,
                                                   AUDIO_OUT };
static const char *const pn_mono[] = { CONTROLS_PN, "Input", "Output" };
static const char *const pn_stereo[] = { CONTROLS_PN, "Input L", "Input R", "Output L",
                                         "Output R" };
#define HINTS                                                                              \
    { LADSPA_HINT_BOUNDED_BELOW | LADSPA_HINT_BOUNDED_ABOVE | LADSPA_HINT_DEFAULT_1,         \
      -(LADSPA_Data)RP_LIVE_MAX_SPEED, (LADSPA_Data)RP_LIVE_MAX_SPEED },                    \
        { LADSPA_HINT_BOUNDED_BELOW | LADSPA_HINT_BOUNDED_ABOVE | LADSPA_HINT_DEFAULT_100, 0, \
          10000 },                                                                          \
        { LADSPA_HINT_BOUNDED_BELOW | LADSPA_HINT_BOUNDED_ABOVE | LADSPA_HINT_DEFAULT_0, 0, 20 }, \
        { LADSPA_HINT_BOUNDED_BELOW | LADSPA_HINT_BOUNDED_ABOVE | LADSPA_HINT_DEFAULT_0, 0,   \
          0.5f },                                                                           \
        { LADSPA_HINT_TOGGLED | LADSPA_HINT_DEFAULT_0, 0, 0 },                              \
        { LADSPA_HINT_BOUNDED_BELOW | LADSPA_HINT_BOUNDED_ABOVE | LADSPA_HINT_DEFAULT_1, 0, 10 }, \
        { LADSPA_HINT_TOGGLED | LADSPA_HINT_DEFAULT_0, 0, 0 },                              \
        { LADSPA_HINT_BOUNDED_BELOW | LADSPA_HINT_BOUNDED_ABOVE | LADSPA_HINT_INTEGER |     \
              LADSPA_HINT_DEFAULT_1, 0, 2 },                                                \
        { LADSPA_HINT_BOUNDED_BELOW | LADSPA_HINT_BOUNDED_ABOVE | LADSPA_HINT_LOGARITHMIC | \
              LADSPA_HINT_DEFAULT_MIDDLE, 1, 100 },                                         \
        { 0, 0, 0 }
static const LADSPA_PortRangeHint ph_mono[] = { HINTS, AUDIO_HINT, AUDIO_HINT };
static const LADSPA_PortRangeHint ph_stereo[] = { HINTS, AUDIO_HINT, AUDIO_HINT, AUDIO_HINT,
                                                  AUDIO_HINT };

static const LADSPA_Descriptor desc[2] = {
    { 4242, "reparam_live_mono", LADSPA_PROPERTY_HARD_RT_CAPABLE,
      "reparam live varispeed (mono)", "reparam", "see the reparam README", P_CONTROLS + 2,
      pd_mono, pn_mono, ph_mono, NULL, instantiate, connect_port, activate, run, NULL, NULL,
      NULL, cleanup },
    { 4243, "reparam_live_stereo", LADSPA_PROPERTY_HARD_RT_CAPABLE,
      "reparam live varispeed (stereo)", "reparam", "see the reparam README", P_CONTROLS + 4,
      pd_stereo, pn_stereo, ph_stereo, NULL, instantiate, connect_port, activate, run, NULL,
      NULL, NULL, cleanup },
};

EXPORT const LADSPA_Descriptor *ladspa_descriptor(unsigned long index)
{
    return index < 2 ? &desc[index] : NULL;
}
