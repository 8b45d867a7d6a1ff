/*
 * map_times.c - companion times (doc/DESIGN.md, "Companion times"): the
 * times of events, labels and annotations taken through the same map as
 * the signal, so that a marker at 2.5 s in the source lands on the output
 * frame that shows that instant. tau for source to output, its inverse p
 * for output to source, with the exactness of the positions themselves.
 *
 * Before the start the map goes on with its first step (the held first
 * velocity), as it does past the end with the last.
 */
#include <math.h>

#include "time_map.h"

static int unit_scale(const rp_map *map, rp_unit unit, double *per_frame)
{
    if (unit == RP_UNIT_FRAMES) {
        *per_frame = 1.0;
        return RP_OK;
    }
    if (unit != RP_UNIT_SECONDS)
        return RP_ERR_ARG;
    if (!(map->config.rate > 0))
        return RP_ERR_NEEDS_RATE;
    *per_frame = map->config.rate;
    return RP_OK;
}

/* The checks both directions share; *r gets frames per unit (source
 * frames; the output's are *r times the output rate's factor). */
static int check(const rp_map *map, const double *x, size_t n, const double *y,
                 rp_unit unit, double *r)
{
    size_t i;
    int rc;
    if (!map || (n && (!x || !y)))
        return RP_ERR_ARG;
    if ((rc = unit_scale(map, unit, r)) != RP_OK)
        return rc;
    for (i = 0; i < n; i++)
        if (!isfinite(x[i]))
            return RP_ERR_VALUE;
    return RP_OK;
}

int rp_map_to_output(const rp_map *map, const double *src, size_t n, double *out, rp_unit unit)
{
    double r, ro, h0;
    size_t i;
    int rc = check(map, src, n, out, unit, &r);
    if (rc != RP_OK)
        return rc;
    h0 = rp_map_step(map, 0.0);
    ro = unit == RP_UNIT_SECONDS && map->rate_f > 0 ? r * map->rate_f : r;
    for (i = 0; i < n; i++) {
        double s = src[i] * r;
        double t = s >= 0 ? rp_map_tau(map, s) : s / h0;
        out[i] = t / ro;
    }
    return RP_OK;
}

int rp_map_to_source(const rp_map *map, const double *out, size_t n, double *src, rp_unit unit)
{
    double r, ro;
    size_t i;
    int rc = check(map, out, n, src, unit, &r);
    if (rc != RP_OK)
        return rc;
    ro = unit == RP_UNIT_SECONDS && map->rate_f > 0 ? r * map->rate_f : r;
    for (i = 0; i < n; i++)
        src[i] = rp_map_position(map, out[i] * ro) / r;
    return RP_OK;
}

size_t rp_map_output_times(const rp_map *map, double s, double *times, size_t cap)
{
    double t;
    if (!map || !isfinite(s) || (cap && !times))
        return 0;
    if (map->config.mode == RP_MODE_OUTPUT)
        return rpi_output_times(map, s, times, cap);
    t = rp_map_tau(map, s);
    if (cap)
        times[0] = t;
    return 1;
}
