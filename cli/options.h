/*
 * options.h - the command line's options (options.c parses them): what
 * one run is asked to do.
 */
#ifndef RPI_CLI_OPTIONS_H
#define RPI_CLI_OPTIONS_H

#include "cli.h"

#define EXIT_RUN 1
#define EXIT_USAGE 2
#define MAX_BLOCK (1 << 20)
#define MAX_LENGTH (1LL << 50)     /* frames: positions stay exact below 2^53 */
#define MAX_DURATION 1e9           /* seconds */
#define MAX_INPUTS 100000          /* inputs of one batch (-o DIR)            */
#define MAX_JOBS 256              /* -j                                     */
#define MAX_COMPANIONS 4           /* --retime-labels and --retime-times      */

typedef struct options {
    const char *velocity, *input, *output, *type, *map_file;
    char velocity_text[40]; /* --semitones, --cents: the velocity they give */
    const char *out_dir;   /* -o DIR: every input into DIR               */
    const char *unwrap;    /* --unwrap LIST[:PERIOD]                     */
    const char *plot_file; /* --plot FILE.svg                            */
    const char *plot_channel; /* --plot-channel N|NAME, or NULL: the first */
    int quat;              /* --rotations quat 1, euler 0; -1: BVH's default (quat) */
    int force;             /* --force: write an output however large     */
    struct {
        const char *in, *out;  /* "{}" is the input's name (batch)       */
        int labels;            /* Audacity labels, else a column of times */
    } companions[MAX_COMPANIONS];
    int n_companions;
    char **inputs;         /* the inputs of a batch (in argv itself)     */
    int n_inputs;
    rp_mode mode;
    int warp;              /* -m warp: -v FILE holds warp keys (output mode) */
    rp_curve curve;
    rp_kernel kernel;
    long long length;
    double duration;
    int keep_ends, regions, progress, list_plugins;
    int no_keep_ends;      /* --no-keep-ends: BVH's length as audio's    */
    int tape;              /* --tape: the level follows the speed below 1 */
    double out_rate;       /* --out-rate HZ: a new output rate; 0: none  */
    int no_antialias;      /* --no-antialias: kernels never widen       */
    struct {
        double hz, depth;      /* --lfo RATE:DEPTH[:SHAPE]; depth 0: none */
        rp_lfo_shape shape;
    } lfo;
    int stdout_closed;     /* stdout was closed when the program started  */
    int jobs;              /* -j N: threads for one run (1: the stream) */
    struct {
        int set;               /* --range A:B given                      */
        double a, b;           /* its ends; b < 0: to the output's end   */
        int a_sec, b_sec;      /* whether each is in seconds (s)         */
        int a_end, b_end;      /* whether each counts back from the end  */
    } range;
    long block;
    sample_choice want;    /* -b, -e, --no-dither                       */
    read_opts ro;
    plugin_args plug;      /* --plugin and the values it is given       */
} options;

/* ---- the options (options_table.c) ------------------------------------- */

typedef enum {
    OPT_VELOCITY, OPT_MODE, OPT_QUALITY, OPT_CURVE, OPT_LENGTH, OPT_DURATION,
    OPT_KEEP_ENDS, OPT_BLOCK_SIZE, OPT_TYPE, OPT_RAW, OPT_RATE, OPT_CHANNELS,
    OPT_TIME_COLUMN, OPT_UNWRAP, OPT_ROTATIONS, OPT_OUTPUT_DIR, OPT_REGIONS, OPT_MAP,
    OPT_PLOT, OPT_PLOT_CHANNEL, OPT_RETIME_LABELS, OPT_RETIME_TIMES, OPT_PLUGIN, OPT_PARAM,
    OPT_LIST_PLUGINS, OPT_FORCE, OPT_PROGRESS, OPT_QUIET, OPT_HELP, OPT_VERSION,
    OPT_SEMITONES, OPT_CENTS, OPT_TAPE, OPT_RANGE, OPT_JOBS, OPT_BITS, OPT_ENCODING,
    OPT_NO_DITHER, OPT_LFO, OPT_OUT_RATE, OPT_NO_KEEP_ENDS, OPT_COMPRESSION, OPT_NO_TAGS, OPT_NO_ANTIALIAS
} opt_id;

/* One option: its names, its value ("KERNEL"; NULL for a flag) and how
 * many arguments it takes, its --help text. */
typedef struct opt_def {
    opt_id id;
    char short_name;       /* 'v' for -v, or 0                            */
    const char *name;      /* "--velocity"                                */
    const char *arg;
    int nargs;             /* 0, 1, or 2 (--retime-labels IN OUT)         */
    const char *help;      /* lines of at most 48 columns                 */
} opt_def;

/* The option "--name" or "-x" is, or NULL. */
const opt_def *opt_find(const char *name);
/* The options' lines of --help, in the table's order. */
void opt_print_help(FILE *f);
/* The option nearest an unknown name (one or two edits, or a prefix), or
 * NULL. */
const char *opt_nearest(const char *name);

/* ---- parsing (options.c) ---------------------------------------------------- */

/* Parse argv into o: 0, an exit status (EXIT_USAGE after a message), or
 * -1 after --help or --version (exit 0). The arguments that are no
 * options are moved to the front of argv: o->inputs points there. */
int options_parse(int argc, char **argv, options *o);

/* The pieces options_parse is made of, each returning 0 or EXIT_USAGE
 * after a message: the message and the usage lines (usage.c); the
 * values with a grammar of their own (options_values.c); the options
 * together, argv's other arguments in pos (options_check.c). */
extern const char *const options_usage_text;   /* the usage lines (usage.c) */
int options_usage_error(const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 1, 2)))
#endif
    ;
/* s a whole number in [lo, hi] (into *v): 1, else 0 (no message) */
int options_parse_whole(const char *s, long long lo, long long hi, long long *v);
int options_parse_length(options *o, const char *val);
int options_parse_lfo(options *o, const char *val);
int options_parse_range(options *o, const char *val);
int options_check_combinations(options *o, char **pos, int npos);

/* ---- the runs (run_one.c, velocity_arg.c, batch_run.c) --------------------- */

/* The map of -v for input `in` (mode, curve, rescale from o). NULL after a
 * message. */
rp_map *make_map(const options *o, const reader *in);
/* One run: INPUT (and the map) into OUTPUT. 0, or an exit status after a
 * message. */
int run_one(const options *base, const char *input, const char *output);
/* -o DIR INPUT...: each input into DIR; 0 when all were done, else an exit
 * status after the messages. */
int batch(const options *o);

/* A finite decimal number filling all of s (blanks around it allowed), or
 * a ratio of two, A/B (45/33.3333: 33 1/3 to 45 rpm). */
int parse_real(const char *s, double *v);
int parse_seconds(const char *s, double *v);
/* -v V checked before the run (velocity_arg.c): 0 for a file that exists
 * or a velocity in range; -1 with the reason in msg for a usage error (a
 * number out of range, a ratio over 0, hexadecimal, stdin); 1 with it for
 * a name that is no file (missing, as an input can be: a run error). */
int velocity_arg_check(const char *v, rp_mode mode, char *msg, size_t size);

#endif
