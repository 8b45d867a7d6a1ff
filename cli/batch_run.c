/*
 * batch_run.c - the batch form, reparam -o DIR INPUT...: each input into
 * DIR under its own name, the whole run's files checked against each
 * other before the first write, and a bad input failing alone. With -j N
 * the clips run side by side, min(N, clips) at once (doc/DESIGN.md,
 * "Threads and ranges").
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <pthread.h>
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

/* The clips of a batch over threads: each thread takes the next clip not
 * yet begun, so a long clip holds one thread while the others go on. */
typedef struct clip_pool {
    pthread_mutex_t mu;
    const options *o;   /* each clip's options: its share of -j, no bar */
    char *const *out;
    int next, done, failed;
    progress_bar bar;   /* clips done, of all */
} clip_pool;

static void *clip_worker(void *arg)
{
    clip_pool *P = arg;
    for (;;) {
        int i, rc;
        pthread_mutex_lock(&P->mu);
        i = P->next < P->o->n_inputs ? P->next++ : -1;
        pthread_mutex_unlock(&P->mu);
        if (i < 0)
            return NULL;
        rc = run_one(P->o, P->o->inputs[i], P->out[i]);
        pthread_mutex_lock(&P->mu);
        if (rc == 0)
            P->done++;
        else
            P->failed++;
        progress_update(&P->bar, P->done + P->failed);
        pthread_mutex_unlock(&P->mu);
    }
}

/* The clips, `threads` at once, each with `per` threads of its own. The
 * clips' counts into *done and *failed. */
static void run_clips(const options *o, char *const *out, int threads, int per, int *done,
                      int *failed)
{
    options each = *o;
    clip_pool P;
    pthread_t *t = calloc((size_t)threads, sizeof *t);
    int i, started = 0;
    each.jobs = per;
    each.progress = -1;
    memset(&P, 0, sizeof P);
    pthread_mutex_init(&P.mu, NULL);
    P.o = &each;
    P.out = out;
    progress_start(&P.bar, o->progress, cli_quiet, o->n_inputs);
    for (i = 0; t && i < threads; i++, started++)
        if (pthread_create(&t[i], NULL, clip_worker, &P) != 0)
            break;
    if (started == 0)
        clip_worker(&P);   /* no thread to be had: the clips in turn, here */
    for (i = 0; i < started; i++)
        pthread_join(t[i], NULL);
    progress_done(&P.bar, P.done + P.failed);
    progress_end(&P.bar);
    pthread_mutex_destroy(&P.mu);
    free(t);
    *done = P.done;
    *failed = P.failed;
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
    /* a folder that is not there yet is made (its parent must be): as
     * sox's and ffmpeg's users expect of an output name */
    if (stat(o->out_dir, &sb) != 0 && errno == ENOENT && mkdir(o->out_dir, 0777) != 0 &&
        errno != EEXIST) {
        cli_error("-o %s: cannot make the folder: %s", o->out_dir, cli_strerror(errno));
        goto end;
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
    if (o->jobs > 1 && o->n_inputs > 1) {
        /* clips side by side; a clip's own threads only where -j is more
         * than the clips */
        int threads = o->jobs < o->n_inputs ? o->jobs : o->n_inputs;
        run_clips(o, out, threads, o->jobs / threads, &done, &failed);
    } else {
        for (i = 0; i < o->n_inputs; i++) {
            if (run_one(o, o->inputs[i], out[i]) == 0)
                done++;
            else
                failed++;
        }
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
