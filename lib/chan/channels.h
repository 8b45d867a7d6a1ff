/*
 * channels.h - rp_channels' inside (channels.c): a resampling's channels
 * that are not plain numbers. Private to the library.
 */
#ifndef RPI_CHAN_CHANNELS_H
#define RPI_CHAN_CHANNELS_H

#include "reparam.h"

/* - angles are unwrapped as they are read, so that a curve crossing +-180
 *   degrees is resampled as the motion it is, and wrapped back into the
 *   input's own range as they are written;
 * - a channel the input holds constant is written as that very value: a
 *   joint that never moves stays bit-identical (kernels whose weights sum
 *   to 1 only to rounding would change its last bit, or a zero's sign);
 * - joints of three Euler angles are resampled as quaternions too, in 4
 *   more channels the stream sees after the input's;
 * - channels that are a quaternion already are kept on one hemisphere as
 *   read and normalized as written. */
struct rp_channels {
    int channels;
    unsigned char *is_angle;
    double *period;        /* 360 for degrees                            */
    double *lo, *hi;       /* the input's range: values inside stay as   */
                           /* they are, others go into the window below  */
    double *win;           /* [win, win + period): centered on the range */
    double *prev, *offset; /* unwrapping: the last value, the turns added */
    int started;
    int used;              /* in or expand ran: the plan is fixed        */
    unsigned char *held;   /* constant in the input                      */
    double *held_value;
    /* --rotations quat: joints whose three angles are resampled as one
     * quaternion, in 4 channels the processor sees after the reader's */
    int quats;
    int *q_idx;            /* each joint's three channels                */
    char *q_axes;          /* and their axes                             */
    double *q_in;          /* the last quaternion read (4 a joint)       */
    int q_in_started;
    /* quaternion channels as given (rp_channels_set_quaternions): each
     * group of four read on the side of the one before, written unit */
    int qgroups;
    int *qg_idx;           /* each group's four channels                 */
    double *qg_prev;       /* the last quaternion read (4 a group)       */
    int qg_started;
    unsigned char *is_quat;
};

#endif
