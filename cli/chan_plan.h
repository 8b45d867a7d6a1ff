/*
 * chan_plan.h - what the pump does to a reader's channels on the way in
 * and out (chan_plan.c): angles unwrapped and wrapped back, held channels,
 * quaternion joints.
 */
#ifndef RPI_CLI_CHAN_PLAN_H
#define RPI_CLI_CHAN_PLAN_H

/* What the pump does to a reader's channels on the way in and out
 * (chan_plan.c):
 * - angles (BVH rotations) are unwrapped as they are read, so that a curve
 *   crossing +-180 degrees is resampled as the motion it is, and wrapped
 *   back into the input's own range as they are written;
 * - a channel the input holds constant is written as that very value: a
 *   joint that never moves stays bit-identical (kernels whose weights sum
 *   to 1 only to rounding would change its last bit, or a zero's sign). */
typedef struct chan_plan {
    int channels;
    unsigned char *is_angle;
    double *period;        /* 360 for degrees                            */
    double *lo, *hi;       /* the input's range: values inside stay as   */
                           /* they are, others go into the window below  */
    double *win;           /* [win, win + period): centered on the range */
    double *prev, *offset; /* unwrapping: the last value, the turns added */
    int started;
    unsigned char *held;   /* constant in the input                      */
    double *held_value;
    /* --rotations quat: joints whose three angles are resampled as one
     * quaternion, in 4 channels the processor sees after the reader's */
    int quats;
    int *q_idx;            /* each joint's three channels                */
    char *q_axes;          /* and their axes                             */
    double *q_in;          /* the last quaternion read (4 a joint)       */
    int q_in_started;
} chan_plan;

/* A plan for `channels` channels that changes nothing yet; NULL when out
 * of memory. */
chan_plan *chan_plan_new(int channels);
void chan_plan_free(chan_plan *a);
/* Mark channel c an angle of `period` whose input lies in [lo, hi]. */
void chan_plan_angle(chan_plan *a, int c, double period, double lo, double hi);
/* Mark channel c constant at v in the input. */
void chan_plan_hold(chan_plan *a, int c, double v);
/* Resample `joints` joints as quaternions: idx and axes hold 3 each (the
 * joint's rotation channels in file order). 0, or -1 out of memory. */
int chan_plan_quat(chan_plan *a, int joints, const int *idx, const char *axes);
/* How many channels the processor sees: the reader's, and 4 a quaternion
 * joint after them. */
int chan_plan_proc_channels(const chan_plan *a);
/* Unwrap n frames in place (read order); wrap n output frames back and
 * restore the held channels. */
void chan_plan_in(chan_plan *a, void *buf, long n, int is_double);
void chan_plan_out(const chan_plan *a, void *buf, long n, int is_double);
/* Quaternion joints: n frames of the reader's channels (doubles) to the
 * processor's, each joint's quaternion on the same hemisphere as the one
 * before (in read order); and back, each joint's angles from its
 * renormalized quaternion, the solution nearest the joint's angles blended
 * on their own, or those angles where both are one rotation (src of the
 * processor's type, dst of the same type with the reader's channels): a
 * function of the frame alone. */
void chan_plan_expand(chan_plan *a, const double *src, double *dst, long n);
void chan_plan_reduce(const chan_plan *a, const void *src, void *dst, long n, int is_double);

#endif
