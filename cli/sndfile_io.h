/*
 * sndfile_io.h - the shared part of the libsndfile reader and writer
 * (sndfile_io.c). The reader and the writer themselves are declared in
 * formats.h.
 */
#ifndef CLI_SNDFILE_IO_H
#define CLI_SNDFILE_IO_H

#include <stddef.h>

#include <sndfile.h>

/* sf_open_fd (fd >= 0) or sf_open of path under the lock that guards
 * libsndfile's global error; NULL with libsndfile's message in why. */
SNDFILE *sndfile_open(int fd, const char *path, int mode, SF_INFO *info, char *why, size_t n);
/* sf_close under the same lock: 0, or libsndfile's code with its message
 * in why. */
int sndfile_close(SNDFILE *sf, char *why, size_t n);

/* "name: libsndfile's text", in the user's words where they are known
 * (cli_error). */
void sndfile_fail(const char *name, const char *text);

#endif
