/*
 * numbers.c - numbers and times as the command line takes them: a finite
 * decimal or a ratio A/B (45/33.3333), seconds with an optional s, or a
 * clock time m:ss.s. A leaf: the options and the -v check both use it.
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "options.h"

/* A finite number; blanks around it are ignored on both sides, as strtod
 * ignores them before it (' 1' and '1 ' alike). A ratio A/B of two such
 * numbers is their quotient (45/33.3333). */
int parse_real(const char *s, double *v)
{
    char *end;
    const char *d = s;
    /* decimal only, as every number of the command line (--range's
     * frames too): strtod would take 0x10 as sixteen */
    while (*d == ' ' || *d == '\t' || *d == '+' || *d == '-')
        d++;
    if (d[0] == '0' && (d[1] == 'x' || d[1] == 'X'))
        return 0;
    errno = 0;
    *v = strtod(s, &end);
    if (end == s)
        return 0;
    while (*end == ' ' || *end == '\t')
        end++;
    if (*end == '/' && errno == 0 && isfinite(*v)) {
        double den;
        if (!parse_real(end + 1, &den) || strchr(end + 1, '/') || den == 0.0)
            return 0;
        *v /= den;
        return isfinite(*v);
    }
    return !*end && errno == 0 && isfinite(*v);
}

/* A clock time [h:]m:ss[.s] in seconds: minutes and seconds two digits
 * each, below 60. 1, or 0 if it is not one. */
static int clock_seconds(const char *s, double *v)
{
    double field[3] = { 0, 0, 0 };
    int n = 0, digits = 0;
    const char *p = s;
    for (; *p >= '0' && *p <= '9'; p++, digits++)
        field[0] = field[0] * 10 + (*p - '0');
    while (*p == ':' && n < 2 && digits > 0) {
        for (n++, p++, digits = 0; *p >= '0' && *p <= '9'; p++, digits++)
            field[n] = field[n] * 10 + (*p - '0');
        if (digits != 2 || field[n] >= 60)
            return 0;
    }
    if (n == 0)
        return 0;
    if (*p == '.') {
        double scale = 0.1;
        for (p++; *p >= '0' && *p <= '9'; p++, scale /= 10)
            field[n] += scale * (*p - '0');
    }
    if (*p)
        return 0;
    *v = n == 1 ? field[0] * 60 + field[1] : field[0] * 3600 + field[1] * 60 + field[2];
    return 1;
}

/* Seconds as a number, with an optional s, or as a clock time [h:]m:ss[.s]
 * (3:25.5), as the velocity file takes them. 1, or 0 if it is neither. */
int parse_seconds(const char *s, double *v)
{
    char buf[64];
    size_t len = strlen(s);
    if (len > 0 && len < sizeof buf && s[len - 1] == 's' && !strchr(s, ':')) {
        memcpy(buf, s, len - 1);
        buf[len - 1] = '\0';
        return parse_real(buf, v);
    }
    if (!strchr(s, ':'))
        return parse_real(s, v);
    return clock_seconds(s, v);
}
