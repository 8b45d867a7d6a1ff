/*
 * entry.c - the `reparam` program's entry: the standard streams held, the
 * options (options.c), then the plugin list, the batch form (batch_run.c)
 * or one run (run_one.c). Exit 0 when done, 1 for a failure while
 * running, 2 for a usage error.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <unistd.h>

#include "options.h"

/* Standard streams closed by the caller (>&-) are held by /dev/null, so
 * that the first file opened does not become "stdout" and take the
 * signal; a run that was to write to the closed stdout is refused. */
static int hold_closed_std_streams(void)
{
    int stdout_closed = 0;
    int fd;
    for (fd = 0; fd <= 2; fd++)
        if (fcntl(fd, F_GETFD) < 0 && errno == EBADF) {
            if (fd == STDOUT_FILENO)
                stdout_closed = 1;
            if (open("/dev/null", fd == 0 ? O_RDONLY : O_WRONLY) != fd)
                break;   /* nothing better to do: the checks below still hold */
        }
    return stdout_closed;
}

int main(int argc, char **argv)
{
    options o;
    int rc, closed = hold_closed_std_streams();
    rc = options_parse(argc, argv, &o);
    if (rc)
        return rc < 0 ? 0 : rc;
    o.stdout_closed = closed;
    if (o.list_plugins)
        rc = plugin_list() < 0 ? EXIT_RUN : 0;
    else if (o.out_dir)
        rc = batch(&o);
    else
        rc = run_one(&o, o.input, o.output);
    return rc;
}
