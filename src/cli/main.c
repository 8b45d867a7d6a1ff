/*
 * main.c - the `reparam` command: options, then one pass
 * reader -> stream -> writer. Exit 0 when done, 1 for a failure while
 * running (bad data, I/O), 2 for a usage error.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <sndfile.h>

#include "cli.h"

#define EXIT_RUN 1
#define EXIT_USAGE 2
#define MAX_BLOCK (1 << 20)
#define MAX_LENGTH (1LL << 50)     /* frames: positions stay exact below 2^53 */
#define MAX_DURATION 1e9           /* seconds */

static const char *usage_text =
    "usage: reparam [options] -v VELOCITY INPUT OUTPUT\n"
    "       reparam --regions -v VELOCITY INPUT\n"
    "       reparam --map FILE -v VELOCITY INPUT [OUTPUT]\n";

static const char *help_text =
    "Retime a sampled signal by a velocity curve: v > 1 plays faster (fewer\n"
    "frames), v < 1 is slow motion; the sample rate stays the same.\n"
    "\n"
    "  -v, --velocity FILE|NUMBER  velocity breakpoints (\"TIME VELOCITY\" lines), or\n"
    "                              one constant velocity such as 0.5\n"
    "  -m, --mode source|paper     curve over the source timeline (default), or the\n"
    "                              paper's per-region rule\n"
    "  -q, --quality KERNEL        linear (the paper's tent), cubic (Keys), sinc\n"
    "                              (audio) or sinc-best (mastering); default: sinc\n"
    "                              at 8 kHz and above, cubic below (motion capture)\n"
    "      --curve linear          velocity linear between breakpoints (default)\n"
    "      --length FRAMES         scale the map to this many output frames\n"
    "      --duration SECONDS      scale the map to this duration\n"
    "      --keep-ends             output's last frame on the input's last (poses)\n"
    "      --block-size FRAMES     processing block, 1 to 1048576 (same bytes for any)\n"
    "  -t, --type TYPE             output format when the name does not say: wav,\n"
    "                              flac, aiff, au, caf, ogg, opus, ..., csv, tsv,\n"
    "                              txt, f32, f64, s16\n"
    "      --raw f32|f64|s16       the input is headerless samples (with --rate and\n"
    "                              --channels), native byte order\n"
    "      --rate HZ               sample rate of raw or text input\n"
    "      --channels N            channel count of raw input\n"
    "      --time-column N|NAME    text: this column is time; it is regenerated and\n"
    "                              gives the rate when --rate is absent\n"
    "      --regions               print the region table for INPUT, write nothing\n"
    "      --map FILE              also write the map: k,position,step per output frame\n"
    "      --plugin FILE[:LABEL]   run a plugin of include/reparam_plugin.h instead\n"
    "                              (-v, -m, -q, --length, --keep-ends set its\n"
    "                              parameters of those names)\n"
    "  -P, --param ID=VALUE        set a plugin parameter (repeatable)\n"
    "      --list-plugins          the plugins on REPARAM_PLUGIN_PATH,\n"
    "                              ~/.reparam/plugins and the install directory\n"
    "      --progress              show a progress bar even when stderr is no terminal\n"
    "      --quiet                 no progress bar and no notes\n"
    "  -h, --help                  this help\n"
    "      --version               versions of reparam, libreparam and libsndfile\n"
    "\n"
    "INPUT and OUTPUT may be '-' for stdin and stdout (WAV streams to a pipe).\n"
    "Formats: everything libsndfile reads and writes, by extension or content;\n"
    ".csv .tsv .txt columns; raw with --raw; .bvh motion capture (the hierarchy\n"
    "kept as it is, rotations unwrapped before resampling and wrapped back).\n"
    "Output keeps the input's rate, channels and sample format.\n"
    "\n"
    "Velocity file: one breakpoint a line, TIME VELOCITY, blanks or one comma\n"
    "between; TIME in s (default), ms, f (frames) or % of the input; '#' comments;\n"
    "two equal times make a step. Velocity in [1e-6, 1e6].\n"
    "\n"
    "Example:\n"
    "  reparam -v examples/fig3.vel --time-column time walk.csv walk-retimed.csv\n"
    "  reparam -v examples/fig3.vel tests/data/mocap/cmu_131_01.bvh walk-fig3.bvh\n"
    "  sox in.wav -t wav - | reparam -v 0.5 - - | sox -t wav - slow.flac\n"
    "\n"
    "Not available yet: --mode output, --curve smooth, --unwrap, --rotations.\n";

typedef struct options {
    const char *velocity, *input, *output, *type, *map_file;
    rp_mode mode;
    rp_kernel kernel;
    long long length;
    double duration;
    int keep_ends, regions, progress, list_plugins;
    long block;
    read_opts ro;
    plugin_args plug;      /* --plugin and the values it is given       */
} options;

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

static int parse_real(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return *s && !*end && errno == 0 && isfinite(*v);
}

/* Options that belong to later issues. */
static const char *later[] = { "--unwrap", "--rotations", NULL };

/* Parse argv into o. 0, or an exit status (help and version: -1 for 0). */
static int parse(int argc, char **argv, options *o)
{
    int i, npos = 0;
    const char *pos[3] = { NULL, NULL, NULL };
    memset(o, 0, sizeof *o);
    o->mode = RP_MODE_SOURCE;
    o->kernel = RP_KERNEL_DEFAULT;   /* by the input's rate (rp_kernel_default) */
    o->length = -1;
    o->duration = -1;
    o->block = 4096;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *val = NULL, *eq;
        char name[64];
        int k, takes;
        if (strcmp(a, "-") == 0 || a[0] != '-') {
            if (npos == 3)
                return usage_error("too many arguments: '%s'", a);
            pos[npos++] = a;
            continue;
        }
        if (strcmp(a, "--") == 0) {
            for (i++; i < argc; i++) {
                if (npos == 3)
                    return usage_error("too many arguments: '%s'", argv[i]);
                pos[npos++] = argv[i];
            }
            break;
        }
        /* --name=value and short aliases */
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
        if (!strcmp(name, "-v")) strcpy(name, "--velocity");
        else if (!strcmp(name, "-m")) strcpy(name, "--mode");
        else if (!strcmp(name, "-q")) strcpy(name, "--quality");
        else if (!strcmp(name, "-t")) strcpy(name, "--type");
        else if (!strcmp(name, "-h")) strcpy(name, "--help");
        else if (!strcmp(name, "-P")) strcpy(name, "--param");
        for (k = 0; later[k]; k++)
            if (!strcmp(name, later[k]))
                return usage_error("%s is not available yet", name);
        takes = !strcmp(name, "--velocity") || !strcmp(name, "--mode") ||
                !strcmp(name, "--quality") || !strcmp(name, "--type") ||
                !strcmp(name, "--curve") || !strcmp(name, "--length") ||
                !strcmp(name, "--duration") || !strcmp(name, "--block-size") ||
                !strcmp(name, "--raw") || !strcmp(name, "--rate") ||
                !strcmp(name, "--channels") || !strcmp(name, "--time-column") ||
                !strcmp(name, "--map") || !strcmp(name, "--plugin") ||
                !strcmp(name, "--param");
        if (takes && !val) {
            if (i + 1 >= argc)
                return usage_error("%s needs a value", name);
            val = argv[++i];
        } else if (!takes && val) {
            return usage_error("%s takes no value", name);
        }
        if (!strcmp(name, "--help")) {
            fputs(usage_text, stdout);
            fputs("\n", stdout);
            fputs(help_text, stdout);
            return -1;
        } else if (!strcmp(name, "--version")) {
            char sfv[128];
            sf_command(NULL, SFC_GET_LIB_VERSION, sfv, sizeof sfv);
            printf("reparam %s (libreparam %s, %s)\n", RP_VERSION_STRING, rp_version(), sfv);
            return -1;
        } else if (!strcmp(name, "--velocity")) {
            o->velocity = val;
        } else if (!strcmp(name, "--plugin")) {
            o->plug.spec = val;
        } else if (!strcmp(name, "--param")) {
            if (!strchr(val, '=') || val[0] == '=')
                return usage_error("--param '%s': use ID=VALUE", val);
            if (o->plug.n_params == PLUGIN_MAX_PARAMS)
                return usage_error("more than %d --param options", PLUGIN_MAX_PARAMS);
            o->plug.params[o->plug.n_params++] = val;
        } else if (!strcmp(name, "--list-plugins")) {
            o->list_plugins = 1;
        } else if (!strcmp(name, "--mode")) {
            o->plug.mode_set = 1;
            if (!strcmp(val, "source"))
                o->mode = RP_MODE_SOURCE;
            else if (!strcmp(val, "paper"))
                o->mode = RP_MODE_PAPER;
            else if (!strcmp(val, "output"))
                return usage_error("--mode output is not available yet");
            else
                return usage_error("--mode '%s': use source or paper", val);
        } else if (!strcmp(name, "--quality")) {
            o->plug.kernel_set = 1;
            if (rp_kernel_from_name(val, &o->kernel) != RP_OK)
                return usage_error("--quality '%s': use linear, cubic, sinc or sinc-best", val);
        } else if (!strcmp(name, "--curve")) {
            if (!strcmp(val, "smooth"))
                return usage_error("--curve smooth is not available yet");
            if (strcmp(val, "linear"))
                return usage_error("--curve '%s': use linear", val);
        } else if (!strcmp(name, "--length")) {
            /* a whole number too large for strtoll is still a whole number */
            if (!parse_whole(val, LLONG_MIN, LLONG_MAX, &o->length) &&
                (val[strspn(val, "+-0123456789")] != '\0' || !strpbrk(val, "0123456789")))
                return usage_error("--length '%s' is not a whole number of frames", val);
            if (errno == ERANGE || o->length < 1 || o->length > MAX_LENGTH)
                return usage_error("--length %s: give 1 to 2^50 (%lld) frames", val,
                                   MAX_LENGTH);
        } else if (!strcmp(name, "--duration")) {
            if (parse_real(val, &o->duration) && (!(o->duration > 0) ||
                                                  o->duration > MAX_DURATION))
                return usage_error("--duration %s: give more than 0 and at most %.0f "
                                   "seconds (30 years)", val, MAX_DURATION);
            if (!parse_real(val, &o->duration) || o->duration < 0)
                return usage_error("--duration '%s' is not a number of seconds >= 0", val);
        } else if (!strcmp(name, "--keep-ends")) {
            o->keep_ends = 1;
        } else if (!strcmp(name, "--block-size")) {
            long long b;
            if (!parse_whole(val, 1, MAX_BLOCK, &b))
                return usage_error("--block-size '%s' is not a whole number from 1 to %d",
                                   val, MAX_BLOCK);
            o->block = (long)b;
        } else if (!strcmp(name, "--type")) {
            fmt_spec s;
            if (fmt_from_type(val, &s) < 0)
                return usage_error("--type '%s': not a format reparam knows", val);
            o->type = val;
        } else if (!strcmp(name, "--raw")) {
            fmt_spec s;
            if (fmt_from_type(val, &s) < 0 || s.kind != FMT_RAW)
                return usage_error("--raw '%s': use f32, f64 or s16", val);
            o->ro.raw = s.raw;
        } else if (!strcmp(name, "--rate")) {
            if (!parse_real(val, &o->ro.rate) || o->ro.rate <= 0)
                return usage_error("--rate '%s' is not a positive number of Hz", val);
        } else if (!strcmp(name, "--channels")) {
            long long c;
            if (!parse_whole(val, 1, CLI_MAX_CHANNELS, &c))
                return usage_error("--channels '%s' is not a whole number from 1 to %d", val,
                                   CLI_MAX_CHANNELS);
            o->ro.channels = (int)c;
        } else if (!strcmp(name, "--time-column")) {
            o->ro.time_column = val;
        } else if (!strcmp(name, "--regions")) {
            o->regions = 1;
        } else if (!strcmp(name, "--map")) {
            o->map_file = val;
        } else if (!strcmp(name, "--progress")) {
            o->progress = 1;
        } else if (!strcmp(name, "--quiet")) {
            cli_quiet = 1;
        } else {
            return usage_error("unknown option '%s'", a);
        }
    }
    if (o->list_plugins) {
        if (npos > 0 || o->velocity)
            return usage_error("--list-plugins takes no other arguments");
        return 0;
    }
    if (!o->velocity && !o->plug.spec)
        return usage_error("no velocity: give -v FILE or -v NUMBER");
    if (o->plug.n_params && !o->plug.spec)
        return usage_error("--param is for --plugin");
    if (o->plug.spec && (o->regions || o->map_file))
        return usage_error("--%s needs the built-in map, not --plugin",
                           o->regions ? "regions" : "map");
    if (o->plug.spec && o->duration >= 0)
        return usage_error("--duration is not a plugin parameter: use --length");
    o->input = pos[0];
    o->output = pos[1];
    if (!o->input)
        return usage_error("no INPUT");
    if (npos > 2)
        return usage_error("too many arguments: '%s'", pos[2]);
    if (o->regions && o->output)
        return usage_error("--regions writes nothing: give INPUT only");
    if (!o->regions && !o->output && !o->map_file)
        return usage_error("no OUTPUT");
    if (o->map_file && o->output && !strcmp(o->map_file, "-") && !strcmp(o->output, "-"))
        return usage_error("--map - and OUTPUT - both go to stdout: choose one");
    if (o->length >= 0 && o->duration >= 0)
        return usage_error("--length and --duration both give the length: choose one");
    if (o->ro.channels && !o->ro.raw)
        return usage_error("--channels is for raw input (--raw)");
    if (o->ro.raw && (o->ro.rate <= 0 || o->ro.channels <= 0))
        return usage_error("--raw needs --rate and --channels");
    return 0;
}

/* A velocity argument that is not a file but a number is a constant: one
 * breakpoint at frame 0, through rp_map_set_points (the velocity's range
 * checked here, so that the message names -v and the value as given). */
static int load_velocity(rp_map *map, const char *v)
{
    struct stat sb;
    double x;
    int rc;
    /* decimal only, as in velocity files (strtod would take 0x1p-1) */
    int number = parse_real(v, &x) && !strpbrk(v, "xX");
    if (stat(v, &sb) != 0 && !number) {
        /* neither a file nor a number: say which of the two it resembles */
        char *end;
        double y = strtod(v, &end);
        if (!strcmp(v, "-"))
            cli_error("-v -: the velocity cannot come from stdin: give a file or a number");
        else if (strpbrk(v, "xX") && end != v && !*end)
            cli_error("-v %s: no such file, and not a decimal number (hexadecimal is not "
                      "taken, as in velocity files)", v);
        else if (end != v && !isfinite(y) && !*end)
            cli_error("-v %s: no such file, and a velocity must be a finite number", v);
        else if (end != v)
            cli_error("-v %s: no such file, and not a number ('%s' after %.*s; units "
                      "belong in a velocity file's TIME column)", v, end, (int)(end - v), v);
        else
            cli_error("-v %s: no such file, and not a number (give a velocity file or a "
                      "number such as 0.5)", v);
        return -1;
    }
    if (stat(v, &sb) != 0) {
        double t0 = 0.0;
        if (!(x >= 1e-6 && x <= 1e6)) {
            cli_error("-v %s: a velocity must be in [1e-6, 1e6]", v);
            return -1;
        }
        rc = rp_map_set_points(map, &t0, &x, 1);
    } else {
        rc = rp_map_load_file(map, v);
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

static rp_map *make_map(const options *o, const reader *in)
{
    rp_map_config cfg;
    rp_map *map;
    int err;
    rp_map_config_init(&cfg);
    cfg.mode = o->mode;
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
    if (load_velocity(map, o->velocity) < 0) {
        rp_map_free(map);
        return NULL;
    }
    return map;
}

/* The output format: -t, else the name's extension, else (stdout) the
 * input's kind. */
int output_format(const char *output, const char *type, const reader *in, fmt_spec *spec)
{
    if (type)
        return fmt_from_type(type, spec);
    if (strcmp(output, "-") != 0)
        return fmt_from_name(output, spec);
    *spec = in->fmt;
    return spec->kind == FMT_NONE ? -1 : 0;
}

/* The library's stream as the pump's processor. */
typedef struct stream_proc {
    rp_stream *st;
    const char *name;
    int use_double;
} stream_proc;

static int stream_process(void *self, const void *in, size_t n, size_t *used, void *out,
                          size_t cap, size_t *made, int eof)
{
    stream_proc *sp = self;
    int rc = sp->use_double
                 ? rp_stream_process_double(sp->st, in, n, used, out, cap, made, eof)
                 : rp_stream_process(sp->st, in, n, used, out, cap, made, eof);
    if (rc < 0) {
        if (rc == RP_ERR_LENGTH)
            cli_error("%s: the input has %s frames than its header says", sp->name,
                      eof ? "fewer" : "more");
        else
            cli_error("%s: %s", sp->name, rp_strerror(rc));
        return -1;
    }
    return rc == RP_END;
}

/* The pass through the library's stream. 0 or -1 after a message. */
static int run(const options *o, reader *in, const rp_map *map, writer *w,
               long long *frames_in)
{
    stream_proc sp;
    processor p;
    int err, rc;
    sp.name = in->name;
    sp.use_double = in->use_double;
    sp.st = rp_stream_new(map, in->channels, o->kernel,
                          in->use_double ? RP_SAMPLE_DOUBLE : RP_SAMPLE_FLOAT, &err);
    if (!sp.st) {
        cli_error("%s: %s%s", in->name, rp_strerror(err),
                  err == RP_ERR_NOMEM ? " (a steep change of speed at a high speed needs a "
                                        "window of about 2 x speed frames)" : "");
        return -1;
    }
    if (rp_stream_memory(sp.st) > ((size_t)256 << 20))
        cli_note("%s: this velocity curve needs %zu MiB of stream memory: where the speed "
                 "changes, the kernel spans the speed in frames", in->name,
                 rp_stream_memory(sp.st) >> 20);
    p.process = stream_process;
    p.self = &sp;
    p.in_double = p.out_double = in->use_double;
    rc = pump(in, &p, w, o->block, o->progress, frames_in);
    rp_stream_free(sp.st);
    return rc;
}

/* Every file the run reads and writes, checked before anything is opened:
 * no file written may be one read or another written. */
static int check_files(const options *o)
{
    file_use u[FILE_USES_MAX];
    int n = 0;
    u[n].path = o->input, u[n].what = "input", u[n++].writes = 0;
    if (o->velocity)
        u[n].path = o->velocity, u[n].what = "velocity file", u[n++].writes = 0;
    if (o->output)
        u[n].path = o->output, u[n].what = "output", u[n++].writes = 1;
    if (o->map_file)
        u[n].path = o->map_file, u[n].what = "--map file", u[n++].writes = 1;
    return files_distinct(u, n);
}

int main(int argc, char **argv)
{
    options o;
    reader in;
    rp_map *map = NULL;
    outfile out, mapout;
    outfile *also[1];
    writer w;
    fmt_spec spec;
    long long frames_in = 0;
    int rc = parse(argc, argv, &o), have_out = 0, have_map = 0, have_writer = 0;
    if (rc)
        return rc < 0 ? 0 : rc;
    if (o.list_plugins)
        return plugin_list() < 0 ? EXIT_RUN : 0;
    if (!o.regions && check_files(&o) < 0)
        return EXIT_RUN;
    if (reader_open(&in, o.input, &o.ro) < 0)
        return EXIT_RUN;
    if (o.plug.spec) {
        o.plug.velocity = o.velocity;
        o.plug.length = o.length;
        o.plug.keep_ends = o.keep_ends;
        o.plug.mode = o.mode;
        o.plug.kernel = o.kernel;
        o.plug.block = o.block;
        o.plug.progress = o.progress;
        return plugin_main(&o.plug, &in, o.output, o.type) < 0 ? EXIT_RUN : 0;
    }
    map = make_map(&o, &in);
    if (!map)
        goto fail;
    if (o.regions) {
        /* the last region ends at the input's end: unknown on a pipe */
        if (in.frames < 0) {
            cli_error("%s: --regions needs the input's length, and a pipe has none: give "
                      "a file", in.name);
            goto fail;
        }
        rc = report_regions(stdout, map, o.mode);
        if (fflush(stdout) != 0 || rc < 0) {
            cli_error("stdout: %s", strerror(errno));
            goto fail;
        }
        in.close(&in);
        rp_map_free(map);
        return 0;
    }
    if (o.output && !strcmp(o.output, "-") && isatty(STDOUT_FILENO)) {
        cli_error("stdout is a terminal: redirect it, or give an OUTPUT file");
        goto fail;
    }
    if (o.output && output_format(o.output, o.type, &in, &spec) < 0) {
        cli_error("%s: cannot tell the output format from the name: give -t TYPE", o.output);
        goto fail;
    }
    /* every output is opened before the first sample, so that one that
     * cannot be written fails the run before anything is replaced */
    if (o.output) {
        if (outfile_open(&out, o.output) < 0)
            goto fail;
        have_out = 1;
    }
    if (o.map_file) {
        if (outfile_open(&mapout, o.map_file) < 0)
            goto fail;
        have_map = 1;
    }
    if (o.output) {
        if (writer_open(&w, strcmp(o.output, "-") ? o.output : "stdout", out.fd, out.seekable,
                        &spec, &in, rp_map_output_length(map, in.frames)) < 0)
            goto fail;
        have_writer = 1;
    }
    if (run(&o, &in, map, have_writer ? &w : NULL, &frames_in) < 0)
        goto fail;
    if (have_map && report_map(&mapout, map, frames_in) < 0)
        goto fail;
    if (rp_map_output_length(map, frames_in) == 0)
        cli_note("%s: the output has no frames (the input has %lld, and the map makes "
                 "less than half a frame of them)", o.output ? o.output : o.map_file,
                 frames_in);
    also[0] = have_map ? &mapout : NULL;
    have_writer = 0;
    if (have_out ? output_finish(&w, &out, also, 1) < 0 : outfile_commit(&mapout) < 0)
        goto done;
    in.close(&in);
    rp_map_free(map);
    return 0;
fail:
    if (have_writer)
        w.discard(&w);
    if (have_out)
        outfile_discard(&out);
    if (have_map)
        outfile_discard(&mapout);
done:
    if (in.close)
        in.close(&in);
    rp_map_free(map);
    return EXIT_RUN;
}
