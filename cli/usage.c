/*
 * usage.c - the usage lines and the usage error (exit 2) that every part
 * of the option parsing reports through: a leaf, below options.c,
 * options_values.c and options_check.c.
 */
#include <stdarg.h>
#include <stdio.h>

#include "options.h"

const char *const options_usage_text =
    "usage: reparam [options] -v VELOCITY INPUT OUTPUT\n"
    "       reparam [options] -v VELOCITY -o DIR INPUT...\n"
    "       reparam --regions -v VELOCITY INPUT\n"
    "       reparam --map FILE -v VELOCITY INPUT [OUTPUT]\n"
    "       reparam --plot FILE.svg -v VELOCITY INPUT [OUTPUT]\n"
    "       reparam --retime-labels IN OUT -v VELOCITY INPUT [OUTPUT]\n";

int options_usage_error(const char *fmt, ...)
{
    va_list ap;
    fputs("reparam: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\n%sTry 'reparam --help'.\n", options_usage_text);
    return EXIT_USAGE;
}
