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
 * local plugins). The instance and its ports are live_ports.c's, shared
 * with the LV2 plugin: every control takes effect from the next block on;
 * the kernel and the maximum lag when the host activates the plugin (they
 * size the buffer).
 */
#include <ladspa.h>

#include "live_ports.h"

#define EXPORT __attribute__((visibility("default")))

static LADSPA_Handle instantiate(const LADSPA_Descriptor *d, unsigned long rate)
{
    return live_ports_new(d->UniqueID == 4243 ? 2 : 1, (double)rate);
}

static void connect_port(LADSPA_Handle h, unsigned long port, LADSPA_Data *data)
{
    live_ports_connect(h, port, data);
}

static void activate(LADSPA_Handle h)
{
    live_ports_activate(h);
}

static void run(LADSPA_Handle h, unsigned long n)
{
    live_ports_run(h, n);
}

static void cleanup(LADSPA_Handle h)
{
    live_ports_free(h);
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
        "Kernel (0 or 1 sinc, 2 sinc-best, 3 cubic; on activate)",                         \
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
              LADSPA_HINT_DEFAULT_0, 0, 3 },                                                \
        { LADSPA_HINT_BOUNDED_BELOW | LADSPA_HINT_BOUNDED_ABOVE | LADSPA_HINT_LOGARITHMIC | \
              LADSPA_HINT_DEFAULT_MIDDLE, 1, 100 },                                         \
        /* latency: an output, but sox's ladspa effect wants a value or a \
         * default for every control port it is not told (-l) is the    \
         * latency: a default lets a speed be given alone */            \
        { LADSPA_HINT_DEFAULT_0, 0, 0 }
static const LADSPA_PortRangeHint ph_mono[] = { HINTS, AUDIO_HINT, AUDIO_HINT };
static const LADSPA_PortRangeHint ph_stereo[] = { HINTS, AUDIO_HINT, AUDIO_HINT, AUDIO_HINT,
                                                  AUDIO_HINT };

static const LADSPA_Descriptor desc[2] = {
    { 4242, "reparam_live_mono", 0,
      "reparam live varispeed (mono)", "reparam", "see the reparam README", LP_CONTROLS + 2,
      pd_mono, pn_mono, ph_mono, NULL, instantiate, connect_port, activate, run, NULL, NULL,
      NULL, cleanup },
    { 4243, "reparam_live_stereo", 0,
      "reparam live varispeed (stereo)", "reparam", "see the reparam README", LP_CONTROLS + 4,
      pd_stereo, pn_stereo, ph_stereo, NULL, instantiate, connect_port, activate, run, NULL,
      NULL, NULL, cleanup },
};

EXPORT const LADSPA_Descriptor *ladspa_descriptor(unsigned long index)
{
    return index < 2 ? &desc[index] : NULL;
}
