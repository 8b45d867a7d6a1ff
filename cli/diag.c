/*
 * diag.c - diagnostics on stderr: "reparam: " + message. stdout never
 * carries them, since it may carry the signal. A message is one locked
 * write, so the clips of a batch run side by side (-j with -o) never
 * cut into each other's lines.
 */
#define _POSIX_C_SOURCE 200809L   /* flockfile */
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "diag.h"

int cli_quiet;

const char *cli_strerror(int e)
{
    switch (e) {
    case ENOSPC:
        return "No space left on device: the file system is full; free some space, or "
               "write the output elsewhere";
#ifdef EDQUOT
    case EDQUOT:
        return "Disk quota exceeded: free some space, or write the output elsewhere";
#endif
    case EROFS:
        return "Read-only file system: write the output elsewhere";
    case EBADF:
        return "Bad file descriptor: the file is closed";
    default:
        return strerror(e);
    }
}

void cli_error(const char *fmt, ...)
{
    va_list ap;
    flockfile(stderr);
    fputs("reparam: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    funlockfile(stderr);
}

void cli_note(const char *fmt, ...)
{
    va_list ap;
    if (cli_quiet)
        return;
    flockfile(stderr);
    fputs("reparam: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    funlockfile(stderr);
}
