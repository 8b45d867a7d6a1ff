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
 *
 * Where the file system has it (Linux's O_TMPFILE: ext4, xfs, btrfs,
 * tmpfs), the temporary has no name at all until the commit links it in
 * beside the target and renames it onto it, so that even SIGKILL, which no
 * handler sees, leaves nothing behind. Elsewhere it is a named file,
 * .NAME.reparam-XXXXXX, which the handled signals remove.
 */
#define _GNU_SOURCE   /* O_TMPFILE, linkat's AT_SYMLINK_FOLLOW: Linux, tested for below */
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "outfile.h"

/* The temporary files of this process (the outputs, the --map file, a
 * spooled stdin and its directory), for the signal handler: slot by slot,
 * so a spool file (registered first) goes before its directory. Clips of
 * a batch run side by side (-j with -o), so a slot is claimed under a
 * lock, held (HELD: the handler passes it by) while its path is written,
 * and only then marked a file or a directory, under the lock again: every
 * change of a slot's state is, so that a claim's scan never races one. */
#define SLOTS 64
enum { FREE, A_FILE, A_DIR, HELD };
static char temp_path[SLOTS][4096];
static volatile sig_atomic_t have_temp[SLOTS];
static pthread_mutex_t slot_lock = PTHREAD_MUTEX_INITIALIZER;

/* A slot back to FREE, under the lock too: the next thread to claim it
 * writes its path where this one wrote (the lock orders the two). */
static void slot_release(int i)
{
    pthread_mutex_lock(&slot_lock);
    have_temp[i] = FREE;
    pthread_mutex_unlock(&slot_lock);
}

/* A held slot marked a file or a directory once its path is written:
 * under the lock too, since another thread's claim reads every slot. */
static void slot_mark(int i, int kind)
{
    pthread_mutex_lock(&slot_lock);
    have_temp[i] = kind;
    pthread_mutex_unlock(&slot_lock);
}

/* A free slot, now HELD; SLOTS when all are taken. */
static int slot_claim(void)
{
    int i;
    pthread_mutex_lock(&slot_lock);
    for (i = 0; i < SLOTS && have_temp[i] != FREE; i++)
        ;
    if (i < SLOTS)
        have_temp[i] = HELD;
    pthread_mutex_unlock(&slot_lock);
    return i;
}

static void on_signal(int sig)
{
    int i;
    for (i = 0; i < SLOTS; i++) {
        if (have_temp[i] == A_FILE)
            unlink(temp_path[i]);
        else if (have_temp[i] == A_DIR)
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

/* An unnamed file in the directory of `real` (O_TMPFILE), or -1 where the
 * system or the file system has none (then a named temporary is used). A
 * commit links it through /proc/self/fd, so that must be there too. */
static int open_unnamed(const char *real, mode_t mode)
{
#ifdef O_TMPFILE
    char dir[4096];
    const char *slash = strrchr(real, '/');
    int fd;
    if (access("/proc/self/fd", X_OK) != 0)
        return -1;
    if (!slash)
        strcpy(dir, ".");
    else if (slash == real)
        strcpy(dir, "/");
    else
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - real), real);
    fd = open(dir, O_TMPFILE | O_WRONLY, mode);
    return fd;
#else
    (void)real, (void)mode;
    return -1;
#endif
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
    o->unnamed = 0;
    o->real[0] = '\0';
    o->slot = SLOTS;   /* none until a named temporary needs one */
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
    if (strlen(o->real) + 24 > sizeof o->link_name) {
        cli_error("%s: the path is too long", target);
        return -1;
    }
    memcpy(o->link_name, o->real, dirlen);
    snprintf(o->link_name + dirlen, sizeof o->link_name - dirlen, ".%s.reparam-XXXXXX",
             o->real + dirlen);
    catch_signals();
    o->fd = open_unnamed(o->real, mode);
    o->unnamed = o->fd >= 0;
    if (o->unnamed) {
        /* link_name is the name it gets at the commit; it needs a slot
         * only then */
        fchmod(o->fd, mode);
        o->seekable = 1;
        return 0;
    }
    o->slot = slot_claim();
    if (o->slot == SLOTS) {
        cli_error("%s: too many output files at once", target);
        return -1;
    }
    strcpy(temp_path[o->slot], o->link_name);
    o->fd = mkstemp(temp_path[o->slot]);
    if (o->fd < 0) {
        cli_error("%s: cannot create a file beside it: %s", target, cli_strerror(errno));
        slot_release(o->slot);
        o->slot = SLOTS;
        return -1;
    }
    slot_mark(o->slot, A_FILE);
    fchmod(o->fd, mode);
    o->seekable = 1;
    return 0;
}

/* Sync and close one output's descriptor (an unnamed one stays open: it
 * is the file until it is linked). 0 or -1 after a message. */
static int settle(outfile *o)
{
    int rc = 0;
    if (o->fd < 0 || o->fd == STDOUT_FILENO) {
        o->fd = -1;
        return 0;
    }
    if (((o->slot < SLOTS && have_temp[o->slot] == A_FILE) || o->unnamed) && fsync(o->fd) != 0) {
        cli_error("%s: %s", o->target, cli_strerror(errno));
        rc = -1;
    }
    if (o->unnamed)
        return rc;
    if (close(o->fd) != 0 && rc == 0) {
        cli_error("%s: %s", o->target, cli_strerror(errno));
        rc = -1;
    }
    o->fd = -1;
    return rc;
}

/* An unnamed output into its target: linked in under its temporary name
 * (held for the signal handler for that moment), then renamed onto the
 * target, as a named temporary is. 0 or -1 after a message. */
static int link_unnamed(outfile *o)
{
    char proc[64];
    int slot, rc = 0, tries;
    size_t n = strlen(o->link_name);   /* it ends in XXXXXX, as mkstemp's */
    snprintf(proc, sizeof proc, "/proc/self/fd/%d", o->fd);
    slot = -1;
    for (tries = 0; tries < 100; tries++) {
        char digits[16];
        /* six digits of the pid and the try (a name another run holds is
         * skipped) */
        snprintf(digits, sizeof digits, "%06u",
                 (unsigned)(((unsigned long)getpid() * 31u + (unsigned long)tries * 7919u) %
                            1000000u));
        memcpy(o->link_name + n - 6, digits, 6);
        cli_temp_forget(slot);
        slot = cli_temp_add(o->link_name, 0);
        if (linkat(AT_FDCWD, proc, AT_FDCWD, o->link_name, AT_SYMLINK_FOLLOW) == 0)
            break;
        if (errno != EEXIST) {
            tries = 100;
            break;
        }
    }
    if (tries == 100) {
        cli_error("%s: %s", o->target, cli_strerror(errno));
        rc = -1;
    } else if (rename(o->link_name, o->real) != 0) {
        cli_error("%s: %s", o->target, cli_strerror(errno));
        unlink(o->link_name);
        rc = -1;
    }
    cli_temp_forget(slot);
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
        if (o[i] && o[i]->unnamed) {
            if (rc == 0 && link_unnamed(o[i]) < 0)
                rc = -1;
            close(o[i]->fd);   /* unlinked, the file goes with it */
            o[i]->fd = -1;
            o[i]->unnamed = 0;
            continue;
        }
        if (!o[i] || o[i]->slot >= SLOTS || have_temp[o[i]->slot] != A_FILE)
            continue;
        if (rc == 0 && rename(temp_path[o[i]->slot], o[i]->real) != 0) {
            cli_error("%s: %s", o[i]->target, cli_strerror(errno));
            rc = -1;
        }
        if (rc != 0)
            unlink(temp_path[o[i]->slot]);
        slot_release(o[i]->slot);
        o[i]->slot = SLOTS;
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
        close(o->fd);   /* an unnamed one is gone with it */
    o->fd = -1;
    o->unnamed = 0;
    if (o->slot < SLOTS && have_temp[o->slot] == A_FILE) {
        unlink(temp_path[o->slot]);
        slot_release(o->slot);
        o->slot = SLOTS;
    }
}

int cli_temp_add(const char *path, int is_dir)
{
    int i;
    if (strlen(path) >= sizeof temp_path[0] || (i = slot_claim()) == SLOTS)
        return -1;
    strcpy(temp_path[i], path);
    catch_signals();
    slot_mark(i, is_dir ? A_DIR : A_FILE);
    return i;
}

void cli_temp_forget(int slot)
{
    if (slot >= 0 && slot < SLOTS)
        slot_release(slot);
}
