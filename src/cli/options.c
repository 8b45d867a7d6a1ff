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

#include <sndfile.h>

#include "options.h"

static const char *usage_text =
    "usage: reparam [options] -v VELOCITY INPUT OUTPUT\n"
    "       reparam [options] -v VELOCITY -o DIR INPUT...\n"
    "       reparam --regions -v VELOCITY INPUT\n"
    "       reparam --map FILE -v VELOCITY INPUT [OUTPUT]\n"
    "       reparam --plot FILE.svg -v VELOCITY INPUT [OUTPUT]\n"
    "       reparam --retime-labels IN OUT -v VELOCITY INPUT [OUTPUT]\n";

static const char *help_text =
    "Retime a sampled signal by a velocity curve: v > 1 plays faster (fewer\n"
    "frames), v < 1 is slow motion; the sample rate stays the same.\n"
    "\n"
    "  -v, --velocity FILE|NUMBER  velocity breakpoints (\"TIME VELOCITY\" lines), or\n"
    "                              one constant velocity such as 0.5\n"
    "  -m, --mode MODE             source: the curve over the source timeline\n"
    "                              (default); output: over the output's time, where\n"
    "                              0 holds a frame and < 0 plays backwards; paper:\n"
    "                              the paper's per-region rule\n"
    "  -q, --quality KERNEL        the resampling kernel (\"Kernels\" below); default:\n"
    "                              sinc at 8 kHz and above, cubic below (motion\n"
    "                              capture)\n"
    "      --curve linear|smooth   velocity linear between breakpoints (default), or\n"
    "                              a monotone cubic through them (no overshoot)\n"
    "      --length FRAMES         scale the map to this many output frames (output\n"
    "                              mode: cut or hold the output at this length)\n"
    "      --duration SECONDS      scale the map to this duration\n"
    "      --keep-ends             output's last frame on the input's last (poses)\n"
    "      --block-size FRAMES     processing block, 1 to 1048576 (any: same bytes)\n"
    "  -t, --type TYPE             output format when the name does not say: wav,\n"
    "                              flac, aiff, au, caf, ogg, opus, ..., csv, tsv,\n"
    "                              txt, f32, f64, s16\n"
    "      --raw f32|f64|s16       the input is headerless samples (with --rate and\n"
    "                              --channels), native byte order\n"
    "      --rate HZ               sample rate of raw or text input\n"
    "      --channels N            channel count of raw input\n"
    "      --time-column N|NAME    text: this column is time; it is regenerated and\n"
    "                              gives the rate when --rate is absent\n"
    "      --unwrap LIST[:PERIOD]  these channels are angles (numbers as columns or\n"
    "                              channels count, N-M, or names); PERIOD 360\n"
    "                              unless given (BVH rotations are angles anyway)\n"
    "      --rotations euler|quat  BVH: resample each unwrapped angle (default), or\n"
    "                              each joint's rotation as a quaternion\n"
    "  -o, --output-dir DIR        each INPUT into DIR under its own name (with -t,\n"
    "                              its extension); a bad one is reported, the\n"
    "                              others still run\n"
    "      --regions               print the region table for INPUT, write nothing\n"
    "      --map FILE              also write the map: k,position,step per frame out\n";

/* (three strings: C99 compilers need take only 4095 bytes in one) */
static const char *help_rest =
    "      --plot FILE.svg         also draw the run: the input with the regions, the\n"
    "                              velocity curve, the output (the paper's Figs. 3-6)\n"
    "      --plot-channel N|NAME   the channel it draws (default the first; a BVH\n"
    "                              channel as Joint.Channel, a text column's name)\n"
    "      --retime-labels IN OUT  an Audacity label track (START<TAB>END<TAB>TEXT,\n"
    "                              in s) retimed by the same map; {} in IN and OUT\n"
    "                              is the input's name (for -o)\n"
    "      --retime-times IN OUT   the same for a column of times in s, one a line\n"
    "      --plugin FILE[:LABEL]   run a plugin of include/reparam_plugin.h instead\n"
    "                              (-v, -m, -q, --length, --keep-ends set its\n"
    "                              parameters of those names)\n"
    "  -P, --param ID=VALUE        set a plugin parameter (repeatable)\n"
    "      --list-plugins          the plugins on REPARAM_PLUGIN_PATH,\n"
    "                              ~/.reparam/plugins and the install directory\n"
    "      --force                 write an output above 1 TiB or the free space\n"
    "                              of its file system (refused otherwise)\n"
    "      --progress              a progress bar even when stderr is no terminal\n"
    "      --quiet                 no progress bar and no notes\n"
    "  -h, --help                  this help\n"
    "      --version               versions of reparam, libreparam and libsndfile\n"
    "\n";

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

/* A finite number; blanks around it are ignored on both sides, as strtod
 * ignores them before it (' 1' and '1 ' alike). */
int parse_real(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    if (end == s)
        return 0;
    while (*end == ' ' || *end == '\t')
        end++;
    return !*end && errno == 0 && isfinite(*v);
}
int options_parse(int argc, char **argv, options *o)
{
    int i, npos = 0;
    /* the arguments that are no options are gathered at the front of argv
     * (argv[1 + npos] was read already, so nothing unread is overwritten) */
    char **pos = argv + 1;
    memset(o, 0, sizeof *o);
    o->inputs = pos;
    o->mode = RP_MODE_SOURCE;
    o->kernel = RP_KERNEL_DEFAULT;   /* by the input's rate (rp_kernel_default) */
    o->length = -1;
    o->duration = -1;
    o->block = 4096;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *val = NULL, *eq;
        char name[64];
        int takes;
        if (strcmp(a, "-") == 0 || a[0] != '-') {
            pos[npos++] = argv[i];
            continue;
        }
        if (strcmp(a, "--") == 0) {
            for (i++; i < argc; i++)
                pos[npos++] = argv[i];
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
        else if (!strcmp(name, "-o")) strcpy(name, "--output-dir");
        if (!strcmp(name, "--retime-labels") || !strcmp(name, "--retime-times")) {
            if (val || i + 2 >= argc)
                return usage_error("%s takes two files: IN OUT", name);
            if (o->n_companions == MAX_COMPANIONS)
                return usage_error("more than %d --retime-labels and --retime-times",
                                   MAX_COMPANIONS);
            o->companions[o->n_companions].in = argv[++i];
            o->companions[o->n_companions].out = argv[++i];
            o->companions[o->n_companions++].labels = !strcmp(name, "--retime-labels");
            continue;
        }
        takes = !strcmp(name, "--velocity") || !strcmp(name, "--mode") ||
                !strcmp(name, "--quality") || !strcmp(name, "--type") ||
                !strcmp(name, "--curve") || !strcmp(name, "--length") ||
                !strcmp(name, "--plot") || !strcmp(name, "--plot-channel") ||
                !strcmp(name, "--duration") || !strcmp(name, "--block-size") ||
                !strcmp(name, "--raw") || !strcmp(name, "--rate") ||
                !strcmp(name, "--channels") || !strcmp(name, "--time-column") ||
                !strcmp(name, "--map") || !strcmp(name, "--plugin") ||
                !strcmp(name, "--param") || !strcmp(name, "--output-dir") ||
                !strcmp(name, "--unwrap") || !strcmp(name, "--rotations");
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
            fputs(help_rest, stdout);
            print_kernels(stdout);
            fputs(help_more, stdout);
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
        } else if (!strcmp(name, "--rotations")) {
            if (strcmp(val, "euler") && strcmp(val, "quat"))
                return usage_error("--rotations '%s': use euler or quat", val);
            o->quat = !strcmp(val, "quat");
        } else if (!strcmp(name, "--unwrap")) {
            if (!*val)
                return usage_error("--unwrap needs channels: LIST[:PERIOD]");
            if (unwrap_syntax(val) < 0)
                return EXIT_USAGE;
            o->unwrap = val;
        } else if (!strcmp(name, "--output-dir")) {
            if (!*val)
                return usage_error("-o needs a directory");
            o->out_dir = val;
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
                o->mode = RP_MODE_OUTPUT;
            else
                return usage_error("--mode '%s': use source, output or paper", val);
        } else if (!strcmp(name, "--quality")) {
            o->plug.kernel_set = 1;
            if (rp_kernel_from_name(val, &o->kernel) != RP_OK) {
                char names[256];
                return usage_error("--quality '%s': use %s", val,
                                   kernel_names(names, sizeof names));
            }
        } else if (!strcmp(name, "--curve")) {
            if (!strcmp(val, "smooth"))
                o->curve = RP_CURVE_SMOOTH;
            else if (!strcmp(val, "linear"))
                o->curve = RP_CURVE_LINEAR;
            else
                return usage_error("--curve '%s': use linear or smooth", val);
        } else if (!strcmp(name, "--length")) {
            /* a whole number too large for strtoll is still a whole number,
             * and so is one in E-notation (1e12, 2.2e9) */
            double x;
            int whole = parse_whole(val, LLONG_MIN, LLONG_MAX, &o->length);
            if (!whole && val[strspn(val, "+-0123456789.eE")] == '\0' && parse_real(val, &x) &&
                x == floor(x)) {
                whole = 1;
                o->length = fabs(x) < 1e18 ? (long long)x : (x < 0 ? -1 : LLONG_MAX);
            } else if (!whole &&
                       (val[strspn(val, "+-0123456789")] != '\0' || !strpbrk(val, "0123456789")))
                return usage_error("--length '%s' is not a whole number of frames", val);
            if (!whole || o->length < 1 || o->length > MAX_LENGTH)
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
        } else if (!strcmp(name, "--plot")) {
            o->plot_file = val;
        } else if (!strcmp(name, "--plot-channel")) {
            o->plot_channel = val;
        } else if (!strcmp(name, "--force")) {
            o->force = 1;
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
    if (o->plug.spec && (o->regions || o->map_file || o->plot_file))
        return usage_error("--%s needs the built-in map, not --plugin",
                           o->regions ? "regions" : o->map_file ? "map" : "plot");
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
    if (o->mode == RP_MODE_OUTPUT && o->keep_ends)
        return usage_error("--keep-ends is for source and paper mode: in output mode the curve "
                           "says where the output ends (or --length does)");
    if (o->length >= 0 && o->duration >= 0)
        return usage_error("--length and --duration both give the length: choose one");
    if (o->ro.channels && !o->ro.raw)
        return usage_error("--channels is for raw input (--raw)");
    if (o->ro.raw && (o->ro.rate <= 0 || o->ro.channels <= 0))
        return usage_error("--raw needs --rate and --channels");
    return 0;
}
