/*
 * outfile.h - the output side's safety: the size guard, which file a name
 * is, and the output file written beside its target and renamed on success.
 */
#ifndef RPI_CLI_OUTFILE_H
#define RPI_CLI_OUTFILE_H

#include "formats.h"

/* ---- the output's size (size_guard.c) -------------------------------- */

/* Before the first sample: note an output above 1 GiB, and refuse one
 * above 1 TiB or the free space of its file system unless `force` (a
 * compressed format's bound after its format's best ratio; stdout, "-",
 * only where it is a regular file). 0, or -1 after a message. */
int size_guard(const char *output, const fmt_spec *spec, const reader *in, long long frames,
               int force);

/* ---- which file a name is (paths.c) ---------------------------------- */

/* One file a run reads or writes, named for messages ("input", "output",
 * "velocity file", "--map file"). "-" is stdin or stdout. */
typedef struct file_use {
    const char *path;
    const char *what;
    int writes;
} file_use;
#define FILE_USES_MAX 16

/* Refuse a run where a file written is a file read, or is written twice:
 * the same inode, or the same new directory entry, however spelled (links
 * followed). Any number of uses (a batch's whole run), in n log n.
 * 0, or -1 after a message. */
int files_distinct(const file_use *uses, size_t n);
/* Follow the symlinks of path to the name the data lands under (the path
 * itself when it is no link). 0, or -1 after a message. */
int path_resolve(const char *path, char *out, size_t size);

/* ---- the output file: temporary beside the target, renamed on success */

typedef struct outfile {
    const char *target;    /* the path the user gave, "-" for stdout    */
    char real[4096];       /* where it lands: the target of its links   */
    int fd;
    int seekable;
    int slot;              /* which temporary-file slot it holds        */
    int unnamed;           /* fd is an O_TMPFILE, linked in at the commit */
    char link_name[4096];  /* the name it is linked under, then renamed */
} outfile;

/* Open the output: a temporary file beside the link-resolved target, or
 * the device itself. 0 or -1 after a message. */
int outfile_open(outfile *o, const char *target);
/* Sync and close every output, then rename each temporary onto its
 * target; a failure in any of them removes all temporaries and leaves
 * every target as it was. NULL entries are skipped. 0 or -1 after a
 * message. */
int outfile_commit_all(outfile *const *o, int n);
int outfile_commit(outfile *o);
/* Remove the temporary; the target stays as it was. */
void outfile_discard(outfile *o);
/* Another temporary for the signal handler to remove (a spooled stdin, its
 * directory): its slot, or -1 when none is free. cli_temp_forget once it
 * is gone. */
int cli_temp_add(const char *path, int is_dir);
void cli_temp_forget(int slot);

/* Finish the writer, then commit its output together with the others in
 * `also` (the --map file), or discard them all after a failure; notes the
 * clipped samples. 0 or -1 after a message. */
int output_finish(writer *w, outfile *o, outfile *const *also, int n_also);

#endif
