/*
 * options.c - the command line's options parsed by the table
 * (options_table.c): --help, usage errors (exit 2), each option applied;
 * the values with a grammar of their own are in options_values.c, the
 * checks of the options together in options_check.c.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <sndfile.h>

#include "options.h"

static const char *help_more =
    "INPUT and OUTPUT may be '-' for stdin and stdout (WAV streams to a pipe).\n"
    "Formats: everything libsndfile reads and writes, by extension or content;\n"
    ".csv .tsv .txt columns; raw with --raw; .bvh motion capture (the hierarchy\n"
    "kept as it is, each joint's rotation resampled as a quaternion, the output\n"
    "ending on the last pose). Output keeps the input's rate, channels and\n"
    "sample format; no output frame extrapolates past the input's ends.\n"
    "\n"
    "Velocity file: one breakpoint a line, TIME VELOCITY, blanks or one comma\n"
    "between; TIME in s (default), ms, f (frames) or % of the input; '#' comments;\n"
    "two equal times make a step. Velocity in [1e-6, 1e6]; in output mode TIME\n"
    "is output time (no %) and velocity in [-1e6, 1e6].\n"
    "\n"
    "Example:\n"
    "  reparam -v examples/fig3.vel --time-column time walk.csv walk-retimed.csv\n"
    "  reparam -v examples/fig3.vel tests/data/mocap/cmu_131_01.bvh walk-fig3.bvh\n"
    "  sox in.wav -t wav - | reparam -v 0.5 - - | sox -t wav - slow.flac\n"
    "  reparam -m output -q sinc -v examples/tape-stop.vel in.wav stop.wav\n";

/* The kernels as the library lists them (-q's names): --help's section. */
static void print_kernels(FILE *f)
{
    size_t i;
    rp_kernel_info k;
    fputs("Kernels (-q):\n", f);
    for (i = 0; rp_kernel_info_at(i, &k) == RP_OK; i++)
        fprintf(f, "  %-12s %s\n", k.name, k.summary);
    fputc('\n', f);
}

/* "linear, cubic, ... or sinc-best": the names, for a message. */
static const char *kernel_names(char *buf, size_t cap)
{
    size_t i, n = rp_kernel_count(), at = 0;
    rp_kernel_info k;
    buf[0] = '\0';
    for (i = 0; i < n && rp_kernel_info_at(i, &k) == RP_OK && at < cap; i++)
        at += (size_t)snprintf(buf + at, cap - at, "%s%s", i == 0 ? "" : i + 1 == n ? " or " : ", ",
                               k.name);
    return buf;
}

/* What an unknown option was likely meant to be, or what to use instead. */
static int unknown_option(const char *a, const char *name)
{
    const char *near;
    if (!strcmp(name, "--speed") || !strcmp(name, "-s"))
        return options_usage_error("unknown option '%s': speed is -v (a velocity of 2 plays twice as "
                           "fast, 0.5 half as fast)", a);
    if (!strcmp(name, "--pitch") || !strcmp(name, "--tempo"))
        return options_usage_error("unknown option '%s': reparam changes speed and pitch together "
                           "(varispeed, -v); for one without the other use a time-stretcher "
                           "such as rubberband", a);
    near = opt_nearest(name);
    if (near)
        return options_usage_error("unknown option '%s' (did you mean %s?)", a, near);
    return options_usage_error("unknown option '%s'", a);
}

/* One option with its value(s) into o: 0, or EXIT_USAGE after a message;
 * -1 after --help or --version. */
static int apply(options *o, const opt_def *d, const char *val, const char *val2)
{
    switch (d->id) {
    case OPT_HELP:
        fputs(options_usage_text, stdout);
        fputs("\nRetime a sampled signal by a velocity curve: v > 1 plays faster (fewer\n"
              "frames), v < 1 is slow motion; the sample rate stays the same.\n\n", stdout);
        opt_print_help(stdout);
        fputc('\n', stdout);
        print_kernels(stdout);
        fputs(help_more, stdout);
        return -1;
    case OPT_VERSION: {
        char sfv[128];
        sf_command(NULL, SFC_GET_LIB_VERSION, sfv, sizeof sfv);
        printf("reparam %s (libreparam %s, %s)\n", RP_VERSION_STRING, rp_version(), sfv);
        return -1;
    }
    case OPT_RETIME_LABELS:
    case OPT_RETIME_TIMES:
        if (o->n_companions == MAX_COMPANIONS)
            return options_usage_error("more than %d --retime-labels and --retime-times",
                               MAX_COMPANIONS);
        o->companions[o->n_companions].in = val;
        o->companions[o->n_companions].out = val2;
        o->companions[o->n_companions++].labels = d->id == OPT_RETIME_LABELS;
        return 0;
    case OPT_VELOCITY:
        if (o->velocity_text[0])
            return options_usage_error("-v and --semitones/--cents both give the speed: choose one");
        o->velocity = val;
        return 0;
    case OPT_SEMITONES:
    case OPT_CENTS: {
        /* a speed as musicians say it: 12 semitones (1200 cents) an octave */
        double n, v;
        if (!parse_real(val, &n))
            return options_usage_error("%s '%s' is not a number", d->name, val);
        v = pow(2.0, n / (d->id == OPT_SEMITONES ? 12.0 : 1200.0));
        if (!(v >= RP_VELOCITY_MIN && v <= RP_VELOCITY_MAX))
            return options_usage_error("%s %s: a speed of %g, outside [1e-6, 1e6]", d->name, val, v);
        if (o->velocity && o->velocity == o->velocity_text)
            return options_usage_error("--semitones and --cents give the speed once: give one "
                                       "of them, once");
        if (o->velocity)
            return options_usage_error("-v and --semitones/--cents both give the speed: choose one");
        snprintf(o->velocity_text, sizeof o->velocity_text, "%.17g", v);
        o->velocity = o->velocity_text;
        return 0;
    }
    case OPT_PLUGIN:
        o->plug.spec = val;
        return 0;
    case OPT_ROTATIONS:
        if (strcmp(val, "euler") && strcmp(val, "quat"))
            return options_usage_error("--rotations '%s': use euler or quat", val);
        o->quat = !strcmp(val, "quat");
        return 0;
    case OPT_UNWRAP:
        if (!*val)
            return options_usage_error("--unwrap needs channels: LIST[:PERIOD]");
        if (unwrap_syntax(val) < 0)
            return EXIT_USAGE;
        o->unwrap = val;
        return 0;
    case OPT_OUTPUT_DIR:
        if (!*val)
            return options_usage_error("-o needs a directory");
        o->out_dir = val;
        return 0;
    case OPT_PARAM:
        if (!strchr(val, '=') || val[0] == '=')
            return options_usage_error("--param '%s': use ID=VALUE", val);
        if (o->plug.n_params == PLUGIN_MAX_PARAMS)
            return options_usage_error("more than %d --param options", PLUGIN_MAX_PARAMS);
        o->plug.params[o->plug.n_params++] = val;
        return 0;
    case OPT_LIST_PLUGINS:
        o->list_plugins = 1;
        return 0;
    case OPT_MODE:
        o->plug.mode_set = 1;
        if (!strcmp(val, "source"))
            o->mode = RP_MODE_SOURCE;
        else if (!strcmp(val, "paper"))
            o->mode = RP_MODE_PAPER;
        else if (!strcmp(val, "output"))
            o->mode = RP_MODE_OUTPUT;
        else if (!strcmp(val, "warp"))
            o->mode = RP_MODE_OUTPUT, o->warp = 1;   /* keys make an output-mode map */
        else
            return options_usage_error("--mode '%s': use source, output, paper or warp", val);
        if (strcmp(val, "warp"))
            o->warp = 0;
        return 0;
    case OPT_QUALITY:
        o->plug.kernel_set = 1;
        if (rp_kernel_from_name(val, &o->kernel) != RP_OK) {
            char names[256];
            return options_usage_error("--quality '%s': use %s", val, kernel_names(names, sizeof names));
        }
        return 0;
    case OPT_CURVE:
        if (!strcmp(val, "smooth"))
            o->curve = RP_CURVE_SMOOTH;
        else if (!strcmp(val, "linear"))
            o->curve = RP_CURVE_LINEAR;
        else
            return options_usage_error("--curve '%s': use linear or smooth", val);
        return 0;
    case OPT_LENGTH:
        return options_parse_length(o, val);
    case OPT_DURATION:
        if (parse_seconds(val, &o->duration) &&
            (!(o->duration > 0) || o->duration > MAX_DURATION))
            return options_usage_error("--duration %s: give more than 0 and at most %.0f seconds (30 "
                               "years)", val, MAX_DURATION);
        if (!parse_seconds(val, &o->duration) || o->duration < 0)
            return options_usage_error("--duration '%s' is not a time: seconds (9.5, 9.5s) or m:ss "
                               "(3:25.5)", val);
        return 0;
    case OPT_KEEP_ENDS:
        o->keep_ends = 1;
        return 0;
    case OPT_NO_KEEP_ENDS:
        o->no_keep_ends = 1;
        return 0;
    case OPT_RANGE:
        return options_parse_range(o, val);
    case OPT_JOBS: {
        long long j;
        if (!options_parse_whole(val, 1, MAX_JOBS, &j))
            return options_usage_error("-j '%s' is not a whole number of threads from 1 to %d", val,
                               MAX_JOBS);
        o->jobs = (int)j;
        return 0;
    }
    case OPT_TAPE:
        o->tape = 1;
        return 0;
    case OPT_BITS: {
        long long b;
        if (!options_parse_whole(val, 8, 64, &b) || (b != 8 && b != 16 && b != 24 && b != 32 && b != 64))
            return options_usage_error("-b '%s': give 8, 16, 24, 32 or 64 bits a sample", val);
        o->want.bits = (int)b;
        return 0;
    }
    case OPT_ENCODING:
        if (!strcmp(val, "signed") || !strcmp(val, "signed-integer"))
            o->want.enc = ENC_SIGNED;
        else if (!strcmp(val, "unsigned") || !strcmp(val, "unsigned-integer"))
            o->want.enc = ENC_UNSIGNED;
        else if (!strcmp(val, "float") || !strcmp(val, "floating-point"))
            o->want.enc = ENC_FLOAT;
        else
            return options_usage_error("-e '%s': give signed, unsigned or float", val);
        return 0;
    case OPT_LFO:
        return options_parse_lfo(o, val);
    case OPT_OUT_RATE:
        if (!parse_real(val, &o->out_rate) || !(o->out_rate > 0 && o->out_rate <= 1e9))
            return options_usage_error("--out-rate '%s': give a rate in Hz above 0 and at most 1e9",
                               val);
        return 0;
    case OPT_NO_DITHER:
        o->want.no_dither = 1;
        return 0;
    case OPT_COMPRESSION:
        /* its range is the output format's (sndfile_write.c): a number here */
        if (!parse_real(val, &o->want.compression) || !isfinite(o->want.compression))
            return options_usage_error("-C '%s': give a number (FLAC 0-8, MP3 kbps, Ogg "
                                       "quality -1 to 10, Opus kbps)", val);
        o->want.has_compression = 1;
        return 0;
    case OPT_NO_TAGS:
        o->want.no_tags = 1;
        return 0;
    case OPT_NO_ANTIALIAS:
        o->no_antialias = 1;
        return 0;
    case OPT_BLOCK_SIZE: {
        long long b;
        if (!options_parse_whole(val, 1, MAX_BLOCK, &b))
            return options_usage_error("--block-size '%s' is not a whole number from 1 to %d", val,
                               MAX_BLOCK);
        o->block = (long)b;
        return 0;
    }
    case OPT_TYPE: {
        fmt_spec s;
        if (fmt_from_type(val, &s) < 0)
            return options_usage_error("--type '%s': not a format reparam knows", val);
        o->type = val;
        return 0;
    }
    case OPT_RAW: {
        fmt_spec s;
        if (fmt_from_type(val, &s) < 0 || s.kind != FMT_RAW)
            return options_usage_error("--raw '%s': use f32, f64 or s16", val);
        o->ro.raw = s.raw;
        return 0;
    }
    case OPT_RATE:
        if (!parse_real(val, &o->ro.rate) || o->ro.rate <= 0)
            return options_usage_error("--rate '%s' is not a positive number of Hz", val);
        return 0;
    case OPT_CHANNELS: {
        long long c;
        if (!options_parse_whole(val, 1, CLI_MAX_CHANNELS, &c))
            return options_usage_error("--channels '%s' is not a whole number from 1 to %d", val,
                               CLI_MAX_CHANNELS);
        o->ro.channels = (int)c;
        return 0;
    }
    case OPT_TIME_COLUMN:
        o->ro.time_column = val;
        return 0;
    case OPT_REGIONS:
        o->regions = 1;
        return 0;
    case OPT_MAP:
        o->map_file = val;
        return 0;
    case OPT_PLOT:
        o->plot_file = val;
        return 0;
    case OPT_PLOT_CHANNEL:
        o->plot_channel = val;
        return 0;
    case OPT_FORCE:
        o->force = 1;
        return 0;
    case OPT_PROGRESS:
        o->progress = 1;
        return 0;
    case OPT_QUIET:
        cli_quiet = 1;
        return 0;
    }
    return options_usage_error("an option the table has and the parser does not: %s", d->name);
}

int options_parse(int argc, char **argv, options *o)
{
    int i, npos = 0, rc;
    /* the arguments that are no options are gathered at the front of argv
     * (argv[1 + npos] was read already, so nothing unread is overwritten) */
    char **pos = argv + 1;
    memset(o, 0, sizeof *o);
    o->inputs = pos;
    o->mode = RP_MODE_SOURCE;
    o->kernel = RP_KERNEL_DEFAULT;   /* by the input's rate (rp_kernel_default) */
    o->length = -1;
    o->quat = -1;   /* BVH: quaternions; elsewhere there are no joints */
    o->duration = -1;
    o->block = 4096;
    o->jobs = 1;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *val = NULL, *val2 = NULL, *eq;
        const opt_def *d;
        char name[64];
        if (strcmp(a, "-") == 0 || a[0] != '-') {
            pos[npos++] = argv[i];
            continue;
        }
        if (strcmp(a, "--") == 0) {
            for (i++; i < argc; i++)
                pos[npos++] = argv[i];
            break;
        }
        /* --name=value */
        eq = a[1] == '-' ? strchr(a, '=') : NULL;
        if (eq && (size_t)(eq - a) < sizeof name) {
            memcpy(name, a, (size_t)(eq - a));
            name[eq - a] = '\0';
            val = eq + 1;
        } else if (strlen(a) < sizeof name) {
            strcpy(name, a);
        } else {
            return options_usage_error("unknown option '%.40s...'", a);
        }
        d = opt_find(name);
        if (!d)
            return unknown_option(a, name);
        if (d->nargs == 2) {
            if (val || i + 2 >= argc)
                return options_usage_error("%s takes two files: IN OUT", d->name);
            val = argv[++i];
            val2 = argv[++i];
        } else if (d->nargs == 1 && !val) {
            if (i + 1 >= argc)
                return options_usage_error("%s needs a value", d->name);
            val = argv[++i];
        } else if (d->nargs == 0 && val) {
            return options_usage_error("%s takes no value", d->name);
        }
        rc = apply(o, d, val, val2);
        if (rc)
            return rc;
    }
    return options_check_combinations(o, pos, npos);
}

