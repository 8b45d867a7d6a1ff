/*
 * fuzz_text.c - libFuzzer target: any bytes as a .csv file for the CLI's
 * text-column reader, with and without a time column. It must either
 * refuse the file with a message or read exactly the frames it announced.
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
    int pass;
    fuzz_file(path, sizeof path, "cols.csv", data, size);
    cli_quiet = 1;
    for (pass = 0; pass < 2; pass++) {
        reader r;
        double buf[64 * 16];
        long long got = 0;
        long n;
        o.time_column = pass ? "1" : NULL;
        if (reader_open(&r, path, &o) != 0)
            continue;
        if (r.channels < 1 || r.frames < 0)
            abort();
        while ((n = r.read(&r, buf, r.channels <= 64 ? 16 : 0)) > 0)
            got += n;
        if (r.channels <= 64 && n == 0 && got != r.frames)
            abort();
        reader_close(&r);
    }
    return 0;
}
