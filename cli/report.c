/*
 * report.c - the region table (--regions) and the time map (--map). An
 * audio input's table has its times in seconds too (the input's rate for
 * input times, the output's for output times), beside the frames.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <string.h>
#include <unistd.h>

#include "run.h"

/* Output mode: the curve's pieces over output time, and where each takes
 * the source (positions clamped into the input, as the output shows);
 * mean_v is the curve's own mean speed over the interval (its travel
 * unclamped, over its span: 1 for a stretch at v = 1, even where the
 * clamp at the last frame shortens what the output shows). */
static int output_regions(FILE *f, const rp_map *map, double rin, double rout)
{
    size_t i, n = rp_map_region_count(map);
    rp_region r;
    double out = 0, travelled = 0, first = 0, last = 0;
    fprintf(f, "# output mode: the curve over output time; out_* in output frames, src_* the "
               "source positions there\n");
    fprintf(f, "# %-6s %12s %12s %12s %12s %12s %12s %10s", "region", "out_start",
            "out_end", "n_out", "src_start", "src_end", "travelled", "mean_v");
    if (rin > 0)
        fprintf(f, " %10s %10s %10s %10s", "out_s", "out_end_s", "src_s", "src_end_s");
    fprintf(f, "\n");
    for (i = 0; i < n; i++) {
        double ps, pe;
        if (rp_map_region(map, i, &r) != RP_OK)
            return -1;
        ps = rp_map_position(map, r.start);
        pe = rp_map_position(map, r.end);
        fprintf(f, "  %-6zu %12.3f %12.3f %12.4f %12.3f %12.3f %12.4f %10.6f", i + 1,
                r.start, r.end, r.out_frames, ps, pe, pe - ps,
                r.delta_c > 0 ? r.delta_n / r.delta_c : 0.0);
        if (rin > 0)
            fprintf(f, " %10.4f %10.4f %10.4f %10.4f", r.start / rout, r.end / rout, ps / rin,
                    pe / rin);
        fprintf(f, "\n");
        if (i == 0)
            first = ps;
        last = pe;
        out += r.out_frames;
        travelled += fabs(pe - ps);
    }
    fprintf(f, "  %-6s %12.3f %12.3f %12.4f %12.3f %12.3f %12.4f %10s", "total", 0.0, out,
            out, first, last, travelled, "");
    if (rin > 0)
        fprintf(f, " %10.4f %10.4f %10.4f %10.4f", 0.0, out / rout, first / rin, last / rin);
    fprintf(f, "\n");
    return ferror(f) ? -1 : 0;
}

int report_regions(FILE *f, const rp_map *map, rp_mode mode, double rin, double rout)
{
    size_t i, n = rp_map_region_count(map);
    rp_region r, t;
    if (rout <= 0)
        rout = rin;
    if (mode == RP_MODE_OUTPUT)
        return output_regions(f, map, rin, rout);
    memset(&t, 0, sizeof t);
    fprintf(f, "# %-6s %12s %12s %10s %12s %12s %10s %12s %12s", "region", "start", "end",
            "n_in", "delta_c", "delta_n", "delta_r",
            mode == RP_MODE_PAPER ? "n_out" : "n_out", "n_out_paper");
    if (rin > 0)
        fprintf(f, " %10s %10s %10s %10s", "start_s", "end_s", "in_s", "out_s");
    fprintf(f, "\n");
    for (i = 0; i < n; i++) {
        if (rp_map_region(map, i, &r) != RP_OK)
            return -1;
        fprintf(f, "  %-6zu %12.3f %12.3f %10lld %12.4f %12.4f %10.6f %12.4f %12.4f", i + 1,
                r.start, r.end, r.frames_in, r.delta_c, r.delta_n, r.delta_r, r.out_frames,
                r.out_paper);
        if (rin > 0)
            fprintf(f, " %10.4f %10.4f %10.4f %10.4f", r.start / rin, r.end / rin,
                    (double)r.frames_in / rin, r.out_frames / rout);
        fprintf(f, "\n");
        if (i == 0)
            t.start = r.start;
        t.end = r.end;
        t.frames_in += r.frames_in;
        t.delta_c += r.delta_c;
        t.delta_n += r.delta_n;
        t.out_frames += r.out_frames;
        t.out_paper += r.out_paper;
    }
    fprintf(f, "  %-6s %12.3f %12.3f %10lld %12.4f %12.4f %10.6f %12.4f %12.4f", "total",
            t.start, t.end, t.frames_in, t.delta_c, t.delta_n,
            t.delta_n > 0 ? t.delta_c / t.delta_n : 0.0, t.out_frames, t.out_paper);
    if (rin > 0)
        fprintf(f, " %10.4f %10.4f %10.4f %10.4f", t.start / rin, t.end / rin,
                (double)t.frames_in / rin, t.out_frames / rout);
    fprintf(f, "\n");
    return ferror(f) ? -1 : 0;
}

int report_map(outfile *o, const rp_map *map, long long frames)
{
    FILE *f;
    long long M = rp_map_output_length(map, frames), k;
    double p[256], h[256];
    int fd = dup(o->fd);
    f = fd >= 0 ? fdopen(fd, "w") : NULL;
    if (!f) {
        cli_error("%s: %s", o->target, cli_strerror(errno));
        if (fd >= 0)
            close(fd);
        return -1;
    }
    fprintf(f, "k,position,step\n");
    for (k = 0; k < M; k += 256) {
        size_t i, n = M - k < 256 ? (size_t)(M - k) : 256;
        rp_map_positions(map, k, n, p, h);
        for (i = 0; i < n; i++)
            fprintf(f, "%lld,%.17g,%.17g\n", k + (long long)i, p[i], h[i]);
    }
    return cli_fclose(f, o->target);
}
