/*
 * fuzz_bvh.c - libFuzzer target: any bytes as a .bvh file for the CLI's
 * BVH reader (the library's rp_bvh beneath it). It must either refuse the
 * file with a message or read exactly the frames it announced, each frame
 * through the channel plan (unwrap in, wrap out) without a fault.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "cli.h"
#include "fuzz_file.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static char path[64];
    read_opts o = { 0, 0, 0, NULL };
    fuzz_file(path, sizeof path, "clip.bvh", data, size);
    cli_quiet = 1;
    {
        reader r;
        double buf[64 * 16];
        long long got = 0;
        long n;
        if (reader_open(&r, path, &o) != 0)
            return 0;
        if (r.channels < 1 || r.frames < 0)
            abort();
        while ((n = r.read(&r, buf, r.channels <= 64 ? 16 : 0)) > 0) {
            if (r.plan) {
                rp_channels_in(r.plan, buf, n, RP_SAMPLE_DOUBLE);
                rp_channels_out(r.plan, buf, n, RP_SAMPLE_DOUBLE);
            }
            got += n;
        }
        if (r.channels <= 64 && n == 0 && got != r.frames)
            abort();
        reader_close(&r);
    }
    return 0;
}
