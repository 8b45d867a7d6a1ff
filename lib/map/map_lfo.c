/*
 * map_lfo.c - the LFO a map may carry (rp_map_set_lfo; doc/DESIGN.md,
 * "The LFO"): the speed becomes h(k) + depth * shape(c k), k the output
 * frame, c the LFO's cycles per output frame, and every position gains
 * the shape's integral in closed form (c = hz / rate),
 *
 *   sine:      depth * (1 - cos(2 pi u)) / (2 pi c)
 *   triangle:  depth * F(u) / c,  F the triangle's integral over a cycle
 *
 * with u = frac(c k) computed in long double, so that an hour of output
 * keeps its positions to the curve's own precision. A function of k
 * alone, as every position is: the same bytes whatever runs it.
 */
#include <math.h>
#include <stdio.h>

#include "time_map.h"

#define TWO_PI_L 6.283185307179586476925286766559L

/* The output's frames a second: the input's, or rp_map_set_output_rate's. */
static long double out_rate(const rp_map *map)
{
    return (long double)map->config.rate * (map->rate_f > 0 ? (long double)map->rate_f : 1.0L);
}


/* The triangle in [-1, 1], rising from 0 as the sine does, and its
 * integral from 0 to u (0 again after a whole cycle). */
static double tri(long double u)
{
    return (double)(u < 0.25L ? 4 * u : u < 0.75L ? 2 - 4 * u : 4 * u - 4);
}

static long double tri_integral(long double u)
{
    if (u < 0.25L)
        return 2 * u * u;
    if (u < 0.75L)
        return 0.125L + 2 * (u - 0.25L) - 2 * (u * u - 0.0625L);
    return 0.125L + 2 * (u * u - 0.5625L) - 4 * (u - 0.75L);
}

void rpi_lfo_shape_at(rp_lfo_shape shape, long double c, double depth, long double k,
                      long double *offset, double *speed)
{
    /* the phase of frame k in cycles, in [0, 1): k times hz / rate, both
     * in long double (hz / rate rounded to a double would be 1e-11 cycles
     * off after hours); the sine of it in double is then exact enough
     * (2e-16 of a cycle), and a tenth of sinl's cost */
    long double u = c * k, d = (long double)depth;
    u -= floorl(u);
    if (shape == RP_LFO_TRIANGLE) {
        *offset = d * tri_integral(u) / c;
        *speed = depth * tri(u);
    } else {
        double a = (double)(TWO_PI_L * u);
        *offset = d * (long double)(1 - cos(a)) / (TWO_PI_L * c);
        *speed = depth * sin(a);
    }
}

void rpi_lfo_at(const rp_map *map, double k, double *p, double *h)
{
    long double offset;
    double speed;
    rpi_lfo_shape_at(map->lfo_shape, map->lfo_c, map->lfo_depth, (long double)k, &offset,
                     &speed);
    *p = (double)((long double)*p + offset);
    if (h)
        *h += speed;
}

void rpi_lfo_run(const rp_map *map, long long first, size_t count, double *p, double *h)
{
    size_t i;
    for (i = 0; i < count; i++)
        rpi_lfo_at(map, (double)(first + (long long)i), p + i, h + i);
}

void rpi_lfo_widen(rp_map *map)
{
    map->h_max = map->h_max_curve + map->lfo_depth;
    /* with an LFO the step changes everywhere */
    map->h_change = map->lfo_depth > 0 ? map->h_max : map->h_change_curve;
}

int rp_map_set_lfo(rp_map *map, double hz, double depth, rp_lfo_shape shape)
{
    char msg[256];
    if (!map)
        return RP_ERR_ARG;
    if (!(map->config.rate > 0))
        return rpi_map_set_error(map->error, sizeof map->error, RP_ERR_NEEDS_RATE, "LFO", 0,
                                 "an LFO's rate is in Hz: the sample rate is needed");
    if (depth == 0) {
        map->lfo_depth = 0;
        rpi_lfo_widen(map);
        return RP_OK;
    }
    if (!(hz > 0 && hz <= map->config.rate / 2) || !(depth > 0 && depth <= RP_VELOCITY_MAX) ||
        (shape != RP_LFO_SINE && shape != RP_LFO_TRIANGLE)) {
        snprintf(msg, sizeof msg,
                 "an LFO of %g Hz and depth %g: the rate must be above 0 and at most half "
                 "the sample rate (%g Hz), the depth above 0 and at most 1e6", hz, depth,
                 map->config.rate / 2);
        return rpi_map_set_error(map->error, sizeof map->error, RP_ERR_VALUE, "LFO", 0, msg);
    }
    /* a source-mode stream reads its input forwards: the speed may dip,
     * not stop or turn back (output mode may: the renderer plays it) */
    if (map->config.mode != RP_MODE_OUTPUT && !(depth < map->h_min_curve)) {
        snprintf(msg, sizeof msg,
                 "an LFO of depth %g would stop or reverse the playback where the curve runs "
                 "at %g, its slowest: give a smaller depth, or the curve in output mode",
                 depth, map->h_min_curve);
        return rpi_map_set_error(map->error, sizeof map->error, RP_ERR_VALUE, "LFO", 0, msg);
    }
    map->lfo_c = (long double)hz / out_rate(map);
    map->lfo_depth = depth;
    map->lfo_shape = shape;
    rpi_lfo_widen(map);
    return RP_OK;
}
