/*
 * two_stage_impl.h - what the three files of the two stages share
 * (two_stage.c: the widths, the geometry, making and freeing;
 * two_stage_a.c: stage A's designs and blocks; two_stage_b.c: stage B and
 * the loop). doc/DESIGN.md, "Two stages". Private to them.
 */
#ifndef RPI_TWO_STAGE_IMPL_H
#define RPI_TWO_STAGE_IMPL_H

#include <math.h>
#include <stddef.h>

#include "kernel.h"
#include "stream_impl.h"
#include "two_stage.h"

#define GRID_STEP 1.03  /* the blends' grid: w a factor of 1.03 apart      */
#define SLOTS 3         /* filters with blocks: the two of a blend, one more */
#define DESIGNS 16      /* designs kept: a ramp comes back to its widths   */
#define MAX_FLAT 64     /* the map's constant widths that get their own   */
#define STEEP_OUTPUTS 128 /* fewer outputs a grid cell: the sum over K     */

/* Where z of a filter of width w lives. */
typedef struct geo {
    int up, dec;        /* z at up / dec samples an input frame           */
    double inv_lz;      /* 1 / lz, for the block of a z sample (block_of)  */
    long long m;        /* the taps' half-length, at up samples a frame   */
    long long mh;       /* m padded: the block's first output is at mh     */
    size_t f_in, f_f;   /* FFT points: the input block; at the filter's rate */
    long long lz;       /* z samples a block                              */
} geo;

/* One design: a width's geometry and its taps' spectrum over f_f points,
 * times 2 / f_f. */
typedef struct design {
    double w;           /* 0 while empty                                   */
    geo g;
    double *h_re, *h_im;
    unsigned long stamp;
} design;

typedef struct filt {
    double w;           /* its width; 0 while empty                       */
    geo g;
    const double *h_re, *h_im; /* its design's spectrum                   */
    long long blk[2];   /* the blocks held                                */
    double *z[2];       /* their z, lz frames of ch values                */
    unsigned long stamp;
} filt;

struct rpi_two {
    const kernel *k;
    const rpi_two_design *d;
    int ch;
    double w_top;       /* the widest width the map asks of the two stages */
    double *grid;       /* 1 = grid[0] < ... = w_top                      */
    size_t ngrid;
    double flat[MAX_FLAT];
    size_t nflat;
    filt slot[SLOTS];
    size_t nslot;
    design des[DESIGNS];
    size_t ndes;
    size_t f_max;       /* the largest FFT, the work arrays' points        */
    long long lz_max, reach, width;
    double *tw_re, *tw_im; /* exp(-2 pi i j / f_max), j < f_max           */
    double *ar, *ai, *br, *bi;
    double *taps;       /* one design's taps                               */
    double *rows;       /* an output's taps' rows, where two blocks hold them */
    unsigned long clock;
    /* the geometries of the widths last asked (a ramp asks a few, a
     * constant speed one): computing one is a design's length */
    double gw[4];
    geo gc[4];
    unsigned gnext;
};

#define NO_BLOCK (-(1LL << 62))

/* The geometry of a filter of width w (its FFT sizes, taps, blocks). */
void rpi_two_geo_of(const rpi_two *t, double w, geo *g);

/* floor(m / lz) without a division: the reciprocal's guess, corrected. */
static inline long long block_of(const geo *g, long long m)
{
    long long b = (long long)floor((double)m * g->inv_lz);
    if (b * g->lz > m)
        b--;
    else if ((b + 1) * g->lz <= m)
        b++;
    return b;
}

/* The first input frame of block b. */
static inline long long block_start(const geo *g, long long b)
{
    /* exact: even on the 2x grid (rpi_two_geo_of); by 2 a shift, not a division */
    long long q = b * g->lz * g->dec - g->mh;
    return g->up == 2 ? q / 2 : q;
}

/* stage A (two_stage_a.c). The slot of filter w, given its design if no
 * slot has it (never `keep`, the other filter of the output): its blocks
 * start anew. */
filt *rpi_two_slot_of(const rp_stream *st, double w, const filt *keep);
/* z of block b of slot s (lz frames of ch values), made if neither of its
 * two held blocks is it; never gives way block `keep` (NO_BLOCK: none). */
const double *rpi_two_block(const rp_stream *st, filt *s, long long b, long long keep);

#endif
