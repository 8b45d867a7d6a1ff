/*
 * live_ports.h - what the LADSPA and LV2 plugins share (live_ports.c):
 * one instance of the live stream (rp_live, doc/DESIGN.md "The live
 * stream") behind the same ports in the same order, read each block and
 * applied where they changed. The two files around it only speak their
 * host's interface.
 */
#ifndef RP_LIVE_PORTS_H
#define RP_LIVE_PORTS_H

#include "reparam.h"

/* The ports, in this order in both plugins; then the audio ports: in (1
 * or 2), out (1 or 2). */
enum {
    LP_SPEED, LP_RAMP, LP_LFO_RATE, LP_LFO_DEPTH, LP_STOP, LP_STOP_TIME, LP_TAPE, LP_KERNEL,
    LP_MAX_LAG, LP_LATENCY, LP_CONTROLS
};

#define LP_MAX_AUDIO 2
#define LP_CHUNK 256 /* frames interleaved at a time for two channels */

typedef struct live_ports {
    double rate;
    int ch;
    float *port[LP_CONTROLS + 2 * LP_MAX_AUDIO];
    rp_live *live;
    double target, ramp_frames, lfo_rate, lfo_depth; /* as last applied */
    int kidx;               /* the kernel and lag the stream was made with */
    long long lag_frames;
    int fresh;              /* activated, no block run yet                 */
    float buf[LP_CHUNK * LP_MAX_AUDIO];
} live_ports;

/* A new instance of `ch` channels at `rate` (NULL: out of memory). */
live_ports *live_ports_new(int ch, double rate);
/* Port `port` at data (ports past the instance's are ignored). */
void live_ports_connect(live_ports *lp, unsigned long port, float *data);
/* The kernel and the maximum lag from their ports: the live stream made
 * anew (they size its buffer). The first run after it makes it again if
 * the ports then say otherwise (hosts may set controls after activate);
 * no other run allocates. */
void live_ports_activate(live_ports *lp);
/* n frames from the input ports to the output ports, the controls read
 * first; silence when not activated. */
void live_ports_run(live_ports *lp, unsigned long n);
void live_ports_free(live_ports *lp);

#endif
