/*
 * cli.h - what the parts of the `reparam` command share: the reader and
 * writer interfaces that each format implements, the safe output file, and
 * diagnostics.
 *
 * Data flows one way: a reader gives interleaved frames (float or double),
 * the library's stream retimes them, a writer stores them. Readers and
 * writers report failures through cli_error() and a -1 return; the caller
 * decides the exit status.
 */
#ifndef RPI_CLI_H
#define RPI_CLI_H

#include <stdio.h>

#include "reparam.h"

/* Channels of one input: 8192 is about 2700 BVH joints (a dense facial
 * rig), or 8192 text columns; the library takes RP_MAX_CHANNELS (65536),
 * but a text row's columns and their formats live in fixed tables here
 * (doc/guide.md, "The command line": Limits). */
#define CLI_MAX_CHANNELS 8192

/* ---- diagnostics (stderr only: stdout may carry the signal) ---------- */

/* "reparam: " + message + "\n" on stderr. */
/* strerror(e), with what to do where the system's words say little (a
 * full disk, a read-only file system, a closed descriptor). */
const char *cli_strerror(int e);
void cli_error(const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 1, 2)))
#endif
    ;
extern int cli_quiet;   /* --quiet: no notes (errors are still printed) */
void cli_note(const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 1, 2)))
#endif
    ;

/* ---- formats -------------------------------------------------------- */

typedef enum {
    FMT_NONE = 0,
    FMT_SNDFILE,   /* anything libsndfile reads or writes              */
    FMT_TEXT,      /* delimited columns: .csv .tsv .txt                */
    FMT_RAW,       /* headerless f32 / f64 / s16, native byte order    */
    FMT_BVH        /* motion capture: hierarchy and frames (bvh_read.c) */
} fmt_kind;

typedef enum { RAW_F32 = 1, RAW_F64, RAW_S16 } raw_type;

/* -b BITS, -e ENCODING and --no-dither: the samples an audio output is
 * asked to hold (0 and ENC_ANY: the writer's own choice, from the input). */
typedef enum { ENC_ANY = 0, ENC_SIGNED, ENC_UNSIGNED, ENC_FLOAT } sample_enc;
typedef struct sample_choice {
    int bits;          /* 8, 16, 24, 32, 64, or 0                   */
    sample_enc enc;
    int no_dither;     /* --no-dither: plain rounding to <= 16 bits */
} sample_choice;

/* What a user asked for by extension or -t: kind, and for libsndfile its
 * major format, for text its delimiter, for raw its sample type; with
 * the samples -b and -e ask for. */
typedef struct fmt_spec {
    fmt_kind kind;
    int sf_major;      /* SF_FORMAT_WAV ... (FMT_SNDFILE)           */
    int sf_sub;        /* the codec the name means (.opus), or 0    */
    char delim;        /* ',' '\t' or ' ' (FMT_TEXT)                */
    raw_type raw;      /* FMT_RAW                                   */
    sample_choice want;
} fmt_spec;

/* Format of a name by extension ("x.wav"), or of a type name ("wav",
 * "csv", "f32"). 0 when known, -1 (kind FMT_NONE) when not. */
int fmt_from_name(const char *path, fmt_spec *spec);
int fmt_from_type(const char *type, fmt_spec *spec);
/* What the first bytes of a stream are: FMT_BVH, FMT_TEXT, or FMT_SNDFILE
 * for anything else (libsndfile tells what it is, or refuses it). */
fmt_kind fmt_probe(const unsigned char *head, size_t n);

/* ---- readers -------------------------------------------------------- */

/* What a text reader saw (text.c), for the writers: typed metadata on the
 * reader, so that no writer reaches into a reader's own state. */
#define TEXT_MAX_COLS (CLI_MAX_CHANNELS + 1)
typedef struct text_meta {
    char delim;            /* ',' '\t', or ' ' for runs of blanks        */
    char *header;          /* the header line without its end, or NULL   */
    const char *eol;       /* "\n" or "\r\n", as the input had it        */
    int cols;
    int time_col;          /* 0-based, -1 for none                       */
    int decimals[TEXT_MAX_COLS];
    int exponent[TEXT_MAX_COLS]; /* the column used exponents: 1 'e', 2 'E' */
    int sig[TEXT_MAX_COLS];      /* its most significant digits          */
    double lo[TEXT_MAX_COLS], hi[TEXT_MAX_COLS]; /* each column's range  */
    double t0, dt;         /* the time column's start and step           */
} text_meta;

/* What a BVH reader saw (bvh_read.c), for the BVH writer: the file's own
 * bytes around the frames, so that v = 1 gives the input back byte for
 * byte, and how each channel's values were written. */
typedef struct bvh_meta {
    char *head;            /* from the start to the Frames: count        */
    size_t head_len;
    char *mid;             /* after the count to the first value: the    */
    size_t mid_len;        /* Frame Time line, as written                */
    char *sep;             /* between two values of a frame              */
    char *row_end;         /* from a frame's last value to the next's    */
    char *tail;            /* after the last value, to the end           */
    int channels;
    char **names;          /* "Hips.Xrotation", for messages and headers */
    int triples;           /* joints with three rotation channels        */
    int *triple;           /* their channels, 3 a joint, in file order   */
    char *axes;            /* and their axes, 'X' 'Y' 'Z', 3 a joint     */
    char *style;           /* 'f' fixed decimals, 't' the same with the  */
                           /* trailing zeros taken off, 'e'/'E' exponent, */
                           /* 'g'/'G' significant digits                 */
    int *digits;           /* decimals ('f', 't', 'e') or significant    */
    int *keep;             /* 't': the decimals always kept ("0.0")      */
    char *neg_zero;        /* the column has "-0.0000": a tiny negative  */
                           /* keeps its sign, as its writer did          */
} bvh_meta;

/* What the pump does to a reader's channels on the way in and out
 * (chan_plan.c):
 * - angles (BVH rotations) are unwrapped as they are read, so that a curve
 *   crossing +-180 degrees is resampled as the motion it is, and wrapped
 *   back into the input's own range as they are written;
 * - a channel the input holds constant is written as that very value: a
 *   joint that never moves stays bit-identical (kernels whose weights sum
 *   to 1 only to rounding would change its last bit, or a zero's sign). */
typedef struct chan_plan {
    int channels;
    unsigned char *is_angle;
    double *period;        /* 360 for degrees                            */
    double *lo, *hi;       /* the input's range: values inside stay as   */
                           /* they are, others go into the window below  */
    double *win;           /* [win, win + period): centered on the range */
    double *prev, *offset; /* unwrapping: the last value, the turns added */
    int started;
    unsigned char *held;   /* constant in the input                      */
    double *held_value;
    /* --rotations quat: joints whose three angles are resampled as one
     * quaternion, in 4 channels the processor sees after the reader's */
    int quats;
    int *q_idx;            /* each joint's three channels                */
    char *q_axes;          /* and their axes                             */
    double *q_in;          /* the last quaternion read (4 a joint)       */
    int q_in_started;
} chan_plan;

/* A plan for `channels` channels that changes nothing yet; NULL when out
 * of memory. */
chan_plan *chan_plan_new(int channels);
void chan_plan_free(chan_plan *a);
/* Mark channel c an angle of `period` whose input lies in [lo, hi]. */
void chan_plan_angle(chan_plan *a, int c, double period, double lo, double hi);
/* Mark channel c constant at v in the input. */
void chan_plan_hold(chan_plan *a, int c, double v);
/* Resample `joints` joints as quaternions: idx and axes hold 3 each (the
 * joint's rotation channels in file order). 0, or -1 out of memory. */
int chan_plan_quat(chan_plan *a, int joints, const int *idx, const char *axes);
/* How many channels the processor sees: the reader's, and 4 a quaternion
 * joint after them. */
int chan_plan_proc_channels(const chan_plan *a);
/* Unwrap n frames in place (read order); wrap n output frames back and
 * restore the held channels. */
void chan_plan_in(chan_plan *a, void *buf, long n, int is_double);
void chan_plan_out(const chan_plan *a, void *buf, long n, int is_double);
/* Quaternion joints: n frames of the reader's channels (doubles) to the
 * processor's, each joint's quaternion on the same hemisphere as the one
 * before (in read order); and back, each joint's angles from its
 * renormalized quaternion, the solution nearest the joint's angles blended
 * on their own, or those angles where both are one rotation (src of the
 * processor's type, dst of the same type with the reader's channels): a
 * function of the frame alone. */
void chan_plan_expand(chan_plan *a, const double *src, double *dst, long n);
void chan_plan_reduce(const chan_plan *a, const void *src, void *dst, long n, int is_double);

/* Split line into at most TEXT_MAX_COLS fields in place, at `delim` (' ':
 * runs of blanks); the count, TEXT_MAX_COLS + 1 when there are more. */
int text_split(char *line, char delim, char **field);

struct plot;
typedef struct reader reader;
struct reader {
    const char *name;      /* for messages: the path, or "stdin"        */
    int channels;
    double rate;           /* 0 if the format has none (text, no time)  */
    long long frames;      /* -1 if unknown (pipes)                     */
    int use_double;        /* frames come as double                     */
    int int_bits;          /* integer PCM values at this depth (16 ->   */
                           /* -32768..32767), 0 for normalized floats   */
    fmt_spec fmt;          /* what it is, for the default output format */
    int sf_format;         /* libsndfile's full format, if FMT_SNDFILE  */
    const int *channel_map; /* the speaker of each channel (SF_CHANNEL_MAP_*:
                            * a WAVE extensible's mask, CAF's layout), or
                            * NULL where the file names none            */
    const text_meta *text; /* what a text input had (header, time        */
                           /* column, decimals), else NULL               */
    const bvh_meta *bvh;   /* what a BVH input had, else NULL            */
    struct plot *plot;     /* --plot: the pump shows it every frame in   */
                           /* and out (plot.h), or NULL                  */
    const rp_map *tape;    /* --tape: the level of output frame k follows */
                           /* the speed there, min(1, |h(k)|), or NULL    */
    double out_rate;       /* --out-rate: the output's rate (0: the input's) */
    long long out_first;   /* --range: the output frame the writer's first */
                           /* frame is (a regenerated time column starts   */
                           /* there), else 0                               */
    chan_plan *plan;       /* what the pump does to its channels, else   */
                           /* NULL (reader_close frees it)               */
    /* read up to n frames into buf: frames read, 0 at the end, -1 error */
    long (*read)(reader *r, void *buf, long n);
    /* each channel's range over the whole input into lo[], hi[] (before
     * the first read): 0, -1 after a message; NULL where the reader cannot
     * tell (a pipe) */
    int (*range)(reader *r, double *lo, double *hi);
    void (*close)(reader *r);
    void *impl;
};

/* Options that readers need. */
typedef struct read_opts {
    raw_type raw;          /* --raw, 0 if not given                     */
    double rate;           /* --rate, 0 if not given                    */
    int channels;          /* --channels, 0 if not given                */
    const char *time_column; /* --time-column, NULL if not given        */
} read_opts;

/* Open INPUT ("-" for stdin). 0 or -1 after a message. */
int reader_open(reader *r, const char *path, const read_opts *o);
/* --unwrap LIST[:PERIOD] (unwrap.c): mark the channels LIST names as angles
 * of PERIOD (360 by default), on r's plan (made if r has none). 0; -2
 * after a message about a channel r does not have, or names twice (a
 * usage error); -1 after another. */
int unwrap_option(reader *r, const char *spec);
/* The shape of an --unwrap LIST[:PERIOD], before any input: 0, or -1
 * after a message. */
int unwrap_syntax(const char *spec);
/* Close r and free its channel plan; r may be closed already. */
void reader_close(reader *r);
/* Open the regular file path as a `kind` input (the format table). */
int fmt_open_reader(fmt_kind kind, reader *r, const char *path, const read_opts *o);

int sndfile_reader_open(reader *r, const char *path, int fd);
/* The open sndfile reader r reads our pipe fd, fed by process feeder:
 * closing r closes fd and reaps feeder. */
void sndfile_reader_adopt(reader *r, int fd, int feeder);
/* stdin: audio through libsndfile, or text columns, by its first bytes */
int stdin_reader_open(reader *r, const read_opts *o);
/* The same for any descriptor that cannot seek (a FIFO given by name). */
int stream_reader_open(reader *r, int fd, const read_opts *o);
int text_reader_open(reader *r, const char *path, const read_opts *o);
int raw_reader_open(reader *r, const char *path, int fd, const read_opts *o);
int bvh_reader_open(reader *r, const char *path, const read_opts *o);

/* ---- writers -------------------------------------------------------- */

typedef struct writer writer;
struct writer {
    const char *name;
    long long clipped;     /* samples clipped to the format's range     */
    long long frame;       /* the output frame the next write begins at
                            * (--range starts it there): the dither is a
                            * function of the frame, not of the blocks  */
    double finite_max;     /* the largest magnitude the format holds:
                            * DBL_MAX, FLT_MAX for float32 (writer_open
                            * sets DBL_MAX; a writer lowers it)          */
    int (*write)(writer *w, const void *buf, long n);   /* 0 or -1      */
    int (*finish)(writer *w);                           /* 0 or -1      */
    void (*discard)(writer *w);     /* free everything, write nothing more */
    void *impl;
};

/* A writer of spec's kind onto fd (format_table.c; writer_open clears w
 * first). 0 or -1 after a message. */
int fmt_open_writer(writer *w, const char *name, int fd, int seekable, const fmt_spec *spec,
                    const reader *in, long long frames);
/* Open a writer of `spec` onto the open descriptor fd (already the
 * temporary file, or stdout). `seekable` says whether fd can seek;
 * `frames` is the output length when known, else -1 (a WAV that it would
 * take past 4 GiB is written as RF64). */
int writer_open(writer *w, const char *name, int fd, int seekable, const fmt_spec *spec,
                const reader *in, long long frames);

int sndfile_writer_open(writer *w, const char *name, int fd, int major, int sub,
                        const sample_choice *want, const reader *in, long long frames);
int wavpipe_writer_open(writer *w, const char *name, int fd, const sample_choice *want,
                        const reader *in, long long frames);
/* A number written as text at its column's precision reads back as a
 * number: near the largest double, rounding to fewer digits can pass it
 * (DBL_MAX at 11 digits reads back as an infinity). Where it would, s is
 * rewritten with the 17 digits that read back exactly. */
void text_number_fits(char *s, size_t size, double v);
/* The bytes per sample of a libsndfile PCM or float subtype, 0 for others. */
int sample_bytes(int sf_format);
/* Whether `bytes` of sample data overflow a RIFF WAV's 32-bit sizes. */
int wav_too_big(long long bytes);
int text_writer_open(writer *w, const char *name, int fd, const reader *in);
int raw_writer_open(writer *w, const char *name, int fd, raw_type t, const sample_choice *want,
                    const reader *in);
/* BVH needs a BVH input: the hierarchy comes from it. */
int bvh_writer_open(writer *w, const char *name, int fd, const reader *in, long long frames);

/* ---- the output's size (size_guard.c) -------------------------------- */

/* Before the first sample: note an output above 1 GiB, and refuse one
 * above 1 TiB or the free space of its file system unless `force` (a
 * compressed format's bound after its format's best ratio; stdout, "-",
 * only where it is a regular file). 0, or -1 after a message. */
int size_guard(const char *output, const fmt_spec *spec, const reader *in, long long frames,
               int force);

/* ---- which file a name is (paths.c) ---------------------------------- */

/* One file a run reads or writes, named for messages ("input", "output",
 * "velocity file", "--map file"). "-" is stdin or stdout. */
typedef struct file_use {
    const char *path;
    const char *what;
    int writes;
} file_use;
#define FILE_USES_MAX 16

/* Refuse a run where a file written is a file read, or is written twice:
 * the same inode, or the same new directory entry, however spelled (links
 * followed). Any number of uses (a batch's whole run), in n log n.
 * 0, or -1 after a message. */
int files_distinct(const file_use *uses, size_t n);
/* Follow the symlinks of path to the name the data lands under (the path
 * itself when it is no link). 0, or -1 after a message. */
int path_resolve(const char *path, char *out, size_t size);

/* ---- the output file: temporary beside the target, renamed on success */

typedef struct outfile {
    const char *target;    /* the path the user gave, "-" for stdout    */
    char real[4096];       /* where it lands: the target of its links   */
    int fd;
    int seekable;
    int slot;              /* which temporary-file slot it holds        */
    int unnamed;           /* fd is an O_TMPFILE, linked in at the commit */
    char link_name[4096];  /* the name it is linked under, then renamed */
} outfile;

/* Open the output: a temporary file beside the link-resolved target, or
 * the device itself. 0 or -1 after a message. */
int outfile_open(outfile *o, const char *target);
/* Sync and close every output, then rename each temporary onto its
 * target; a failure in any of them removes all temporaries and leaves
 * every target as it was. NULL entries are skipped. 0 or -1 after a
 * message. */
int outfile_commit_all(outfile *const *o, int n);
int outfile_commit(outfile *o);
/* Remove the temporary; the target stays as it was. */
void outfile_discard(outfile *o);
/* Another temporary for the signal handler to remove (a spooled stdin, its
 * directory): its slot, or -1 when none is free. cli_temp_forget once it
 * is gone. */
int cli_temp_add(const char *path, int is_dir);
void cli_temp_forget(int slot);

/* Flush and close f, with a message naming `name` if either fails
 * (a full disk shows here). 0 or -1. Closes f either way (fileio.c). */
int cli_fclose(FILE *f, const char *name);

/* Finish the writer, then commit its output together with the others in
 * `also` (the --map file), or discard them all after a failure; notes the
 * clipped samples. 0 or -1 after a message. */
int output_finish(writer *w, outfile *o, outfile *const *also, int n_also);

/* ---- the pass (pump.c) ---------------------------------------------- */

/* What turns input frames into output frames: the library's stream, or a
 * plugin. process() works as rp_stream_process on interleaved frames of
 * its own sample types: 0 to go on, 1 when the output is complete, -1
 * after a message. */
typedef struct processor {
    int (*process)(void *self, const void *in, size_t in_frames, size_t *used, void *out,
                   size_t out_cap, size_t *made, int end_of_input);
    void *self;
    int in_double;     /* its input is double (else float); a reader of   */
                       /* doubles is narrowed to float for it if not      */
    int out_double;    /* its output is double                            */
} processor;

/* The channels the processor sees: the reader's, and 4 a quaternion joint
 * of its plan. */
int pump_channels(const reader *in);
/* The pump's buffers and its two sides, for the passes that do not take
 * the one loop (output mode's spool and render, render_run.c):
 * pump_read reads a block and applies the channel plan on the way in
 * (into ibuf, of the processor's type); pump_emit applies it on the way
 * out (from obuf) and writes. */
typedef struct pump_bufs {
    char *ibuf, *obuf, *wbuf;
    double *rbuf, *xbuf;
    int in_double, out_double, expand, narrow, staged;
    long long emitted;     /* output frames handed on so far            */
} pump_bufs;
int pump_bufs_init(pump_bufs *b, const reader *in, int in_double, int out_double, long block);
void pump_bufs_free(pump_bufs *b);
long pump_read(reader *in, pump_bufs *b, long block);
int pump_emit(reader *in, pump_bufs *b, long made, writer *w);

/* Read `in` in blocks of `block` frames through p into w (NULL: count
 * only), with the progress bar; *frames_in gets the input's length. 0, or
 * -1 after a message. */
int pump(reader *in, const processor *p, writer *w, long block, int progress,
         long long *frames_in);

/* ---- channels by number or name (unwrap.c) ----------------------------- */

/* The 0-based channel ITEM names (a 1-based number: the column of a text
 * file as --time-column counts, or the channel; or a header field or BVH
 * channel name); -1 after a message that names OPT. */
int reader_channel(const reader *r, const char *item, const char *opt);
/* Channel c's name: the BVH channel, the header field, or "channel N". */
void channel_name(const reader *r, int c, char *buf, size_t cap);

/* All n bytes to fd, through EINTR and short writes (fileio.c, a leaf).
 * 0, or -1 with errno. */
int fd_write_all(int fd, const void *data, size_t n);

/* ---- output mode (render_run.c) ---------------------------------------- */

/* The input as the processor sees it, in an unlinked temporary file. */
typedef struct spool {
    int fd;
    long long frames;
    size_t frame_bytes;
    int use_double;
} spool;

/* Read all of `in` through its channel plan into sp; in->frames is then
 * its length. 0, or -1 after a message. */
int spool_input(reader *in, spool *sp, long block);
void spool_close(spool *sp);
/* Render output frames k0 .. k1 - 1 of map over the spool into w (NULL:
 * nothing written), the outputs through the channel plan on the way out;
 * k1 < 0: to the end; with `threads` > 1 by that many threads
 * (render_jobs, jobs_run.c: the same bytes). 0, or -1 after a message. */
int render_run(reader *in, const rp_map *map, rp_kernel kernel, spool *sp, writer *w,
               long block, int progress, long long k0, long long k1, int threads);
int render_jobs(reader *in, const rp_map *map, rp_kernel kernel, spool *sp, writer *w,
                long block, int progress, long long k0, long long k1, int threads);
/* The renderers' reader over the spool (user: the spool): 0 or -1. */
int spool_read(void *user, long long first, size_t count, void *frames);

/* ---- companion files (companion.c) ----------------------------------- */

/* Retime the label track (labels: Audacity's START<TAB>END<TAB>TEXT) or
 * the column of times in file `in`, seconds of r's source, into the open
 * output o, by the map. 0, or -1 after a message (FILE:LINE). */
int companion_write(const char *in, outfile *o, const rp_map *map, const reader *r,
                    int labels);

/* A companion file's name for one input: "{}" in pattern becomes the
 * input's name without its directory and extension (companion.c).
 * malloc'd, or NULL when out of memory. */
char *companion_name(const char *pattern, const char *input);

/* ---- reports -------------------------------------------------------- */

int report_regions(FILE *f, const rp_map *map, rp_mode mode);
/* Write the map's rows into the open output o (not committed). 0 or -1. */
int report_map(outfile *o, const rp_map *map, long long frames);

/* ---- plugins (plugin_run.c) ---------------------------------------- */

#define PLUGIN_MAX_PARAMS 64

typedef struct plugin_args {
    const char *spec;          /* --plugin FILE[:LABEL]                    */
    const char *velocity;      /* -v, for a "velocity" or "speed" parameter */
    int mode_set, kernel_set;
    rp_mode mode;
    rp_curve curve;            /* --curve smooth -> "curve"                 */
    rp_kernel kernel;
    long long length;          /* -1 unless --length                       */
    int keep_ends;
    const char *params[PLUGIN_MAX_PARAMS]; /* --param ID=VALUE             */
    int n_params;
    long block;
    int progress;
    int force;                 /* --force (size_guard)                     */
} plugin_args;

/* Run INPUT through the plugin into OUTPUT (safe output as the built-in
 * path). 0 or -1 after a message. */
int plugin_main(const plugin_args *a, reader *in, const char *output, const char *type,
                const sample_choice *want);
/* --list-plugins on stdout. 0 or -1. */
int plugin_list(void);

/* The output format for OUTPUT: -t, the extension, or the input's (io.c,
 * beside the format table). */
int output_format(const char *output, const char *type, const reader *in, fmt_spec *spec);
/* -b/-e/--no-dither into spec: 0, or -1 after a message where the
 * output's kind has no such choice (text, BVH; raw takes its type). */
int output_choice(const char *output, const sample_choice *want, fmt_spec *spec);
/* Why -b/-e cannot be for an output of spec's kind, or NULL. */
const char *output_choice_refusal(const sample_choice *want, const fmt_spec *spec);

/* ---- progress ------------------------------------------------------- */

/* One bar, owned by the run that draws it (a batch over threads has one
 * for its clips, and its clips none). force: 1 always (--progress), 0
 * when stderr is a terminal, -1 never. */
typedef struct progress_bar {
    int on, shown;
    long long total;
    double start, last;
} progress_bar;

void progress_start(progress_bar *pg, int force, int quiet, long long total);
void progress_update(progress_bar *pg, long long done);
/* The run is complete: a bar shown is drawn once more, full. */
void progress_done(progress_bar *pg, long long done);
void progress_end(progress_bar *pg);

#endif
