/*
 * map_warp.c - warp keys (doc/DESIGN.md, "Warp keys"): the output-mode
 * map given as output time -> source time, as Maya's timeWarp, Blender's
 * NLA strip time and Houdini's Warp CHOP author it, instead of as a
 * velocity. Between keys the position is a straight line, or with the
 * smooth curve a monotone cubic (Fritsch-Carlson: it rises where the keys
 * rise, falls where they fall, holds where two keys are equal, and never
 * overshoots a key). The velocity is the warp's slope, so the kernel
 * widens where the warp runs fast, as for a velocity curve.
 *
 * Each piece starts on its key: p = s_j + u (q0 + u (q1 + u q2)), u the
 * output frames past t_j, so that at a key's frame p is that key's source
 * frame bit for bit. A --map table read back as keys gives its own step
 * as the slope after each key, so it replays its positions and steps, and
 * with them its samples.
 * Before the first key the first source frame is held, after the last
 * the last; the last key is the last output frame.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "time_map.h"

/* The slope at key j: 0 where the keys turn or stay, the weighted
 * harmonic mean of the two secants inside a rise or a fall (inside the
 * Fritsch-Carlson region: each cubic stays monotone), the secant at the
 * ends (so two keys are a straight line). */
static double key_slope(const double *t, const double *s, size_t n, size_t j)
{
    double h0, h1, d0, d1, w1, w2;
    if (n < 2)
        return 0.0;
    if (j == 0)
        return (s[1] - s[0]) / (t[1] - t[0]);
    if (j + 1 == n)
        return (s[n - 1] - s[n - 2]) / (t[n - 1] - t[n - 2]);
    h0 = t[j] - t[j - 1];
    h1 = t[j + 1] - t[j];
    d0 = (s[j] - s[j - 1]) / h0;
    d1 = (s[j + 1] - s[j]) / h1;
    if (d0 == 0.0 || d1 == 0.0 || (d0 < 0.0) != (d1 < 0.0))
        return 0.0;
    w1 = 2.0 * h1 + h0;
    w2 = h1 + 2.0 * h0;
    return (w1 + w2) / (w1 / d0 + w2 / d1);
}

static void held(rpi_opiece *pc, double ta, double s)
{
    memset(pc, 0, sizeof *pc);
    pc->ta = ta;
    pc->pa = s;
}

int rpi_warp_build(rp_map *map, const double *t, const double *s, const double *h,
                   size_t n)
{
    rpi_opiece *pcs = malloc((n + 2) * sizeof *pcs);
    size_t np = 0, j;
    int smooth = map->config.curve == RP_CURVE_SMOOTH;
    long long M;
    if (!pcs)
        return RP_ERR_NOMEM;
    if (t[0] > 0)
        held(&pcs[np++], 0.0, s[0]);
    for (j = 0; j + 1 < n; j++) {
        rpi_opiece *pc = &pcs[np++];
        double H = t[j + 1] - t[j], dl = (s[j + 1] - s[j]) / H;
        held(pc, t[j], s[j]);
        if (h) {
            /* a --map table: its own step, so that its frames replay
             * their positions and steps, and so their samples */
            pc->q[0] = pc->w[0] = h[j];
        } else if (smooth && H >= RPI_SMOOTH_MIN_GAP && isfinite(dl)) {
            /* the Hermite cubic through both keys with their slopes */
            double d0 = key_slope(t, s, n, j), d1 = key_slope(t, s, n, j + 1);
            double c2 = (3.0 * dl - 2.0 * d0 - d1) / H, c3 = (d0 + d1 - 2.0 * dl) / (H * H);
            pc->q[0] = d0;
            pc->q[1] = c2;
            pc->q[2] = c3;
            pc->w[0] = d0;
            pc->w[1] = 2.0 * c2;
            pc->w[2] = 3.0 * c3;
        } else if (isfinite(dl)) {
            pc->q[0] = pc->w[0] = dl;
        }
    }
    held(&pcs[np++], t[n - 1], s[n - 1]);
    M = (long long)floor(t[n - 1]) + 1;
    if (map->config.rescale == RP_RESCALE_LENGTH)
        M = map->config.length;   /* cut, or the last key held, up to it */
    if (map->config.frames == 0)
        M = 0;
    map->warp_length = (long long)floor(t[n - 1]) + 1;
    return rpi_output_finish(map, pcs, np, t, n, M);
}
