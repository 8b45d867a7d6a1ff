/*
 * sum.h - the stream's inner loops: one output frame as the weighted sum
 * of a few input frames, for every channel.
 *
 * The sum is the stream's canonical one (stream.c): taps in ascending
 * input order, zero weights already left out, accumulated in double from
 * -0.0, then multiplied by 1 / wsum. -0.0 + a == a for every a, so the
 * first product is the start value: the bytes are those of the plain loop.
 * Loops run over channels with restrict pointers so the compiler can
 * vectorize them; the tap count is specialized up to 8.
 */
#ifndef RPI_SUM_H
#define RPI_SUM_H

#include <stddef.h>

#define RPI_SUM_MAX_TAPS 72   /* 2 * ceil(2 * 16) + 2 for cubic at w = 16 */

/* x[j] points at tap j's frame (of IN_T samples), wt[j] its weight, n >= 1
 * taps. acc is scratch of ch doubles, used when n > 8. The functions are
 * out of line (ATTR carries noinline and the target): inlined at every
 * call site of every copy of the fast loops they made the library 20
 * times larger, for a call per output that costs nothing next to a sum
 * over 3 channels or more. */
#include "time_map.h"

/* Tap j's frame as IN_T samples. */
#define RPI_TAP(IN_T, j) ((const IN_T *)x[j])

/* The sum over taps 0 .. n-1 of channel c, ascending: spelled out so that
 * the whole sum stays in registers (n <= 8 covers Keys up to w = 2). */
#define RPI_S1(c) (w[0] * t0[c])
#define RPI_S2(c) (RPI_S1(c) + w[1] * t1[c])
#define RPI_S3(c) (RPI_S2(c) + w[2] * t2[c])
#define RPI_S4(c) (RPI_S3(c) + w[3] * t3[c])
#define RPI_S5(c) (RPI_S4(c) + w[4] * t4[c])
#define RPI_S6(c) (RPI_S5(c) + w[5] * t5[c])
#define RPI_S7(c) (RPI_S6(c) + w[6] * t6[c])
#define RPI_S8(c) (RPI_S7(c) + w[7] * t7[c])

#define RPI_DEFINE_SUM(NAME, OUT_T, IN_T, ATTR)                                           \
    ATTR RPI_NOINLINE static void NAME(OUT_T *restrict o, const void *const *x,           \
                                   const double *wt, int n, double inv, int ch,           \
                                   double *restrict acc)                                  \
    {                                                                                     \
        int c, j;                                                                         \
        double w[8];                                                                      \
        const IN_T *restrict t0 = RPI_TAP(IN_T, 0);                                         \
        const IN_T *restrict t1 = n > 1 ? RPI_TAP(IN_T, 1) : t0;                            \
        const IN_T *restrict t2 = n > 2 ? RPI_TAP(IN_T, 2) : t0;                            \
        const IN_T *restrict t3 = n > 3 ? RPI_TAP(IN_T, 3) : t0;                            \
        const IN_T *restrict t4 = n > 4 ? RPI_TAP(IN_T, 4) : t0;                            \
        const IN_T *restrict t5 = n > 5 ? RPI_TAP(IN_T, 5) : t0;                            \
        const IN_T *restrict t6 = n > 6 ? RPI_TAP(IN_T, 6) : t0;                            \
        const IN_T *restrict t7 = n > 7 ? RPI_TAP(IN_T, 7) : t0;                            \
        for (j = 0; j < 8; j++)                                                           \
            w[j] = j < n ? wt[j] : 0.0;                                                   \
        switch (n) {                                                                      \
        case 1: for (c = 0; c < ch; c++) o[c] = RPI_CVT_##OUT_T(RPI_S1(c) * inv); return;          \
        case 2: for (c = 0; c < ch; c++) o[c] = RPI_CVT_##OUT_T(RPI_S2(c) * inv); return;          \
        case 3: for (c = 0; c < ch; c++) o[c] = RPI_CVT_##OUT_T(RPI_S3(c) * inv); return;          \
        case 4: for (c = 0; c < ch; c++) o[c] = RPI_CVT_##OUT_T(RPI_S4(c) * inv); return;          \
        case 5: for (c = 0; c < ch; c++) o[c] = RPI_CVT_##OUT_T(RPI_S5(c) * inv); return;          \
        case 6: for (c = 0; c < ch; c++) o[c] = RPI_CVT_##OUT_T(RPI_S6(c) * inv); return;          \
        case 7: for (c = 0; c < ch; c++) o[c] = RPI_CVT_##OUT_T(RPI_S7(c) * inv); return;          \
        case 8: for (c = 0; c < ch; c++) o[c] = RPI_CVT_##OUT_T(RPI_S8(c) * inv); return;          \
        default: break;                                                                   \
        }                                                                                 \
        /* wider kernels: eight taps at a time through acc */                             \
        for (c = 0; c < ch; c++)                                                          \
            acc[c] = RPI_S8(c);                                                            \
        for (j = 8; j < n; j++) {                                                         \
            const IN_T *restrict b = RPI_TAP(IN_T, j);                                      \
            double wj = wt[j];                                                            \
            for (c = 0; c < ch; c++)                                                      \
                acc[c] += wj * b[c];                                                      \
        }                                                                                 \
        for (c = 0; c < ch; c++)                                                          \
            o[c] = RPI_CVT_##OUT_T(acc[c] * inv);                                                 \
    }

/* The same sum for at most 4 taps (interpolation at w = 1), inlined: there
 * the call and the dispatch on n cost as much as the sum itself. */
#define RPI_DEFINE_SUM4(NAME, OUT_T, IN_T)                                                \
    static inline RPI_INLINE_ATTR void NAME(OUT_T *restrict o, const void *const *x,    \
                                            const double *wt, int n, double inv, int ch)  \
    {                                                                                     \
        int c;                                                                            \
        double w[4];                                                                      \
        const IN_T *restrict t0 = RPI_TAP(IN_T, 0);                                         \
        const IN_T *restrict t1 = n > 1 ? RPI_TAP(IN_T, 1) : t0;                            \
        const IN_T *restrict t2 = n > 2 ? RPI_TAP(IN_T, 2) : t0;                            \
        const IN_T *restrict t3 = n > 3 ? RPI_TAP(IN_T, 3) : t0;                            \
        w[0] = wt[0];                                                                     \
        w[1] = n > 1 ? wt[1] : 0.0;                                                       \
        w[2] = n > 2 ? wt[2] : 0.0;                                                       \
        w[3] = n > 3 ? wt[3] : 0.0;                                                       \
        if (n == 1)                                                                       \
            for (c = 0; c < ch; c++) o[c] = RPI_CVT_##OUT_T(RPI_S1(c) * inv);                      \
        else if (n == 2)                                                                  \
            for (c = 0; c < ch; c++) o[c] = RPI_CVT_##OUT_T(RPI_S2(c) * inv);                      \
        else if (n == 3)                                                                  \
            for (c = 0; c < ch; c++) o[c] = RPI_CVT_##OUT_T(RPI_S3(c) * inv);                      \
        else                                                                              \
            for (c = 0; c < ch; c++) o[c] = RPI_CVT_##OUT_T(RPI_S4(c) * inv);                      \
    }

RPI_DEFINE_SUM4(rpi_sum4_float, float, double)
RPI_DEFINE_SUM4(rpi_sum4_double, double, double)
RPI_DEFINE_SUM4(rpi_sum4_float_f, float, float)

/* float or double out, from the double window or straight from float
 * input; each copy of fast_core.h has its own (compiled with its flags) */
RPI_DEFINE_SUM(rpi_sum_float, float, double, )
RPI_DEFINE_SUM(rpi_sum_double, double, double, )
RPI_DEFINE_SUM(rpi_sum_float_f, float, float, )

#endif
