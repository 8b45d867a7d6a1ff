/*
 * sum.h - the stream's inner loops: one output frame as the weighted sum
 * of a few input frames, for every channel.
 *
 * The sum is the stream's canonical one (stream.c): taps in ascending
 * input order, zero weights already left out, accumulated in double from
 * -0.0, then multiplied by 1 / wsum. -0.0 + a == a for every a, so the
 * first product is the start value: the bytes are those of the plain loop.
 * Loops run over channels with restrict pointers so the compiler can
 * vectorize them; the tap count is specialized where it is small.
 */
#ifndef RP_SUM_H
#define RP_SUM_H

#include <stddef.h>

#define RP_SUM_MAX_TAPS 72   /* 2 * ceil(2 * 16) + 2 for cubic at w = 16 */

/* x[j] points at tap j's frame (of IN_T samples), wt[j] its weight, n >= 1
 * taps. acc is scratch of ch doubles, used when n > 4. */
#if defined(__GNUC__)
#define RP_SUM_INLINE inline __attribute__((always_inline))
#else
#define RP_SUM_INLINE inline
#endif

#define RP_DEFINE_SUM(NAME, OUT_T, IN_T)                                             \
    static RP_SUM_INLINE void NAME(OUT_T *restrict o, const void *const *x,                 \
                            const double *wt, int n, double inv, int ch,             \
                            double *restrict acc)                                    \
    {                                                                                \
        int c, j;                                                                    \
        const IN_T *restrict a = (const IN_T *)x[0];                                             \
        double w0 = wt[0];                                                           \
        if (n == 1) {                                                                \
            for (c = 0; c < ch; c++)                                                 \
                o[c] = (OUT_T)(w0 * a[c] * inv);                                     \
        } else if (n == 2) {                                                         \
            const IN_T *restrict b = (const IN_T *)x[1];                                         \
            double w1 = wt[1];                                                       \
            for (c = 0; c < ch; c++)                                                 \
                o[c] = (OUT_T)((w0 * a[c] + w1 * b[c]) * inv);                       \
        } else if (n == 3) {                                                         \
            const IN_T *restrict b = (const IN_T *)x[1], *restrict d = (const IN_T *)x[2];                     \
            double w1 = wt[1], w2 = wt[2];                                           \
            for (c = 0; c < ch; c++)                                                 \
                o[c] = (OUT_T)((w0 * a[c] + w1 * b[c] + w2 * d[c]) * inv);           \
        } else if (n == 4) {                                                         \
            const IN_T *restrict b = (const IN_T *)x[1], *restrict d = (const IN_T *)x[2], \
                               *restrict e = (const IN_T *)x[3]; \
            double w1 = wt[1], w2 = wt[2], w3 = wt[3];                               \
            for (c = 0; c < ch; c++)                                                 \
                o[c] = (OUT_T)((w0 * a[c] + w1 * b[c] + w2 * d[c] + w3 * e[c]) * inv); \
        } else {                                                                     \
            for (c = 0; c < ch; c++)                                                 \
                acc[c] = w0 * a[c];                                                  \
            for (j = 1; j < n; j++) {                                                \
                const IN_T *restrict b = (const IN_T *)x[j];                                     \
                double w = wt[j];                                                    \
                for (c = 0; c < ch; c++)                                             \
                    acc[c] += w * b[c];                                              \
            }                                                                        \
            for (c = 0; c < ch; c++)                                                 \
                o[c] = (OUT_T)(acc[c] * inv);                                        \
        }                                                                            \
    }

RP_DEFINE_SUM(rp_sum_float, float, double)   /* from the window            */
RP_DEFINE_SUM(rp_sum_double, double, double)
RP_DEFINE_SUM(rp_sum_float_f, float, float)  /* straight from float input   */

#endif
