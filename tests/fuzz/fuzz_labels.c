/*
 * fuzz_labels.c - libFuzzer target: any bytes as an Audacity label track
 * and as a column of times for --retime-labels / --retime-times. Each must
 * be retimed or refused with a message, never crash; a label track that
 * is retimed has as many lines as it came with.
 */
#define _POSIX_C_SOURCE 200809L
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "fuzz_file.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static size_t lines_of(const char *path)
{
    FILE *f = fopen(path, "rb");
    size_t n = 0;
    int c, last = '\n';
    if (!f)
        abort();
    while ((c = getc(f)) != EOF) {
        n += c == '\n';
        last = c;
    }
    fclose(f);
    return n + (last != '\n');
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static char in_path[64], out_path[64];
    static rp_map *map;
    reader r;
    int labels;
    if (!in_path[0]) {
        rp_map_config cfg;
        int err;
        snprintf(out_path, sizeof out_path, "/tmp/fuzz-labels-%ld.out", (long)getpid());
        rp_map_config_init(&cfg);
        cfg.rate = 100;
        cfg.frames = 1000;
        map = rp_map_new(&cfg, &err);
        if (!map || rp_map_load_string(map, "0 1\n2 2\n4 0.5\n", "fuzz") != RP_OK)
            abort();
    }
    fuzz_file(in_path, sizeof in_path, "labels.txt", data, size);
    cli_quiet = 1;
    memset(&r, 0, sizeof r);
    r.name = "fuzz";
    r.rate = 100;
    r.frames = 1000;
    for (labels = 0; labels < 2; labels++) {
        outfile o;
        int rc;
        memset(&o, 0, sizeof o);
        o.target = out_path;
        o.fd = open(out_path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
        if (o.fd < 0)
            abort();
        rc = companion_write(in_path, &o, map, &r, labels);
        close(o.fd);
        if (rc == 0 && labels && lines_of(out_path) != lines_of(in_path))
            abort();
    }
    return 0;
}
