/*
 * two_stage_a.c - stage A of the two stages (doc/DESIGN.md, "Two stages";
 * two_stage.c has the whole picture): a width's design (its taps'
 * spectrum), the slots that hold a filter's last two blocks, and a block
 * of z made by overlap-save FFT from the input frames at its absolute
 * place, a channel at a time through real transforms.
 */
#include <stdlib.h>
#include <string.h>

#include "simd.h"
#include "two_stage_impl.h"

/* ---- stage A ------------------------------------------------------------ */

static double *fft(const rp_stream *st, size_t n, int inverse, double *re, double *im,
                   double *wre, double *wim)
{
    const rpi_two *t = st->two;
    return rpi_simd_row(st->simd)->fft(n, inverse, re, im, wre, wim, t->tw_re, t->tw_im,
                                       t->f_max);
}

/* The design of width w: kept, or made in the place least lately used. */
static const design *design_of(const rp_stream *st, double w)
{
    rpi_two *t = st->two;
    design *d = NULL;
    size_t i, n, f;
    long long m, j;
    double *r;
    for (i = 0; i < t->ndes; i++)
        if (t->des[i].w == w) {
            t->des[i].stamp = ++t->clock;
            return &t->des[i];
        }
    for (i = 0; i < t->ndes; i++) {
        design *c = &t->des[i];
        if (!d || c->w == 0.0 || (d->w != 0.0 && c->stamp < d->stamp))
            d = c;
    }
    rpi_two_geo_of(t, w, &d->g);
    f = d->g.f_f;
    m = rpi_two_stage_a(t->k, w, d->g.up, t->taps);
    for (n = 0; n < f; n++)
        t->ar[n] = t->ai[n] = 0.0;
    /* over f / 2: the real inverse of half the points (make_block) */
    for (j = -m; j <= m; j++)
        t->ar[(size_t)(j + (long long)f) % f] = t->taps[j + m] * (2.0 / (double)f);
    r = fft(st, f, 0, t->ar, t->ai, t->br, t->bi);
    memcpy(d->h_re, r, f * sizeof(double));
    memcpy(d->h_im, r == t->ar ? t->ai : t->bi, f * sizeof(double));
    d->w = w;
    d->stamp = ++t->clock;
    return d;
}

/* The slot of filter w, given its design if no slot has it (not `keep`,
 * the other filter of the output): its blocks start anew. */
filt *rpi_two_slot_of(const rp_stream *st, double w, const filt *keep)
{
    rpi_two *t = st->two;
    filt *s = NULL;
    const design *d;
    size_t i;
    for (i = 0; i < t->nslot; i++)
        if (t->slot[i].w == w) {
            s = &t->slot[i];
            s->stamp = ++t->clock;
            return s;
        }
    for (i = 0; i < t->nslot; i++) {
        filt *c = &t->slot[i];
        if (c == keep)
            continue;
        if (!s || c->w == 0.0 || (s->w != 0.0 && c->stamp < s->stamp))
            s = c;
    }
    d = design_of(st, w);
    s->g = d->g;
    s->h_re = d->h_re;
    s->h_im = d->h_im;
    s->w = w;
    s->blk[0] = s->blk[1] = NO_BLOCK;
    s->stamp = ++t->clock;
    return s;
}

/* Input frame i, the ends held; present in the window (the span). */
static const double *frame(const rp_stream *st, long long i)
{
    if (i <= 0)
        return st->x0;
    if (st->N >= 0 && i >= st->N - 1)
        return st->xlast;
    return st->buf + (size_t)(i - st->buf_first) * (size_t)st->ch;
}

/* The spectrum X[0 .. n/2] of n real samples from the transform (zr, zi)
 * of their n/2 pairs (x[2j] + i x[2j+1]) into (xr, xi): with E and O the
 * even and odd samples' transforms, X[k] = E[k] + W^k O[k], W = e^{-2 pi
 * i / n}. */
static void real_unpack(const rpi_two *t, size_t n, const double *zr, const double *zi,
                        double *xr, double *xi)
{
    const size_t h = n / 2, step = t->f_max / n;
    size_t k;
    xr[0] = zr[0] + zi[0];
    xi[0] = 0.0;
    xr[h] = zr[0] - zi[0];
    xi[h] = 0.0;
    for (k = 1; k < h; k++) {
        const double ar = zr[k], ai = zi[k], br = zr[h - k], bi = -zi[h - k];
        const double er = 0.5 * (ar + br), ei = 0.5 * (ai + bi);
        const double or_ = 0.5 * (ai - bi), oi = -0.5 * (ar - br); /* (a - b) / 2i */
        const double wr = t->tw_re[k * step], wi = t->tw_im[k * step];
        xr[k] = er + (or_ * wr - oi * wi);
        xi[k] = ei + (or_ * wi + oi * wr);
    }
}

/* The reverse: the transform (zr, zi) of the n/2 pairs of the real
 * samples whose spectrum is X[0 .. n/2] (Hermitian), E[k] + i O[k] with
 * E[k] = (X[k] + conj X[n/2 - k]) / 2, O[k] = (X[k] - conj X[n/2 - k])
 * conj(W^k) / 2. */
static void real_pack(const rpi_two *t, size_t n, const double *xr, const double *xi, double *zr,
                      double *zi)
{
    const size_t h = n / 2, step = t->f_max / n;
    size_t k;
    for (k = 0; k < h; k++) {
        const double ar = xr[k], ai = xi[k], br = xr[h - k], bi = -xi[h - k];
        const double er = 0.5 * (ar + br), ei = 0.5 * (ai + bi);
        const double dr = 0.5 * (ar - br), di = 0.5 * (ai - bi);
        const double wr = t->tw_re[k * step], wi = -t->tw_im[k * step]; /* conj W^k */
        const double or_ = dr * wr - di * wi, oi = dr * wi + di * wr;
        zr[k] = er - oi;   /* E + i O */
        zi[k] = ei + or_;
    }
}

/* Block b of slot s into z, a channel at a time (a channel's z depends on
 * its samples alone, whatever travels with it): a real transform of the
 * input block (its pairs through a complex one of half the size), the
 * product with the filter's spectrum, the real inverse. */
static void make_block(const rp_stream *st, filt *s, long long b, double *z)
{
    rpi_two *t = st->two;
    const geo *g = &s->g;
    const size_t f_in = g->f_in, nf = g->f_f / (size_t)g->dec, ch = (size_t)t->ch;
    const size_t hin = f_in / 2, hout = nf / 2;
    const long long i0 = block_start(g, b), first = g->mh / g->dec;
    size_t c, j, kk;
    long long m;
    /* the block's frames in the window, none of them held: read in place */
    const int inside = i0 > 0 && i0 >= st->buf_first &&
                       i0 + (long long)f_in <= st->n_recv &&
                       !(st->N >= 0 && i0 + (long long)f_in > st->N - 1);
    for (c = 0; c < ch; c++) {
        double *pr, *pi, *qr, *qi, *yr, *yi;
        if (inside) {
            const double *x = st->buf + (size_t)(i0 - st->buf_first) * ch + c;
            for (j = 0; j < hin; j++) {
                t->ar[j] = x[2 * j * ch];
                t->ai[j] = x[(2 * j + 1) * ch];
            }
        } else {
            for (j = 0; j < hin; j++) {
                t->ar[j] = frame(st, i0 + 2 * (long long)j)[c];
                t->ai[j] = frame(st, i0 + 2 * (long long)j + 1)[c];
            }
        }
        pr = fft(st, hin, 0, t->ar, t->ai, t->br, t->bi);
        pi = pr == t->ar ? t->ai : t->bi;
        qr = pr == t->ar ? t->br : t->ar;
        qi = pr == t->ar ? t->bi : t->ai;
        real_unpack(t, f_in, pr, pi, qr, qi);           /* U[0 .. f_in/2] in q */
        /* the spectrum at the filter's rate (U repeated up times: the
         * input zero-stuffed), times the filter's, folded dec times (the
         * decimated grid), bins 0 .. nf/2 into p */
        if (g->dec == 1 && g->up == 2) {
            /* the common case, the oversampled grid: bins 0 .. f_in of the
             * filter's rate read U at k (to f_in / 2), its mirror (to
             * f_in), and U[0] again at f_in */
            const double *restrict hr = s->h_re, *restrict hi = s->h_im;
            for (kk = 0; kk <= hin; kk++) {
                double xr = qr[kk], xi = qi[kk];
                pr[kk] = 0.0 + (hr[kk] * xr - hi[kk] * xi);
                pi[kk] = 0.0 + (hr[kk] * xi + hi[kk] * xr);
            }
            for (; kk < f_in; kk++) {
                double xr = qr[f_in - kk], xi = -qi[f_in - kk];
                pr[kk] = 0.0 + (hr[kk] * xr - hi[kk] * xi);
                pi[kk] = 0.0 + (hr[kk] * xi + hi[kk] * xr);
            }
            pr[f_in] = 0.0 + (hr[f_in] * qr[0] - hi[f_in] * qi[0]);
            pi[f_in] = 0.0 + (hr[f_in] * qi[0] + hi[f_in] * qr[0]);
        } else {
            for (kk = 0; kk <= hout; kk++) {
                double sr = 0.0, si = 0.0;
                size_t q;
                for (q = 0; q < (size_t)g->dec; q++) {
                    size_t k = kk + q * nf, ki = k & (f_in - 1);
                    double hr = s->h_re[k], hi = s->h_im[k], xr, xi;
                    if (ki <= hin) {
                        xr = qr[ki];
                        xi = qi[ki];
                    } else {
                        xr = qr[f_in - ki];
                        xi = -qi[f_in - ki];
                    }
                    sr += hr * xr - hi * xi;
                    si += hr * xi + hi * xr;
                }
                pr[kk] = sr;
                pi[kk] = si;
            }
        }
        real_pack(t, nf, pr, pi, qr, qi);
        yr = fft(st, hout, 1, qr, qi, pr, pi);
        yi = yr == qr ? qi : pi;
        /* z sample first + m is the real part of pair (first + m) / 2 when
         * even, the imaginary part when odd */
        {
            double *zc = z + c;
            const long long a = first;
            m = 0;
            if (a & 1) {
                zc[0] = yi[a >> 1];
                m = 1;
            }
            for (; m + 1 < g->lz; m += 2) {
                const size_t pidx = (size_t)((a + m) >> 1);
                zc[(size_t)m * ch] = yr[pidx];
                zc[(size_t)(m + 1) * ch] = yi[pidx];
            }
            if (m < g->lz)
                zc[(size_t)m * ch] = yr[(a + m) >> 1];
        }
    }
}

/* z of block b of slot s, made if neither of its two held blocks is it:
 * the one farther from b gives way, never block `keep` (one the caller
 * still reads). */
const double *rpi_two_block(const rp_stream *st, filt *s, long long b, long long keep)
{
    int j;
    if (s->blk[0] == b)
        return s->z[0];
    if (s->blk[1] == b)
        return s->z[1];
    j = s->blk[0] == NO_BLOCK ? 0 : s->blk[1] == NO_BLOCK ? 1
        : llabs(s->blk[0] - b) >= llabs(s->blk[1] - b) ? 0 : 1;
    if (s->blk[j] == keep && keep != NO_BLOCK)
        j = 1 - j;
    make_block(st, s, b, s->z[j]);
    s->blk[j] = b;
    return s->z[j];
}
