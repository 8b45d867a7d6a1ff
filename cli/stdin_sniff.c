/*
 * stdin_sniff.c - what arrives on stdin, or on any input that cannot seek
 * (a named FIFO, <(cmd), a device): audio for libsndfile, text columns or
 * BVH. The first block is read and looked at (fmt_probe):
 *   - BVH (it starts with HIERARCHY) or text (no control bytes but tab, CR
 *     and LF): the whole of stdin is spooled to a temporary file, since
 *     these readers make two passes; the file is removed as soon as it is
 *     open; so is what starts like MPEG audio (libsndfile reads it safely
 *     only from a file), FLAC ("fLaC") and Ogg ("OggS": Vorbis, Opus),
 *     whose decoders in libsndfile seek ("flac decoder lost sync" on a
 *     pipe): compressed, their spool is the input's own size;
 *   - stdin redirected from a regular file: read as that file;
 *   - anything else: a child process writes that block and then the rest
 *     of the input into a pipe, and libsndfile reads the pipe as it would
 *     have read stdin, streaming in bounded memory.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"

#define HEAD 4096

static ssize_t read_some(int fd, unsigned char *buf, size_t n)
{
    size_t got = 0;
    while (got < n) {
        ssize_t k = read(fd, buf + got, n - got);
        if (k < 0 && errno == EINTR)
            continue;
        if (k < 0)
            return -1;
        if (k == 0)
            break;
        got += (size_t)k;
    }
    return (ssize_t)got;
}

/* Copy head and then the rest of src to out; 0 or -1. */
static int copy_rest(int src, int out, const unsigned char *head, size_t n)
{
    unsigned char buf[65536];
    ssize_t k;
    if (fd_write_all(out, head, n) < 0)
        return -1;
    while ((k = read_some(src, buf, sizeof buf)) > 0)
        if (fd_write_all(out, buf, (size_t)k) < 0)
            return -1;
    return k < 0 ? -1 : 0;
}

static int looks_like_mpeg(const unsigned char *b, size_t n)
{
    return (n >= 3 && b[0] == 'I' && b[1] == 'D' && b[2] == '3') ||
           (n >= 2 && b[0] == 0xFF && (b[1] & 0xE0) == 0xE0);
}

/* The compressed formats libsndfile reads only from a file: its
 * extension for the spool, or NULL. */
static const char *seeking_codec(const unsigned char *b, size_t n)
{
    if (n >= 4 && !memcmp(b, "fLaC", 4))
        return "flac";
    if (n >= 4 && !memcmp(b, "OggS", 4))
        return "ogg";
    return NULL;
}

static int open_spooled(reader *r, fmt_kind kind, int src, const unsigned char *head,
                        size_t n, const read_opts *o)
{
    char dir[4096], path[4200];
    const char *tmp = getenv("TMPDIR");
    const char *ext = kind == FMT_SNDFILE && seeking_codec(head, n) ? seeking_codec(head, n)
                      : kind == FMT_SNDFILE     ? "mp3"
                      : kind == FMT_BVH         ? "bvh"
                      : memchr(head, ',', n)    ? "csv"
                      : memchr(head, '\t', n)  ? "tsv"
                                               : "txt";
    int fd, rc, s_file, s_dir;
    snprintf(dir, sizeof dir, "%s/reparam-stdin-XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(dir)) {
        cli_error("%s: cannot make a temporary directory for the input: %s", r->name,
                  cli_strerror(errno));
        return -1;
    }
    snprintf(path, sizeof path, "%s/stdin.%s", dir, ext);
    /* a signal while the input is spooled removes the file, then the
     * directory (the file's slot comes first) */
    s_file = cli_temp_add(path, 0);
    s_dir = cli_temp_add(dir, 1);
    fd = open(path, O_WRONLY | O_CREAT | O_EXCL, 0600);
    if (fd < 0 || copy_rest(src, fd, head, n) < 0 || close(fd) != 0) {
        cli_error("%s: cannot spool the input: %s", r->name, cli_strerror(errno));
        if (fd >= 0)
            unlink(path);
        rmdir(dir);
        cli_temp_forget(s_file);
        cli_temp_forget(s_dir);
        return -1;
    }
    /* r->name stays "stdin" (or the FIFO's name): messages name the input
     * as the user knows it, not the spool */
    rc = fmt_open_reader(kind, r, path, o);
    /* open (or refused): the file is not needed by name any more */
    unlink(path);
    rmdir(dir);
    cli_temp_forget(s_file);
    cli_temp_forget(s_dir);
    return rc;
}

static int open_audio(reader *r, int src, const unsigned char *head, size_t n)
{
    int p[2];
    pid_t pid;
    if (pipe(p) != 0) {
        cli_error("%s: %s", r->name, cli_strerror(errno));
        return -1;
    }
    pid = fork();
    if (pid < 0) {
        cli_error("%s: %s", r->name, cli_strerror(errno));
        close(p[0]);
        close(p[1]);
        return -1;
    }
    if (pid == 0) {
        /* the child feeds the pipe; if reparam stops reading, EPIPE ends it.
         * It has no temporary files of its own: the default actions. */
        signal(SIGPIPE, SIG_DFL);
        signal(SIGINT, SIG_DFL);
        signal(SIGTERM, SIG_DFL);
        signal(SIGHUP, SIG_DFL);
        signal(SIGQUIT, SIG_DFL);
        close(p[0]);
        _exit(copy_rest(src, p[1], head, n) < 0 ? 1 : 0);
    }
    close(p[1]);
    if (sndfile_reader_open(r, "-", p[0]) < 0) {
        close(p[0]);
        kill(pid, SIGTERM);
        waitpid(pid, NULL, 0);
        return -1;
    }
    /* the reader closes the pipe and reaps the child when it is closed */
    sndfile_reader_adopt(r, p[0], pid);
    return 0;
}

int stream_reader_open(reader *r, int src, const read_opts *o)
{
    unsigned char head[HEAD];
    off_t start = lseek(src, 0, SEEK_CUR);  /* -1 on a pipe */
    ssize_t n = read_some(src, head, sizeof head);
    struct stat sb;
    fmt_kind kind;
    if (n < 0) {
        cli_error("%s: %s", r->name, cli_strerror(errno));
        return -1;
    }
    if (n == 0) {
        cli_error("%s: no input", r->name);
        return -1;
    }
    kind = fmt_probe(head, (size_t)n);
    if (kind == FMT_BVH || kind == FMT_TEXT)
        return open_spooled(r, kind, src, head, (size_t)n, o);
    /* MPEG audio has no header to stream by, and libsndfile 1.2's MPEG
     * reader overruns a buffer on some pipes (make fuzz found it): what
     * starts like MPEG (an ID3 tag, a frame sync) is read from a file */
    if ((looks_like_mpeg(head, (size_t)n) || seeking_codec(head, (size_t)n)) &&
        !(fstat(src, &sb) == 0 && S_ISREG(sb.st_mode)))
        return open_spooled(r, FMT_SNDFILE, src, head, (size_t)n, o);
    /* stdin redirected from a file can go back: read it as the file it is,
     * with its length (a pipe's is unknown) */
    if (start >= 0 && fstat(src, &sb) == 0 && S_ISREG(sb.st_mode) &&
        lseek(src, start, SEEK_SET) == start)
        return sndfile_reader_open(r, "-", src);
    return open_audio(r, src, head, (size_t)n);
}

int stdin_reader_open(reader *r, const read_opts *o)
{
    return stream_reader_open(r, STDIN_FILENO, o);
}
