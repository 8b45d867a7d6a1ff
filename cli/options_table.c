/*
 * options_table.c - the one list of the command line's options: each
 * option's names, its value, and its --help text. options.c parses by
 * it, --help is printed from it, a near miss is answered from it ("did
 * you mean --quality?"), and tests/cli/run.sh checks every option it
 * lists against doc/reparam.1. A new option is one row here and one case
 * in options.c's apply().
 */
#include <stdio.h>
#include <string.h>

#include "options.h"

/* Help text: lines of at most 48 columns, "\n" between them; --help puts
 * them beside the names at column 30. */
static const opt_def table[] = {
    { OPT_VELOCITY, 'v', "--velocity", "FILE|NUMBER", 1,
      "velocity breakpoints (\"TIME VELOCITY\" lines), or\n"
      "one constant velocity such as 0.5" },
    { OPT_SEMITONES, 0, "--semitones", "N", 1,
      "a constant speed of N semitones, 2^(N/12) (1 up\n"
      "is 1.0595); fractions and ratios taken" },
    { OPT_CENTS, 0, "--cents", "N", 1, "the same in cents (2^(N/1200))" },
    { OPT_MODE, 'm', "--mode", "MODE", 1,
      "source: the curve over the source timeline\n"
      "(default); output: over the output's time, where\n"
      "0 holds a frame and < 0 plays backwards; paper:\n"
      "the paper's per-region rule; warp: -v FILE\n"
      "holds warp keys, OUTPUT_TIME SOURCE_TIME lines\n"
      "(the last key the last frame; --curve smooth: a\n"
      "monotone cubic; a --map table reads as keys)" },
    { OPT_QUALITY, 'q', "--quality", "KERNEL", 1,
      "the resampling kernel (\"Kernels\" below); default:\n"
      "sinc at 8 kHz and above, cubic below (motion\n"
      "capture)" },
    { OPT_CURVE, 0, "--curve", "linear|smooth", 1,
      "velocity linear between breakpoints (default), or\n"
      "a monotone cubic through them (no overshoot)" },
    { OPT_LFO, 0, "--lfo", "HZ:DEPTH[:SHAPE]", 1,
      "add an LFO to the speed (vibrato 5:20c, wow\n"
      "0.5:0.2%, flutter 12:0.05%): DEPTH a speed,\n"
      "N% of 1 or Nc cents; SHAPE sine (default) or\n"
      "triangle; the exact integral" },
    { OPT_TAPE, 0, "--tape", NULL, 0,
      "audio: the level follows the speed below 1, as a\n"
      "tape's does, so a tape stop ends in silence" },
    { OPT_LENGTH, 0, "--length", "FRAMES", 1,
      "scale the map to this many output frames (output\n"
      "mode: cut or hold the output at this length)" },
    { OPT_DURATION, 0, "--duration", "SECONDS", 1,
      "scale the map to this duration (9.5, 9.5s or\n"
      "m:ss.s)" },
    { OPT_KEEP_ENDS, 0, "--keep-ends", NULL, 0,
      "output's last frame on the input's last: first and\n"
      "last poses kept (the default for BVH)" },
    { OPT_NO_KEEP_ENDS, 0, "--no-keep-ends", NULL, 0,
      "BVH: the length of the speed alone (N / v, as\n"
      "audio), frames past the last pose holding it" },
    { OPT_RANGE, 0, "--range", "A:B", 1,
      "write only output frames A to B-1 (s after a\n"
      "number: seconds of output; no B: to the end;\n"
      "end-A or -A: from the end): the ranges of one\n"
      "run join into its bytes" },
    { OPT_JOBS, 'j', "--jobs", "N", 1,
      "threads for one run, 1 to 256 (default 1: it\n"
      "streams; more spool the input to a temporary\n"
      "file, as output mode does): the same bytes;\n"
      "with -o, N clips side by side" },
    { OPT_BLOCK_SIZE, 0, "--block-size", "FRAMES", 1,
      "processing block, 1 to 1048576 (any: same bytes)" },
    { OPT_TYPE, 't', "--type", "TYPE", 1,
      "output format when the name does not say: wav,\n"
      "flac, aiff, au, caf, ogg, opus, ..., csv, tsv,\n"
      "txt, f32, f64, s16" },
    { OPT_BITS, 'b', "--bits", "BITS", 1,
      "audio output: 8, 16, 24, 32 or 64 bits a sample\n"
      "(default: the input's, where the format has it)" },
    { OPT_ENCODING, 'e', "--encoding", "ENC", 1,
      "audio output: signed, unsigned or float (sox's\n"
      "signed-integer ... taken); -b 32 alone keeps a\n"
      "float input float" },
    { OPT_NO_DITHER, 0, "--no-dither", NULL, 0,
      "round to 16 bits or fewer plainly: without it\n"
      "TPDF dither is added (not to a sample already\n"
      "on the grid: v = 1, linear stays bit for bit)" },
    { OPT_COMPRESSION, 'C', "--compression", "N", 1,
      "as sox's -C: FLAC level 0-8 (default 5); MP3\n"
      "bitrate 32-320 kbps (constant); Ogg Vorbis\n"
      "quality -1 to 10; Opus 6-256 kbps a channel" },
    { OPT_NO_TAGS, 0, "--no-tags", NULL, 0,
      "leave the input's tags (title, artist, ...) out:\n"
      "by default they go to every output format that\n"
      "holds them" },
    { OPT_NO_ANTIALIAS, 0, "--no-antialias", NULL, 0,
      "the kernel never widens where time is compressed:\n"
      "an integral step reads captured frames exactly\n"
      "(120 Hz -> 30 fps: every 4th pose, with linear or\n"
      "cubic); what is above the output's Nyquist folds\n"
      "back" },
    { OPT_OUT_RATE, 'r', "--out-rate", "HZ", 1,
      "the output at this rate, in the same pass (120 Hz\n"
      "mocap to 30 fps, 48 kHz to 44.1 kHz; anti-\n"
      "aliased); --rate is the input's, for raw input" },
    { OPT_RAW, 0, "--raw", "f32|f64|s16", 1,
      "the input is headerless samples (with --rate and\n"
      "--channels), native byte order" },
    { OPT_RATE, 0, "--rate", "HZ", 1, "sample rate of raw or text input" },
    { OPT_CHANNELS, 0, "--channels", "N", 1, "channel count of raw input" },
    { OPT_TIME_COLUMN, 0, "--time-column", "N|NAME", 1,
      "text: this column is time; it is regenerated and\n"
      "gives the rate when --rate is absent" },
    { OPT_UNWRAP, 0, "--unwrap", "LIST[:PERIOD]", 1,
      "these channels are angles (numbers as columns or\n"
      "channels count, N-M, names, or patterns such as\n"
      "'*rotation'); PERIOD 360 unless given (BVH\n"
      "rotations are angles anyway)" },
    { OPT_ROTATIONS, 0, "--rotations", "euler|quat", 1,
      "BVH: each joint's rotation as a quaternion (quat,\n"
      "the default), or each unwrapped angle (euler)" },
    { OPT_OUTPUT_DIR, 'o', "--output-dir", "DIR", 1,
      "each INPUT into DIR under its own name (with -t,\n"
      "its extension); a bad one is reported, the\n"
      "others still run" },
    { OPT_REGIONS, 0, "--regions", NULL, 0, "print the region table for INPUT, write nothing" },
    { OPT_MAP, 0, "--map", "FILE", 1, "also write the map: k,position,step per frame out" },
    { OPT_PLOT, 0, "--plot", "FILE.svg", 1,
      "also draw the run: the input with the regions, the\n"
      "velocity curve, the output (the paper's Figs. 3-6)" },
    { OPT_PLOT_CHANNEL, 0, "--plot-channel", "N|NAME", 1,
      "the channel it draws (default the first; a BVH\n"
      "channel as Joint.Channel, a text column's name)" },
    { OPT_RETIME_LABELS, 0, "--retime-labels", "IN OUT", 2,
      "an Audacity label track (START<TAB>END<TAB>TEXT,\n"
      "in s) retimed by the same map; {} in IN and OUT\n"
      "is the input's name (for -o)" },
    { OPT_RETIME_TIMES, 0, "--retime-times", "IN OUT", 2,
      "the same for a column of times in s, one a line" },
    { OPT_PLUGIN, 0, "--plugin", "FILE[:LABEL]", 1,
      "run a plugin of include/reparam_plugin.h instead\n"
      "(-v, -m, -q, --length, --keep-ends set its\n"
      "parameters of those names)" },
    { OPT_PARAM, 'P', "--param", "ID=VALUE", 1, "set a plugin parameter (repeatable)" },
    { OPT_LIST_PLUGINS, 0, "--list-plugins", NULL, 0,
      "the plugins on REPARAM_PLUGIN_PATH,\n"
      "~/.reparam/plugins and the install directory" },
    { OPT_FORCE, 0, "--force", NULL, 0,
      "write an output above 1 TiB or the free space\n"
      "of its file system (refused otherwise)" },
    { OPT_PROGRESS, 0, "--progress", NULL, 0, "a progress bar even when stderr is no terminal" },
    { OPT_QUIET, 0, "--quiet", NULL, 0, "no progress bar and no notes" },
    { OPT_HELP, 'h', "--help", NULL, 0, "this help" },
    { OPT_VERSION, 0, "--version", NULL, 0, "versions of reparam, libreparam and libsndfile" },
};

#define N_OPTS (sizeof table / sizeof table[0])
#define HELP_COLUMN 30

const opt_def *opt_find(const char *name)
{
    size_t i;
    for (i = 0; i < N_OPTS; i++)
        if (!strcmp(name, table[i].name) ||
            (table[i].short_name && name[0] == '-' && name[1] == table[i].short_name &&
             !name[2]))
            return &table[i];
    return NULL;
}

void opt_print_help(FILE *f)
{
    size_t i;
    for (i = 0; i < N_OPTS; i++) {
        const opt_def *d = &table[i];
        const char *h = d->help;
        int col;
        if (d->short_name)
            col = fprintf(f, "  -%c, %s", d->short_name, d->name);
        else
            col = fprintf(f, "      %s", d->name);
        if (d->arg)
            col += fprintf(f, " %s", d->arg);
        /* the first line beside the names, the others under it */
        for (;;) {
            const char *nl = strchr(h, '\n');
            size_t len = nl ? (size_t)(nl - h) : strlen(h);
            fprintf(f, "%*s%.*s\n", col < HELP_COLUMN ? HELP_COLUMN - col : 1, "", (int)len, h);
            if (!nl)
                break;
            h = nl + 1;
            col = 0;
        }
    }
}

/* The edits between a and b (Levenshtein), up to 3; more is 4. */
static int distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b), i, j;
    int row[64], prev, cur;
    if (la > 60 || lb > 60)
        return 4;
    for (j = 0; j <= lb; j++)
        row[j] = (int)j;
    for (i = 1; i <= la; i++) {
        prev = row[0];
        row[0] = (int)i;
        for (j = 1; j <= lb; j++) {
            int sub = prev + (a[i - 1] != b[j - 1]);
            int del = row[j] + 1, ins = row[j - 1] + 1;
            cur = sub < del ? sub : del;
            cur = cur < ins ? cur : ins;
            prev = row[j];
            row[j] = cur;
        }
    }
    return row[lb] > 3 ? 4 : row[lb];
}

const char *opt_nearest(const char *name)
{
    size_t i;
    int best = 3;
    const char *found = NULL;
    for (i = 0; i < N_OPTS; i++) {
        int d = distance(name, table[i].name);
        /* a prefix of a longer option counts as near too (--dur) */
        if (strlen(name) >= 4 && !strncmp(name, table[i].name, strlen(name)))
            d = 1;
        if (d < best) {
            best = d;
            found = table[i].name;
        }
    }
    return found;
}
