/*
 * options.c - the command line's options: --help, usage errors (exit 2),
 * and every check that needs no file.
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

static const char *usage_text =
    "usage: reparam [options] -v VELOCITY INPUT OUTPUT\n"
    "       reparam [options] -v VELOCITY -o DIR INPUT...\n"
    "       reparam --regions -v VELOCITY INPUT\n"
    "       reparam --map FILE -v VELOCITY INPUT [OUTPUT]\n"
    "       reparam --plot FILE.svg -v VELOCITY INPUT [OUTPUT]\n"
    "       reparam --retime-labels IN OUT -v VELOCITY INPUT [OUTPUT]\n";

static const char *help_more =
    "INPUT and OUTPUT may be '-' for stdin and stdout (WAV streams to a pipe).\n"
    "Formats: everything libsndfile reads and writes, by extension or content;\n"
    ".csv .tsv .txt columns; raw with --raw; .bvh motion capture (the hierarchy\n"
    "kept as it is, rotations unwrapped before resampling and wrapped back).\n"
    "Output keeps the input's rate, channels and sample format.\n"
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

static int usage_error(const char *fmt, ...)
{
    va_list ap;
    fputs("reparam: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\n%sTry 'reparam --help'.\n", usage_text);
    return EXIT_USAGE;
}

static int parse_whole(const char *s, long long lo, long long hi, long long *v)
{
    char *end;
    errno = 0;
    *v = strtoll(s, &end, 10);
    return *s && !*end && errno == 0 && *v >= lo && *v <= hi;
}

/* --length: a whole number of frames, also one too large for strtoll or
 * in E-notation (1e12, 2.2e9). 0, or EXIT_USAGE after a message. */
static int parse_length(options *o, const char *val)
{
    double x;
    int whole = parse_whole(val, LLONG_MIN, LLONG_MAX, &o->length);
    if (!whole && val[strspn(val, "+-0123456789.eE")] == '\0' && parse_real(val, &x) &&
        x == floor(x)) {
        whole = 1;
        o->length = fabs(x) < 1e18 ? (long long)x : (x < 0 ? -1 : LLONG_MAX);
    } else if (!whole &&
               (val[strspn(val, "+-0123456789")] != '\0' || !strpbrk(val, "0123456789"))) {
        return usage_error("--length '%s' is not a whole number of frames", val);
    }
    if (!whole || o->length < 1 || o->length > MAX_LENGTH)
        return usage_error("--length %s: give 1 to 2^50 (%lld) frames", val, MAX_LENGTH);
    return 0;
}

static int check_combinations(options *o, char **pos, int npos);

/* What an unknown option was likely meant to be, or what to use instead. */
static int unknown_option(const char *a, const char *name)
{
    const char *near;
    if (!strcmp(name, "--speed") || !strcmp(name, "-s"))
        return usage_error("unknown option '%s': speed is -v (a velocity of 2 plays twice as "
                           "fast, 0.5 half as fast)", a);
    if (!strcmp(name, "--pitch") || !strcmp(name, "--tempo"))
        return usage_error("unknown option '%s': reparam changes speed and pitch together "
                           "(varispeed, -v); for one without the other use a time-stretcher "
                           "such as rubberband", a);
    near = opt_nearest(name);
    if (near)
        return usage_error("unknown option '%s' (did you mean %s?)", a, near);
    return usage_error("unknown option '%s'", a);
}

/* One end of --range: a whole number of frames, or seconds with an s
 * (0.5s), either counted back from the output's end after "end-" or "-"
 * ("end" alone: the end). 1, or 0 if it is neither. */
static int range_end(const char *text, size_t len, double *v, int *sec, int *from_end)
{
    char buf[64];
    long long f;
    *from_end = 0;
    if (len >= 3 && !strncmp(text, "end", 3)) {
        *from_end = 1;
        *sec = 0;
        *v = 0;
        if (len == 3)
            return 1;
        text += 3, len -= 3;
        if (text[0] != '-')
            return 0;
    }
    if (len > 0 && text[0] == '-')
        *from_end = 1, text++, len--;
    if (len == 0 || len >= sizeof buf)
        return 0;
    memcpy(buf, text, len);
    buf[len] = '\0';
    *sec = buf[len - 1] == 's';
    if (*sec) {
        buf[len - 1] = '\0';
        return parse_real(buf, v) && *v >= 0 && *v <= MAX_DURATION;
    }
    if (!parse_whole(buf, 0, MAX_LENGTH, &f))
        return 0;
    *v = (double)f;
    return 1;
}

/* --lfo HZ:DEPTH[:SHAPE]: DEPTH a speed (0.01), a percentage of speed 1
 * (1%) or cents (20c: 2^(20/1200) - 1). */
static int parse_lfo(options *o, const char *val)
{
    char buf[128], *depth, *shape, *end;
    size_t n;
    double x;
    if (strlen(val) >= sizeof buf)
        return usage_error("--lfo '%s' is too long", val);
    strcpy(buf, val);
    depth = strchr(buf, ':');
    if (!depth)
        return usage_error("--lfo '%s': give HZ:DEPTH[:SHAPE], such as 5:20c (vibrato) or "
                           "0.5:0.2%% (wow)", val);
    *depth++ = '\0';
    shape = strchr(depth, ':');
    if (shape)
        *shape++ = '\0';
    if (!parse_real(buf, &o->lfo.hz) || !(o->lfo.hz > 0))
        return usage_error("--lfo '%s': the rate '%s' is not a number of Hz above 0", val, buf);
    n = strlen(depth);
    x = 0;
    end = n > 1 && (depth[n - 1] == '%' || depth[n - 1] == 'c') ? depth + n - 1 : NULL;
    if (end) {
        char unit = *end;
        *end = '\0';
        if (!parse_real(depth, &x) || !(x >= 0))
            return usage_error("--lfo '%s': the depth '%s%c' is not a number >= 0", val, depth,
                               unit);
        x = unit == '%' ? x / 100.0 : pow(2.0, x / 1200.0) - 1.0;
    } else if (!parse_real(depth, &x) || !(x >= 0)) {
        return usage_error("--lfo '%s': the depth '%s' is not a speed >= 0 (0.01), N%% or "
                           "N cents (20c)", val, depth);
    }
    o->lfo.depth = x;
    o->lfo.shape = RP_LFO_SINE;
    if (shape && !strcmp(shape, "triangle"))
        o->lfo.shape = RP_LFO_TRIANGLE;
    else if (shape && strcmp(shape, "sine"))
        return usage_error("--lfo '%s': the shape '%s' is sine or triangle", val, shape);
    return 0;
}

/* --range A:B (B may be left out: to the end). */
static int parse_range(options *o, const char *val)
{
    const char *colon = strchr(val, ':');
    if (!colon || !range_end(val, (size_t)(colon - val), &o->range.a, &o->range.a_sec,
                             &o->range.a_end))
        return usage_error("--range '%s': give A:B, output frames A to B-1 (1000:2000), or "
                           "seconds with s (10s:20s); no B: to the end (10s:); end-A or -A "
                           "counts back from the end (-10s:)", val);
    o->range.b = -1.0;
    o->range.b_sec = o->range.b_end = 0;
    if (colon[1] && !range_end(colon + 1, strlen(colon + 1), &o->range.b, &o->range.b_sec,
                               &o->range.b_end))
        return usage_error("--range '%s': '%s' is not a number of frames or of seconds (s)",
                           val, colon + 1);
    if (o->range.b >= 0 && o->range.a_sec == o->range.b_sec &&
        o->range.a_end == o->range.b_end &&
        (o->range.a_end ? o->range.b > o->range.a : o->range.b < o->range.a))
        return usage_error("--range '%s': the end comes before the start", val);
    o->range.set = 1;
    return 0;
}

/* One option with its value(s) into o: 0, or EXIT_USAGE after a message;
 * -1 after --help or --version. */
static int apply(options *o, const opt_def *d, const char *val, const char *val2)
{
    switch (d->id) {
    case OPT_HELP:
        fputs(usage_text, stdout);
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
            return usage_error("more than %d --retime-labels and --retime-times",
                               MAX_COMPANIONS);
        o->companions[o->n_companions].in = val;
        o->companions[o->n_companions].out = val2;
        o->companions[o->n_companions++].labels = d->id == OPT_RETIME_LABELS;
        return 0;
    case OPT_VELOCITY:
        if (o->velocity_text[0])
            return usage_error("-v and --semitones/--cents both give the speed: choose one");
        o->velocity = val;
        return 0;
    case OPT_SEMITONES:
    case OPT_CENTS: {
        /* a speed as musicians say it: 12 semitones (1200 cents) an octave */
        double n, v;
        if (!parse_real(val, &n))
            return usage_error("%s '%s' is not a number", d->name, val);
        v = pow(2.0, n / (d->id == OPT_SEMITONES ? 12.0 : 1200.0));
        if (!(v >= RP_VELOCITY_MIN && v <= RP_VELOCITY_MAX))
            return usage_error("%s %s: a speed of %g, outside [1e-6, 1e6]", d->name, val, v);
        if (o->velocity)
            return usage_error("-v and --semitones/--cents both give the speed: choose one");
        snprintf(o->velocity_text, sizeof o->velocity_text, "%.17g", v);
        o->velocity = o->velocity_text;
        return 0;
    }
    case OPT_PLUGIN:
        o->plug.spec = val;
        return 0;
    case OPT_ROTATIONS:
        if (strcmp(val, "euler") && strcmp(val, "quat"))
            return usage_error("--rotations '%s': use euler or quat", val);
        o->quat = !strcmp(val, "quat");
        return 0;
    case OPT_UNWRAP:
        if (!*val)
            return usage_error("--unwrap needs channels: LIST[:PERIOD]");
        if (unwrap_syntax(val) < 0)
            return EXIT_USAGE;
        o->unwrap = val;
        return 0;
    case OPT_OUTPUT_DIR:
        if (!*val)
            return usage_error("-o needs a directory");
        o->out_dir = val;
        return 0;
    case OPT_PARAM:
        if (!strchr(val, '=') || val[0] == '=')
            return usage_error("--param '%s': use ID=VALUE", val);
        if (o->plug.n_params == PLUGIN_MAX_PARAMS)
            return usage_error("more than %d --param options", PLUGIN_MAX_PARAMS);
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
            return usage_error("--mode '%s': use source, output, paper or warp", val);
        if (strcmp(val, "warp"))
            o->warp = 0;
        return 0;
    case OPT_QUALITY:
        o->plug.kernel_set = 1;
        if (rp_kernel_from_name(val, &o->kernel) != RP_OK) {
            char names[256];
            return usage_error("--quality '%s': use %s", val, kernel_names(names, sizeof names));
        }
        return 0;
    case OPT_CURVE:
        if (!strcmp(val, "smooth"))
            o->curve = RP_CURVE_SMOOTH;
        else if (!strcmp(val, "linear"))
            o->curve = RP_CURVE_LINEAR;
        else
            return usage_error("--curve '%s': use linear or smooth", val);
        return 0;
    case OPT_LENGTH:
        return parse_length(o, val);
    case OPT_DURATION:
        if (parse_seconds(val, &o->duration) &&
            (!(o->duration > 0) || o->duration > MAX_DURATION))
            return usage_error("--duration %s: give more than 0 and at most %.0f seconds (30 "
                               "years)", val, MAX_DURATION);
        if (!parse_seconds(val, &o->duration) || o->duration < 0)
            return usage_error("--duration '%s' is not a time: seconds (9.5, 9.5s) or m:ss "
                               "(3:25.5)", val);
        return 0;
    case OPT_KEEP_ENDS:
        o->keep_ends = 1;
        return 0;
    case OPT_NO_KEEP_ENDS:
        o->no_keep_ends = 1;
        return 0;
    case OPT_RANGE:
        return parse_range(o, val);
    case OPT_JOBS: {
        long long j;
        if (!parse_whole(val, 1, MAX_JOBS, &j))
            return usage_error("-j '%s' is not a whole number of threads from 1 to %d", val,
                               MAX_JOBS);
        o->jobs = (int)j;
        return 0;
    }
    case OPT_TAPE:
        o->tape = 1;
        return 0;
    case OPT_BITS: {
        long long b;
        if (!parse_whole(val, 8, 64, &b) || (b != 8 && b != 16 && b != 24 && b != 32 && b != 64))
            return usage_error("-b '%s': give 8, 16, 24, 32 or 64 bits a sample", val);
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
            return usage_error("-e '%s': give signed, unsigned or float", val);
        return 0;
    case OPT_LFO:
        return parse_lfo(o, val);
    case OPT_OUT_RATE:
        if (!parse_real(val, &o->out_rate) || !(o->out_rate > 0 && o->out_rate <= 1e9))
            return usage_error("--out-rate '%s': give a rate in Hz above 0 and at most 1e9",
                               val);
        return 0;
    case OPT_NO_DITHER:
        o->want.no_dither = 1;
        return 0;
    case OPT_BLOCK_SIZE: {
        long long b;
        if (!parse_whole(val, 1, MAX_BLOCK, &b))
            return usage_error("--block-size '%s' is not a whole number from 1 to %d", val,
                               MAX_BLOCK);
        o->block = (long)b;
        return 0;
    }
    case OPT_TYPE: {
        fmt_spec s;
        if (fmt_from_type(val, &s) < 0)
            return usage_error("--type '%s': not a format reparam knows", val);
        o->type = val;
        return 0;
    }
    case OPT_RAW: {
        fmt_spec s;
        if (fmt_from_type(val, &s) < 0 || s.kind != FMT_RAW)
            return usage_error("--raw '%s': use f32, f64 or s16", val);
        o->ro.raw = s.raw;
        return 0;
    }
    case OPT_RATE:
        if (!parse_real(val, &o->ro.rate) || o->ro.rate <= 0)
            return usage_error("--rate '%s' is not a positive number of Hz", val);
        return 0;
    case OPT_CHANNELS: {
        long long c;
        if (!parse_whole(val, 1, CLI_MAX_CHANNELS, &c))
            return usage_error("--channels '%s' is not a whole number from 1 to %d", val,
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
    return usage_error("an option the table has and the parser does not: %s", d->name);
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
            return usage_error("unknown option '%.40s...'", a);
        }
        d = opt_find(name);
        if (!d)
            return unknown_option(a, name);
        if (d->nargs == 2) {
            if (val || i + 2 >= argc)
                return usage_error("%s takes two files: IN OUT", d->name);
            val = argv[++i];
            val2 = argv[++i];
        } else if (d->nargs == 1 && !val) {
            if (i + 1 >= argc)
                return usage_error("%s needs a value", d->name);
            val = argv[++i];
        } else if (d->nargs == 0 && val) {
            return usage_error("%s takes no value", d->name);
        }
        rc = apply(o, d, val, val2);
        if (rc)
            return rc;
    }
    return check_combinations(o, pos, npos);
}

/* The options together: what needs what, what excludes what. 0, or
 * EXIT_USAGE after a message. */
static int check_combinations(options *o, char **pos, int npos)
{
    int i;
    if (o->list_plugins) {
        if (npos > 0 || o->velocity)
            return usage_error("--list-plugins takes no other arguments");
        return 0;
    }
    /* --length or --duration alone: the constant speed that fits */
    if (!o->velocity && !o->plug.spec && (o->length >= 0 || o->duration >= 0))
        o->velocity = "1";
    if (!o->velocity && !o->plug.spec)
        return usage_error("no velocity: give -v FILE or -v NUMBER (or --semitones N, or "
                           "--duration alone)");
    if (o->warp && o->velocity && parse_real(o->velocity, &(double){ 0 }) &&
        access(o->velocity, F_OK) != 0)
        return usage_error("-m warp takes a file of warp keys (OUTPUT_TIME SOURCE_TIME "
                           "lines), not a number: -v %s is a speed (-m output)", o->velocity);
    if (o->warp && o->keep_ends)
        return usage_error("--keep-ends with -m warp: the keys say where the output ends");
    if (o->velocity) {
        /* a bad number is a usage error (exit 2); a missing file waits for
         * the run, as a missing input does */
        char msg[512];
        if (velocity_arg_check(o->velocity, o->mode, msg, sizeof msg) < 0)
            return usage_error("%s", msg);
    }
    if (o->plug.n_params && !o->plug.spec)
        return usage_error("--param is for --plugin");
    if (o->out_rate > 0 && o->plot_file)
        return usage_error("--plot with --out-rate: the picture's axes are the input's rate");
    if (o->out_rate > 0 && (o->mode == RP_MODE_OUTPUT || o->plug.spec))
        return usage_error("--out-rate is for source and paper mode%s", o->plug.spec
                           ? ", not --plugin" : ": an output-mode curve or warp is drawn over "
                           "the output's own time");
    if (o->lfo.depth > 0 && o->plug.spec)
        return usage_error("--lfo is for the built-in map, not --plugin");
    if (o->lfo.depth > 0 && o->n_companions)
        return usage_error("--retime-%s with --lfo: companion times follow the curve, not the "
                           "LFO's wobble (run them without --lfo)",
                           o->companions[0].labels ? "labels" : "times");
    if (o->plug.spec && (o->regions || o->map_file || o->plot_file))
        return usage_error("--%s needs the built-in map, not --plugin",
                           o->regions ? "regions" : o->map_file ? "map" : "plot");
    if (o->want.enc == ENC_FLOAT && o->want.bits && o->want.bits != 32 && o->want.bits != 64)
        return usage_error("-e float -b %d: float samples are 32 or 64 bits", o->want.bits);
    if (o->want.enc == ENC_UNSIGNED && o->want.bits && o->want.bits != 8)
        return usage_error("-e unsigned -b %d: unsigned samples are 8 bits (libsndfile's only "
                           "unsigned type)", o->want.bits);
    if (o->want.enc == ENC_SIGNED && o->want.bits == 64)
        return usage_error("-e signed -b 64: signed samples are 8 to 32 bits; 64 are float");
    if (o->jobs > 1 && o->plug.spec)
        return usage_error("-j is for the built-in map, not --plugin");
    if (o->range.set && (o->plug.spec || o->regions || o->map_file || o->plot_file))
        return usage_error("--range writes part of the output; --%s is about the whole run",
                           o->plug.spec ? "plugin" : o->regions ? "regions"
                           : o->map_file ? "map" : "plot");
    if (o->plot_channel && !o->plot_file)
        return usage_error("--plot-channel is for --plot");
    if (o->plot_file && o->map_file && !strcmp(o->plot_file, "-") && !strcmp(o->map_file, "-"))
        return usage_error("--plot - and --map - both go to stdout: choose one");
    if (o->plug.spec && o->n_companions)
        return usage_error("--retime-labels and --retime-times need the built-in map, not "
                           "--plugin");
    if (o->plug.spec && o->duration >= 0)
        return usage_error("--duration is not a plugin parameter: use --length");
    o->n_inputs = npos;
    o->input = npos > 0 ? pos[0] : NULL;
    o->output = npos > 1 ? pos[1] : NULL;
    if (!o->input)
        return usage_error("no INPUT");
    if (o->out_dir) {
        /* the batch form: every argument is an input */
        for (i = 0; i < npos; i++)
            if (!strcmp(pos[i], "-"))
                return usage_error("-o DIR takes input files, not stdin");
        if (npos > MAX_INPUTS)
            return usage_error("more than %d inputs: split the batch", MAX_INPUTS);
        if (o->regions || o->map_file || o->plot_file)
            return usage_error("--%s writes one %s: run it on each input, not with -o",
                               o->regions ? "regions" : o->map_file ? "map" : "plot",
                               o->plot_file && !o->regions && !o->map_file ? "picture"
                                                                           : "table");
        o->output = NULL;
        for (i = 0; i < o->n_companions; i++)
            if (!strstr(o->companions[i].out, "{}"))
                return usage_error("with -o, --retime-%s needs {} in OUT: it stands for each "
                                   "input's name", o->companions[i].labels ? "labels" : "times");
    } else {
        if (npos > 2)
            return usage_error("too many arguments: '%s' (several inputs go with -o DIR)",
                               pos[2]);
        if (o->regions && o->output)
            return usage_error("--regions writes nothing: give INPUT only");
        if (!o->regions && !o->output && !o->map_file && !o->n_companions && !o->plot_file)
            return usage_error("no OUTPUT");
        if (o->plot_file && o->output && !strcmp(o->plot_file, "-") && !strcmp(o->output, "-"))
            return usage_error("--plot - and OUTPUT - both go to stdout: choose one");
        if (o->plot_file && o->regions && !strcmp(o->plot_file, "-"))
            return usage_error("--plot - and --regions both go to stdout: give --plot a file");
        if (o->map_file && o->output && !strcmp(o->map_file, "-") && !strcmp(o->output, "-"))
            return usage_error("--map - and OUTPUT - both go to stdout: choose one");
    }
    if (o->keep_ends && o->no_keep_ends)
        return usage_error("--keep-ends and --no-keep-ends: choose one");
    if (o->mode == RP_MODE_OUTPUT && o->keep_ends)
        return usage_error("--keep-ends is for source and paper mode: in output mode the curve "
                           "says where the output ends (or --length does)");
    if (o->length >= 0 && o->duration >= 0)
        return usage_error("--length and --duration both give the length: choose one");
    if (o->ro.channels && !o->ro.raw)
        return usage_error("--channels is for raw input (--raw)");
    if (o->ro.raw && (o->ro.rate <= 0 || o->ro.channels <= 0))
        return usage_error("--raw needs --rate and --channels");
    if ((o->output && strcmp(o->output, "-")) || o->type) {
        /* what the name or -t says is known now: a usage error if wrong */
        fmt_spec spec;
        const char *why;
        const char *name = o->output ? o->output : o->type;
        if (!o->type && fmt_from_name(o->output, &spec) < 0)
            return usage_error("%s: cannot tell the output format from the name: give -t TYPE",
                               o->output);
        if (o->type)
            fmt_from_type(o->type, &spec);
        if ((why = output_choice_refusal(&o->want, &spec)))
            return usage_error("%s: %s", name, why);
    }
    return 0;
}
