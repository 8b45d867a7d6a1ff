/*
 * outfile.c - safe output. The result goes to a temporary file beside the
 * target and is renamed onto it only when everything has been written, so
 * a failed or interrupted run leaves no partial output and an existing file
 * as it was. SIGINT, SIGTERM, SIGHUP, SIGQUIT and SIGPIPE remove the temporaries before
 * the program dies of the signal. Devices and pipes (stdout, /dev/null,
 * /dev/full) are written directly: there is nothing to rename. A symlink
 * is written through to its target. A run's outputs (the signal, the
 * --map file) are committed together: all are synced before any is
 * renamed, and a failure in one leaves every target as it was.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"

/* The temporary files of this process (the outputs, the --map file, a
 * spooled stdin and its directory), for the signal handler: slot by slot,
 * so a spool file (registered first) goes before its directory. */
#define SLOTS 10
static char temp_path[SLOTS][4096];
static volatile sig_atomic_t have_temp[SLOTS];   /* 1: a file, 2: a directory */

static void on_signal(int sig)
{
    int i;
    for (i = 0; i < SLOTS; i++) {
        if (have_temp[i] == 1)
            unlink(temp_path[i]);
        else if (have_temp[i] == 2)
            rmdir(temp_path[i]);
    }
    signal(sig, SIG_DFL);
    raise(sig);
}

/* Every signal whose default ends the process: SIGPIPE too (stderr to a
 * closed pipe, with --progress), and SIGQUIT. */
static void catch_signals(void)
{
    static const int sigs[] = { SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGQUIT };
    struct sigaction sa;
    size_t i;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    for (i = 0; i < sizeof sigs / sizeof sigs[0]; i++) {
        struct sigaction old;
        /* a signal ignored at startup (nohup, a background job) stays so */
        if (sigaction(sigs[i], NULL, &old) == 0 && old.sa_handler == SIG_IGN)
            continue;
        sigaction(sigs[i], &sa, NULL);
    }
}

static int is_seekable(int fd)
{
    struct stat sb;
    return fstat(fd, &sb) == 0 && S_ISREG(sb.st_mode) && lseek(fd, 0, SEEK_CUR) >= 0;
}

int outfile_open(outfile *o, const char *target)
{
    struct stat st;
    const char *slash;
    size_t dirlen;
    mode_t mode = 0666, mask;
    o->target = target;
    o->fd = -1;
    o->real[0] = '\0';
    for (o->slot = 0; o->slot < SLOTS && have_temp[o->slot]; o->slot++)
        ;
    if (o->slot == SLOTS) {
        cli_error("%s: too many output files", target);
        return -1;
    }
    if (strcmp(target, "-") == 0) {
        o->slot = SLOTS;   /* nothing to rename: no slot */
        o->fd = STDOUT_FILENO;
        o->seekable = is_seekable(o->fd);
        return 0;
    }
    /* a symlink is written through: the temporary goes beside its target
     * and is renamed onto it, and the link stays */
    if (path_resolve(target, o->real, sizeof o->real) < 0)
        return -1;
    if (stat(o->real, &st) == 0) {
        if (S_ISDIR(st.st_mode)) {
            cli_error("%s: is a directory", target);
            return -1;
        }
        if (!S_ISREG(st.st_mode)) {
            o->slot = SLOTS;
            o->fd = open(o->real, O_WRONLY);
            if (o->fd < 0) {
                cli_error("%s: %s", target, cli_strerror(errno));
                return -1;
            }
            o->seekable = is_seekable(o->fd);
            return 0;
        }
        mode = st.st_mode & 07777;
    } else {
        mask = umask(0);
        umask(mask);
        mode = 0666 & ~mask;
    }
    slash = strrchr(o->real, '/');
    dirlen = slash ? (size_t)(slash - o->real) + 1 : 0;
    if (strlen(o->real) + 24 > sizeof temp_path[0]) {
        cli_error("%s: the path is too long", target);
        return -1;
    }
    memcpy(temp_path[o->slot], o->real, dirlen);
    snprintf(temp_path[o->slot] + dirlen, sizeof temp_path[0] - dirlen, ".%s.reparam-XXXXXX",
             o->real + dirlen);
    catch_signals();
    o->fd = mkstemp(temp_path[o->slot]);
    if (o->fd < 0) {
        cli_error("%s: cannot create a file beside it: %s", target, cli_strerror(errno));
        temp_path[o->slot][0] = '\0';
        return -1;
    }
    have_temp[o->slot] = 1;
    fchmod(o->fd, mode);
    o->seekable = 1;
    return 0;
}

/* Sync and close one output's descriptor. 0 or -1 after a message. */
static int settle(outfile *o)
{
    int rc = 0;
    if (o->fd < 0 || o->fd == STDOUT_FILENO) {
        o->fd = -1;
        return 0;
    }
    if (o->slot < SLOTS && have_temp[o->slot] && fsync(o->fd) != 0) {
        cli_error("%s: %s", o->target, cli_strerror(errno));
        rc = -1;
    }
    if (close(o->fd) != 0 && rc == 0) {
        cli_error("%s: %s", o->target, cli_strerror(errno));
        rc = -1;
    }
    o->fd = -1;
    return rc;
}

int outfile_commit_all(outfile *const *o, int n)
{
    int i, rc = 0;
    /* everything is on disk before the first rename: a full disk or an
     * I/O error in any output keeps every target as it was */
    for (i = 0; i < n; i++)
        if (o[i] && settle(o[i]) < 0)
            rc = -1;
    for (i = 0; i < n; i++) {
        if (!o[i] || o[i]->slot >= SLOTS || !have_temp[o[i]->slot])
            continue;
        if (rc == 0 && rename(temp_path[o[i]->slot], o[i]->real) != 0) {
            cli_error("%s: %s", o[i]->target, cli_strerror(errno));
            rc = -1;
        }
        if (rc != 0)
            unlink(temp_path[o[i]->slot]);
        have_temp[o[i]->slot] = 0;
    }
    return rc;
}

int outfile_commit(outfile *o)
{
    return outfile_commit_all(&o, 1);
}

void outfile_discard(outfile *o)
{
    if (o->fd >= 0 && o->fd != STDOUT_FILENO)
        close(o->fd);
    o->fd = -1;
    if (o->slot < SLOTS && have_temp[o->slot]) {
        unlink(temp_path[o->slot]);
        have_temp[o->slot] = 0;
    }
}

int cli_temp_add(const char *path, int is_dir)
{
    int i;
    for (i = 0; i < SLOTS && have_temp[i]; i++)
        ;
    if (i == SLOTS || strlen(path) >= sizeof temp_path[0])
        return -1;
    strcpy(temp_path[i], path);
    catch_signals();
    have_temp[i] = is_dir ? 2 : 1;
    return i;
}

void cli_temp_forget(int slot)
{
    if (slot >= 0 && slot < SLOTS)
        have_temp[slot] = 0;
}
