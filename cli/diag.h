/*
 * diag.h - the command's diagnostics, on stderr only (stdout may carry the
 * signal), and the leaf helpers that close and write files with a message:
 * the floor every other part of cli/ stands on.
 */
#ifndef RPI_CLI_DIAG_H
#define RPI_CLI_DIAG_H

#include <stddef.h>
#include <stdio.h>

/* ---- diagnostics (stderr only: stdout may carry the signal) ---------- */

/* "reparam: " + message + "\n" on stderr. */
/* strerror(e), with what to do where the system's words say little (a
 * full disk, a read-only file system, a closed descriptor). */
const char *cli_strerror(int e);
void cli_error(const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 1, 2)))
#endif
    ;
extern int cli_quiet;   /* --quiet: no notes (errors are still printed) */
void cli_note(const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 1, 2)))
#endif
    ;

/* ---- the leaf file helpers (fileio.c) --------------------------------- */

/* Flush and close f, with a message naming `name` if either fails
 * (a full disk shows here). 0 or -1. Closes f either way (fileio.c). */
int cli_fclose(FILE *f, const char *name);

/* All n bytes to fd, through EINTR and short writes (fileio.c, a leaf).
 * 0, or -1 with errno. */
int fd_write_all(int fd, const void *data, size_t n);

#endif
