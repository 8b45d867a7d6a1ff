/*
 * jobs_run.c - -j N: one run's output made by N threads (doc/DESIGN.md,
 * "Threads and ranges"). Output frame k is a function of k alone, so the
 * output is cut into chunks (at most JOB_BYTES, JOB_FRAMES_MAX frames),
 * chunk c made by thread c mod N with its own renderer over the spooled
 * input (rp_render_seek to the chunk's first frame; pread on one
 * descriptor is safe from many threads), and
 * the main thread hands the chunks on in order, through the pump's output
 * side (angles wrapped back, --tape, the finite clamp) to the writer, as
 * render_run does for one thread: the same bytes as -j 1.
 *
 * Memory: each thread has two chunk buffers (it makes the next while the
 * writer takes the last) and its renderer's window: at most
 * 2 x JOB_BYTES + the renderer's few hundred KiB a thread, whatever the
 * length.
 */
#define _POSIX_C_SOURCE 200809L
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

#define JOB_BYTES (1 << 20)     /* one chunk's samples, at most            */
#define JOB_FRAMES_MAX 16384    /* and at most this many frames            */

enum { SLOT_EMPTY, SLOT_BUSY, SLOT_FULL };

typedef struct job_slot {
    int state;
    int rc;            /* RP_OK, or the renderer's error                  */
    long long n;       /* frames in it                                    */
    void *buf;
} job_slot;

struct jobs;

typedef struct worker {
    pthread_t thread;
    int started;
    int index;
    rp_render *r;
    job_slot slot[2];
    struct jobs *J;
} worker;

typedef struct jobs {
    pthread_mutex_t mu;
    pthread_cond_t cv;
    int stop;          /* the writer failed: every thread ends            */
    int n;             /* threads                                         */
    long long k0, k1;  /* the output frames to make                       */
    long long chunk;   /* frames a chunk                                  */
    size_t frame_bytes;
    worker *w;
} jobs;

/* Frames [first, first + n) by renderer r into buf: RP_OK or an error. */
static int make_chunk(rp_render *r, long long first, long long n, char *buf, size_t fb)
{
    long long got = 0;
    int rc = rp_render_seek(r, first);
    while (rc >= 0 && got < n) {
        size_t made = 0;
        rc = rp_render_process(r, buf + (size_t)got * fb, (size_t)(n - got), &made);
        got += (long long)made;
        if (rc == RP_END && got < n)
            return RP_ERR_INTERNAL;   /* the length said more */
    }
    return rc < 0 ? rc : RP_OK;
}

/* One thread: its chunks c = index, index + n, ... each into the next of
 * its two slots once the writer has emptied it. */
static void *worker_main(void *arg)
{
    worker *w = arg;
    jobs *J = w->J;
    long long c;
    int j = 0;
    for (c = w->index;; c += J->n, j ^= 1) {
        long long first = J->k0 + c * J->chunk, n;
        job_slot *s = &w->slot[j];
        int rc;
        if (first >= J->k1)
            break;
        n = J->k1 - first < J->chunk ? J->k1 - first : J->chunk;
        pthread_mutex_lock(&J->mu);
        while (s->state != SLOT_EMPTY && !J->stop)
            pthread_cond_wait(&J->cv, &J->mu);
        if (J->stop) {
            pthread_mutex_unlock(&J->mu);
            break;
        }
        s->state = SLOT_BUSY;
        pthread_mutex_unlock(&J->mu);
        rc = make_chunk(w->r, first, n, s->buf, J->frame_bytes);
        pthread_mutex_lock(&J->mu);
        s->rc = rc;
        s->n = n;
        s->state = SLOT_FULL;
        pthread_cond_broadcast(&J->cv);
        pthread_mutex_unlock(&J->mu);
        if (rc != RP_OK)
            break;
    }
    return NULL;
}

static void jobs_stop(jobs *J)
{
    int i;
    pthread_mutex_lock(&J->mu);
    J->stop = 1;
    pthread_cond_broadcast(&J->cv);
    pthread_mutex_unlock(&J->mu);
    for (i = 0; i < J->n; i++)
        if (J->w[i].started)
            pthread_join(J->w[i].thread, NULL);
}

static void jobs_free(jobs *J)
{
    int i;
    for (i = 0; i < J->n; i++) {
        rp_render_free(J->w[i].r);
        free(J->w[i].slot[0].buf);
        free(J->w[i].slot[1].buf);
    }
    free(J->w);
    pthread_cond_destroy(&J->cv);
    pthread_mutex_destroy(&J->mu);
}

int render_jobs(reader *in, const rp_map *map, rp_kernel kernel, spool *sp, writer *w,
                long block, int progress, long long k0, long long k1, int threads,
                const pass_extras *x)
{
    jobs J;
    pump_bufs b;
    progress_bar bar;
    long long c, done = 0, M;
    int i, err, result = -1;
    memset(&J, 0, sizeof J);
    pthread_mutex_init(&J.mu, NULL);
    pthread_cond_init(&J.cv, NULL);
    J.frame_bytes = sp->frame_bytes;
    J.chunk = (long long)(JOB_BYTES / J.frame_bytes);
    if (J.chunk > JOB_FRAMES_MAX)
        J.chunk = JOB_FRAMES_MAX;
    if (J.chunk < 1)
        J.chunk = 1;
    J.w = calloc((size_t)threads, sizeof *J.w);
    if (!J.w) {
        cli_error("out of memory");
        jobs_free(&J);
        return -1;
    }
    J.n = threads;
    for (i = 0; i < threads; i++) {
        worker *wk = &J.w[i];
        wk->index = i;
        wk->J = &J;
        wk->r = rp_render_new(map, sp->frames, pump_channels(in), kernel,
                              sp->use_double ? RP_SAMPLE_DOUBLE : RP_SAMPLE_FLOAT, spool_read,
                              sp, &err);
        wk->slot[0].buf = malloc((size_t)J.chunk * J.frame_bytes);
        wk->slot[1].buf = malloc((size_t)J.chunk * J.frame_bytes);
        if (!wk->r) {
            cli_error("%s: %s", in->name, rp_strerror(err));
            jobs_free(&J);
            return -1;
        }
        if (!wk->slot[0].buf || !wk->slot[1].buf) {
            cli_error("out of memory");
            jobs_free(&J);
            return -1;
        }
    }
    M = rp_render_length(J.w[0].r);
    if (k1 < 0 || k1 > M)
        k1 = M;
    if (k0 > k1)
        k0 = k1;
    J.k0 = k0;
    J.k1 = k1;
    if (pump_bufs_init(&b, in, sp->use_double, sp->use_double, block, x) < 0) {
        jobs_free(&J);
        return -1;
    }
    b.emitted = k0;
    for (i = 0; i < threads; i++) {
        if (pthread_create(&J.w[i].thread, NULL, worker_main, &J.w[i]) != 0) {
            cli_error("cannot start thread %d of -j %d", i + 1, threads);
            goto done;
        }
        J.w[i].started = 1;
    }
    progress_start(&bar, progress, cli_quiet, k1 - k0);
    /* the chunks in order: chunk c from thread c mod n, its slot (c / n)
     * mod 2 */
    for (c = 0; k0 + c * J.chunk < k1; c++) {
        job_slot *s = &J.w[c % threads].slot[(c / threads) & 1];
        long long at;
        pthread_mutex_lock(&J.mu);
        while (s->state != SLOT_FULL)
            pthread_cond_wait(&J.cv, &J.mu);
        pthread_mutex_unlock(&J.mu);
        if (s->rc != RP_OK) {
            cli_error("%s: %s", in->name,
                      s->rc == RP_ERR_IO ? "the spooled input cannot be read back"
                                         : rp_strerror(s->rc));
            goto done;
        }
        for (at = 0; at < s->n; at += block) {
            long part = s->n - at < block ? (long)(s->n - at) : block;
            memcpy(b.obuf, (char *)s->buf + (size_t)at * J.frame_bytes,
                   (size_t)part * J.frame_bytes);
            if (pump_emit(in, &b, part, w) < 0)
                goto done;
        }
        done += s->n;
        progress_update(&bar, done);
        pthread_mutex_lock(&J.mu);
        s->state = SLOT_EMPTY;
        pthread_cond_broadcast(&J.cv);
        pthread_mutex_unlock(&J.mu);
    }
    progress_done(&bar, done);
    result = 0;
done:
    progress_end(&bar);
    jobs_stop(&J);
    pump_bufs_free(&b);
    jobs_free(&J);
    return result;
}
