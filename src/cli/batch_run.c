/*
 * batch_run.c - the batch form, reparam -o DIR INPUT...: each input into
 * DIR under its own name, the whole run's files checked against each
 * other before the first write, and a bad input failing alone.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "options.h"

/* The output of one input of a batch: DIR/NAME, with -t TYPE's extension
 * in place of NAME's. malloc'd, or NULL when out of memory. */
static char *batch_output(const options *o, const char *input)
{
    const char *base = strrchr(input, '/'), *dot;
    size_t n, stem;
    char *out;
    base = base ? base + 1 : input;
    dot = strrchr(base, '.');
    stem = o->type && dot && dot != base ? (size_t)(dot - base) : strlen(base);
    n = strlen(o->out_dir) + 1 + stem + (o->type ? 1 + strlen(o->type) : 0) + 1;
    out = malloc(n);
    if (!out)
        return NULL;
    if (o->type)
        snprintf(out, n, "%s/%.*s.%s", o->out_dir, (int)stem, base, o->type);
    else
        snprintf(out, n, "%s/%s", o->out_dir, base);
    return out;
}

/* Every file the whole batch reads and writes, checked before its first
 * write: one clip's output (or retimed companion) may be, through a link,
 * another clip's input, which a check of each clip alone cannot see.
 * 0, or -1 after a message. */
static int check_batch_files(const options *o, char *const *out)
{
    size_t per = 2 + 2 * (size_t)o->n_companions, n = 0;
    file_use *u = calloc((size_t)o->n_inputs * per + 1, sizeof *u);
    char **names = calloc((size_t)o->n_inputs * 2 * (size_t)o->n_companions + 1, sizeof *names);
    size_t nn = 0;
    int i, c, rc = -1;
    if (!u || !names) {
        cli_error("out of memory");
        goto end;
    }
    if (o->velocity)
        u[n].path = o->velocity, u[n].what = "velocity file", u[n++].writes = 0;
    for (i = 0; i < o->n_inputs; i++) {
        u[n].path = o->inputs[i], u[n].what = "input", u[n++].writes = 0;
        u[n].path = out[i], u[n].what = "output", u[n++].writes = 1;
        for (c = 0; c < o->n_companions; c++) {
            char *ci = companion_name(o->companions[c].in, o->inputs[i]);
            char *co = companion_name(o->companions[c].out, o->inputs[i]);
            names[nn++] = ci;
            names[nn++] = co;
            if (!ci || !co) {
                cli_error("out of memory");
                goto end;
            }
            u[n].path = ci, u[n].what = "label or times file", u[n++].writes = 0;
            u[n].path = co, u[n].what = "retimed label or times file", u[n++].writes = 1;
        }
    }
    rc = files_distinct(u, n);
end:
    while (names && nn > 0)
        free(names[--nn]);
    free(names);
    free(u);
    return rc;
}

/* reparam -o DIR INPUT...: each input on its own, into DIR; a bad one is
 * reported and the others still run. 0 when all were done. */
int batch(const options *o)
{
    struct stat sb;
    char **out = calloc((size_t)o->n_inputs, sizeof *out);
    int i, k, failed = 0, done = 0, rc = EXIT_RUN;
    if (!out) {
        cli_error("out of memory");
        return EXIT_RUN;
    }
    if (stat(o->out_dir, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
        cli_error("-o %s: %s", o->out_dir,
                  stat(o->out_dir, &sb) != 0 ? cli_strerror(errno) : "not a directory");
        goto end;
    }
    for (i = 0; i < o->n_inputs; i++) {
        if (!(out[i] = batch_output(o, o->inputs[i]))) {
            cli_error("out of memory");
            goto end;
        }
        /* two inputs of one name would write one file twice */
        for (k = 0; k < i; k++)
            if (!strcmp(out[k], out[i])) {
                cli_error("%s and %s would both be written to %s: nothing done",
                          o->inputs[k], o->inputs[i], out[i]);
                goto end;
            }
    }
    if (check_batch_files(o, out) < 0) {
        cli_error("nothing done");
        goto end;
    }
    for (i = 0; i < o->n_inputs; i++) {
        if (run_one(o, o->inputs[i], out[i]) == 0)
            done++;
        else
            failed++;
    }
    if (failed || !cli_quiet)
        fprintf(stderr, "reparam: %d done, %d failed\n", done, failed);
    rc = failed ? EXIT_RUN : 0;
end:
    for (i = 0; i < o->n_inputs; i++)
        free(out[i]);
    free(out);
    return rc;
}

