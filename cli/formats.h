/*
 * formats.h - the reader and writer interfaces that each format implements,
 * the format table's kinds, what a text or BVH reader saw for its writer,
 * and the output format a name or -t chooses.
 *
 * Data flows one way: a reader gives interleaved frames (float or double),
 * the library's stream retimes them, a writer stores them. Readers and
 * writers report failures through cli_error() and a -1 return; the caller
 * decides the exit status.
 */
#ifndef RPI_CLI_FORMATS_H
#define RPI_CLI_FORMATS_H

#include <stdio.h>

#include "reparam.h"
#include "diag.h"


/* Channels of one input: 8192 is about 2700 BVH joints (a dense facial
 * rig), or 8192 text columns; the library takes RP_MAX_CHANNELS (65536),
 * but a text row's columns and their formats live in fixed tables here
 * (doc/guide.md, "The command line": Limits). */
#define CLI_MAX_CHANNELS 8192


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
    int has_compression; /* -C N given: its N, in the format's unit  */
    double compression;  /* (sndfile_write.c, compression_level)    */
    int no_tags;       /* --no-tags: the input's tags left out      */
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
    double rate;       /* --out-rate: the output's rate (0: the input's) */
    long long first;   /* --range: the output frame the writer's first */
                       /* frame is (a regenerated time column starts   */
                       /* there), else 0                               */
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



/* Split line into at most TEXT_MAX_COLS fields in place, at `delim` (' ':
 * runs of blanks); the count, TEXT_MAX_COLS + 1 when there are more. */
int text_split(char *line, char delim, char **field);

/* How a channel's numbers were written in a file of numbers (text, BVH),
 * for a writer of numbers and the size guard. */
typedef struct num_style {
    int decimals;          /* digits after the point (of the mantissa)  */
    int exponent;          /* 0 none, 1 'e', 2 'E'                      */
    int sig;               /* significant digits, for an exponent or 'g' */
} num_style;

#define CLI_TAGS 10     /* SF_STR_TITLE .. SF_STR_GENRE               */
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
    /* How the file counts, names and writes its channels, for every
     * option that names a channel (--unwrap, --plot-channel), a writer of
     * numbers and the size guard, whatever the format (unwrap.c): */
    int fields;            /* what a user counts in it: a text file's    */
                           /* columns (its time column too); else 0, the */
                           /* channels                                   */
    int time_column;       /* that time column, counted from 1; 0 none   */
    double t0;             /* its first time (s), where frames carry one */
    const char *const *names; /* each field's name (NULL entries: none),  */
                           /* or NULL where the file names none          */
    const num_style *style; /* each channel's numbers as written, or     */
                           /* NULL for binary samples (audio, raw)       */
    int joints;            /* joints whose three angles are one rotation */
    const int *joint_channels; /* their channels, 3 a joint, file order  */
    const char *joint_axes;    /* their axes, 'X' 'Y' 'Z', 3 a joint     */
    /* A format's own, for its own writer alone: a text output of a text
     * input keeps its header, time column and line ends; a BVH output
     * takes a BVH input's hierarchy and bytes. */
    const text_meta *text; /* a text input's, else NULL                  */
    /* an audio input's tags (title, artist ...: libsndfile's strings, by
     * SF_STR_* - SF_STR_FIRST), NULL where it has none */
    const char *tags[CLI_TAGS];
    const rp_bvh *bvh;     /* a BVH input's clip (the library's), else NULL */
    rp_channels *plan;     /* what the pump does to its channels: the    */
                           /* reader's held and angle channels, what     */
                           /* --unwrap and --rotations add; else NULL    */
                           /* (reader_close frees it)                    */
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
    /* The format's last bytes (a header it could not write before, a
     * tail, libsndfile's close), or NULL: 0 or -1 after a message. */
    int (*finish)(writer *w);
    /* Free the format's own state (impl), or NULL. */
    void (*discard)(writer *w);
    void *impl;
    /* The stdio stream of a writer that writes through one (text, raw,
     * BVH), else NULL: writer_finish closes it (a failed close is a failed
     * write), writer_discard drops it. */
    FILE *out;
};

/* The end of every writer, in this order: the format's finish, the close
 * of its stream, its state freed. 0, or -1 after a message (and the
 * writer freed all the same). writer_discard frees all of it and writes
 * nothing more (after a failure). */
int writer_finish(writer *w);
void writer_discard(writer *w);

/* ---- the table ------------------------------------------------------ */

/* One row of the format table (format_table.c): what a format is and
 * takes, and how it is read and written. Every question the command line
 * asks of a format is a column here, not a test of its kind elsewhere. */
typedef struct fmt_row {
    fmt_kind kind;
    const char *frames;    /* its frames in messages: "audio", "poses"   */
    const char *field;     /* what a user counts in it: "channel", "column" */
    int time_column;       /* it takes --time-column                     */
    const char *own_rate;  /* why it refuses --rate, a format of the     */
                           /* file's own rate (%g Hz), or NULL: takes it */
    const char *no_samples; /* why an output of it refuses -b and -e, or  */
                           /* NULL: it takes them                        */
    int poses;             /* its frames are poses: a run ends on the    */
                           /* last one unless its length is given        */
    int audio;             /* a level that follows the speed (--tape)    */
                           /* has a meaning for it                       */
    int joints;            /* its channels are JOINT.Channel of joints   */
                           /* (BVH): named by joint, rotations in threes */
    const char *names_hint; /* how its channels are named, for a message */
    /* Bytes an output frame of it takes for input `in` (a bound); *ratio
     * the compression the bound is divided by (1: exact). */
    double (*frame_bytes)(const fmt_spec *spec, const reader *in, double *ratio);
    int (*open_reader)(reader *r, const char *path, const read_opts *o);
    int (*open_writer)(writer *w, const char *name, int fd, int seekable,
                       const fmt_spec *spec, const reader *in, long long frames);
} fmt_row;

/* The row of a kind (FMT_NONE: libsndfile's, which tells by content). */
const fmt_row *fmt_row_of(fmt_kind kind);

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

int sndfile_writer_open(writer *w, const char *name, int fd, const fmt_spec *spec,
                        const reader *in, long long frames);
int wavpipe_writer_open(writer *w, const char *name, int fd, const fmt_spec *spec,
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
int text_writer_open(writer *w, const char *name, int fd, const fmt_spec *spec,
                     const reader *in);
int raw_writer_open(writer *w, const char *name, int fd, const fmt_spec *spec,
                    const reader *in);
/* BVH needs a BVH input: the hierarchy comes from it. */
int bvh_writer_open(writer *w, const char *name, int fd, const fmt_spec *spec,
                    const reader *in, long long frames);

/* ---- channels by number or name (unwrap.c) ----------------------------- */

/* The 0-based channel ITEM names (a 1-based number: the column of a text
 * file as --time-column counts, or the channel; or a header field or BVH
 * channel name); -1 after a message that names OPT. */
int reader_channel(const reader *r, const char *item, const char *opt);
/* Channel c's name: the BVH channel, the header field, or "channel N". */
void channel_name(const reader *r, int c, char *buf, size_t cap);

/* ---- the output's format (io.c, beside the format table) -------------- */

/* The output format for OUTPUT: -t, the extension, or the input's (io.c,
 * beside the format table). */
int output_format(const char *output, const char *type, const reader *in, fmt_spec *spec);
/* -b/-e/--no-dither into spec: 0, or -1 after a message where the
 * output's kind has no such choice (text, BVH; raw takes its type). */
int output_choice(const char *output, const sample_choice *want, fmt_spec *spec);
/* Why -b/-e cannot be for an output of spec's kind, or NULL. */
const char *output_choice_refusal(const sample_choice *want, const fmt_spec *spec);

#endif
