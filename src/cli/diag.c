/*
 * diag.c - diagnostics on stderr: "reparam: " + message. stdout never
 * carries them, since it may carry the signal.
 */
#include <stdarg.h>
#include <stdio.h>

#include "cli.h"

int cli_quiet;

void cli_error(const char *fmt, ...)
{
    va_list ap;
    fputs("reparam: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

void cli_note(const char *fmt, ...)
{
    va_list ap;
    if (cli_quiet)
        return;
    fputs("reparam: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}
