/*
 * fileio.c - the two ways bytes leave the program, with the messages a
 * failure gets: a whole buffer onto a descriptor, and the end of a stdio
 * stream. A leaf: the formats (sndfile_write.c, text_write.c, ...) and the
 * spools call it; it knows none of them.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <unistd.h>

#include "diag.h"

int fd_write_all(int fd, const void *data, size_t n)
{
    const unsigned char *buf = data;
    while (n > 0) {
        ssize_t k = write(fd, buf, n);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0)
            return -1;
        buf += k;
        n -= (size_t)k;
    }
    return 0;
}

int cli_fclose(FILE *f, const char *name)
{
    int rc = 0;
    if (fflush(f) != 0 || ferror(f)) {
        cli_error("%s: %s", name, cli_strerror(errno));
        rc = -1;
    }
    if (fclose(f) != 0 && rc == 0) {
        cli_error("%s: %s", name, cli_strerror(errno));
        rc = -1;
    }
    return rc;
}

