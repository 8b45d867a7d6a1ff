/*
 * fuzz_raw.c - libFuzzer target: any bytes as headerless samples (f32, f64
 * and s16, one to three channels). The reader must give exactly the whole
 * frames the bytes hold, or refuse with a message: a frame cut short at
 * the end, or a NaN or an infinity in float samples.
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
    static const raw_type types[3] = { RAW_F32, RAW_F64, RAW_S16 };
    static const size_t bytes[3] = { 4, 8, 2 };
    int t, ch;
    fuzz_file(path, sizeof path, "samples.f32", data, size);
    cli_quiet = 1;
    for (t = 0; t < 3; t++)
        for (ch = 1; ch <= 3; ch++) {
            read_opts o = { 0, 100.0, 0, NULL };
            reader r;
            double buf[3 * 64];
            long long got = 0;
            long n;
            o.raw = types[t];
            o.channels = ch;
            if (reader_open(&r, path, &o) != 0)
                continue;
            if (r.channels != ch)
                abort();
            while ((n = r.read(&r, buf, 64)) > 0)
                got += n;
            /* all frames read: they are the whole frames of the bytes */
            if (n == 0 && got != (long long)(size / (bytes[t] * (size_t)ch)))
                abort();
            reader_close(&r);
        }
    return 0;
}
