/*
 * progress.c - a progress bar on stderr, for runs longer than a moment
 * when stderr is a terminal (or with --progress); never with --quiet.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <time.h>
#include <unistd.h>

#include "run.h"


static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

void progress_start(progress_bar *pg, int force, int quiet, long long total)
{
    pg->on = !quiet && force >= 0 && (force || isatty(STDERR_FILENO));
    pg->shown = 0;
    pg->total = total;
    pg->start = pg->last = now();
}

static void draw(progress_bar *pg, long long done, double t)
{
    pg->last = t;
    pg->shown = 1;
    if (pg->total > 0) {
        int i, fill = (int)(40.0 * (double)done / (double)pg->total);
        fputs("\rreparam: [", stderr);
        for (i = 0; i < 40; i++)
            fputc(i < fill ? '#' : '.', stderr);
        fprintf(stderr, "] %3d%% %6.1f s", (int)(100.0 * (double)done / (double)pg->total),
                t - pg->start);
    } else {
        fprintf(stderr, "\rreparam: %lld frames %6.1f s", done, t - pg->start);
    }
    fflush(stderr);
}

void progress_update(progress_bar *pg, long long done)
{
    double t;
    if (!pg->on)
        return;
    t = now();
    /* wait half a second before the first bar; redraw ten times a second */
    if (t - pg->start < 0.5 || t - pg->last < 0.1)
        return;
    draw(pg, done, t);
}

void progress_done(progress_bar *pg, long long done)
{
    /* a bar on the screen ends on what was done: 100 % */
    if (pg->on && pg->shown)
        draw(pg, pg->total > 0 ? pg->total : done, now());
}

void progress_end(progress_bar *pg)
{
    if (pg->on && pg->shown)
        fputs("\n", stderr);
    pg->shown = 0;
}
