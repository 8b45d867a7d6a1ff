/*
 * velocity_arg.c - the map a run uses, from -v (a velocity file, or a
 * number: one constant speed, a ratio A/B too) and the options that shape
 * it (mode, curve, rescale), with the notes a user may not expect of a
 * file's times.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "options.h"

int velocity_arg_check(const char *v, rp_mode mode, char *msg, size_t size)
{
    struct stat sb;
    char *end;
    double x, y;
    /* decimal only, as in velocity files (strtod would take 0x1p-1) */
    int number = parse_real(v, &x) && !strpbrk(v, "xX");
    if (stat(v, &sb) == 0)
        return 0;
    if (number) {
        if (mode == RP_MODE_OUTPUT && !(fabs(x) <= RP_VELOCITY_MAX)) {
            snprintf(msg, size, "-v %s: in output mode a velocity must be in [-1e6, 1e6]", v);
            return -1;
        }
        if (mode != RP_MODE_OUTPUT && !(x >= RP_VELOCITY_MIN && x <= RP_VELOCITY_MAX)) {
            snprintf(msg, size, "-v %s: a velocity must be in [1e-6, 1e6]%s", v,
                     x <= 0 ? " (0 and below hold or reverse: --mode output)" : "");
            return -1;
        }
        return 0;
    }
    /* neither a file nor a number: say which of the two it resembles */
    y = strtod(v, &end);
    if (!strcmp(v, "-"))
        snprintf(msg, size, "-v -: the velocity cannot come from stdin: give a file or a number");
    else if (strpbrk(v, "xX") && end != v && !*end)
        snprintf(msg, size, "-v %s: no such file, and not a decimal number (hexadecimal is not "
                 "taken, as in velocity files)", v);
    else if (strchr(v, '/') && end != v)
        snprintf(msg, size, "-v %s: no such file, and not a ratio A/B of two numbers (B not 0)",
                 v);
    else if (end != v && !isfinite(y) && !*end)
        snprintf(msg, size, "-v %s: no such file, and a velocity must be a finite number", v);
    else if (end != v)
        snprintf(msg, size, "-v %s: no such file, and not a number ('%s' after %.*s; units "
                 "belong in a velocity file's TIME column)", v, end, (int)(end - v), v);
    else {
        snprintf(msg, size, "-v %s: no such file, and not a number (give a velocity file or "
                 "a number such as 0.5)", v);
        return 1;   /* a name: the file is missing, as an input can be */
    }
    return -1;
}

/* A velocity argument that is not a file but a number is a constant: one
 * breakpoint at frame 0, through rp_map_set_points (the velocity's range
 * checked by velocity_arg_check, so that the message names -v and the
 * value as given). */
static int load_velocity(rp_map *map, const char *v, rp_mode mode, int warp)
{
    struct stat sb;
    char msg[512];
    double x;
    int rc;
    if (velocity_arg_check(v, mode, msg, sizeof msg) != 0) {
        cli_error("%s", msg);
        return -1;
    }
    if (stat(v, &sb) != 0) {
        double t0 = 0.0;
        parse_real(v, &x);
        rc = rp_map_set_points(map, &t0, &x, 1);
    } else {
        rc = warp ? rp_map_load_warp_file(map, v) : rp_map_load_file(map, v);
    }
    if (rc != RP_OK) {
        const char *hint = rc == RP_ERR_NEEDS_RATE    ? " (give --rate or --time-column)"
                           : rc == RP_ERR_NEEDS_LENGTH ? " (a pipe has no length: give a file)"
                                                      : "";
        cli_error("%s%s", rp_map_error(map), hint);
        return -1;
    }
    return 0;
}

/* What a user may not expect of a velocity file's times: they count from
 * the first frame, not from a text time column's first value, and
 * breakpoints past the input's end change nothing. */
static void notes_on_times(const options *o, const reader *in, const rp_map *map)
{
    struct stat sb;
    double last = rp_map_last_breakpoint(map);
    if (stat(o->velocity, &sb) != 0 || o->warp)
        return;   /* a constant; or warp keys, whose times are the output's */
    if (in->time_column && in->t0 != 0)
        cli_note("%s: its times count from the first frame (0 s), not from the time "
                 "column's first value (%g s)", o->velocity, in->t0);
    if (in->frames > 0 && last > (double)in->frames * (1 + 1e-12)) {
        if (in->rate > 0)
            cli_note("%s: a breakpoint at %g s is past the input's end (%g s): it changes "
                     "nothing", o->velocity, last / in->rate, (double)in->frames / in->rate);
        else
            cli_note("%s: a breakpoint at frame %g is past the input's end (%lld frames): "
                     "it changes nothing", o->velocity, last, in->frames);
    }
}

rp_map *make_map(const options *o, const reader *in)
{
    rp_map_config cfg;
    rp_map *map;
    int err;
    rp_map_config_init(&cfg);
    cfg.mode = o->mode;
    cfg.curve = o->curve;
    cfg.rate = in->rate;
    cfg.frames = in->frames;
    if (o->duration >= 0) {
        if (in->rate <= 0) {
            cli_error("%s: --duration needs the sample rate (give --rate)", in->name);
            return NULL;
        }
        cfg.rescale = RP_RESCALE_LENGTH;
        cfg.length = llround(o->duration * in->rate);
        if (cfg.length < 1 || cfg.length > MAX_LENGTH) {
            cli_error("%s: --duration %g s is %lld frames at %g Hz: give 1 to 2^50 frames",
                      in->name, o->duration, cfg.length, in->rate);
            return NULL;
        }
    }
    if (o->length >= 0) {
        cfg.rescale = RP_RESCALE_LENGTH;
        cfg.length = o->length;
    }
    if (o->keep_ends) {
        cfg.rescale = RP_RESCALE_KEEP_ENDS;
        if (o->length < 0 && o->duration < 0)
            cfg.length = 0;
    }
    if (cfg.rescale != RP_RESCALE_NONE && cfg.frames < 0) {
        cli_error("%s: %s needs the input length, and a pipe has none: give a file", in->name,
                  o->keep_ends ? "--keep-ends" : o->length >= 0 ? "--length" : "--duration");
        return NULL;
    }
    map = rp_map_new(&cfg, &err);
    if (!map) {
        cli_error("%s: %s", in->name, rp_strerror(err));
        return NULL;
    }
    if (o->out_rate > 0 && rp_map_set_output_rate(map, o->out_rate) != RP_OK) {
        cli_error("%s: --out-rate: %s%s", in->name, rp_map_error(map),
                  in->rate > 0 ? "" : " (give --rate)");
        rp_map_free(map);
        return NULL;
    }
    if (o->no_antialias)
        rp_map_set_antialias(map, 0);
    if (load_velocity(map, o->velocity, o->mode, o->warp) < 0) {
        rp_map_free(map);
        return NULL;
    }
    if (o->lfo.depth > 0) {
        int rc = rp_map_set_lfo(map, o->lfo.hz, o->lfo.depth, o->lfo.shape);
        if (rc != RP_OK) {
            cli_error("%s: %s%s", in->name, rp_map_error(map),
                      rc == RP_ERR_NEEDS_RATE ? " (give --rate)" : "");
            rp_map_free(map);
            return NULL;
        }
    }
    notes_on_times(o, in, map);
    return map;
}

