/*
 * map_load.c - what a map is loaded from (doc/DESIGN.md, "The time map",
 * "Warp keys"): a velocity file or text, warp keys, or arrays of points,
 * each parsed (velocity.c) and handed to map.c's builders. A file is read
 * whole, stopping at a NUL byte and refusing one past 64 MiB.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "time_map.h"

#define VELOCITY_MAX_BYTES ((size_t)64 << 20)

static int load_text(rp_map *map, const char *text, size_t len, const char *name, int keys);

/* A text given whole: the checks of both string loaders. */
static int load_string(rp_map *map, const char *text, const char *name, int keys)
{
    if (!map)
        return RP_ERR_ARG;
    if (!name)
        name = "<string>";
    if (!text) {
        rpi_map_set_error(map->error, sizeof map->error, RP_ERR_ARG, name, 0, "no text");
        return RP_ERR_ARG;
    }
    return load_text(map, text, strlen(text), name, keys);
}

int rp_map_load_string(rp_map *map, const char *text, const char *name)
{
    return load_string(map, text, name, 0);
}

int rp_map_load_warp_string(rp_map *map, const char *text, const char *name)
{
    return load_string(map, text, name, 1);
}

/* A velocity or warp file's text, whole (stopping at a NUL byte), into
 * *text and *len. RP_OK, or an error with its message in the map. */
static int read_text(rp_map *map, const char *path, char **out, size_t *out_len)
{
    FILE *f;
    char *text = NULL;
    size_t len = 0, cap = 0;
    if (!path) {
        rpi_map_set_error(map->error, sizeof map->error, RP_ERR_ARG, "(null)", 0, "no path");
        return RP_ERR_ARG;
    }
    f = fopen(path, "rb");
    if (!f) {
        rpi_map_set_error(map->error, sizeof map->error, RP_ERR_IO, path, 0, strerror(errno));
        return RP_ERR_IO;
    }
    for (;;) {
        size_t got;
        if (len == cap) {
            size_t ncap = cap ? cap * 2 : 4096;
            char *nt = realloc(text, ncap);
            if (!nt) {
                free(text);
                fclose(f);
                rpi_map_set_error(map->error, sizeof map->error, RP_ERR_NOMEM, path, 0, "out of memory");
                return RP_ERR_NOMEM;
            }
            text = nt;
            cap = ncap;
        }
        got = fread(text + len, 1, cap - len, f);
        /* a velocity file is text: a NUL byte ends the reading (the parser
         * names its line), so that /dev/zero, a device of random bytes or
         * a WAV given by mistake are refused at once, not read whole */
        if (got > 0 && memchr(text + len, '\0', got)) {
            len += got;
            break;
        }
        len += got;
        if (got == 0)
            break;
        if (len > VELOCITY_MAX_BYTES) {
            free(text);
            fclose(f);
            rpi_map_set_error(map->error, sizeof map->error, RP_ERR_SYNTAX, path, 0,
                      "larger than 64 MiB: not a velocity file (a million breakpoints take "
                      "about 20 MB)");
            return RP_ERR_SYNTAX;
        }
    }
    if (ferror(f)) {
        int e = errno;
        free(text);
        fclose(f);
        rpi_map_set_error(map->error, sizeof map->error, RP_ERR_IO, path, 0,
                  e ? strerror(e) : "read error");
        return RP_ERR_IO;
    }
    fclose(f);
    *out = text;
    *out_len = len;
    return RP_OK;
}

/* Parse and build: a velocity curve, or (keys) warp keys. */
static int load_text(rp_map *map, const char *text, size_t len, const char *name, int keys)
{
    rpi_point *pts;
    size_t n;
    int rc = (keys ? rpi_keys_parse : rpi_velocity_parse)(text, len, name, &pts, &n,
                                                          map->error, sizeof map->error);
    if (rc != RP_OK)
        return rc;
    rc = keys ? rpi_map_build_keys(map, pts, n, name) : rpi_map_build(map, pts, n, name);
    free(pts);
    return rc;
}

static int load_file(rp_map *map, const char *path, int keys)
{
    char *text;
    size_t len;
    int rc;
    if (!map)
        return RP_ERR_ARG;
    rc = read_text(map, path, &text, &len);
    if (rc != RP_OK)
        return rc;
    rc = load_text(map, text, len, path, keys);
    free(text);
    return rc;
}

int rp_map_load_file(rp_map *map, const char *path)
{
    return load_file(map, path, 0);
}

int rp_map_load_warp_file(rp_map *map, const char *path)
{
    return load_file(map, path, 1);
}


/* x in the fewest digits that read back as x (1e-07, not
 * 9.9999999999999995e-08), for messages that quote the point. */
static void shortest(char *buf, size_t size, double x)
{
    int digits;
    for (digits = 6; digits < 17; digits++) {
        snprintf(buf, size, "%.*g", digits, x);
        if (strtod(buf, NULL) == x)
            return;
    }
    snprintf(buf, size, "%.17g", x);
}

static int set_points(rp_map *map, const double *times, const double *velocity, size_t n,
                      int keys);

int rp_map_set_points(rp_map *map, const double *times, const double *velocity,
                      size_t n)
{
    return set_points(map, times, velocity, n, 0);
}

int rp_map_set_warp(rp_map *map, const double *out_frames, const double *src_frames, size_t n)
{
    return set_points(map, out_frames, src_frames, n, 1);
}

/* Points from arrays, in frames: breakpoints, or (keys) warp keys. */
static int set_points(rp_map *map, const double *times, const double *velocity, size_t n,
                      int keys)
{
    rpi_point *pts;
    size_t j;
    int rc;
    if (!map)
        return RP_ERR_ARG;
    if (!times || !velocity || n == 0) {
        rpi_map_set_error(map->error, sizeof map->error, RP_ERR_ARG, "points", 0,
                  "no breakpoints");
        return RP_ERR_ARG;
    }
    pts = calloc(n, sizeof *pts);
    if (!pts) {
        rpi_map_set_error(map->error, sizeof map->error, RP_ERR_NOMEM, "points", 0, "out of memory");
        return RP_ERR_NOMEM;
    }
    for (j = 0; j < n; j++) {
        pts[j].time = times[j];
        pts[j].unit = pts[j].src_unit = RPI_UNIT_FRAMES;
        pts[j].velocity = velocity[j];
        pts[j].line = (long)j + 1;
        shortest(pts[j].time_text, sizeof pts[j].time_text, times[j]);
        shortest(pts[j].velocity_text, sizeof pts[j].velocity_text, velocity[j]);
        if (!isfinite(times[j]) || !isfinite(velocity[j])) {
            char msg[96];
            snprintf(msg, sizeof msg, "point %lu is not finite", (unsigned long)j + 1);
            free(pts);
            return rpi_map_set_error(map->error, sizeof map->error, RP_ERR_VALUE, "points", 0, msg);
        }
    }
    rc = keys ? rpi_map_build_keys(map, pts, n, "keys") : rpi_map_build(map, pts, n, "points");
    free(pts);
    return rc;
}
