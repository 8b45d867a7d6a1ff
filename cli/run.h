/*
 * run.h - a run's passes: the pump through a processor, output mode's spool
 * and renderer, the companion files, reports, plugins, the progress bar.
 */
#ifndef RPI_CLI_RUN_H
#define RPI_CLI_RUN_H

#include "outfile.h"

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

/* What a pass does beside the processor, set by the run (not the
 * reader): --plot's picture, shown every frame in and out (plot.h), and
 * --tape's level, output frame k scaled by min(1, |h(k)|) of this map;
 * either NULL. */
struct plot;
typedef struct pass_extras {
    struct plot *plot;
    const rp_map *tape;
} pass_extras;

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
    long long held_in;     /* double input values past +-2^1000, which  */
                           /* the library holds there (pump_read)       */
    pass_extras x;         /* the run's picture and tape level          */
} pump_bufs;
/* The note that the library held n input values at +-2^1000, if any. */
void pump_note_held(const reader *in, long long n);
int pump_bufs_init(pump_bufs *b, const reader *in, int in_double, int out_double, long block,
                   const pass_extras *x);
void pump_bufs_free(pump_bufs *b);
long pump_read(reader *in, pump_bufs *b, long block);
int pump_emit(reader *in, pump_bufs *b, long made, writer *w);

/* Read `in` in blocks of `block` frames through p into w (NULL: count
 * only), with the progress bar; *frames_in gets the input's length. 0, or
 * -1 after a message. */
int pump(reader *in, const processor *p, writer *w, long block, int progress,
         long long *frames_in, const pass_extras *x);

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
int spool_input(reader *in, spool *sp, long block, const pass_extras *x);
void spool_close(spool *sp);
/* Render output frames k0 .. k1 - 1 of map over the spool into w (NULL:
 * nothing written), the outputs through the channel plan on the way out;
 * k1 < 0: to the end; with `threads` > 1 by that many threads
 * (render_jobs, jobs_run.c: the same bytes). 0, or -1 after a message. */
int render_run(reader *in, const rp_map *map, rp_kernel kernel, spool *sp, writer *w,
               long block, int progress, long long k0, long long k1, int threads,
               const pass_extras *x);
int render_jobs(reader *in, const rp_map *map, rp_kernel kernel, spool *sp, writer *w,
                long block, int progress, long long k0, long long k1, int threads,
                const pass_extras *x);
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

/* The region table; rin > 0 (audio): seconds beside the frames, output
 * times at rout (0: rin). */
int report_regions(FILE *f, const rp_map *map, rp_mode mode, double rin, double rout);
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
