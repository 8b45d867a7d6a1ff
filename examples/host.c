/*
 * host.c - a complete host of include/reparam_plugin.h: load a plugin by
 * path, set its parameters from the command line, run it over a WAV file.
 *
 *   host PLUGIN.so[:LABEL] IN.wav OUT.wav [ID=VALUE...]
 *   host build/plugins/reparam.so:speed in.wav out.wav speed=0.5
 *
 * Build: cc -std=c99 host.c -o host $(pkg-config --cflags --libs sndfile) -ldl
 * It needs only the ABI header and libsndfile, not libreparam.
 */
#define _POSIX_C_SOURCE 200809L
#include <dlfcn.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sndfile.h>

#include "reparam_plugin.h"

#define BLOCK 4096

static int die(const char *what, const char *detail)
{
    fprintf(stderr, "host: %s%s%s\n", what, detail ? ": " : "", detail ? detail : "");
    return 1;
}

int main(int argc, char **argv)
{
    char path[4096], *label;
    void *lib, *sym;
    rpp_discovery_fn discover;
    const rpp_descriptor *d = NULL;
    rpp_instance *inst;
    rpp_format fi = { sizeof(rpp_format), 0, 0, 0, RPP_SAMPLE_FLOAT32 },
               fo = { sizeof(rpp_format), 0, 0, 0, RPP_SAMPLE_FLOAT32 };
    SF_INFO info;
    SNDFILE *in, *out;
    float *ibuf, *obuf;
    sf_count_t have = 0, at = 0;
    int i, k, rc = RPP_OK, eof = 0;
    uint32_t n;

    if (argc < 4)
        return die("usage: host PLUGIN.so[:LABEL] IN.wav OUT.wav [ID=VALUE...]", NULL);
    /* 1. open the file and find the descriptor: index 0, 1, ... to NULL */
    snprintf(path, sizeof path, "%s", argv[1]);
    label = strrchr(path, ':');
    if (label)
        *label++ = '\0';
    if (!(lib = dlopen(path, RTLD_NOW | RTLD_LOCAL)))
        return die("dlopen", dlerror());
    if (!(sym = dlsym(lib, RPP_DISCOVERY_SYMBOL)))
        return die(path, "not a reparam plugin");
    memcpy(&discover, &sym, sizeof discover);
    for (n = 0; (d = discover(n)) != NULL; n++) {
        /* 2. check the size and the version before reading anything else */
        if (d->struct_size < RPP_DESCRIPTOR_SIZE_1_0 || d->abi_major != RPP_ABI_MAJOR)
            return die(path, "built for another plugin ABI");
        if (!label || strcmp(d->label, label) == 0)
            break;
    }
    if (!d)
        return die(path, "no such label");
    /* 3. an instance, and its parameters from ID=VALUE arguments */
    if (!(inst = d->create(d, &rc)))
        return die("create", "out of memory");
    for (i = 4; i < argc; i++) {
        char *eq = strchr(argv[i], '=');
        for (k = 0; eq && k < (int)d->param_count; k++)
            if (strlen(d->params[k].id) == (size_t)(eq - argv[i]) &&
                strncmp(d->params[k].id, argv[i], (size_t)(eq - argv[i])) == 0)
                break;
        if (!eq || k == (int)d->param_count)
            return die("no such parameter", argv[i]);
        if (d->params[k].type == RPP_PARAM_NUMBER || d->params[k].type == RPP_PARAM_INTEGER) {
            /* the whole value a number (0.5junk is not 0.5, abc not 0); an
             * integer as written, which a double holds to 2^53 */
            char *end;
            double v;
            errno = 0;
            v = strtod(eq + 1, &end);
            if (end == eq + 1 || *end || errno == ERANGE)
                return die(argv[i], "not a number");
            if (d->params[k].type == RPP_PARAM_INTEGER && (v != floor(v) || fabs(v) > 9007199254740992.0))
                return die(argv[i], "not a whole number up to 2^53");
            rc = d->set_param(inst, (uint32_t)k, v, NULL);
        } else
            rc = d->set_param(inst, (uint32_t)k, 0, eq + 1);
        if (rc != RPP_OK)
            return die(argv[i], d->error_detail(inst));
    }
    /* 4. start with the input's format; the plugin says the output's */
    memset(&info, 0, sizeof info);
    if (!(in = sf_open(argv[2], SFM_READ, &info)))
        return die(argv[2], sf_strerror(NULL));
    fi.channels = (uint32_t)info.channels;
    fi.rate = info.samplerate;
    fi.frames = info.frames;
    if (d->start(inst, &fi, &fo) != RPP_OK)
        return die("start", d->error_detail(inst));
    info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
    if (!(out = sf_open(argv[3], SFM_WRITE, &info)))
        return die(argv[3], sf_strerror(NULL));
    ibuf = malloc(BLOCK * sizeof(float) * fi.channels);
    obuf = malloc(BLOCK * sizeof(float) * fi.channels);
    if (!ibuf || !obuf)
        return die("out of memory", NULL);
    /* 5. process: each call consumes some input and produces some output,
     * their counts independent; end_of_input after the last frame */
    while (rc != RPP_END) {
        rpp_process b = { sizeof(rpp_process), 0, NULL, 0, 0, NULL, 0, 0, NULL, NULL };
        if (at == have && !eof) {
            have = sf_readf_float(in, ibuf, BLOCK);
            at = 0;
            eof = have == 0;
        }
        b.in = ibuf + at * fi.channels;
        b.in_frames = (uint64_t)(have - at);
        b.out = obuf;
        b.out_capacity = BLOCK;
        b.end_of_input = eof;
        if ((rc = d->process(inst, &b)) < 0)
            return die("process", d->error_detail(inst));
        at += (sf_count_t)b.in_used;
        if (sf_writef_float(out, obuf, (sf_count_t)b.out_made) != (sf_count_t)b.out_made)
            return die(argv[3], sf_strerror(out));
    }
    /* 6. stop, destroy, close */
    d->stop(inst);
    d->destroy(inst);
    sf_close(in);
    if (sf_close(out) != 0)
        return die(argv[3], "close failed");
    free(ibuf);
    free(obuf);
    printf("%s: %lld frames in, %lld out\n", argv[3], (long long)fi.frames,
           (long long)fo.frames);
    dlclose(lib);
    return 0;
}
