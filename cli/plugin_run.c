/*
 * plugin_run.c - `reparam --plugin FILE[:LABEL]`: the same reader, writer
 * and safe output as the built-in path, with a plugin of
 * include/reparam_plugin.h in place of the library's stream.
 *
 * The command's own options set the plugin's parameters of the same
 * meaning when it has them: -v -> velocity (a file) or velocity_text or
 * speed (a number), -m -> mode, -q -> quality, --length -> length,
 * --keep-ends -> keep_ends, --curve smooth -> curve. --param ID=VALUE sets any parameter and comes
 * last, so it wins.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "plugin_host.h"

typedef struct session {
    rph_plugin plugin;
    const rpp_descriptor *d;
    rpp_instance *inst;
    const char *spec;
    const char *input_name;    /* for messages */
    int stalls;                /* process() calls in a row without progress */
    int doubles;               /* samples are double (ABI 1.1 agreed on it) */
} session;

#define STALL_LIMIT 3

static int param_fail(const session *s, const char *id, int rc)
{
    cli_error("%s: parameter %s: %s", s->spec, id,
              *s->d->error_detail(s->inst) ? s->d->error_detail(s->inst)
                                           : rc == RPP_ERR_PARAM ? "value not accepted"
                                                                 : "cannot be set");
    return -1;
}

/* Set parameter `id` from text, converting for number types. */
static int set_by_text(session *s, const char *id, const char *value, int must_exist)
{
    int k = rph_param_index(s->d, id), rc;
    const rpp_param *p;
    if (k < 0) {
        if (!must_exist)
            return 1;
        cli_error("%s: no parameter '%s'", s->spec, id);
        return -1;
    }
    p = &s->d->params[k];
    if (p->type == RPP_PARAM_NUMBER || p->type == RPP_PARAM_INTEGER) {
        char *end;
        double x = strtod(value, &end);
        if (end == value || *end) {
            cli_error("%s: parameter %s: '%s' is not a number", s->spec, id, value);
            return -1;
        }
        rc = s->d->set_param(s->inst, (uint32_t)k, x, NULL);
    } else {
        rc = s->d->set_param(s->inst, (uint32_t)k, 0, value);
    }
    return rc == RPP_OK ? 0 : param_fail(s, id, rc);
}

static int set_params(session *s, const plugin_args *a)
{
    struct stat sb;
    char num[64];
    int i;
    if (a->velocity) {
        char *end;
        double v = strtod(a->velocity, &end);
        int is_number = stat(a->velocity, &sb) != 0 && end != a->velocity && !*end;
        int rc = 1;
        if (!is_number) {
            rc = set_by_text(s, "velocity", a->velocity, 0);
        } else if (rph_param_index(s->d, "speed") >= 0) {
            rc = set_by_text(s, "speed", a->velocity, 1);
        } else if (rph_param_index(s->d, "velocity_text") >= 0) {
            char text[80];
            snprintf(text, sizeof text, "0f %.17g\n", v);
            rc = set_by_text(s, "velocity_text", text, 1);
        }
        if (rc < 0)
            return -1;
        if (rc > 0) {
            cli_error("%s: -v: the plugin has no velocity or speed parameter", s->spec);
            return -1;
        }
    }
    if (a->mode_set && set_by_text(s, "mode", a->mode == RP_MODE_PAPER    ? "paper"
                                              : a->mode == RP_MODE_OUTPUT ? "output"
                                                                          : "source",
                                   1) < 0)
        return -1;
    if (a->curve == RP_CURVE_SMOOTH && set_by_text(s, "curve", "smooth", 1) < 0)
        return -1;
    if (a->kernel_set && set_by_text(s, "quality", rp_kernel_name(a->kernel), 1) < 0)
        return -1;
    if (a->length >= 0) {
        snprintf(num, sizeof num, "%lld", a->length);
        if (set_by_text(s, "length", num, 1) < 0)
            return -1;
    }
    if (a->keep_ends && set_by_text(s, "keep_ends", "1", 1) < 0)
        return -1;
    for (i = 0; i < a->n_params; i++) {
        const char *eq = strchr(a->params[i], '=');
        char id[128];
        size_t len = (size_t)(eq - a->params[i]);
        if (len >= sizeof id) {
            cli_error("%s: no parameter '%.40s...'", s->spec, a->params[i]);
            return -1;
        }
        memcpy(id, a->params[i], len);
        id[len] = '\0';
        if (set_by_text(s, id, eq + 1, 1) < 0)
            return -1;
    }
    return 0;
}

/* The plugin's process() as the pump's processor, trusting none of its
 * counts. */
static int plugin_process(void *self, const void *in, size_t n, size_t *used, void *out,
                          size_t cap, size_t *made, int eof)
{
    session *s = self;
    rpp_process b;
    int rc;
    memset(&b, 0, sizeof b);
    b.struct_size = sizeof b;
    if (s->doubles) {
        b.in64 = in;
        b.out64 = out;
    } else {
        b.in = in;
        b.out = out;
    }
    b.in_frames = (uint64_t)n;
    b.out_capacity = (uint64_t)cap;
    b.end_of_input = eof;
    rc = s->d->process(s->inst, &b);
    if (rc < 0) {
        const char *detail = s->d->error_detail(s->inst);
        if (detail && *detail)
            cli_error("%s: %s: %s", s->spec, s->input_name, detail);
        else
            cli_error("%s: %s: process() failed with status %d and no detail", s->spec,
                      s->input_name, rc);
        return -1;
    }
    if (rc != RPP_OK && rc != RPP_END) {
        cli_error("%s: process() returned status %d, which the plugin ABI does not have",
                  s->spec, rc);
        return -1;
    }
    if (b.in_used > b.in_frames || b.out_made > b.out_capacity) {
        cli_error("%s: process() reports more than it was given", s->spec);
        return -1;
    }
    /* the pump calls with input or at the end of input: a call that takes
     * nothing and makes nothing would be made again forever */
    s->stalls = rc == RPP_OK && b.in_used == 0 && b.out_made == 0 ? s->stalls + 1 : 0;
    if (s->stalls >= STALL_LIMIT) {
        cli_error("%s: process() made no progress (it took no input and gave no output "
                  "%d times in a row)", s->spec, STALL_LIMIT);
        return -1;
    }
    *used = (size_t)b.in_used;
    *made = (size_t)b.out_made;
    return rc == RPP_END;
}

/* The pass through the plugin: doubles in and out where start() agreed on
 * them (ABI 1.1), else floats. */
static int pass(session *s, const plugin_args *a, reader *in, writer *w)
{
    processor p;
    p.process = plugin_process;
    p.self = s;
    p.in_double = p.out_double = s->doubles;
    s->input_name = in->name;
    s->stalls = 0;
    return pump(in, &p, w, a->block, a->progress, NULL, NULL);
}

int plugin_main(const plugin_args *a, reader *in, const char *output, const char *type,
                const sample_choice *want)
{
    session s;
    char err[1024];
    int code, result = -1, started = 0;
    rpp_format fi, fo;
    reader as_float;
    fmt_spec spec;
    outfile out;
    writer w;
    memset(&s, 0, sizeof s);
    s.spec = a->spec;
    if (rph_open(a->spec, &s.plugin, err, sizeof err) < 0) {
        cli_error("%s", err);
        reader_close(in);
        return -1;
    }
    s.d = s.plugin.desc;
    s.inst = s.d->create(s.d, &code);
    if (!s.inst) {
        cli_error("%s: create failed (%d)", a->spec, code);
        goto done;
    }
    if (set_params(&s, a) < 0)
        goto done;
    if (!(in->rate > 0)) {
        cli_error("%s: a plugin needs the sample rate: give --rate", in->name);
        goto done;
    }
    memset(&fi, 0, sizeof fi);
    memset(&fo, 0, sizeof fo);
    fi.struct_size = fo.struct_size = sizeof(rpp_format);
    fi.channels = (uint32_t)pump_channels(in);
    fi.rate = in->rate;
    fi.frames = in->frames;
    /* doubles where the data is double (ABI 1.1): a 1.0 plugin leaves the
     * answer at float, and the pump narrows for it */
    fi.sample_type = in->use_double ? RPP_SAMPLE_FLOAT64 : RPP_SAMPLE_FLOAT32;
    fo.sample_type = RPP_SAMPLE_FLOAT32;
    if (s.d->start(s.inst, &fi, &fo) != RPP_OK) {
        cli_error("%s: %s", a->spec, s.d->error_detail(s.inst));
        goto done;
    }
    started = 1;
    if (fo.sample_type != RPP_SAMPLE_FLOAT32 &&
        (fo.sample_type != RPP_SAMPLE_FLOAT64 || !fi.sample_type || !rph_has_drain64(s.d))) {
        cli_error("%s: start() answered sample type %u, which it was not asked for or "
                  "cannot drain (ABI 1.1 needs drain64 for doubles)", a->spec,
                  (unsigned)fo.sample_type);
        goto done;
    }
    s.doubles = fo.sample_type == RPP_SAMPLE_FLOAT64;
    if (fo.channels != fi.channels || fo.rate != fi.rate) {
        cli_error("%s: the plugin changes the channels or the rate; reparam cannot write that",
                  a->spec);
        goto done;
    }
    /* the writer sees the frames of the type agreed on */
    as_float = *in;
    as_float.use_double = s.doubles;
    if (output_format(output, type, in, &spec) < 0) {
        cli_error("%s: cannot tell the output format from the name: give -t TYPE", output);
        goto done;
    }
    if (output_choice(output, want, &spec) < 0)
        goto done;
    if (size_guard(output, &spec, &as_float, fo.frames,
                   a->force) < 0)
        goto done;
    if (!strcmp(output, "-") && isatty(STDOUT_FILENO)) {
        cli_error("stdout is a terminal: redirect it, or give an OUTPUT file");
        goto done;
    }
    if (outfile_open(&out, output) < 0)
        goto done;
    if (writer_open(&w, strcmp(output, "-") ? output : "stdout", out.fd, out.seekable, &spec,
                    &as_float, fo.frames) < 0) {
        outfile_discard(&out);
        goto done;
    }
    if (pass(&s, a, in, &w) < 0) {
        writer_discard(&w);
        outfile_discard(&out);
        goto done;
    }
    if (output_finish(&w, &out, NULL, 0) < 0)
        goto done;
    result = 0;
done:
    if (s.inst) {
        if (started)
            s.d->stop(s.inst);
        s.d->destroy(s.inst);
    }
    rph_close(&s.plugin);
    reader_close(in);
    return result;
}

int plugin_list(void)
{
    int n = rph_list(stdout);
    if (fflush(stdout) != 0)
        return -1;
    if (n == 0)
        cli_note("no plugins found on REPARAM_PLUGIN_PATH, ~/.reparam/plugins or the "
                 "install directory");
    return 0;
}
