/*
 * fuzz_file.h - what the file-reading fuzz targets share: the input's
 * bytes written to this process's own temporary file, named `name` (its
 * extension picks the reader). The path; the process aborts if it cannot.
 */
#ifndef FUZZ_FILE_H
#define FUZZ_FILE_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

static const char *fuzz_file(char *path, size_t size_of_path, const char *name,
                             const uint8_t *data, size_t size)
{
    FILE *f;
    if (!path[0])
        snprintf(path, size_of_path, "/tmp/fuzz-%ld-%s", (long)getpid(), name);
    f = fopen(path, "wb");
    if (!f || fwrite(data, 1, size, f) != size || fclose(f) != 0)
        abort();
    return path;
}

#endif
