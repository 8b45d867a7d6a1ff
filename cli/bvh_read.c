/*
 * bvh_read.c - a BVH input (doc/DESIGN.md, "BVH"): the library's clip
 * reader (rp_bvh, lib/bvh/) as one of the command line's readers. The
 * library reads the file through once, checking every row and learning the
 * formats and ranges, then gives the frames; this gives the run its
 * channels, names, number styles, joints and channel plan (held channels,
 * rotations as angles), and the clip to the BVH writer (bvh_write.c).
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"

typedef struct bvh_in {
    rp_bvh *clip;
    num_style *style;     /* each channel's numbers (reader.style)      */
    const char **names;   /* each channel's name (reader.names)         */
} bvh_in;

static void bvh_rclose(reader *r)
{
    bvh_in *b = r->impl;
    if (b) {
        rp_bvh_free(b->clip);
        free(b->style);
        free(b->names);
        free(b);
    }
    r->impl = NULL;
}

static long bvh_read(reader *r, void *out, long n)
{
    bvh_in *b = r->impl;
    long got = rp_bvh_read(b->clip, out, n);
    if (got < 0) {
        cli_error("%s", rp_bvh_error(b->clip));
        return -1;
    }
    return got;
}

int bvh_reader_open(reader *r, const char *path, const read_opts *o)
{
    bvh_in *b = calloc(1, sizeof *b);
    const int *joint_channels;
    const char *joint_axes;
    FILE *f;
    int c, rc;
    (void)o;   /* --rate and --time-column are refused by reader_open */
    if (!b || !(b->clip = rp_bvh_new())) {
        free(b);
        cli_error("out of memory");
        return -1;
    }
    r->impl = b;
    r->close = bvh_rclose;
    f = fopen(path, "rb");
    if (!f) {
        cli_error("%s: %s", r->name, cli_strerror(errno));
        goto fail;
    }
    rc = rp_bvh_open_file(b->clip, f, r->name);
    if (rc != RP_OK) {
        cli_error("%s", rp_bvh_error(b->clip));
        goto fail;
    }
    r->channels = rp_bvh_channels(b->clip);
    r->rate = rp_bvh_rate(b->clip);
    r->frames = rp_bvh_frames(b->clip);
    r->use_double = 1;
    r->int_bits = 0;
    r->fmt.kind = FMT_BVH;
    r->bvh = b->clip;
    r->read = bvh_read;
    /* the channels as the interface gives them: by joint and channel
     * name, each written in its own style, rotations in threes */
    b->style = malloc((size_t)r->channels * sizeof *b->style);
    b->names = malloc((size_t)r->channels * sizeof *b->names);
    r->plan = rp_channels_new(r->channels);
    if (!b->style || !b->names || !r->plan || rp_bvh_plan(b->clip, r->plan) != RP_OK) {
        cli_error("out of memory");
        goto fail;
    }
    for (c = 0; c < r->channels; c++) {
        rp_bvh_number_style(b->clip, c, &b->style[c].decimals, &b->style[c].exponent,
                            &b->style[c].sig);
        b->names[c] = rp_bvh_channel_name(b->clip, c);
    }
    r->style = b->style;
    r->names = b->names;
    r->joints = rp_bvh_joints(b->clip, &joint_channels, &joint_axes);
    r->joint_channels = joint_channels;
    r->joint_axes = joint_axes;
    return 0;
fail:
    bvh_rclose(r);
    rp_channels_free(r->plan);   /* reader_close frees it once open */
    r->plan = NULL;
    r->bvh = NULL;
    return -1;
}
