/*
 * paths.c - which file a name really is. Two rules of safe output
 * (doc/DESIGN.md, "Safe output") need it:
 * - every file a run writes differs from every file it reads and from
 *   every other file it writes, by inode, not by spelling;
 * - a symlink given as an output is written through to its target, so the
 *   link stays a link and the target gets the new data.
 */
#define _XOPEN_SOURCE 700   /* realpath */
#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"

#define MAX_LINKS 40   /* as the kernel's own limit (ELOOP) */

/* Follow the links; 0, or an errno value (ENAMETOOLONG, ELOOP, ...). */
static int resolve(const char *path, char *out, size_t size)
{
    char link[PATH_MAX], next[PATH_MAX];
    int hops;
    if (strlen(path) >= size)
        return ENAMETOOLONG;
    strcpy(out, path);
    for (hops = 0; hops < MAX_LINKS; hops++) {
        struct stat sb;
        ssize_t n;
        const char *slash;
        size_t dirlen;
        if (lstat(out, &sb) != 0 || !S_ISLNK(sb.st_mode))
            return 0;   /* the name itself (or a new file) is where data lands */
        n = readlink(out, link, sizeof link - 1);
        if (n < 0)
            return errno;
        link[n] = '\0';
        /* a relative link is relative to the directory that holds it */
        slash = strrchr(out, '/');
        dirlen = link[0] != '/' && slash ? (size_t)(slash - out) + 1 : 0;
        if (dirlen + (size_t)n >= sizeof next || dirlen + (size_t)n >= size)
            return ENAMETOOLONG;
        memcpy(next, out, dirlen);
        memcpy(next + dirlen, link, (size_t)n + 1);
        strcpy(out, next);
    }
    return ELOOP;
}

int path_resolve(const char *path, char *out, size_t size)
{
    int e = resolve(path, out, size);
    if (e)
        cli_error("%s: %s", path, strerror(e));
    return e ? -1 : 0;
}

/* What a name is: an inode when it exists, else the directory entry it
 * would create (its directory's real path and its last component). */
typedef struct file_id {
    int known;          /* 0: nothing to compare (a device, stdout)     */
    int exists;
    dev_t dev;
    ino_t ino;
    char entry[2 * PATH_MAX + 2];
} file_id;

static void identify(const file_use *u, file_id *id)
{
    struct stat sb;
    char target[PATH_MAX], dir[PATH_MAX], real[PATH_MAX];
    const char *slash, *base;
    memset(id, 0, sizeof *id);
    if (!strcmp(u->path, "-")) {
        /* stdin redirected from a file is that file; stdout is not
         * compared (the shell has already opened it) */
        if (!u->writes && fstat(STDIN_FILENO, &sb) == 0 && S_ISREG(sb.st_mode)) {
            id->known = id->exists = 1;
            id->dev = sb.st_dev;
            id->ino = sb.st_ino;
        }
        return;
    }
    if (stat(u->path, &sb) == 0) {
        /* devices and pipes may be read and written by anyone: /dev/null
         * twice is no loss */
        if (S_ISREG(sb.st_mode) || S_ISDIR(sb.st_mode)) {
            id->known = id->exists = 1;
            id->dev = sb.st_dev;
            id->ino = sb.st_ino;
        }
        return;
    }
    if (!u->writes)
        return;   /* a read that fails says so itself */
    /* a new file, perhaps through a dangling link */
    if (resolve(u->path, target, sizeof target) != 0)
        return;
    slash = strrchr(target, '/');
    base = slash ? slash + 1 : target;
    if (slash) {
        size_t n = (size_t)(slash - target);
        memcpy(dir, target, n);
        dir[n] = '\0';
        if (n == 0)
            strcpy(dir, "/");
    } else {
        strcpy(dir, ".");
    }
    if (!realpath(dir, real))
        return;   /* no such directory: opening it will say so */
    id->known = 1;
    snprintf(id->entry, sizeof id->entry, "%s/%s", real, base);
}

static int same(const file_id *a, const file_id *b)
{
    if (!a->known || !b->known || a->exists != b->exists)
        return 0;
    return a->exists ? a->dev == b->dev && a->ino == b->ino : !strcmp(a->entry, b->entry);
}

int files_distinct(const file_use *uses, int n)
{
    file_id ids[FILE_USES_MAX];
    const char *other;
    int i, j;
    if (n > FILE_USES_MAX)
        n = FILE_USES_MAX;
    for (i = 0; i < n; i++)
        identify(&uses[i], &ids[i]);
    for (i = 0; i < n; i++) {
        if (!uses[i].writes)
            continue;
        for (j = 0; j < n; j++) {
            if (j == i || (uses[j].writes && j > i) || !same(&ids[i], &ids[j]))
                continue;
            other = !strcmp(uses[j].path, "-")              ? " (stdin)"
                    : !strcmp(uses[i].path, uses[j].path) ? ""
                                                           : NULL;
            cli_error("%s: the %s is the %s%s%s; write to another file", uses[i].path,
                      uses[i].what, uses[j].what, other ? other : " ",
                      other ? "" : uses[j].path);
            return -1;
        }
    }
    return 0;
}
