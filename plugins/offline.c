/*
 * plugins/offline.c - the library as a plugin of include/reparam_plugin.h,
 * with two labels:
 *   reparam  a velocity file (or its text), mode, quality, length, keep-ends,
 *            curve
 *   speed    one constant velocity
 * A thin layer: parameters become an rp_map config, start() builds the map
 * and the stream, process() is rp_stream_process (or, where the host asks
 * for doubles, ABI 1.1, rp_stream_process_double). So its output is the
 * built-in path's, bit for bit. In output mode the map may read the input
 * out of order: process() keeps the input in a temporary file (tmpfile())
 * until end_of_input, then gives the pull renderer's output from it. Built with hidden visibility and a version
 * script: reparam_plugin_descriptor is the only exported symbol.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <unistd.h>

#include "reparam.h"
#include "reparam_plugin.h"

#define EXPORT __attribute__((visibility("default")))

enum { KIND_REPARAM = 0, KIND_SPEED = 1 };
enum { P_VELOCITY, P_VELOCITY_TEXT, P_MODE, P_QUALITY, P_LENGTH, P_KEEP_ENDS, P_CURVE };
enum { S_SPEED, S_QUALITY };

/* new choices go at the end: a host may have shown these in this order */
static const char *const modes[] = { "source", "paper", "output", NULL };
static const rp_mode mode_of[] = { RP_MODE_SOURCE, RP_MODE_PAPER, RP_MODE_OUTPUT };
static const char *const curves[] = { "linear", "smooth", NULL };
/* The library's kernels by name (rp_kernel_info), then "auto" for
 * RP_KERNEL_DEFAULT: filled when the plugin is loaded, so that a new
 * kernel is in the menu with no line here. Hosts set a choice by its text. */
#define MAX_QUALITIES 32
static const char *qualities[MAX_QUALITIES + 2];

__attribute__((constructor)) static void list_qualities(void)
{
    size_t i, n = 0;
    rp_kernel_info k;
    for (i = 0; i < MAX_QUALITIES && rp_kernel_info_at(i, &k) == RP_OK; i++)
        qualities[n++] = k.name;
    qualities[n++] = "auto";
    qualities[n] = NULL;
}

static const rpp_param reparam_params[] = {
    { sizeof(rpp_param), RPP_PARAM_PATH, 0, "velocity", "Velocity file",
      "breakpoints, one \"TIME VELOCITY\" a line (or set velocity_text)", 0, 0, 0, NULL, NULL },
    { sizeof(rpp_param), RPP_PARAM_TEXT, 0, "velocity_text", "Velocity text",
      "the same breakpoints as text, for hosts without a file", 0, 0, 0, NULL, NULL },
    { sizeof(rpp_param), RPP_PARAM_CHOICE, 0, "mode", "Mode",
      "source: curve over the source timeline; output: over the output's time (0 holds, "
      "< 0 plays backwards; the input is kept in a temporary file until its end); paper: "
      "the paper's region rule", 0, 0, 0, "source", modes },
    { sizeof(rpp_param), RPP_PARAM_CHOICE, 0, "quality", "Kernel",
      "the resampling kernel (its choices are the library's kernels, as reparam --help lists "
      "them); auto: sinc at 8 kHz and above, cubic below", 0, 0, 0, "auto", qualities },
    { sizeof(rpp_param), RPP_PARAM_INTEGER, 0, "length", "Output length",
      "scale the map to this many output frames; -1 for none", -1, 9007199254740992.0, -1,
      NULL, NULL },
    { sizeof(rpp_param), RPP_PARAM_INTEGER, 0, "keep_ends", "Keep ends",
      "1: the last output frame sits on the last input frame", 0, 1, 0, NULL, NULL },
    { sizeof(rpp_param), RPP_PARAM_CHOICE, 0, "curve", "Curve",
      "linear between breakpoints, or smooth: a monotone cubic through them", 0, 0, 0,
      "linear", curves },
};

static const rpp_param speed_params[] = {
    { sizeof(rpp_param), RPP_PARAM_NUMBER, RPP_PARAM_REQUIRED, "speed", "Speed",
      "playback speed: 2 is twice as fast, 0.5 is 2x slow motion", RP_VELOCITY_MIN,
      RP_VELOCITY_MAX, 1, NULL,
      NULL },
    { sizeof(rpp_param), RPP_PARAM_CHOICE, 0, "quality", "Kernel",
      "the resampling kernel (its choices are the library's kernels, as reparam --help lists "
      "them); auto: sinc at 8 kHz and above, cubic below", 0, 0, 0, "auto", qualities },
};

struct rpp_instance {
    int kind;
    /* parameters */
    char *velocity, *velocity_text;
    rp_mode mode;
    rp_curve curve;
    rp_kernel kernel;
    long long length;
    int keep_ends;
    double speed;
    int speed_set;
    /* the stream, between start and stop */
    int started;
    int doubles;            /* started with RPP_SAMPLE_FLOAT64 (ABI 1.1) */
    rp_map *map;
    rp_stream *stream;
    /* output mode: the input spooled until its end, then rendered */
    FILE *spool;
    long long spooled;
    int channels;
    rp_render *render;
    char detail[600];
};

static int fail(rpp_instance *in, int code, const char *fmt, const char *arg)
{
    snprintf(in->detail, sizeof in->detail, fmt, arg ? arg : "");
    return code;
}

static const rpp_descriptor descriptors[2];

static rpp_instance *create(const rpp_descriptor *d, int *error)
{
    rpp_instance *in = calloc(1, sizeof *in);
    if (!in) {
        if (error)
            *error = RPP_ERR_NOMEM;
        return NULL;
    }
    in->kind = d == &descriptors[KIND_SPEED] ? KIND_SPEED : KIND_REPARAM;
    in->mode = RP_MODE_SOURCE;
    in->kernel = RP_KERNEL_DEFAULT;
    in->length = -1;
    in->speed = 1.0;
    if (error)
        *error = RPP_OK;
    return in;
}

static void stop_stream(rpp_instance *in)
{
    rp_stream_free(in->stream);
    rp_render_free(in->render);
    if (in->spool)
        fclose(in->spool);
    rp_map_free(in->map);
    in->stream = NULL;
    in->render = NULL;
    in->spool = NULL;
    in->map = NULL;
    in->started = 0;
}

static void destroy(rpp_instance *in)
{
    if (!in)
        return;
    stop_stream(in);
    free(in->velocity);
    free(in->velocity_text);
    free(in);
}

static int choice(const char *const *list, const char *text)
{
    int i;
    for (i = 0; list[i]; i++)
        if (strcmp(list[i], text) == 0)
            return i;
    return -1;
}

static int set_text(rpp_instance *in, char **slot, const char *text)
{
    char *copy = strdup(text);
    if (!copy)
        return fail(in, RPP_ERR_NOMEM, "out of memory", NULL);
    free(*slot);
    *slot = copy;
    return RPP_OK;
}

static int set_param(rpp_instance *in, uint32_t index, double number, const char *text)
{
    char num[64];
    if (!in)
        return RPP_ERR_ARG;
    in->detail[0] = '\0';
    if (in->started)
        return fail(in, RPP_ERR_STATE, "parameters are set before start (or after stop)",
                    NULL);
    snprintf(num, sizeof num, "%.17g", number);
    if (in->kind == KIND_SPEED) {
        if (index == S_SPEED) {
            if (!(number >= RP_VELOCITY_MIN && number <= RP_VELOCITY_MAX))
                return fail(in, RPP_ERR_PARAM, "speed %s is outside [1e-6, 1e6]", num);
            in->speed = number;
            in->speed_set = 1;
            return RPP_OK;
        }
        if (index != S_QUALITY)
            return fail(in, RPP_ERR_ARG, "no parameter %s", "of that index");
        index = P_QUALITY;
    }
    switch (index) {
    case P_VELOCITY:
    case P_VELOCITY_TEXT:
        if (!text)
            return fail(in, RPP_ERR_ARG, "%s needs a text value",
                        reparam_params[index].id);
        return set_text(in, index == P_VELOCITY ? &in->velocity : &in->velocity_text, text);
    case P_MODE:
        if (!text)
            return fail(in, RPP_ERR_ARG, "mode needs a text value", NULL);
        if (choice(modes, text) < 0)
            return fail(in, RPP_ERR_PARAM, "mode '%.200s': use source, output or paper", text);
        in->mode = mode_of[choice(modes, text)];
        return RPP_OK;
    case P_CURVE:
        if (!text)
            return fail(in, RPP_ERR_ARG, "curve needs a text value", NULL);
        if (choice(curves, text) < 0)
            return fail(in, RPP_ERR_PARAM, "curve '%.200s': use linear or smooth", text);
        in->curve = (rp_curve)choice(curves, text);
        return RPP_OK;
    case P_QUALITY:
        if (!text)
            return fail(in, RPP_ERR_ARG, "quality needs a text value", NULL);
        if (!strcmp(text, "auto")) {
            in->kernel = RP_KERNEL_DEFAULT;
            return RPP_OK;
        }
        if (rp_kernel_from_name(text, &in->kernel) != RP_OK) {
            char names[200];
            size_t i, at = 0;
            for (i = 0; qualities[i] && at < sizeof names; i++)
                at += (size_t)snprintf(names + at, sizeof names - at, "%s%s",
                                       i == 0 ? "" : qualities[i + 1] ? ", " : " or ",
                                       qualities[i]);
            snprintf(in->detail, sizeof in->detail, "quality '%.150s': use %.199s", text, names);
            return RPP_ERR_PARAM;
        }
        return RPP_OK;
    case P_LENGTH:
        if (!(number >= -1 && number <= 9007199254740992.0) || number != (long long)number)
            return fail(in, RPP_ERR_PARAM, "length %s: give a whole number of frames from 1 to "
                        "2^53, or -1 for the length the speed gives", num);
        if (number == 0)
            return fail(in, RPP_ERR_PARAM, "length %s: an output of no frames; give 1 or more, "
                        "or -1 for the length the speed gives", num);
        in->length = (long long)number;
        return RPP_OK;
    case P_KEEP_ENDS:
        if (number != 0 && number != 1)
            return fail(in, RPP_ERR_PARAM, "keep_ends %s: use 0 or 1", num);
        in->keep_ends = number == 1;
        return RPP_OK;
    default:
        return fail(in, RPP_ERR_ARG, "no parameter %s", "of that index");
    }
}

/* A map for a stream of `frames` frames at `rate`, from the parameters;
 * NULL after a detail text, with *code set. */
static rp_map *build_map(rpp_instance *in, double rate, long long frames, int *code)
{
    rp_map_config cfg;
    rp_map *map;
    int err, rc;
    rp_map_config_init(&cfg);
    cfg.rate = rate;
    cfg.frames = frames;
    cfg.mode = in->kind == KIND_SPEED ? RP_MODE_SOURCE : in->mode;
    cfg.curve = in->kind == KIND_SPEED ? RP_CURVE_LINEAR : in->curve;
    if (cfg.mode == RP_MODE_OUTPUT && in->keep_ends) {
        *code = fail(in, RPP_ERR_PARAM, "keep_ends is for source and paper mode", NULL);
        return NULL;
    }
    if (in->kind == KIND_REPARAM && in->length >= 0) {
        cfg.rescale = RP_RESCALE_LENGTH;
        cfg.length = in->length;
    }
    if (in->kind == KIND_REPARAM && in->keep_ends) {
        cfg.rescale = RP_RESCALE_KEEP_ENDS;
        cfg.length = in->length >= 0 ? in->length : 0;
    }
    if (cfg.rescale != RP_RESCALE_NONE && frames < 0) {
        *code = fail(in, RPP_ERR_FORMAT, "%s needs the input length (frames >= 0)",
                     in->keep_ends ? "keep_ends" : "length");
        return NULL;
    }
    map = rp_map_new(&cfg, &err);
    if (!map) {
        *code = fail(in, err == RP_ERR_NOMEM ? RPP_ERR_NOMEM : RPP_ERR_FORMAT, "%s",
                     rp_strerror(err));
        return NULL;
    }
    if (in->kind == KIND_SPEED && !in->speed_set) {
        rp_map_free(map);
        *code = fail(in, RPP_ERR_PARAM, "speed is required", NULL);
        return NULL;
    } else if (in->kind == KIND_SPEED) {
        double t0 = 0.0;
        rc = rp_map_set_points(map, &t0, &in->speed, 1);
    } else if (in->velocity && in->velocity_text) {
        rp_map_free(map);
        *code = fail(in, RPP_ERR_PARAM, "set velocity or velocity_text, not both", NULL);
        return NULL;
    } else if (in->velocity) {
        rc = rp_map_load_file(map, in->velocity);
    } else if (in->velocity_text) {
        rc = rp_map_load_string(map, in->velocity_text, "velocity_text");
    } else {
        rp_map_free(map);
        *code = fail(in, RPP_ERR_PARAM, "velocity or velocity_text is required", NULL);
        return NULL;
    }
    if (rc != RP_OK) {
        *code = fail(in, rc == RP_ERR_NOMEM ? RPP_ERR_NOMEM : RPP_ERR_PARAM, "%s",
                     rp_map_error(map));
        rp_map_free(map);
        return NULL;
    }
    return map;
}

static int start(rpp_instance *in, const rpp_format *fi, rpp_format *fo)
{
    int err, code = RPP_OK;
    if (!in)
        return RPP_ERR_ARG;
    in->detail[0] = '\0';
    if (!fi || !fo || fi->struct_size < RPP_FORMAT_SIZE_1_0 ||
        fo->struct_size < RPP_FORMAT_SIZE_1_0)
        return fail(in, RPP_ERR_ARG, "start needs the input and output formats", NULL);
    if (in->started)
        return fail(in, RPP_ERR_STATE, "already started: stop first", NULL);
    if (fi->channels < 1 || fi->channels > RP_MAX_CHANNELS || !(fi->rate > 0) ||
        fi->frames < -1)
        return fail(in, RPP_ERR_FORMAT, "the input format is not valid (channels, rate, "
                    "frames)", NULL);
    in->map = build_map(in, fi->rate, (long long)fi->frames, &code);
    if (!in->map)
        return code;
    /* doubles where the host asks for them and can hear the answer (1.1) */
    in->doubles = fi->struct_size >= sizeof(rpp_format) &&
                  fo->struct_size >= sizeof(rpp_format) && fi->sample_type == RPP_SAMPLE_FLOAT64;
    in->channels = (int)fi->channels;
    in->spooled = 0;
    if (rp_map_get_config(in->map)->mode == RP_MODE_OUTPUT) {
        /* the map reads the input out of order: it is kept until its end */
        in->spool = tmpfile();
        if (!in->spool) {
            rp_map_free(in->map);
            in->map = NULL;
            return fail(in, RPP_ERR_NOMEM, "output mode keeps the input in a temporary "
                        "file, and none can be made", NULL);
        }
    } else {
        in->stream = rp_stream_new(in->map, (int)fi->channels, in->kernel,
                                   in->doubles ? RP_SAMPLE_DOUBLE : RP_SAMPLE_FLOAT, &err);
    }
    if (!in->stream && !in->spool) {
        rp_map_free(in->map);
        in->map = NULL;
        return fail(in, err == RP_ERR_NOMEM ? RPP_ERR_NOMEM : RPP_ERR_FORMAT, "%s",
                    rp_strerror(err));
    }
    fo->channels = fi->channels;
    fo->rate = fi->rate;
    fo->frames = fi->frames >= 0 ? rp_map_output_length(in->map, fi->frames) : -1;
    if (fo->struct_size >= sizeof(rpp_format))
        fo->sample_type = in->doubles ? RPP_SAMPLE_FLOAT64 : RPP_SAMPLE_FLOAT32;
    in->started = 1;
    return RPP_OK;
}

/* The renderer's reader: frames from the spool. */
static int read_spool(void *user, long long first, size_t count, void *frames)
{
    rpp_instance *in = user;
    size_t fb = (size_t)in->channels * (in->doubles ? sizeof(double) : sizeof(float));
    if (fseeko(in->spool, (off_t)first * (off_t)fb, SEEK_SET) != 0)
        return -1;
    return fread(frames, fb, count, in->spool) == count ? 0 : -1;
}

/* Output mode: keep the input until its end, then render from it. */
static int spool_run(rpp_instance *in, const void *src, size_t n, size_t *u, void *out,
                     size_t cap, size_t *m, int eoi)
{
    size_t fb = (size_t)in->channels * (in->doubles ? sizeof(double) : sizeof(float));
    int err;
    *u = *m = 0;
    if (!in->render && n > 0) {
        if (fseeko(in->spool, 0, SEEK_END) != 0 || fwrite(src, fb, n, in->spool) != n)
            return RP_ERR_IO;
        in->spooled += (long long)n;
        *u = n;
    }
    if (!eoi)
        return RP_OK;
    if (!in->render) {
        if (fflush(in->spool) != 0)
            return RP_ERR_IO;
        in->render = rp_render_new(in->map, in->spooled, in->channels, in->kernel,
                                   in->doubles ? RP_SAMPLE_DOUBLE : RP_SAMPLE_FLOAT,
                                   read_spool, in, &err);
        if (!in->render)
            return err;
    }
    return rp_render_process(in->render, out, cap, m);
}

/* One call on the stream, of the sample type it was started with (src and
 * out are float or double). */
static int run(rpp_instance *in, const void *src, uint64_t n, uint64_t *used, void *out,
               uint64_t cap, uint64_t *made, int eoi)
{
    size_t u = 0, m = 0;
    int rc;
    if (!in->started)
        return fail(in, RPP_ERR_STATE, "process before start", NULL);
    if (in->spool)
        rc = spool_run(in, src, (size_t)n, &u, out, (size_t)cap, &m, eoi);
    else
        rc = in->doubles ? rp_stream_process_double(in->stream, src, (size_t)n, &u, out,
                                                    (size_t)cap, &m, eoi)
                         : rp_stream_process(in->stream, src, (size_t)n, &u, out,
                                             (size_t)cap, &m, eoi);
    *used = u;
    *made = m;
    if (rc == RP_OK)
        return RPP_OK;
    if (rc == RP_END)
        return RPP_END;
    if (rc == RP_ERR_STATE)
        return fail(in, RPP_ERR_STATE, "%s (input after end_of_input)", rp_strerror(rc));
    if (rc == RP_ERR_ARG)
        return fail(in, RPP_ERR_ARG, "%s", rp_strerror(rc));
    if (rc == RP_ERR_IO)
        return fail(in, RPP_ERR_PROCESS, "the input's temporary file: %s", strerror(errno));
    return fail(in, RPP_ERR_PROCESS, "%s", rp_strerror(rc));
}

static int process(rpp_instance *in, rpp_process *b)
{
    if (!in)
        return RPP_ERR_ARG;
    in->detail[0] = '\0';
    if (!b || b->struct_size < RPP_PROCESS_SIZE_1_0 ||
        (in->doubles && b->struct_size < sizeof(rpp_process)))
        return fail(in, RPP_ERR_ARG, "process needs an rpp_process block", NULL);
    b->in_used = 0;
    b->out_made = 0;
    if (in->doubles) {
        if ((!b->in64 && b->in_frames) || (!b->out64 && b->out_capacity))
            return fail(in, RPP_ERR_ARG, "a NULL in64 or out64 with a nonzero count (the "
                        "stream was started with doubles)", NULL);
        return run(in, b->in64, b->in_frames, &b->in_used, b->out64, b->out_capacity,
                   &b->out_made, b->end_of_input != 0);
    }
    if ((!b->in && b->in_frames) || (!b->out && b->out_capacity))
        return fail(in, RPP_ERR_ARG, "a NULL buffer with a nonzero count", NULL);
    return run(in, b->in, b->in_frames, &b->in_used, b->out, b->out_capacity, &b->out_made,
               b->end_of_input != 0);
}

static int drain_any(rpp_instance *in, void *out, int doubles, uint64_t cap, uint64_t *made)
{
    uint64_t used = 0, dummy = 0;
    if (!in)
        return RPP_ERR_ARG;
    in->detail[0] = '\0';
    if (!made)
        made = &dummy;
    *made = 0;
    if (!out && cap)
        return fail(in, RPP_ERR_ARG, "a NULL buffer with a nonzero count", NULL);
    if (in->started && doubles != in->doubles)
        return fail(in, RPP_ERR_ARG, doubles ? "drain64 on a stream of floats: use drain"
                                             : "drain on a stream of doubles: use drain64",
                    NULL);
    return run(in, NULL, 0, &used, out, cap, made, 1);
}

static int drain(rpp_instance *in, float *out, uint64_t cap, uint64_t *made)
{
    return drain_any(in, out, 0, cap, made);
}

static int drain64(rpp_instance *in, double *out, uint64_t cap, uint64_t *made)
{
    return drain_any(in, out, 1, cap, made);
}

static int64_t output_length(const rpp_instance *in, int64_t frames)
{
    rpp_instance *self = (rpp_instance *)in; /* only its detail text changes */
    rp_map *map;
    int code;
    long long m;
    if (!in || frames < 0)
        return -1;
    if (in->started)
        return rp_map_output_length(in->map, frames);
    /* before start the rate is unknown: the length is known when the
     * times are in frames or percent */
    map = build_map(self, 0, frames, &code);
    if (!map)
        return -1;
    m = rp_map_output_length(map, frames);
    rp_map_free(map);
    return m;
}

static int reset(rpp_instance *in)
{
    if (!in)
        return RPP_ERR_ARG;
    in->detail[0] = '\0';
    if (!in->started)
        return fail(in, RPP_ERR_STATE, "reset before start", NULL);
    if (in->spool) {
        rp_render_free(in->render);
        in->render = NULL;
        in->spooled = 0;
        rewind(in->spool);
        return ftruncate(fileno(in->spool), 0) == 0 ? RPP_OK : RPP_ERR_PROCESS;
    }
    return rp_stream_reset(in->stream) == RP_OK ? RPP_OK : RPP_ERR_PROCESS;
}

static int stop(rpp_instance *in)
{
    if (!in)
        return RPP_ERR_ARG;
    in->detail[0] = '\0';
    if (!in->started)
        return fail(in, RPP_ERR_STATE, "stop before start", NULL);
    stop_stream(in);
    return RPP_OK;
}

static const char *error_detail(const rpp_instance *in)
{
    return in ? in->detail : "no instance";
}

static const void *extension(const rpp_descriptor *d, const char *id)
{
    (void)d;
    (void)id;
    return NULL;
}

static const rpp_descriptor descriptors[2] = {
    { sizeof(rpp_descriptor), RPP_ABI_MAJOR, RPP_ABI_MINOR, "reparam",
      "Retime by a velocity curve", "reparam", RP_VERSION_STRING,
      RPP_PROP_LENGTH_CHANGES | RPP_PROP_NEEDS_LENGTH,
      sizeof reparam_params / sizeof reparam_params[0], reparam_params, create, destroy,
      set_param, start, process, drain, output_length, reset, stop, error_detail,
      extension, drain64 },
    { sizeof(rpp_descriptor), RPP_ABI_MAJOR, RPP_ABI_MINOR, "speed", "Constant speed",
      "reparam", RP_VERSION_STRING, RPP_PROP_LENGTH_CHANGES,
      sizeof speed_params / sizeof speed_params[0], speed_params, create, destroy, set_param,
      start, process, drain, output_length, reset, stop, error_detail, extension, drain64 },
};

EXPORT const rpp_descriptor *reparam_plugin_descriptor(uint32_t index);

const rpp_descriptor *reparam_plugin_descriptor(uint32_t index)
{
    return index < 2 ? &descriptors[index] : NULL;
}
