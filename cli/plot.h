/*
 * plot.h - --plot FILE.svg: the paper's Figures 3-6 for a run (doc/guide.md,
 * "Pictures"; doc/DESIGN.md, "Pictures"). plot.c gathers the plotted
 * channel as the pump passes it, in and out, into envelopes of bounded
 * size; plot_svg.c lays the three panels out and writes the SVG.
 */
#ifndef RPI_CLI_PLOT_H
#define RPI_CLI_PLOT_H

#include <stdio.h>

#include "reparam.h"

#define ENV_CAP 4096   /* buckets of an envelope: min and max of each */

/* The min and max of a signal over buckets of `per` frames; when the
 * buckets run out, neighbours merge and `per` doubles, so any length fits
 * in ENV_CAP buckets and the run needs no second pass. */
typedef struct envelope {
    double lo[ENV_CAP], hi[ENV_CAP];
    size_t n;          /* full buckets                                   */
    long long per;     /* frames per bucket, a power of 2                */
    long long in_cur;  /* frames in the bucket being filled              */
    double cur_lo, cur_hi;
    long long frames;  /* all frames added                               */
} envelope;

void env_init(envelope *e);
void env_add(envelope *e, double x);
/* The bucket being filled joins the others (call once, at the end). */
void env_finish(envelope *e);

typedef struct plot {
    int channel;              /* the plotted channel, 0-based            */
    char name[128];           /* its name, for the panel titles          */
    envelope in, out;         /* the input and the output                */
} plot;

/* What the picture says about its run. */
typedef struct plot_info {
    const char *input, *velocity;
    rp_mode mode;
    rp_curve curve;
    double rate;              /* Hz, 0: axes in frames                   */
    long long frames_in, frames_out;
} plot_info;

void plot_init(plot *p, int channel, const char *name);
/* n frames of `channels` channels (double or float) passing in or out. */
void plot_input(plot *p, const void *buf, long n, int channels, int is_double);
void plot_output(plot *p, const void *buf, long n, int channels, int is_double);
/* The SVG, after the run. 0, or -1 (errno set) when the stream fails or
 * memory runs out. */
int plot_write(plot *p, FILE *f, const rp_map *map, const plot_info *info);

#endif
