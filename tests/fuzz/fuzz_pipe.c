/*
 * fuzz_pipe.c - libFuzzer target: any bytes arriving on a pipe, as stdin
 * or a FIFO would bring them: the first-bytes probe, the spooled text and
 * BVH readers, and libsndfile reading a pipe fed by our child process (a
 * WAV header that lies, a truncated one, our own RF64 pipe header). It
 * must either refuse the input with a message or read exactly the frames
 * it announced (when it announces any), and close without leaking.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    read_opts o = { 0, 0, 0, NULL };
    reader r;
    int p[2];
    double buf[64 * 16];
    long long got = 0;
    long n;
    /* -max_len keeps an input below a pipe's capacity: written whole, then
     * the end of the input */
    if (size > 60000 || pipe(p) != 0)
        return 0;
    if (size && write(p[1], data, size) != (ssize_t)size)
        abort();
    close(p[1]);
    cli_quiet = 1;
    memset(&r, 0, sizeof r);
    r.name = "pipe";
    if (stream_reader_open(&r, p[0], &o) != 0) {
        close(p[0]);
        return 0;
    }
    if (r.channels < 1)
        abort();
    if (r.channels <= 64)
        while ((n = r.read(&r, buf, 16)) > 0)
            got += n;
    /* our readers give exactly the frames they announce; libsndfile's
     * length of MPEG audio is an estimate (the stream refuses a length
     * that turns out wrong, with a message) */
    if (r.channels <= 64 && n == 0 && r.frames >= 0 && got != r.frames &&
        r.fmt.kind != FMT_SNDFILE)
        abort();
    reader_close(&r);
    /* p[0] is ours on every path: the spools read it to its end, the audio
     * path's child copies it into a pipe of its own (which the reader
     * adopted and has closed) */
    close(p[0]);
    return 0;
}
