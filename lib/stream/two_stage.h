/*
 * two_stage.h - the sinc kernels' outputs in two stages (two_stage.c,
 * doc/DESIGN.md "Two stages"): stage A, an FFT filter over the input at
 * absolute blocks, and stage B, a short interpolator at the output's exact
 * place. Private to the library's stream layer.
 */
#ifndef RPI_TWO_STAGE_H
#define RPI_TWO_STAGE_H

#include <stddef.h>

struct rp_stream;
struct pos_chunk;
typedef struct rpi_two rpi_two;

/* Which of stage A's filters an output of width w = max(1, |h|) reads:
 * n = 1, filter w[0]; n = 2, the blend y0 + alpha (y1 - y0) of w[0] < w[1],
 * the grid points around w; n = 0: w is wider than the two stages make
 * (the sum over K). A function of w alone. */
typedef struct two_plan {
    int n;
    double w[2];
    double alpha;
} two_plan;

/* The two stages of stream st (its kernel has a design, its map the
 * widths): st->two; RP_OK, RP_ERR_NOMEM. rpi_two_free accepts NULL. */
int rpi_two_new(struct rp_stream *st);
void rpi_two_free(rpi_two *t);
size_t rpi_two_memory(const rpi_two *t);

void rpi_two_plan(const rpi_two *t, double w, two_plan *pl);
/* Whether the two stages make the output of width w whose next output is
 * of width w_next: not where w is wider than they make, nor on a ramp so
 * steep that it crosses a grid cell in fewer than STEEP_OUTPUTS outputs
 * (there stage A's blocks of a filter would serve a few outputs each: the
 * sum over K costs less). A function of the map alone. */
int rpi_two_takes(const rpi_two *t, double w, double w_next);
/* The input frames lo .. hi that the output at p of plan pl reads
 * (stage A's blocks; frames outside [0, N) are the held ends). */
void rpi_two_span(rpi_two *t, const two_plan *pl, double p, long long *lo, long long *hi);
/* The most input frames any output's span starts before floor(p); the
 * most frames a span holds. */
long long rpi_two_reach(const rpi_two *t);
long long rpi_two_width(const rpi_two *t);
/* Output y (ch values) at p by plan pl: the blocks it reads made from st's
 * window, whose frames the span names must be there. */
void rpi_two_output(const struct rp_stream *st, const two_plan *pl, double p, double *y);

/* The stream's loop for a kernel in two stages (loops.c picks it): the
 * outputs from k_act on whose spans are in the window, as rpi_loop. */
void rpi_two_run(const struct rp_stream *st, struct pos_chunk *pos, void *out, size_t cap,
                 size_t *made);

#endif
