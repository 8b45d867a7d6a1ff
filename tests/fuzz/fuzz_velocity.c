/*
 * fuzz_velocity.c - libFuzzer target: any bytes as a velocity file, in
 * source, paper and output mode, with the linear and the smooth curve, and
 * as warp keys (linear, smooth), with an LFO on what loads. A
 * load either fails with a FILE:LINE message or gives a map whose queries
 * are finite and monotone (output mode: inside the input, the times that
 * show a position ascending); no crash, no leak, no undefined behaviour
 * (built with ASan and UBSan).
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "reparam.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    int mode;
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    /* source, paper, output; then the three again with the smooth curve;
     * then warp keys, linear and smooth (output-mode maps) */
    for (mode = 0; mode < 8; mode++) {
        rp_map_config cfg;
        rp_map *map;
        int err, rc, keys = mode >= 6, out = mode % 3 == 2 || keys;
        rp_map_config_init(&cfg);
        cfg.mode = keys ? RP_MODE_OUTPUT : mode % 3 == 0 ? RP_MODE_SOURCE
                   : mode % 3 == 1 ? RP_MODE_PAPER : RP_MODE_OUTPUT;
        cfg.curve = (mode >= 3 && mode < 6) || mode == 7 ? RP_CURVE_SMOOTH : RP_CURVE_LINEAR;
        cfg.rate = 120;
        cfg.frames = 1000;
        map = rp_map_new(&cfg, &err);
        if (!map)
            abort();
        rc = keys ? rp_map_load_warp_string(map, text, "fuzz")
                  : rp_map_load_string(map, text, "fuzz");
        /* an LFO on half the maps: shallow enough for any source curve
         * whose slowest speed it stays under, else refused with a message */
        if (rc == RP_OK && (size & 1) && rp_map_set_lfo(map, 5, 1e-7, RP_LFO_SINE) != RP_OK &&
            strncmp(rp_map_error(map), "LFO:", 4) != 0)
            abort();
        if (rc == RP_OK) {
            double prev = -1, p[64], h[64];
            long long M = rp_map_output_length(map, 1000), k;
            size_t i, n = rp_map_region_count(map);
            rp_region r;
            if (M < 0)
                abort();
            rp_map_positions(map, 0, 64, p, h);
            for (k = 0; k < 64; k++) {
                /* output mode: inside the input, any direction; else
                 * rising, to the map's accuracy (a smooth paper-mode map
                 * crawling into a region's end at v = 4e-5 stepped back
                 * 2 ulps: tests/fuzz/seeds/velocity/paper-smooth-crawl) */
                if (out ? !(p[k] >= 0 && p[k] <= 999 && isfinite(h[k]))
                        : !isfinite(p[k]) || !(p[k] >= prev - 1e-12 * (1 + fabs(prev))) ||
                              !(h[k] > 0))
                    abort();
                prev = p[k];
            }
            for (i = 0; i < n; i++)
                if (rp_map_region(map, i, &r) != RP_OK || !(r.end >= r.start))
                    abort();
            if (out) {
                double t[8];
                size_t j, nt = rp_map_output_times(map, 500.0, t, 8);
                for (j = 1; j < nt && j < 8; j++)
                    if (!(t[j] > t[j - 1]))
                        abort();
            }
        } else if (strncmp(rp_map_error(map), "fuzz:", 5) != 0) {
            abort(); /* every failure names the place */
        }
        rp_map_free(map);
    }
    free(text);
    return 0;
}
