/*
 * plugin_host.h - the plugin loader that `reparam --plugin` and `--list-plugins`
 * use: finds a plugin file on the search path, opens it, and checks each
 * descriptor's ABI version and struct size before reading anything else.
 *
 * Search path: REPARAM_PLUGIN_PATH (directories separated by ':'), then
 * $HOME/.reparam/plugins, then the install directory (RPI_PLUGIN_DIR, set
 * by the Makefile to PREFIX/lib/reparam/plugins). A name with a '/' is used
 * as it is.
 */
#ifndef RPI_HOST_H
#define RPI_HOST_H

#include <stdio.h>

#include "reparam_plugin.h"

typedef struct rph_plugin {
    void *handle;                 /* from dlopen                         */
    const rpp_descriptor *desc;   /* the chosen descriptor               */
    char path[4096];              /* the file it came from               */
} rph_plugin;

/* Open "FILE[:LABEL]" (the first descriptor when LABEL is absent). 0, or
 * -1 with a message ("FILE: ...") in err. */
int rph_open(const char *spec, rph_plugin *plugin, char *err, size_t err_size);

/* Whether descriptor d may be used by this host: 0, or -1 with the reason
 * in err. Reads struct_size and the ABI version before anything else. */
int rph_check(const rpp_descriptor *d, char *err, size_t err_size);

void rph_close(rph_plugin *plugin);

/* One line per plugin found on the search path: "LABEL  NAME  (FILE)",
 * with its parameters below; broken files get a line saying why. Returns
 * the number of usable descriptors. */
int rph_list(FILE *out);

/* Whether d can drain a stream of doubles (ABI 1.1: its descriptor is
 * long enough to hold drain64, and has one). */
int rph_has_drain64(const rpp_descriptor *d);

/* Index of parameter `id`, or -1. */
int rph_param_index(const rpp_descriptor *d, const char *id);

#endif
