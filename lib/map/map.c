/*
 * map.c - building the time map (doc/DESIGN.md, "The time map"):
 * breakpoints -> pieces, the length rule, the rescales and the region
 * table, and the map object. Its evaluation (tau, p, h) is map_eval.c.
 *
 * Source mode: tau(s) = integral_0^s du / v(u), in closed form on every
 * piece (curve.c). Paper mode: piece i (the paper's region r_i) spans
 * Delta_c * Delta_r = L_i^2 / Delta_n output frames instead of
 * integral 1/v, and inside it positions keep the source-mode density
 * stretched to that span. Both are one list of pieces, each with its own
 * output start t0 and stretch `scale`, so the one evaluation serves both
 * (and will serve the smooth curve and output mode, which differ only in
 * how pieces are made).
 *
 * Positions are computed from the piece's own start for each k, never by
 * stepping from the previous frame: the error does not grow with k.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "time_map.h"

void rp_map_config_init(rp_map_config *config)
{
    if (!config)
        return;
    memset(config, 0, sizeof *config);
    config->struct_size = sizeof *config;
    config->mode = RP_MODE_SOURCE;
    config->curve = RP_CURVE_LINEAR;
    config->rate = 0.0;
    config->frames = -1;
    config->rescale = RP_RESCALE_NONE;
    config->length = -1;
}

/* ---- building ------------------------------------------------------- */

typedef struct built {
    rpi_piece *pieces;
    double *tab;            /* the cubic pieces' tables */
    size_t ntab;
    size_t n_pieces;
    rp_region *regions;
    size_t n_regions;
    double c, inv_c, h_max, h_change, h_min;
    long long length;
} built;

static void built_free(built *b)
{
    free(b->pieces);
    free(b->tab);
    free(b->regions);
}

/* Cut [0, inf) at every breakpoint inside it and at N: one piece per
 * stretch where v is linear. Fills b->pieces (unmerged), b->regions. */
static int make_pieces(const rp_map_config *cfg, const double *t,
                       const double *v, size_t n, built *b)
{
    size_t cap = n + 3, nc = 0, j;
    double *cut = malloc(cap * sizeof *cut);
    double n_clip = cfg->frames >= 0 ? (double)cfg->frames : INFINITY;
    double t0 = 0.0;
    int paper = cfg->mode == RP_MODE_PAPER;

    if (!cut)
        return RP_ERR_NOMEM;
    cut[nc++] = 0.0;
    for (j = 0; j < n; j++) {
        double s = t[j];
        if (cfg->frames >= 0 && s > n_clip && cut[nc - 1] < n_clip)
            cut[nc++] = n_clip;
        if (s > cut[nc - 1])
            cut[nc++] = s;
    }
    if (cfg->frames > 0 && cut[nc - 1] < n_clip)
        cut[nc++] = n_clip;

    b->pieces = malloc(nc * sizeof *b->pieces);
    b->regions = malloc(nc * sizeof *b->regions);
    if (!b->pieces || !b->regions) {
        free(cut);
        return RP_ERR_NOMEM;
    }
    for (j = 0; j < nc; j++) {
        rpi_piece *pc = &b->pieces[j];
        double a = cut[j], e = j + 1 < nc ? cut[j + 1] : INFINITY;
        double va = rpi_v_after(t, v, n, a);
        double vb = isfinite(e) ? rpi_v_before(t, v, n, e) : va;
        double len = e - a, span_src, span_mode;
        memset(pc, 0, sizeof *pc);
        pc->a = a;
        pc->b = e;
        pc->va = va;
        pc->m = (isfinite(e) && vb != va) ? (vb - va) / len : 0.0;
        pc->t0 = t0;
        pc->scale = 1.0;
        if (cfg->curve == RP_CURVE_SMOOTH && isfinite(e)) {
            double w[4];
            rpi_smooth_coeffs(t, v, n, a, e, w);
            pc->va = va = w[0];
            pc->m = w[1];
            pc->c2 = w[2];
            pc->c3 = w[3];
            if ((pc->c2 != 0.0 || pc->c3 != 0.0) &&
                rpi_cubic_table(pc, len, &b->tab, &b->ntab) != RP_OK) {
                free(cut);
                return RP_ERR_NOMEM;
            }
        }
        if (isfinite(e)) {
            double delta_n = pc->nk ? len * (va + len * (pc->m / 2 + len * (pc->c2 / 3 +
                                                                         len * pc->c3 / 4)))
                                    : 0.5 * (va + vb) * len;
            rp_region *rg = &b->regions[j];
            span_src = pc->nk ? rpi_cubic_time(pc, b->tab, len) : rpi_seg_time(va, pc->m, len);
            span_mode = span_src;
            if (paper && (pc->m != 0.0 || pc->nk)) {
                span_mode = len * (len / delta_n);
                pc->scale = span_src / span_mode;
            }
            rg->start = a;
            rg->end = e;
            rg->frames_in = (long long)ceil(e) - (long long)ceil(a);
            rg->delta_c = len;
            rg->delta_n = delta_n;
            rg->delta_r = len / delta_n;
            rg->out_source = span_src;
            rg->out_paper = len * rg->delta_r;
            rg->out_frames = span_mode; /* rescaled below */
            t0 += span_mode;
        } else {
            rp_region *rg = &b->regions[j];
            rg->start = a;
            rg->end = INFINITY;
            rg->frames_in = -1;
            rg->delta_c = rg->delta_n = rg->out_source = rg->out_paper = INFINITY;
            rg->out_frames = INFINITY;
            rg->delta_r = 1.0 / va;
        }
    }
    b->n_pieces = nc;
    /* the region table: what lies inside [0, N) (everything if N unknown) */
    b->n_regions = 0;
    for (j = 0; j < nc; j++)
        if (b->regions[j].start < n_clip && b->regions[j].end > b->regions[j].start)
            b->n_regions = j + 1;
    free(cut);
    return RP_OK;
}

/* Output position before the rescale for source position s. */
double rpi_map_tau0(const rpi_piece *pcs, size_t n, const double *tab, double s)
{
    size_t lo = 0, hi = n;
    const rpi_piece *pc;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (pcs[mid].a <= s)
            lo = mid;
        else
            hi = mid;
    }
    pc = &pcs[lo];
    if (s < pc->a) /* before 0: the first velocity, held */
        return pc->t0 + (s - pc->a) / pc->va;
    if (pc->nk)
        return pc->t0 + rpi_cubic_time(pc, tab, s - pc->a) / pc->scale;
    return pc->t0 + rpi_seg_time(pc->va, pc->m, s - pc->a) / pc->scale;
}

/* Merge neighbours that are flat at the same velocity: the evaluation then
 * takes one piece where the map is one line, so v = 1 gives p(k) = k
 * exactly however many breakpoints say 1. */
static void merge_flat(built *b)
{
    size_t j, n = 0;
    for (j = 0; j < b->n_pieces; j++) {
        rpi_piece *pc = &b->pieces[j];
        if (n > 0) {
            rpi_piece *prev = &b->pieces[n - 1];
            if (prev->m == 0.0 && pc->m == 0.0 && prev->va == pc->va && !prev->nk && !pc->nk &&
                prev->scale == 1.0 && pc->scale == 1.0) {
                prev->b = pc->b;
                continue;
            }
        }
        b->pieces[n++] = *pc;
    }
    b->n_pieces = n;
}

/* The rescale c (tau = c tau0) and the length. f is the output rate's
 * factor (rp_map_set_output_rate: out_rate / rate), which scales the
 * output's frames where no length is given; a given length is in the
 * output's own frames already. */
static int rescale(const rp_map_config *cfg, double f, built *b, char *err,
                   size_t err_size, const char *name)
{
    long long N = cfg->frames, M;
    b->c = f;
    b->length = -1;
    if (N < 0)
        return RP_OK;
    if (N == 0) {
        b->length = 0;
        return RP_OK;
    }
    if (cfg->rescale == RP_RESCALE_KEEP_ENDS) {
        double last = rpi_map_tau0(b->pieces, b->n_pieces, b->tab, (double)(N - 1));
        if (cfg->length <= 0 && !(last < 4.0e15)) {
            return rpi_map_set_error(err, err_size, RP_ERR_VALUE, name, 0,
                             "the output would be longer than 4e15 frames");
        }
        M = cfg->length > 0 ? cfg->length : (long long)floor(last * f + 0.5) + 1;
        if (last > 0 && M > 1)
            b->c = (double)(M - 1) / last;
    } else if (cfg->rescale == RP_RESCALE_LENGTH) {
        double T = rpi_map_tau0(b->pieces, b->n_pieces, b->tab, (double)N);
        M = cfg->length;
        if (M <= 0) {
            return rpi_map_set_error(err, err_size, RP_ERR_ARG, name, 0,
                             "the rescale needs a length of at least one frame");
        }
        b->c = (double)M / T;
    } else {
        double T = rpi_map_tau0(b->pieces, b->n_pieces, b->tab, (double)N) * f;
        if (!(T < 4.0e15)) {
            return rpi_map_set_error(err, err_size, RP_ERR_VALUE, name, 0,
                             "the output would be longer than 4e15 frames");
        }
        M = (long long)floor(T + 0.5);
    }
    if (!(b->c > 0 && isfinite(b->c)))
        return rpi_map_set_error(err, err_size, RP_ERR_VALUE, name, 0, "the rescale is not finite");
    b->length = M;
    return RP_OK;
}

static void finish(const rp_map_config *cfg, built *b)
{
    size_t j;
    double n_clip = cfg->frames >= 0 ? (double)cfg->frames : INFINITY;
    b->inv_c = 1.0 / b->c;
    b->h_max = 0.0;
    b->h_change = 0.0;
    b->h_min = INFINITY;
    for (j = 0; j < b->n_regions; j++)
        b->regions[j].out_frames *= b->c;
    for (j = 0; j < b->n_pieces; j++) {
        const rpi_piece *pc = &b->pieces[j];
        double hs = pc->va * pc->scale * b->inv_c;
        double he = isfinite(pc->b) ? rpi_piece_v(pc, pc->b - pc->a) * pc->scale * b->inv_c : hs;
        double hm = hs > he ? hs : he;
        if (pc->a < n_clip && hm > b->h_max)
            b->h_max = hm;
        if (pc->a < n_clip && (hs < b->h_min || he < b->h_min))
            b->h_min = hs < he ? hs : he;
        /* in the merged list every boundary is a change of h */
        if (b->n_pieces > 1 && hm > b->h_change)
            b->h_change = hm;
    }
    if (b->h_max == 0.0)
        b->h_max = b->pieces[0].va * b->inv_c;
}

/* The new breakpoints (t, then v, in one block) into the map. */
static void keep_points(rp_map *map, double *tv, size_t n)
{
    free(map->bp);
    map->bp = tv;
    map->n_bp = n;
    map->last_point = tv[n - 1];
}

int rpi_map_build(rp_map *map, const rpi_point *pts, size_t n, const char *name)
{
    built b;
    double *tv = malloc(2 * n * sizeof *tv), *t = tv, *v = tv ? tv + n : NULL;
    int rc;
    memset(&b, 0, sizeof b);
    if (!tv) {
        rpi_map_set_error(map->error, sizeof map->error, RP_ERR_NOMEM, name, 0, "out of memory");
        return RP_ERR_NOMEM;
    }
    rc = rpi_map_resolve(&map->config, pts, n, name, t, v, map->error, sizeof map->error);
    if (rc == RP_OK && map->config.mode == RP_MODE_OUTPUT) {
        rc = rpi_output_build(map, t, v, n);
        if (rc == RP_ERR_NOMEM)
            rpi_map_set_error(map->error, sizeof map->error, rc, name, 0, "out of memory");
        else if (rc != RP_OK)
            rpi_map_set_error(map->error, sizeof map->error, rc, name, 0,
                      "the output would be longer than 4e15 frames");
        if (rc != RP_OK) {
            free(tv);
            return rc;
        }
        keep_points(map, tv, n);
        map->error[0] = '\0';
        return RP_OK;
    }
    if (rc == RP_OK) {
        rc = make_pieces(&map->config, t, v, n, &b);
        if (rc == RP_ERR_NOMEM)
            rpi_map_set_error(map->error, sizeof map->error, rc, name, 0, "out of memory");
    }
    if (rc == RP_OK) {
        merge_flat(&b);
        rc = rescale(&map->config, map->rate_f > 0 ? map->rate_f : 1.0, &b, map->error,
                     sizeof map->error, name);
    }
    if (rc != RP_OK) {
        free(tv);
        built_free(&b);
        return rc;
    }
    finish(&map->config, &b);
    keep_points(map, tv, n);
    free(map->pieces);
    free(map->regions);
    free(map->stab);
    map->stab = b.tab;
    map->n_stab = b.ntab;
    map->pieces = b.pieces;
    map->n_pieces = b.n_pieces;
    map->regions = b.regions;
    map->n_regions = b.n_regions;
    map->c = b.c;
    map->inv_c = b.inv_c;
    map->length = b.length;
    map->h_max_curve = b.h_max;
    map->h_change_curve = b.h_change;
    map->h_min_curve = isfinite(b.h_min) ? b.h_min : b.h_max;
    map->lfo_depth = 0;   /* a new curve: set the LFO again */
    map->warp_length = -1;
    rpi_lfo_widen(map);
    map->error[0] = '\0';
    return RP_OK;
}

/* Warp keys into an output-mode map; the kept breakpoints are the keys'
 * output times and the warp's slope after each (a velocity to draw). */
int rpi_map_build_keys(rp_map *map, const rpi_point *pts, size_t n, const char *name)
{
    double *tv, *s;
    size_t j;
    int rc;
    if (map->config.mode != RP_MODE_OUTPUT)
        return rpi_map_set_error(map->error, sizeof map->error, RP_ERR_ARG, name, 0,
                                 "warp keys make an output-mode map: create it in output "
                                 "mode");
    tv = malloc(2 * n * sizeof *tv);
    s = malloc(n * sizeof *s);
    if (!tv || !s) {
        free(tv);
        free(s);
        return rpi_map_set_error(map->error, sizeof map->error, RP_ERR_NOMEM, name, 0,
                                 "out of memory");
    }
    rc = rpi_map_resolve_keys(&map->config, pts, n, name, tv, s, map->error,
                              sizeof map->error);
    for (j = 0; j < n && pts[j].has_step; j++)
        ;
    if (rc == RP_OK) {
        double *h = j == n ? malloc(n * sizeof *h) : NULL;
        for (j = 0; h && j < n; j++)
            h[j] = pts[j].step;
        rc = j == n && !h ? RP_ERR_NOMEM : rpi_warp_build(map, tv, s, h, n);
        free(h);
        if (rc != RP_OK)
            rpi_map_set_error(map->error, sizeof map->error, rc, name, 0, "out of memory");
    }
    if (rc != RP_OK) {
        free(tv);
        free(s);
        return rc;
    }
    for (j = 0; j < n; j++)
        tv[n + j] = j + 1 < n ? (s[j + 1] - s[j]) / (tv[j + 1] - tv[j]) : 0.0;
    free(s);
    keep_points(map, tv, n);
    map->error[0] = '\0';
    return RP_OK;
}

/* ---- the object ----------------------------------------------------- */

int rpi_map_use_simd(rp_map *map, int level)
{
    return map->simd = rpi_simd_best(level);
}

rp_map *rp_map_new(const rp_map_config *config, int *error)
{
    rp_map *map;
    rpi_point one;
    int rc;
    int dummy;
    if (!error)
        error = &dummy;
    if (!config || config->struct_size < sizeof(rp_map_config) ||
        !(config->rate >= 0) || !isfinite(config->rate) || config->frames < -1 ||
        (config->mode != RP_MODE_SOURCE && config->mode != RP_MODE_OUTPUT &&
         config->mode != RP_MODE_PAPER) ||
        (config->curve != RP_CURVE_LINEAR && config->curve != RP_CURVE_SMOOTH) ||
        (config->rescale != RP_RESCALE_NONE && config->rescale != RP_RESCALE_LENGTH &&
         config->rescale != RP_RESCALE_KEEP_ENDS) ||
        (config->rescale == RP_RESCALE_LENGTH && config->length < 1)) {
        *error = RP_ERR_ARG;
        return NULL;
    }
    /* output mode's curve is in output time already: a length cuts or
     * extends it, nothing rescales it */
    if (config->mode == RP_MODE_OUTPUT && config->rescale == RP_RESCALE_KEEP_ENDS) {
        *error = RP_ERR_ARG;
        return NULL;
    }
    if (config->rescale != RP_RESCALE_NONE && config->frames < 0) {
        *error = RP_ERR_NEEDS_LENGTH;
        return NULL;
    }
    map = calloc(1, sizeof *map);
    if (!map) {
        *error = RP_ERR_NOMEM;
        return NULL;
    }
    map->config = *config;
    map->config.struct_size = sizeof map->config;
    rpi_map_use_simd(map, rpi_simd_wanted());
    memset(&one, 0, sizeof one);
    one.unit = RPI_UNIT_FRAMES;
    one.velocity = 1.0;
    one.line = 0;
    strcpy(one.time_text, "0f");
    strcpy(one.velocity_text, "1");
    rc = rpi_map_build(map, &one, 1, "identity");
    if (rc != RP_OK) {
        *error = rc;
        rp_map_free(map);
        return NULL;
    }
    *error = RP_OK;
    return map;
}

void rp_map_free(rp_map *map)
{
    if (!map)
        return;
    free(map->pieces);
    free(map->opieces);
    free(map->stab);
    free(map->bp);
    free(map->regions);
    free(map);
}

rp_map *rpi_map_clone(const rp_map *map, int *error)
{
    rp_map *copy = calloc(1, sizeof *copy);
    if (!copy) {
        *error = RP_ERR_NOMEM;
        return NULL;
    }
    *copy = *map;
    copy->pieces = malloc((map->n_pieces ? map->n_pieces : 1) * sizeof *copy->pieces);
    copy->opieces = malloc((map->n_opieces ? map->n_opieces : 1) * sizeof *copy->opieces);
    copy->regions = malloc((map->n_regions ? map->n_regions : 1) * sizeof *copy->regions);
    copy->stab = malloc((map->n_stab ? map->n_stab : 1) * sizeof *copy->stab);
    copy->bp = malloc(2 * map->n_bp * sizeof *copy->bp);
    if (!copy->pieces || !copy->regions || !copy->opieces || !copy->stab || !copy->bp) {
        free(copy->pieces);
        free(copy->opieces);
        free(copy->stab);
        free(copy->bp);
        free(copy->regions);
        free(copy);
        *error = RP_ERR_NOMEM;
        return NULL;
    }
    if (map->n_pieces)
        memcpy(copy->pieces, map->pieces, map->n_pieces * sizeof *copy->pieces);
    if (map->n_opieces)
        memcpy(copy->opieces, map->opieces, map->n_opieces * sizeof *copy->opieces);
    if (map->n_stab)
        memcpy(copy->stab, map->stab, map->n_stab * sizeof *copy->stab);
    memcpy(copy->bp, map->bp, 2 * map->n_bp * sizeof *copy->bp);
    if (map->n_regions)
        memcpy(copy->regions, map->regions, map->n_regions * sizeof *copy->regions);
    *error = RP_OK;
    return copy;
}

const char *rp_map_error(const rp_map *map)
{
    return map ? map->error : "no map";
}

const rp_map_config *rp_map_get_config(const rp_map *map)
{
    return map ? &map->config : NULL;
}

int rp_map_set_antialias(rp_map *map, int on)
{
    if (!map)
        return RP_ERR_ARG;
    map->no_antialias = !on;
    return RP_OK;
}

int rp_map_antialias(const rp_map *map)
{
    return map ? !map->no_antialias : -1;
}

int rp_map_set_output_rate(rp_map *map, double out_rate)
{
    if (!map)
        return RP_ERR_ARG;
    if (!(map->config.rate > 0))
        return rpi_map_set_error(map->error, sizeof map->error, RP_ERR_NEEDS_RATE, "rate", 0,
                                 "a new output rate needs the input's rate");
    if (!(out_rate > 0 && out_rate <= 1e9))
        return rpi_map_set_error(map->error, sizeof map->error, RP_ERR_VALUE, "rate", 0,
                                 "the output rate must be above 0 and at most 1e9");
    if (map->config.mode == RP_MODE_OUTPUT)
        return rpi_map_set_error(map->error, sizeof map->error, RP_ERR_VALUE, "rate", 0,
                                 "a new output rate is for source and paper mode (an output-"
                                 "mode curve is drawn over the output's own frames)");
    map->rate_f = out_rate / map->config.rate;
    return RP_OK;
}
