/*
 * bvh_clip.c - the rp_bvh clip object (doc/DESIGN.md, "BVH"): making and
 * freeing it, what the reader (bvh_read.c) learned as accessors, the
 * joints whose rotation is three channels, and the clip's channel plan
 * (held channels, angles with their range).
 */
#include <stdlib.h>
#include <string.h>

#include "bvh.h"

static void meta_free(bvh_meta *m)
{
    int c;
    free(m->head);
    free(m->mid);
    free(m->sep);
    free(m->row_end);
    free(m->tail);
    if (m->names)
        for (c = 0; c < m->channels; c++)
            free(m->names[c]);
    free(m->names);
    free(m->rot);
    free(m->style);
    free(m->digits);
    free(m->keep);
    free(m->neg_zero);
    free(m->triple);
    free(m->axes);
}

/* The joints whose rotation is three channels, for --rotations quat. */
int bvh_triples_of(bvh_meta *m, const bvh_hier *h)
{
    int c, j, n = 0;
    m->triple = calloc((size_t)h->channels + 1, sizeof *m->triple);
    m->axes = calloc((size_t)h->channels + 1, 1);
    if (!m->triple || !m->axes)
        return -1;
    for (j = 0, c = 0; j < h->joints; j++) {
        int at[3], k = 0;
        for (; c < h->channels && h->joint_of[c] == j; c++)
            if (m->rot[c] && k < 3)
                at[k++] = c;
            else if (m->rot[c])
                k = 4;
        if (k != 3)
            continue;
        for (k = 0; k < 3; k++) {
            m->triple[3 * n + k] = at[k];
            m->axes[3 * n + k] = m->rot[at[k]];
        }
        n++;
    }
    m->triples = n;
    return 0;
}

rp_bvh *rp_bvh_new(void)
{
    return calloc(1, sizeof(rp_bvh));
}

void bvh_clip_clear(rp_bvh *b)
{
    if (b->s.f)
        fclose(b->s.f);
    meta_free(&b->meta);
    free(b->first);
    free(b->varies);
    free(b->lo);
    free(b->hi);
    free(b->tok.p);
    free(b->name);
    memset(b, 0, sizeof *b);
}

/* bvh_clip_clear, the failure's message kept for rp_bvh_error. */
void bvh_clip_keep_message(rp_bvh *b)
{
    char msg[BVH_MSG];
    memcpy(msg, b->msg, sizeof msg);
    bvh_clip_clear(b);
    memcpy(b->msg, msg, sizeof msg);
}

void rp_bvh_free(rp_bvh *b)
{
    if (!b)
        return;
    bvh_clip_clear(b);
    free(b);
}

const char *rp_bvh_error(const rp_bvh *b)
{
    return b ? b->msg : "no clip";
}

int rp_bvh_channels(const rp_bvh *b)
{
    return b && b->opened ? b->meta.channels : RP_ERR_ARG;
}

long long rp_bvh_frames(const rp_bvh *b)
{
    return b && b->opened ? b->frames : RP_ERR_ARG;
}

double rp_bvh_rate(const rp_bvh *b)
{
    return b && b->opened ? b->rate : 0;
}

const char *rp_bvh_channel_name(const rp_bvh *b, int c)
{
    return b && b->opened && c >= 0 && c < b->meta.channels ? b->meta.names[c] : NULL;
}

int rp_bvh_channel_axis(const rp_bvh *b, int c)
{
    if (!b || !b->opened || c < 0 || c >= b->meta.channels)
        return RP_ERR_ARG;
    return b->meta.rot[c];
}

int rp_bvh_number_style(const rp_bvh *b, int c, int *decimals, int *exponent, int *sig)
{
    char st;
    int d;
    if (!b || !b->opened || c < 0 || c >= b->meta.channels || !decimals || !exponent || !sig)
        return RP_ERR_ARG;
    st = b->meta.style[c];
    d = b->meta.digits[c];
    *decimals = d;
    *exponent = st == 'E' || st == 'G' ? 2 : st == 'e' || st == 'g';
    *sig = st == 'e' || st == 'E' ? d + 1 : d;
    return RP_OK;
}

int rp_bvh_joints(const rp_bvh *b, const int **channels, const char **axes)
{
    if (!b || !b->opened || !channels || !axes)
        return RP_ERR_ARG;
    *channels = b->meta.triple;
    *axes = b->meta.axes;
    return b->meta.triples;
}

int rp_bvh_plan(const rp_bvh *b, rp_channels *plan)
{
    int c, rc = RP_OK;
    if (!b || !b->opened || !plan)
        return RP_ERR_ARG;
    for (c = 0; c < b->meta.channels && rc == RP_OK; c++) {
        if (!b->varies[c])
            rc = rp_channels_set_held(plan, c, b->first[c]);
        else if (b->meta.rot[c])
            rc = rp_channels_set_angle(plan, c, 360.0, b->lo[c], b->hi[c]);
    }
    return rc;
}
