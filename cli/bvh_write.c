/*
 * bvh_write.c - a BVH output: the library's clip writer (rp_bvh_write_*,
 * lib/bvh/bvh_write.c) over the input's clip (doc/DESIGN.md, "BVH"): the
 * input's hierarchy byte for byte, the Frames: count of the output, the
 * Frame Time line as written (or, with --out-rate, its time one over the
 * new rate), each value in its channel's own format. At v = 1 the output
 * is the input, byte for byte.
 *
 * The count comes before the frames: when the output length is not known
 * in advance (a plugin that does not say), the rows are spooled to an
 * unnamed temporary file and copied after the header at the end.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

typedef struct bvh_writer {
    FILE *f;               /* the output                                  */
    FILE *rows;            /* the spool when the count is not known, or f */
    const rp_bvh *clip;    /* the input's: the hierarchy, the formats     */
    long long announced;   /* the count written, -1 until the end        */
    long long k;           /* frames written                             */
    double out_rate;       /* --out-rate: the Frame Time is 1 / this     */
} bvh_writer;

static int bvh_write(writer *w, const void *buf, long n)
{
    bvh_writer *b = w->impl;
    /* a BVH input is read as doubles: its frames come as doubles */
    if (rp_bvh_write_frames(b->clip, b->rows, buf, n, b->k) != RP_OK) {
        cli_error("%s: %s", w->name, cli_strerror(errno));
        return -1;
    }
    b->k += n;
    return 0;
}

static void bvh_wfree(writer *w)
{
    bvh_writer *b = w->impl;
    if (b) {
        if (b->rows && b->rows != b->f)
            fclose(b->rows);
        free(b);
    }
    w->impl = NULL;
}

static int put_header(bvh_writer *b, long long frames)
{
    b->announced = frames;
    return rp_bvh_write_head(b->clip, b->f, frames, b->out_rate) == RP_OK ? 0 : -1;
}

static int bvh_finish(writer *w)
{
    bvh_writer *b = w->impl;
    int rc = 0;
    if (b->announced < 0) {
        char chunk[65536];
        size_t k;
        if (put_header(b, b->k) < 0 || fflush(b->rows) != 0 || fseek(b->rows, 0, SEEK_SET) != 0)
            rc = -1;
        while (rc == 0 && (k = fread(chunk, 1, sizeof chunk, b->rows)) > 0)
            if (fwrite(chunk, 1, k, b->f) != k)
                rc = -1;
        if (rc == 0 && ferror(b->rows))
            rc = -1;
        if (rc < 0)
            cli_error("%s: %s", w->name, cli_strerror(errno));
    } else if (b->k != b->announced) {
        cli_error("%s: %lld frames written, but its Frames: line says %lld", w->name, b->k,
                  b->announced);
        rc = -1;
    }
    if (rc == 0 && rp_bvh_write_tail(b->clip, b->f, b->k) != RP_OK) {
        cli_error("%s: %s", w->name, cli_strerror(errno));
        rc = -1;
    }
    if (b->rows != b->f)
        fclose(b->rows);
    b->rows = NULL;
    return rc;
}

int bvh_writer_open(writer *w, const char *name, int fd, const fmt_spec *spec,
                    const reader *in, long long frames)
{
    bvh_writer *b;
    if (!in->bvh) {
        cli_error("%s: BVH output needs a BVH input: the hierarchy comes from it", name);
        return -1;
    }
    b = calloc(1, sizeof *b);
    if (!b) {
        cli_error("out of memory");
        return -1;
    }
    b->clip = in->bvh;
    b->out_rate = spec->rate;
    b->announced = -1;
    b->f = fdopen(dup(fd), "w");
    if (!b->f) {
        cli_error("%s: %s", name, cli_strerror(errno));
        free(b);
        return -1;
    }
    w->impl = b;
    w->out = b->f;   /* closed by writer_finish, b->f a name for it */
    w->name = name;
    w->write = bvh_write;
    w->finish = bvh_finish;
    w->discard = bvh_wfree;
    if (frames >= 0) {
        b->rows = b->f;
        if (put_header(b, frames) < 0) {
            cli_error("%s: %s", name, cli_strerror(errno));
            bvh_wfree(w);
            return -1;
        }
    } else {
        b->rows = tmpfile();
        if (!b->rows) {
            cli_error("%s: cannot make a temporary file for the frames: %s", name,
                      cli_strerror(errno));
            bvh_wfree(w);
            return -1;
        }
    }
    return 0;
}
