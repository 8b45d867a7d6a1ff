/*
 * kernel_lanczos.c - Lanczos-3 (doc/DESIGN.md, "Kernels"): the sinc
 * windowed by its own central lobe three times wider,
 *
 *   K(x) = sinc(x) sinc(x / 3),  |x| < 3,   sinc(x) = sin(pi x) / (pi x),
 *
 * the common sharp choice of image and audio tools: six taps at w = 1,
 * flatter in the upper passband than Keys and with less ringing than a
 * plain truncated sinc. Its weights do not sum to 1 between the integers
 * (by up to 2 %); the stream's normalization makes that a ripple that
 * low tones show (997 Hz at 48 kHz, v = 0.7: 55 dB, where Keys, a
 * partition of unity, gives 92), while high ones gain (7919 Hz: 40 dB
 * against 34; at v = 2 28 against 16). K is exactly 1 at 0 and exactly 0
 * at the other integers
 * (not sin(pi k) rounded), so that integer positions give the input sample
 * itself: v = 1 is the identity, bit for bit, as with the tent and Keys.
 *
 * It is the kernel that shows what a new one costs: this file, its line
 * in kernel_list.c's table and its value in rp_kernel. No loop is picked
 * for it (loops.c): the stream's generic path runs it.
 */
#include <math.h>

#include "kernel.h"

#define PI 3.14159265358979323846
#define LOBES 3.0

/* sin(pi x) with the argument reduced to [-1/2, 1/2]: exact zeros at the
 * integers, and no loss of digits from pi x at |x| near 3. */
static double sin_pi(double x)
{
    double n = nearbyint(x), r = x - n, s = sin(PI * r);
    return fmod(n, 2.0) == 0.0 ? s : -s;
}

static double lanczos_weight(const kernel *k, double x)
{
    double ax = fabs(x);
    (void)k;
    if (!(ax < LOBES))
        return 0.0;
    if (ax == 0.0)
        return 1.0;
    if (ax == floor(ax))
        return 0.0;
    return LOBES * sin_pi(ax) * sin_pi(ax / LOBES) / (PI * PI * ax * ax);
}

const kernel_desc rpi_kernel_lanczos3 = {
    RP_KERNEL_LANCZOS3, "lanczos3", "Lanczos-3, 6 taps: sharper than cubic in the upper band", RPI_FAMILY_TABLE, LOBES, 1, NULL, lanczos_weight, NULL
};
