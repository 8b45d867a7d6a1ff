/*
 * render_run.c - output mode in the command line (doc/DESIGN.md, "Output
 * mode"). A curve over output time may hold a frame or play backwards,
 * so it reads the input out of order: the input is first spooled as the
 * processor sees it (the channel plan applied: angles unwrapped,
 * quaternions expanded) to an unlinked temporary file, which also gives
 * its length on a pipe; then the library's renderer reads the frames each
 * output needs from there, in any order, and the outputs leave through
 * the pump's output side (angles wrapped back) to the writer. --range
 * takes this path in every mode: the renderer seeks to any output frame.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

void spool_close(spool *sp)
{
    if (sp->fd >= 0)
        close(sp->fd);
    sp->fd = -1;
}

int spool_input(reader *in, spool *sp, long block, const pass_extras *x)
{
    char path[4200];
    const char *tmp = getenv("TMPDIR");
    pump_bufs b;
    long have;
    int pch = pump_channels(in);
    sp->fd = -1;
    sp->frames = 0;
    sp->use_double = in->use_double;
    sp->frame_bytes = (size_t)pch * (in->use_double ? sizeof(double) : sizeof(float));
    snprintf(path, sizeof path, "%s/reparam-spool-XXXXXX", tmp && *tmp ? tmp : "/tmp");
    sp->fd = mkstemp(path);
    if (sp->fd < 0) {
        cli_error("%s: cannot make a temporary file to read the input out of order "
                  "(TMPDIR=%s): %s", in->name, tmp && *tmp ? tmp : "/tmp", cli_strerror(errno));
        return -1;
    }
    /* removed at once: nothing is left behind, whatever stops the run */
    unlink(path);
    if (pump_bufs_init(&b, in, in->use_double, in->use_double, block, x) < 0) {
        spool_close(sp);
        return -1;
    }
    while ((have = pump_read(in, &b, block)) > 0) {
        if (fd_write_all(sp->fd, b.ibuf, (size_t)have * sp->frame_bytes) < 0) {
            cli_error("%s: cannot spool the input to %s: %s", in->name,
                      tmp && *tmp ? tmp : "/tmp", cli_strerror(errno));
            have = -1;
            break;
        }
        sp->frames += have;
    }
    if (have == 0)
        pump_note_held(in, b.held_in);
    pump_bufs_free(&b);
    if (have < 0) {
        spool_close(sp);
        return -1;
    }
    in->frames = sp->frames;
    return 0;
}

/* The renderer's reader: frames from the spool (pread: the threads of -j
 * share the descriptor). */
int spool_read(void *user, long long first, size_t count, void *frames)
{
    const spool *sp = user;
    char *dst = frames;
    size_t n = count * sp->frame_bytes;
    off_t at = (off_t)first * (off_t)sp->frame_bytes;
    while (n > 0) {
        ssize_t k = pread(sp->fd, dst, n, at);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0)
            return -1;
        dst += k;
        at += k;
        n -= (size_t)k;
    }
    return 0;
}

int render_run(reader *in, const rp_map *map, rp_kernel kernel, spool *sp, writer *w,
               long block, int progress, long long k0, long long k1, int threads,
               const pass_extras *x)
{
    pump_bufs b;
    progress_bar bar;
    rp_render *r;
    long long done = 0;
    int err, rc = RP_OK, result = -1;
    if (threads > 1 && w)
        return render_jobs(in, map, kernel, sp, w, block, progress, k0, k1, threads, x);
    r = rp_render_new(map, sp->frames, pump_channels(in), kernel,
                      sp->use_double ? RP_SAMPLE_DOUBLE : RP_SAMPLE_FLOAT, spool_read, sp,
                      &err);
    if (!r) {
        cli_error("%s: %s", in->name, rp_strerror(err));
        return -1;
    }
    if (pump_bufs_init(&b, in, sp->use_double, sp->use_double, block, x) < 0) {
        rp_render_free(r);
        return -1;
    }
    if (k1 < 0 || k1 > rp_render_length(r))
        k1 = rp_render_length(r);
    if (k0 > k1)
        k0 = k1;
    /* --range: from k0 on (each output is a function of its index: the
     * same bytes as in the whole run), the pump counting from there */
    rp_render_seek(r, k0);
    b.emitted = k0;
    progress_start(&bar, progress, cli_quiet, k1 - k0);
    while (rc == RP_OK && done < k1 - k0) {
        size_t made = 0, want = k1 - k0 - done < block ? (size_t)(k1 - k0 - done) : (size_t)block;
        rc = rp_render_process(r, b.obuf, want, &made);
        if (rc < 0) {
            cli_error("%s: %s", in->name,
                      rc == RP_ERR_IO ? "the spooled input cannot be read back"
                                      : rp_strerror(rc));
            goto done;
        }
        if (pump_emit(in, &b, (long)made, w) < 0)
            goto done;
        done += (long long)made;
        progress_update(&bar, done);
    }
    progress_done(&bar, done);
    result = 0;
done:
    progress_end(&bar);
    pump_bufs_free(&b);
    rp_render_free(r);
    return result;
}
