/*
 * run_one.c - one run of the `reparam` command, INPUT into OUTPUT
 * (entry.c calls it, and batch_run.c once per input): reader -> stream
 * (or renderer, for output mode, --range and -j) -> writer, through the
 * pump. The map from -v is made in velocity_arg.c. Its result: 0 when
 * done, 1 (EXIT_RUN) for a failure while running (bad data, I/O), 2
 * (EXIT_USAGE) for a usage error found on the open input.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "options.h"
#include "plot.h"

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
               long long *frames_in, spool *spooled, long long k0, long long k1,
               const pass_extras *x)
{
    stream_proc sp;
    processor p;
    int err, rc;
    if (o->mode == RP_MODE_OUTPUT || o->range.set || o->jobs > 1) {
        /* the renderer over the spooled input (output mode reads it out
         * of order; --range starts anywhere); with nothing to write, the
         * length is all the run needs (known: the input was spooled or is
         * a file) */
        *frames_in = in->frames;
        return w || x->plot ? render_run(in, map, o->kernel, spooled, w, o->block, o->progress,
                                         k0, k1, x->plot ? 1 : o->jobs, x)
                            : 0;
    }
    sp.name = in->name;
    sp.use_double = in->use_double;
    sp.st = rp_stream_new(map, pump_channels(in), o->kernel,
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
    rc = pump(in, &p, w, o->block, o->progress, frames_in, x);
    rp_stream_free(sp.st);
    return rc;
}

/* Every file the run reads and writes, checked before anything is opened:
 * no file written may be one read or another written. */
static int check_files(const options *o, char *const *cin, char *const *cout)
{
    file_use u[FILE_USES_MAX];
    int n = 0, i;
    u[n].path = o->input, u[n].what = "input", u[n++].writes = 0;
    if (o->velocity)
        u[n].path = o->velocity, u[n].what = "velocity file", u[n++].writes = 0;
    if (o->output)
        u[n].path = o->output, u[n].what = "output", u[n++].writes = 1;
    if (o->map_file)
        u[n].path = o->map_file, u[n].what = "--map file", u[n++].writes = 1;
    if (o->plot_file)
        u[n].path = o->plot_file, u[n].what = "--plot file", u[n++].writes = 1;
    for (i = 0; i < o->n_companions; i++) {
        u[n].path = cin[i], u[n].what = "label or times file", u[n++].writes = 0;
        u[n].path = cout[i], u[n].what = "retimed label or times file", u[n++].writes = 1;
    }
    return files_distinct(u, (size_t)n);
}

/* The picture of the run into its (uncommitted) file. 0, or -1 after a
 * message. */
static int write_plot(plot *pl, outfile *po, const rp_map *map, const options *o,
                      const reader *in, long long frames_in)
{
    plot_info info;
    struct stat sb;
    char constant[96];
    FILE *f = fdopen(dup(po->fd), "w");
    int rc;
    if (!f) {
        cli_error("%s: %s", po->target, cli_strerror(errno));
        return -1;
    }
    /* a velocity file by its name, a constant by its value */
    snprintf(constant, sizeof constant, "v = %s", o->velocity);
    info.input = in->name;
    info.velocity = stat(o->velocity, &sb) == 0 ? o->velocity : constant;
    info.mode = o->mode;
    info.curve = o->curve;
    info.rate = in->rate;
    info.frames_in = frames_in;
    info.frames_out = rp_map_output_length(map, frames_in);
    rc = plot_write(pl, f, map, &info);
    if (rc < 0) {
        cli_error("%s: %s", po->target, cli_strerror(errno));
        fclose(f);
        return -1;
    }
    return cli_fclose(f, po->target);
}

/* --unwrap and --rotations on the open input: 0, EXIT_USAGE after a
 * message about a channel it does not have, or EXIT_RUN after another. */
static int channel_options(const options *o, reader *in)
{
    int rc;
    if (o->unwrap && (rc = unwrap_option(in, o->unwrap)) < 0)
        return rc == -2 ? EXIT_USAGE : EXIT_RUN;
    int joints = fmt_row_of(in->fmt.kind)->joints;
    if (!o->quat || (o->quat < 0 && !joints))
        return 0;   /* Euler asked for; or no joints, and none asked for */
    if (!joints) {
        cli_error("%s: --rotations quat is for BVH input (its joints say which angles "
                  "make one rotation)", in->name);
        return EXIT_RUN;
    }
    if (rp_channels_set_rotations(in->plan, in->joints, in->joint_channels, in->joint_axes) !=
        RP_OK) {
        cli_error("out of memory");
        return EXIT_RUN;
    }
    return 0;
}

/* The options a plugin takes as parameters of the same names. */
static void plugin_args_of(options *o)
{
    o->plug.velocity = o->velocity;
    o->plug.length = o->length;
    o->plug.keep_ends = o->keep_ends;
    o->plug.mode = o->mode;
    o->plug.curve = o->curve;
    o->plug.kernel = o->kernel;
    o->plug.block = o->block;
    o->plug.progress = o->progress;
    o->plug.force = o->force;
}

/* --plot: the plotted channel and its file, before anything is read.
 * 0, or -1 after a message (*pl may then be set: the caller frees it). */
static int open_plot(const options *o, const reader *in, plot **pl, outfile *plotout)
{
    int c = o->plot_channel ? reader_channel(in, o->plot_channel, "--plot-channel") : 0;
    char name[128];
    if (c < 0)
        return -1;
    *pl = malloc(sizeof **pl);
    if (!*pl) {
        cli_error("out of memory");
        return -1;
    }
    channel_name(in, c, name, sizeof name);
    plot_init(*pl, c, name);
    return outfile_open(plotout, o->plot_file);
}

/* An empty result is said, not written silently. */
static void note_empty_output(const options *o, const rp_map *map, long long frames_in)
{
    if (rp_map_output_length(map, frames_in) != 0)
        return;
    if (o->mode == RP_MODE_OUTPUT)
        cli_note("%s: the output has no frames (the curve never takes the input to its "
                 "end, and its last breakpoint is at 0)", o->output ? o->output : o->map_file);
    else
        cli_note("%s: the output has no frames (the input has %lld, and the map makes "
                 "less than half a frame of them)", o->output ? o->output : o->map_file,
                 frames_in);
}

/* --range's ends as output frames (seconds at the output's rate,
 * rounded to the nearest frame), B clamped to the output's end. 0, or -1
 * after a message: a start past the end. */
static int range_frames(const options *o, const reader *in, const rp_map *map,
                        long long *k0, long long *k1)
{
    long long M = rp_map_output_length(map, in->frames);
    double a = o->range.a_sec ? floor(o->range.a * in->rate + 0.5) : o->range.a;
    double b = o->range.b < 0 ? (double)M
               : o->range.b_sec ? floor(o->range.b * in->rate + 0.5) : o->range.b;
    /* end-10s: from the output's end, and never before its start */
    if (o->range.a_end)
        a = a > (double)M ? 0 : (double)M - a;
    if (o->range.b_end && o->range.b >= 0)
        b = b > (double)M ? 0 : (double)M - b;
    if (b > (double)M)
        b = (double)M;
    if (a > (double)M) {
        cli_error("%s: --range starts at output frame %.0f, past the output's end (%lld "
                  "frames)", in->name, a, M);
        return -1;
    }
    if (b < a) {
        cli_error("%s: --range ends at output frame %.0f, before its start (%.0f)", in->name,
                  b, a);
        return -1;
    }
    *k0 = (long long)a;
    *k1 = (long long)b;
    return 0;
}

/* One run: INPUT (and the map) into OUTPUT. 0, or EXIT_RUN after a
 * message. */
/* What the open input decides: a BVH clip ends on its last pose unless
 * the length is given another way (its frames past the end would all hold
 * that pose); --tape is for audio through the built-in map. 0, or
 * EXIT_USAGE after a message. */
static int input_choices(options *o, const reader *in)
{
    const fmt_row *row = fmt_row_of(in->fmt.kind);
    struct stat sb;
    /* a rate change at a constant speed keeps its exact step (frame k at
     * source frame k x step: 120 Hz -> 30 fps reads every 4th pose), so
     * the last pose is not pulled onto the last frame there (doc/guide.md,
     * "A new frame rate") */
    int exact_step = o->out_rate > 0 && o->velocity && stat(o->velocity, &sb) != 0;
    if (row->poses && !o->keep_ends && !o->no_keep_ends && o->mode != RP_MODE_OUTPUT &&
        !o->warp && o->length < 0 && o->duration < 0 && in->frames >= 0 && !exact_step)
        o->keep_ends = 1;
    if (o->tape && !row->audio) {
        cli_error("%s: --tape is for audio: a level that follows the speed has no meaning "
                  "for %s", in->name, row->frames);
        return EXIT_USAGE;
    }
    if (o->tape && o->plug.spec) {
        cli_error("--tape needs the built-in map, not --plugin");
        return EXIT_USAGE;
    }
    return 0;
}

/* Where OUTPUT goes and in what format: stdout open and no terminal, the
 * format from -t, the name or the input, -b/-e/--no-dither into spec. 0,
 * or -1 after a message. */
static int output_target(const options *o, const reader *in, fmt_spec *spec)
{
    if (!strcmp(o->output, "-") && o->stdout_closed) {
        cli_error("stdout is closed: give an OUTPUT file, or redirect stdout (> out.wav, "
                  "| sox ...)");
        return -1;
    }
    if (!strcmp(o->output, "-") && isatty(STDOUT_FILENO)) {
        cli_error("stdout is a terminal: redirect it, or give an OUTPUT file");
        return -1;
    }
    if (output_format(o->output, o->type, in, spec) < 0) {
        cli_error("%s: cannot tell the output format from the name: give -t TYPE", o->output);
        return -1;
    }
    return output_choice(o->output, &o->want, spec);
}

int run_one(const options *base, const char *input, const char *output)
{
    options o = *base;
    reader in;
    rp_map *map = NULL;
    outfile out, mapout, plotout, comp[MAX_COMPANIONS];
    outfile *also[2 + MAX_COMPANIONS];
    plot *pl = NULL;
    pass_extras x = { NULL, NULL };
    char *cin[MAX_COMPANIONS] = { NULL }, *cout[MAX_COMPANIONS] = { NULL };
    writer w;
    fmt_spec spec;
    long long frames_in = 0;
    int rc, i, result = EXIT_RUN, have_out = 0, have_map = 0, have_writer = 0, n_comp = 0;
    int have_plot = 0;
    spool sp;
    int have_spool = 0;
    long long k0 = 0, k1 = -1, out_len;
    o.input = input;
    o.output = output;
    memset(&in, 0, sizeof in);
    for (i = 0; i < o.n_companions; i++) {
        cin[i] = companion_name(o.companions[i].in, input);
        cout[i] = companion_name(o.companions[i].out, input);
        if (!cin[i] || !cout[i]) {
            cli_error("out of memory");
            goto done;
        }
    }
    if ((!o.regions || o.n_companions) && check_files(&o, cin, cout) < 0)
        goto done;
    if (reader_open(&in, o.input, &o.ro) < 0)
        goto done;
    if ((rc = channel_options(&o, &in)) != 0) {
        result = rc;
        goto fail;
    }
    if ((rc = input_choices(&o, &in)) != 0) {
        result = rc;
        goto fail;
    }
    if (o.plug.spec) {
        plugin_args_of(&o);
        result = plugin_main(&o.plug, &in, o.output, o.type, &o.want) < 0 ? EXIT_RUN : 0;
        goto done;
    }
    if (o.plot_file) {
        if (open_plot(&o, &in, &pl, &plotout) < 0)
            goto fail;
        x.plot = pl;
        have_plot = 1;
    }
    /* output mode reads the input out of order: spooled first (which also
     * gives a pipe's length) */
    if ((o.mode == RP_MODE_OUTPUT || o.range.set || o.jobs > 1) &&
        (o.output || o.plot_file || in.frames < 0)) {
        if (spool_input(&in, &sp, o.block, &x) < 0)
            goto fail;
        have_spool = 1;
    }
    map = make_map(&o, &in);
    if (!map)
        goto fail;
    if (o.tape)
        x.tape = map;
    /* output mode with nothing to play (-v 0, a curve that ends at its
     * start): a file of no frames is no result, so the run fails (issue 22) */
    if (o.mode == RP_MODE_OUTPUT && in.frames > 0 && rp_map_output_length(map, in.frames) == 0 &&
        !o.regions) {
        cli_error("%s: the output would have no frames: the curve never takes the input to "
                  "its end, and its last breakpoint is at 0 (give --length, or a curve that "
                  "plays)", in.name);
        goto fail;
    }
    /* the companion files need only the map: written now, committed with
     * the other outputs at the end */
    for (i = 0; i < o.n_companions; i++) {
        if (outfile_open(&comp[i], cout[i]) < 0)
            goto fail;
        n_comp++;
        if (companion_write(cin[i], &comp[i], map, &in, o.companions[i].labels) < 0)
            goto fail;
    }
    for (i = 0; i < n_comp; i++)
        also[i] = &comp[i];
    if (o.regions) {
        /* the last region ends at the input's end: unknown on a pipe */
        if (in.frames < 0) {
            cli_error("%s: --regions needs the input's length, and a pipe has none: give "
                      "a file", in.name);
            goto fail;
        }
        rc = report_regions(stdout, map, o.mode,
                            in.fmt.kind == FMT_SNDFILE && in.rate > 0 ? in.rate : 0.0,
                            o.out_rate);
        /* n_out is tau's, before the length rule rounds it and keep-ends
         * puts the last frame on the last pose: the file's count beside it */
        if (rc == 0 && printf("# the output: %lld frames\n",
                              rp_map_output_length(map, in.frames)) < 0)
            rc = -1;
        if (fflush(stdout) != 0 || rc < 0) {
            cli_error("stdout: %s", cli_strerror(errno));
            goto fail;
        }
        if (have_plot) {
            /* the picture needs the signal: one pass, nothing written */
            if (run(&o, &in, map, NULL, &frames_in, have_spool ? &sp : NULL, 0, -1, &x) < 0 ||
                write_plot(pl, &plotout, map, &o, &in, frames_in) < 0)
                goto fail;
            also[n_comp] = &plotout;
            have_plot = 0;
            i = n_comp + 1;
        } else {
            i = n_comp;
        }
        n_comp = 0;
        if (outfile_commit_all(also, i) < 0)
            goto done;
        result = 0;
        goto done;
    }
    if (o.output && output_target(&o, &in, &spec) < 0)
        goto fail;
    if (o.range.set && range_frames(&o, &in, map, &k0, &k1) < 0)
        goto fail;
    out_len = o.range.set ? k1 - k0 : rp_map_output_length(map, in.frames);
    spec.first = k0;
    spec.rate = o.out_rate;
    if (o.output && size_guard(o.output, &spec, &in, out_len, o.force) < 0)
        goto fail;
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
                        &spec, &in, out_len) < 0)
            goto fail;
        w.frame = k0;   /* the dither follows the frame's place in the whole run */
        have_writer = 1;
    }
    if (run(&o, &in, map, have_writer ? &w : NULL, &frames_in, have_spool ? &sp : NULL, k0,
            k1, &x) < 0)
        goto fail;
    if (have_map && report_map(&mapout, map, frames_in) < 0)
        goto fail;
    if (have_plot && write_plot(pl, &plotout, map, &o, &in, frames_in) < 0)
        goto fail;
    note_empty_output(&o, map, frames_in);
    i = n_comp;
    if (have_map)
        also[i++] = &mapout;
    if (have_plot)
        also[i++] = &plotout;
    have_writer = have_map = have_plot = 0;
    n_comp = 0;
    /* the signal, the map, the picture and the companions: all committed,
     * or none */
    if (have_out) {
        have_out = 0;
        if (output_finish(&w, &out, also, i) < 0)
            goto done;
    } else if (outfile_commit_all(also, i) < 0) {
        goto done;
    }
    result = 0;
    goto done;
fail:
    if (have_writer)
        writer_discard(&w);
    if (have_out)
        outfile_discard(&out);
    if (have_map)
        outfile_discard(&mapout);
    if (have_plot)
        outfile_discard(&plotout);
    for (i = 0; i < n_comp; i++)
        outfile_discard(&comp[i]);
done:
    free(pl);
    if (have_spool)
        spool_close(&sp);
    reader_close(&in);
    rp_map_free(map);
    for (i = 0; i < o.n_companions; i++) {
        free(cin[i]);
        free(cout[i]);
    }
    return result;
}
