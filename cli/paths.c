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

#include "outfile.h"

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
    char *entry;        /* malloc'd, for a file not yet there           */
    size_t use;         /* its index in the uses given                  */
} file_id;

/* 0, or -1 when out of memory */
static int identify(const file_use *u, file_id *id)
{
    struct stat sb;
    char target[PATH_MAX], dir[PATH_MAX], real[PATH_MAX];
    const char *slash, *base;
    size_t n;
    memset(id, 0, sizeof *id);
    if (!strcmp(u->path, "-")) {
        /* stdin redirected from a file is that file; stdout is not
         * compared (the shell has already opened it) */
        if (!u->writes && fstat(STDIN_FILENO, &sb) == 0 && S_ISREG(sb.st_mode)) {
            id->known = id->exists = 1;
            id->dev = sb.st_dev;
            id->ino = sb.st_ino;
        }
        return 0;
    }
    if (stat(u->path, &sb) == 0) {
        /* devices and pipes may be read and written by anyone: /dev/null
         * twice is no loss */
        if (S_ISREG(sb.st_mode) || S_ISDIR(sb.st_mode)) {
            id->known = id->exists = 1;
            id->dev = sb.st_dev;
            id->ino = sb.st_ino;
        }
        return 0;
    }
    if (!u->writes)
        return 0;   /* a read that fails says so itself */
    /* a new file, perhaps through a dangling link */
    if (resolve(u->path, target, sizeof target) != 0)
        return 0;
    slash = strrchr(target, '/');
    base = slash ? slash + 1 : target;
    if (slash) {
        n = (size_t)(slash - target);
        memcpy(dir, target, n);
        dir[n] = '\0';
        if (n == 0)
            strcpy(dir, "/");
    } else {
        strcpy(dir, ".");
    }
    if (!realpath(dir, real))
        return 0;   /* no such directory: opening it will say so */
    n = strlen(real) + 1 + strlen(base) + 1;
    if (!(id->entry = malloc(n)))
        return -1;
    snprintf(id->entry, n, "%s/%s", real, base);
    id->known = 1;
    return 0;
}

/* The order that puts one file's uses next to each other, each file's in
 * the order they were given; the unknown ones last. */
static int by_file(const void *pa, const void *pb)
{
    const file_id *x = pa, *y = pb;
    int c;
    if (x->known != y->known)
        return x->known ? -1 : 1;
    if (x->known && x->exists != y->exists)
        return x->exists ? -1 : 1;
    if (x->known && x->exists) {
        if (x->dev != y->dev)
            return x->dev < y->dev ? -1 : 1;
        if (x->ino != y->ino)
            return x->ino < y->ino ? -1 : 1;
    } else if (x->known && (c = strcmp(x->entry, y->entry)) != 0) {
        return c;
    }
    return x->use < y->use ? -1 : x->use > y->use;
}

static int same(const file_id *a, const file_id *b)
{
    if (!a->known || !b->known || a->exists != b->exists)
        return 0;
    return a->exists ? a->dev == b->dev && a->ino == b->ino : !strcmp(a->entry, b->entry);
}

int files_distinct(const file_use *uses, size_t n)
{
    file_id *ids = calloc(n ? n : 1, sizeof *ids);
    size_t i, g, end, bad_w = (size_t)-1, bad_o = 0;
    const char *other;
    int rc = 0;
    if (!ids) {
        cli_error("out of memory");
        return -1;
    }
    for (i = 0; i < n && rc == 0; i++) {
        rc = identify(&uses[i], &ids[i]);
        ids[i].use = i;
    }
    if (rc < 0) {
        cli_error("out of memory");
        goto end;
    }
    /* one file's uses side by side: n log n for a batch of many clips */
    qsort(ids, n, sizeof *ids, by_file);
    for (g = 0; g < n && ids[g].known; g = end) {
        size_t w1 = (size_t)-1, w2 = (size_t)-1, r1 = (size_t)-1, w, o;
        for (end = g; end < n && same(&ids[g], &ids[end]); end++) {
            size_t u = ids[end].use;
            if (!uses[u].writes)
                r1 = r1 == (size_t)-1 ? u : r1;
            else if (w1 == (size_t)-1)
                w1 = u;
            else if (w2 == (size_t)-1)
                w2 = u;
        }
        /* a file written and read: the first writer and the first reader;
         * written twice: the second writer and the first */
        if (w1 == (size_t)-1 || (r1 == (size_t)-1 && w2 == (size_t)-1))
            continue;
        w = r1 != (size_t)-1 ? w1 : w2;
        o = r1 != (size_t)-1 ? r1 : w1;
        /* the first that the uses' own order meets, as a reader would */
        if (bad_w == (size_t)-1 || w < bad_w)
            bad_w = w, bad_o = o;
    }
    if (bad_w != (size_t)-1) {
        other = !strcmp(uses[bad_o].path, "-")                 ? " (stdin)"
                : !strcmp(uses[bad_w].path, uses[bad_o].path) ? ""
                                                               : NULL;
        cli_error("%s: the %s is the %s%s%s; write to another file", uses[bad_w].path,
                  uses[bad_w].what, uses[bad_o].what, other ? other : " ",
                  other ? "" : uses[bad_o].path);
        rc = -1;
    }
end:
    for (i = 0; i < n; i++)
        free(ids[i].entry);
    free(ids);
    return rc;
}
