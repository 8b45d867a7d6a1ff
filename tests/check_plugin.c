/*
 * check_plugin.c - plugins/reparam.so through the ABI of
 * include/reparam_plugin.h, and the loader of cli/plugin_host.c: discovery and
 * its checks, the refusal of broken plugins, bit-exactness against the
 * library, misuse, and the `speed` label.
 */
#define _POSIX_C_SOURCE 200809L
#include <dlfcn.h>
#include <stdlib.h>

#include "plugin_host.h"
#include "testutil.h"

static rph_plugin plug;

static const rpp_descriptor *open_label(const char *label)
{
    char spec[512], err[512];
    snprintf(spec, sizeof spec, "%s:%s", PLUGIN_FILE, label);
    ck_assert_msg(rph_open(spec, &plug, err, sizeof err) == 0, "%s", err);
    return plug.desc;
}

static int param(const rpp_descriptor *d, rpp_instance *in, const char *id, double x,
                 const char *text)
{
    int k = rph_param_index(d, id);
    ck_assert_msg(k >= 0, "no parameter %s", id);
    return d->set_param(in, (uint32_t)k, x, text);
}

/* ---- discovery ------------------------------------------------------------ */

START_TEST(discovery_every_index)
{
    void *h = dlopen(PLUGIN_FILE, RTLD_NOW | RTLD_LOCAL);
    void *sym;
    rpp_discovery_fn fn;
    const char *labels[2] = { "reparam", "speed" };
    uint32_t i, k, j;
    char err[256];
    ck_assert_msg(h != NULL, "%s", dlerror());
    sym = dlsym(h, RPP_DISCOVERY_SYMBOL);
    ck_assert(sym != NULL);
    memcpy(&fn, &sym, sizeof fn);
    for (i = 0; i < 2; i++) {
        const rpp_descriptor *d = fn(i);
        ck_assert(d != NULL);
        ck_assert_uint_eq(d->struct_size, sizeof(rpp_descriptor));
        ck_assert_uint_ge(d->struct_size, RPP_DESCRIPTOR_SIZE_1_0);
        ck_assert_uint_eq(d->abi_major, RPP_ABI_MAJOR);
        ck_assert_uint_le(d->abi_minor, RPP_ABI_MINOR);
        ck_assert_str_eq(d->label, labels[i]);
        ck_assert(d->name && *d->name && d->maker && *d->maker && d->version && *d->version);
        ck_assert(d->properties & RPP_PROP_LENGTH_CHANGES);
        ck_assert_int_eq(rph_check(d, err, sizeof err), 0);
        ck_assert(d->extension(d, "org.example.none") == NULL);
        ck_assert_uint_gt(d->param_count, 0);
        for (k = 0; k < d->param_count; k++) {
            const rpp_param *p = &d->params[k];
            const char *c;
            ck_assert_uint_eq(p->struct_size, sizeof(rpp_param));
            ck_assert(p->id && *p->id && p->name && *p->name && p->help && *p->help);
            for (c = p->id; *c; c++)
                ck_assert((*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9') || *c == '_');
            for (j = 0; j < k; j++)
                ck_assert_str_ne(p->id, d->params[j].id);
            ck_assert(p->type >= RPP_PARAM_NUMBER && p->type <= RPP_PARAM_PATH);
            if (p->type == RPP_PARAM_NUMBER || p->type == RPP_PARAM_INTEGER) {
                ck_assert(p->min <= p->default_number && p->default_number <= p->max);
            }
            if (p->type == RPP_PARAM_CHOICE) {
                int found = 0;
                ck_assert(p->choices && p->choices[0]);
                for (j = 0; p->choices[j]; j++)
                    found |= strcmp(p->choices[j], p->default_text) == 0;
                ck_assert_msg(found, "default of %s is not a choice", p->id);
            }
        }
    }
    ck_assert(fn(2) == NULL);
    ck_assert(fn(1000) == NULL);
    ck_assert(fn(UINT32_MAX) == NULL);
    dlclose(h);
}
END_TEST

static void refused(const char *spec, const char *want)
{
    char err[512];
    rph_plugin p;
    ck_assert_int_eq(rph_open(spec, &p, err, sizeof err), -1);
    ck_assert_msg(strstr(err, want) != NULL, "'%s' lacks '%s'", err, want);
    ck_assert(p.handle == NULL);
}

START_TEST(loader_refuses_broken_plugins)
{
    char want[128];
    snprintf(want, sizeof want, "descriptor is %u bytes; ABI 1.0 needs at least %u",
             (unsigned)(sizeof(uint32_t) + 2 * sizeof(uint16_t) + sizeof(char *)),
             (unsigned)RPP_DESCRIPTOR_SIZE_1_0);
    refused(BAD_DIR "/bad_major.so", "built for plugin ABI 0.9; this host takes 1.x");
    refused(BAD_DIR "/bad_major.so:old", "built for plugin ABI 0.9");
    refused(BAD_DIR "/bad_size.so", want);
    refused(BAD_DIR "/bad_size.so:short", want);
    refused(BAD_DIR "/no_symbol.so", "no function reparam_plugin_descriptor");
    refused(BAD_DIR "/nope.so", "no such plugin file");
    refused(PLUGIN_FILE ":nope", "no label 'nope' (it has: reparam, speed)");
    setenv("REPARAM_PLUGIN_PATH", "/nonexistent", 1);
    refused("reparam:speed", "not found on REPARAM_PLUGIN_PATH");
}
END_TEST

START_TEST(loader_search_path)
{
    char dir[512], err[512];
    rph_plugin p;
    const char *slash = strrchr(PLUGIN_FILE, '/');
    snprintf(dir, sizeof dir, "/nonexistent::%.*s", (int)(slash - PLUGIN_FILE), PLUGIN_FILE);
    setenv("REPARAM_PLUGIN_PATH", dir, 1);
    ck_assert_msg(rph_open("reparam.so:speed", &p, err, sizeof err) == 0, "%s", err);
    ck_assert_str_eq(p.desc->label, "speed");
    rph_close(&p);
    ck_assert_msg(rph_open("reparam", &p, err, sizeof err) == 0, "%s", err);
    ck_assert_str_eq(p.desc->label, "reparam");
    rph_close(&p);
}
END_TEST

/* ---- the output is the library's, bit for bit -------------------------------- */

#define CH 5
#define N 3000
static const char *RAMP = "0f 1\n300f 1\n700f 3\n1200f 3\n1500f 0.3\n2200f 0.3\n2600f 1.5\n";

static float *signal_in(void)
{
    float *x = malloc(N * CH * sizeof *x);
    uint64_t seed = 42;
    size_t i;
    for (i = 0; i < N * CH; i++)
        x[i] = (float)(sin(0.01 * (double)i) + 0.1 * (tu_uniform(&seed) - 0.5));
    return x;
}

/* Run the plugin over x with the given block sizes; returns frames made. */
static size_t run_plugin(const rpp_descriptor *d, rpp_instance *in, const float *x, size_t n,
                         float *out, size_t cap, size_t bin, size_t bout)
{
    size_t pos = 0, made = 0;
    int rc = RPP_OK;
    while (rc != RPP_END) {
        rpp_process b;
        memset(&b, 0, sizeof b);
        b.struct_size = sizeof b;
        b.in = x + pos * CH;
        b.in_frames = n - pos < bin ? n - pos : bin;
        b.end_of_input = pos + b.in_frames == n;
        b.out = out + made * CH;
        b.out_capacity = cap - made < bout ? cap - made : bout;
        rc = d->process(in, &b);
        ck_assert_msg(rc >= 0, "process: %s", d->error_detail(in));
        pos += b.in_used;
        made += b.out_made;
    }
    ck_assert_uint_eq(pos, n);
    return made;
}

START_TEST(plugin_equals_library)
{
    static const size_t sizes[3] = { 1, 7, 4096 };
    const rpp_descriptor *d = open_label("reparam");
    float *x = signal_in(), *want, *got;
    rp_map *map = tu_map(RAMP, RP_MODE_SOURCE, 100, N);
    size_t M = (size_t)rp_map_output_length(map, N), made, a, b;
    rpp_format fi = { sizeof(rpp_format), CH, 100, N, RPP_SAMPLE_FLOAT32 },
               fo = { sizeof(rpp_format), 0, 0, 0, RPP_SAMPLE_FLOAT32 };
    rpp_instance *in;
    int err;
    want = malloc(M * CH * sizeof *want);
    got = malloc((M + 8) * CH * sizeof *got);
    ck_assert_int_eq(rp_retime(map, CH, RP_KERNEL_CUBIC, x, N, want, M, &made), RP_OK);
    in = d->create(d, &err);
    ck_assert(in != NULL);
    ck_assert_int_eq(param(d, in, "velocity_text", 0, RAMP), RPP_OK);
    ck_assert_int_eq(d->output_length(in, N), (int64_t)M);
    ck_assert_int_eq(d->start(in, &fi, &fo), RPP_OK);
    ck_assert_int_eq(fo.frames, (int64_t)M);
    ck_assert_uint_eq(fo.channels, CH);
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++) {
            memset(got, 0, (M + 8) * CH * sizeof *got);
            ck_assert_int_eq(d->reset(in), RPP_OK);
            ck_assert_uint_eq(run_plugin(d, in, x, N, got, M + 8, sizes[a], sizes[b]), M);
            ck_assert_msg(memcmp(got, want, M * CH * sizeof *got) == 0,
                          "in blocks %zu, out blocks %zu differ", sizes[a], sizes[b]);
        }
    ck_assert_int_eq(d->stop(in), RPP_OK);
    /* the same through a velocity file, linear kernel, paper mode */
    rp_map_free(map);
    map = tu_map(NULL, RP_MODE_PAPER, 100, N);
    ck_assert_int_eq(rp_map_load_file(map, TEST_DATA "/good/fig3.vel"), RP_OK);
    M = (size_t)rp_map_output_length(map, N);
    free(want);
    want = malloc(M * CH * sizeof *want);
    free(got);
    got = malloc(M * CH * sizeof *got);
    ck_assert_int_eq(rp_retime(map, CH, RP_KERNEL_LINEAR, x, N, want, M, &made), RP_OK);
    ck_assert_int_eq(param(d, in, "velocity_text", 0, NULL), RPP_ERR_ARG);
    d->destroy(in);
    in = d->create(d, &err);
    ck_assert_int_eq(param(d, in, "velocity", 0, TEST_DATA "/good/fig3.vel"), RPP_OK);
    ck_assert_int_eq(param(d, in, "quality", 0, "linear"), RPP_OK);
    ck_assert_int_eq(param(d, in, "mode", 0, "paper"), RPP_OK);
    ck_assert_int_eq(d->start(in, &fi, &fo), RPP_OK);
    ck_assert_uint_eq(run_plugin(d, in, x, N, got, M, 7, 1), M);
    ck_assert(memcmp(got, want, M * CH * sizeof *got) == 0);
    d->destroy(in); /* destroy without stop frees the stream too */
    rp_map_free(map);
    free(x);
    free(want);
    free(got);
    rph_close(&plug);
}
END_TEST

/* Output mode and the smooth curve as parameters: the plugin keeps the
 * input until its end, then gives the renderer's output (rp_retime's),
 * in any blocks, again after reset; fo.frames is known where N is. */
START_TEST(output_mode_and_smooth_curve)
{
    static const char *REV = "0f 1\n200f 1\n200f -1\n350f -1\n350f 2\n";
    const rpp_descriptor *d = open_label("reparam");
    float *x = signal_in(), *want, *got;
    rp_map_config cfg;
    rp_map *map;
    size_t M, made, k;
    rpp_format fi = { sizeof(rpp_format), CH, 100, -1, RPP_SAMPLE_FLOAT32 },
               fo = { sizeof(rpp_format), 0, 0, 0, RPP_SAMPLE_FLOAT32 };
    rpp_instance *in;
    int err, c;
    for (c = 0; c < 2; c++) {
        rp_map_config_init(&cfg);
        cfg.mode = c ? RP_MODE_SOURCE : RP_MODE_OUTPUT;
        cfg.curve = c ? RP_CURVE_SMOOTH : RP_CURVE_LINEAR;
        cfg.rate = 100;
        cfg.frames = N;
        map = tu_map_cfg(&cfg, c ? RAMP : REV);
        M = (size_t)rp_map_output_length(map, N);
        want = malloc(M * CH * sizeof *want);
        got = malloc((M + 8) * CH * sizeof *got);
        ck_assert_int_eq(rp_retime(map, CH, RP_KERNEL_CUBIC, x, N, want, M, &made), RP_OK);
        in = d->create(d, &err);
        ck_assert_int_eq(param(d, in, "velocity_text", 0, c ? RAMP : REV), RPP_OK);
        ck_assert_int_eq(param(d, in, "quality", 0, "cubic"), RPP_OK);
        ck_assert_int_eq(param(d, in, c ? "curve" : "mode", 0, c ? "smooth" : "output"),
                         RPP_OK);
        ck_assert_int_eq(d->output_length(in, N), (int64_t)M);
        ck_assert_int_eq(d->start(in, &fi, &fo), RPP_OK); /* a host without the length */
        for (k = 0; k < 2; k++) {
            ck_assert_int_eq(d->reset(in), RPP_OK);
            memset(got, 0, (M + 8) * CH * sizeof *got);
            ck_assert_uint_eq(run_plugin(d, in, x, N, got, M + 8, k ? 7 : 4096, k ? 5 : 4096),
                              M);
            ck_assert(memcmp(got, want, M * CH * sizeof *got) == 0);
        }
        ck_assert_int_eq(d->stop(in), RPP_OK);
        d->destroy(in);
        free(want);
        free(got);
        rp_map_free(map);
    }
    in = d->create(d, &err);
    ck_assert_int_eq(param(d, in, "mode", 0, "backwards"), RPP_ERR_PARAM);
    ck_assert_int_eq(param(d, in, "curve", 0, "spline"), RPP_ERR_PARAM);
    ck_assert_int_eq(param(d, in, "mode", 0, "output"), RPP_OK);
    ck_assert_int_eq(param(d, in, "keep_ends", 1, NULL), RPP_OK);
    ck_assert_int_eq(param(d, in, "velocity_text", 0, REV), RPP_OK);
    fi.frames = N;
    ck_assert_int_eq(d->start(in, &fi, &fo), RPP_ERR_PARAM);
    ck_assert(strstr(d->error_detail(in), "keep_ends") != NULL);
    d->destroy(in);
    free(x);
    rph_close(&plug);
}
END_TEST

/* ABI 1.1: a host that asks for doubles gets them, and the same samples as
 * rp_retime_double; a host of 1.0 (a shorter rpp_format) gets floats. */
START_TEST(doubles_are_negotiated)
{
    const rpp_descriptor *d = open_label("reparam");
    rp_map *map = tu_map(RAMP, RP_MODE_SOURCE, 100, N);
    size_t M = (size_t)rp_map_output_length(map, N), made = 0, pos = 0, i;
    double *x = malloc(N * CH * sizeof *x), *want = malloc(M * CH * sizeof *want);
    double *got = calloc((M + 8) * CH, sizeof *got);
    rpp_format fi = { sizeof(rpp_format), CH, 100, N, RPP_SAMPLE_FLOAT64 },
               fo = { sizeof(rpp_format), 0, 0, 0, RPP_SAMPLE_FLOAT32 };
    rpp_instance *in;
    uint64_t m = 0;
    int err, rc = RPP_OK;
    for (i = 0; i < N * CH; i++)
        x[i] = sin(0.01 * (double)i) + 1e-12 * (double)i;   /* not a float's values */
    ck_assert_int_eq(rp_retime_double(map, CH, RP_KERNEL_CUBIC, x, N, want, M, &made), RP_OK);
    ck_assert(d->struct_size >= RPP_DESCRIPTOR_SIZE_1_1 && d->drain64 != NULL);
    in = d->create(d, &err);
    ck_assert_int_eq(param(d, in, "velocity_text", 0, RAMP), RPP_OK);
    ck_assert_int_eq(d->start(in, &fi, &fo), RPP_OK);
    ck_assert_uint_eq(fo.sample_type, RPP_SAMPLE_FLOAT64);
    made = 0;
    while (rc == RPP_OK && pos < N) {
        rpp_process b;
        memset(&b, 0, sizeof b);
        b.struct_size = sizeof b;
        b.in64 = x + pos * CH;
        b.in_frames = N - pos < 7 ? N - pos : 7;
        b.out64 = got + made * CH;
        b.out_capacity = 5;
        rc = d->process(in, &b);
        ck_assert_msg(rc >= 0, "process: %s", d->error_detail(in));
        pos += b.in_used;
        made += b.out_made;
    }
    /* the rest by drain64; drain (floats) is refused on this stream */
    ck_assert_int_eq(d->drain(in, (float *)got, 0, &m), RPP_ERR_ARG);
    while (rc != RPP_END) {
        rc = d->drain64(in, got + made * CH, 3, &m);
        ck_assert_msg(rc >= 0, "drain64: %s", d->error_detail(in));
        made += m;
    }
    ck_assert_uint_eq(made, M);
    ck_assert(memcmp(got, want, M * CH * sizeof *got) == 0);
    ck_assert_int_eq(d->stop(in), RPP_OK);
    /* a 1.0 host's format has no sample_type: floats, and fo's tail kept */
    fi.struct_size = fo.struct_size = RPP_FORMAT_SIZE_1_0;
    fo.sample_type = 77;
    ck_assert_int_eq(d->start(in, &fi, &fo), RPP_OK);
    ck_assert_uint_eq(fo.sample_type, 77);
    {
        rpp_process b;
        float fx[CH] = { 0 }, fy[4 * CH];
        memset(&b, 0, sizeof b);
        b.struct_size = RPP_PROCESS_SIZE_1_0;
        b.in = fx;
        b.in_frames = 1;
        b.out = fy;
        b.out_capacity = 4;
        ck_assert_int_ge(d->process(in, &b), 0);
    }
    d->destroy(in);
    rp_map_free(map);
    free(x);
    free(want);
    free(got);
    rph_close(&plug);
}
END_TEST

/* ---- misuse: codes and detail texts, never a crash ----------------------------- */

START_TEST(misuse)
{
    const rpp_descriptor *d = open_label("reparam");
    rpp_format fi = { sizeof(rpp_format), 2, 48000, 100, RPP_SAMPLE_FLOAT32 },
               fo = { sizeof(rpp_format), 0, 0, 0, RPP_SAMPLE_FLOAT32 };
    rpp_process b;
    float buf[64] = { 0 };
    uint64_t made = 9;
    rpp_instance *in;
    int err;
    d->destroy(NULL);
    ck_assert_int_eq(d->set_param(NULL, 0, 0, "x"), RPP_ERR_ARG);
    ck_assert_int_eq(d->start(NULL, &fi, &fo), RPP_ERR_ARG);
    ck_assert_int_eq(d->process(NULL, &b), RPP_ERR_ARG);
    ck_assert_int_eq(d->drain(NULL, buf, 1, &made), RPP_ERR_ARG);
    ck_assert_int_eq(d->reset(NULL), RPP_ERR_ARG);
    ck_assert_int_eq(d->stop(NULL), RPP_ERR_ARG);
    ck_assert_int_eq(d->output_length(NULL, 10), -1);
    ck_assert(d->error_detail(NULL) != NULL);

    in = d->create(d, &err);
    ck_assert(in != NULL);
    ck_assert_str_eq(d->error_detail(in), "");
    memset(&b, 0, sizeof b);
    b.struct_size = sizeof b;
    b.in = buf;
    b.in_frames = 4;
    b.out = buf + 8;
    b.out_capacity = 4;
    ck_assert_int_eq(d->process(in, &b), RPP_ERR_STATE);
    ck_assert_str_eq(d->error_detail(in), "process before start");
    ck_assert_int_eq(d->drain(in, buf, 4, &made), RPP_ERR_STATE);
    ck_assert_int_eq(d->reset(in), RPP_ERR_STATE);
    ck_assert_int_eq(d->stop(in), RPP_ERR_STATE);
    ck_assert_str_eq(d->error_detail(in), "stop before start");
    ck_assert_int_eq(d->set_param(in, 99, 0, "x"), RPP_ERR_ARG);
    ck_assert_int_eq(param(d, in, "mode", 0, "fast"), RPP_ERR_PARAM);
    ck_assert_str_eq(d->error_detail(in), "mode 'fast': use source, output or paper");
    ck_assert_int_eq(param(d, in, "mode", 0, NULL), RPP_ERR_ARG);
    ck_assert_int_eq(param(d, in, "length", 2.5, NULL), RPP_ERR_PARAM);
    ck_assert_str_eq(d->error_detail(in), "length 2.5: give a whole number of frames from 1 to "
                                          "2^53, or -1 for the length the speed gives");
    ck_assert_int_eq(param(d, in, "length", 0, NULL), RPP_ERR_PARAM);
    ck_assert_str_eq(d->error_detail(in), "length 0: an output of no frames; give 1 or more, "
                                          "or -1 for the length the speed gives");
    ck_assert_int_eq(param(d, in, "length", 9223372036854775807.0, NULL), RPP_ERR_PARAM);
    ck_assert_int_eq(param(d, in, "keep_ends", 3, NULL), RPP_ERR_PARAM);
    /* start without a velocity, then with a bad one */
    ck_assert_int_eq(d->start(in, &fi, &fo), RPP_ERR_PARAM);
    ck_assert_str_eq(d->error_detail(in), "velocity or velocity_text is required");
    ck_assert_int_eq(param(d, in, "velocity_text", 0, "0 1\n0.5 x\n"), RPP_OK);
    ck_assert_int_eq(d->start(in, &fi, &fo), RPP_ERR_PARAM);
    ck_assert_str_eq(d->error_detail(in), "velocity_text:2: velocity 'x' is not a number");
    ck_assert_int_eq(param(d, in, "velocity", 0, "/nonexistent.vel"), RPP_OK);
    ck_assert_int_eq(d->start(in, &fi, &fo), RPP_ERR_PARAM);
    ck_assert_str_eq(d->error_detail(in), "set velocity or velocity_text, not both");
    ck_assert_int_eq(d->start(in, NULL, &fo), RPP_ERR_ARG);
    ck_assert_int_eq(d->start(in, &fi, NULL), RPP_ERR_ARG);
    fi.channels = 0;
    d->destroy(in);
    in = d->create(d, &err);
    ck_assert_int_eq(param(d, in, "velocity_text", 0, "0 2\n"), RPP_OK);
    ck_assert_int_eq(d->start(in, &fi, &fo), RPP_ERR_FORMAT);
    fi.channels = 2;
    ck_assert_int_eq(param(d, in, "keep_ends", 1, NULL), RPP_OK);
    fi.frames = -1;
    ck_assert_int_eq(d->start(in, &fi, &fo), RPP_ERR_FORMAT);
    ck_assert_str_eq(d->error_detail(in), "keep_ends needs the input length (frames >= 0)");
    ck_assert_int_eq(param(d, in, "keep_ends", 0, NULL), RPP_OK);
    ck_assert_int_eq(d->start(in, &fi, &fo), RPP_OK);
    ck_assert_int_eq(fo.frames, -1);
    ck_assert_int_eq(d->start(in, &fi, &fo), RPP_ERR_STATE);
    ck_assert_int_eq(param(d, in, "mode", 0, "paper"), RPP_ERR_STATE);
    ck_assert_str_eq(d->error_detail(in), "parameters are set before start (or after stop)");
    ck_assert_int_eq(d->process(in, NULL), RPP_ERR_ARG);
    b.in = NULL;
    ck_assert_int_eq(d->process(in, &b), RPP_ERR_ARG);
    b.in = buf;
    b.end_of_input = 1;
    b.in_frames = 4;
    ck_assert_int_ge(d->process(in, &b), 0);
    ck_assert_uint_eq(b.in_used, 4);
    b.in_frames = 1;
    ck_assert_int_eq(d->process(in, &b), RPP_ERR_STATE);
    ck_assert(strstr(d->error_detail(in), "input after end_of_input") != NULL);
    ck_assert_int_eq(d->stop(in), RPP_OK);
    ck_assert_int_eq(param(d, in, "mode", 0, "paper"), RPP_OK);
    d->destroy(in);
    rph_close(&plug);
}
END_TEST

/* ---- speed ---------------------------------------------------------------- */

/* 1000 frames through `speed` = v: process in blocks of 64 frames with
 * room for 100, then drain to the end. Returns the frames produced. */
static size_t speed_frames(const rpp_descriptor *d, double v, int64_t *hint, int64_t *fo_frames)
{
    rpp_format fi = { sizeof(rpp_format), 3, 120, 1000, RPP_SAMPLE_FLOAT32 },
               fo = { sizeof(rpp_format), 0, 0, 0, RPP_SAMPLE_FLOAT32 };
    float *x = calloc(1000 * 3, sizeof *x), *out = malloc(4000 * 3 * sizeof *out);
    rpp_instance *in;
    size_t made = 0, pos = 0;
    uint64_t got = 0;
    int err, rc;
    in = d->create(d, &err);
    ck_assert_int_eq(param(d, in, "speed", v, NULL), RPP_OK);
    *hint = d->output_length(in, 1000);
    ck_assert_int_eq(d->start(in, &fi, &fo), RPP_OK);
    *fo_frames = fo.frames;
    while (pos < 1000) {
        rpp_process b;
        memset(&b, 0, sizeof b);
        b.struct_size = sizeof b;
        b.in = x + pos * 3;
        b.in_frames = 1000 - pos < 64 ? 1000 - pos : 64;
        b.out = out + made * 3;
        b.out_capacity = 100;
        ck_assert_int_ge(d->process(in, &b), 0);
        pos += b.in_used;
        made += b.out_made;
    }
    do {
        rc = d->drain(in, out + made * 3, 100, &got);
        ck_assert_int_ge(rc, 0);
        made += got;
    } while (rc != RPP_END);
    ck_assert_int_eq(d->drain(in, out, 100, &got), RPP_END);
    ck_assert_uint_eq(got, 0);
    d->destroy(in);
    free(x);
    free(out);
    return made;
}

START_TEST(speed_lengths_and_bad_values)
{
    const rpp_descriptor *d = open_label("speed");
    rpp_format fi = { sizeof(rpp_format), 1, 120, 10, RPP_SAMPLE_FLOAT32 },
               fo = { sizeof(rpp_format), 0, 0, 0, RPP_SAMPLE_FLOAT32 };
    int64_t hint, fo_frames;
    rpp_instance *in;
    int err;
    ck_assert(d->params[0].flags & RPP_PARAM_REQUIRED);
    /* 1000 frames at 2x: floor(500 + 1/2) = 500; at 0.5x: 2000 */
    ck_assert_uint_eq(speed_frames(d, 2, &hint, &fo_frames), 500);
    ck_assert_int_eq(hint, 500);
    ck_assert_int_eq(fo_frames, 500);
    ck_assert_uint_eq(speed_frames(d, 0.5, &hint, &fo_frames), 2000);
    ck_assert_int_eq(hint, 2000);
    ck_assert_int_eq(fo_frames, 2000);
    in = d->create(d, &err);
    ck_assert_int_eq(d->start(in, &fi, &fo), RPP_ERR_PARAM);
    ck_assert_str_eq(d->error_detail(in), "speed is required");
    ck_assert_int_eq(param(d, in, "speed", 0, NULL), RPP_ERR_PARAM);
    ck_assert_str_eq(d->error_detail(in), "speed 0 is outside [1e-6, 1e6]");
    ck_assert_int_eq(param(d, in, "speed", 2e6, NULL), RPP_ERR_PARAM);
    ck_assert_int_eq(param(d, in, "speed", NAN, NULL), RPP_ERR_PARAM);
    ck_assert_int_eq(param(d, in, "quality", 0, "sinc-fast"), RPP_ERR_PARAM);
    {
        /* the names of the library's list, then auto */
        char want[512] = "quality 'sinc-fast': use ";
        size_t i;
        for (i = 0; i < rp_kernel_count(); i++) {
            rp_kernel_info k;
            ck_assert_int_eq(rp_kernel_info_at(i, &k), RP_OK);
            if (i > 0)
                strcat(want, ", ");
            strcat(want, k.name);
        }
        strcat(want, " or auto");
        ck_assert_str_eq(d->error_detail(in), want);
    }
    d->destroy(in);
    rph_close(&plug);
}
END_TEST

int main(void)
{
    const tu_test tests[] = {
        { discovery_every_index, 0 },
        { loader_refuses_broken_plugins, 0 },
        { loader_search_path, 0 },
        { plugin_equals_library, 0 },
        { doubles_are_negotiated, 0 },
        { output_mode_and_smooth_curve, 0 },
        { misuse, 0 },
        { speed_lengths_and_bad_values, 0 }
    };
    return tu_main("plugin", 120, TU_TESTS(tests));
}
