/*
 * plugin_host.c - see plugin_host.h.
 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <dlfcn.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "plugin_host.h"

#ifndef RPI_PLUGIN_DIR
#define RPI_PLUGIN_DIR "/usr/local/lib/reparam/plugins"
#endif

/* What a host takes from a plugin, so that nothing it returns makes the
 * host loop, crash or print without end (doc/DESIGN.md). */
#define RPH_MAX_DESCRIPTORS 256   /* discovery: index 256 must give NULL    */
#define RPH_MAX_PARAMS 256
#define RPH_MAX_CHOICES 256
#define RPH_MAX_TEXT 256          /* labels and parameter ids               */

/* Parameter k of descriptor d: an id (what -P names), a name, a type of
 * the ABI, an ordered finite range with its default inside for numbers,
 * a bounded NULL-terminated list for choices. */
static int check_param(const rpp_descriptor *d, uint32_t k, char *err, size_t n)
{
    const rpp_param *q = &d->params[k];
    size_t c;
    if (q->struct_size < sizeof(rpp_param)) {
        snprintf(err, n, "descriptor '%s': parameter %u is %u bytes; ABI %d.0 needs %u",
                 d->label, (unsigned)k, (unsigned)q->struct_size, RPP_ABI_MAJOR,
                 (unsigned)sizeof(rpp_param));
        return -1;
    }
    if (!q->id || !*q->id || strlen(q->id) > RPH_MAX_TEXT || !q->name) {
        snprintf(err, n, "descriptor '%s': parameter %u has no id or no name", d->label,
                 (unsigned)k);
        return -1;
    }
    if (q->type < RPP_PARAM_NUMBER || q->type > RPP_PARAM_PATH) {
        snprintf(err, n, "descriptor '%s': parameter '%s' has type %u, which the ABI does not "
                 "have", d->label, q->id, (unsigned)q->type);
        return -1;
    }
    if ((q->type == RPP_PARAM_NUMBER || q->type == RPP_PARAM_INTEGER) &&
        !(q->min <= q->max && q->default_number >= q->min && q->default_number <= q->max)) {
        snprintf(err, n, "descriptor '%s': parameter '%s' has the range [%g, %g] and the "
                 "default %g", d->label, q->id, q->min, q->max, q->default_number);
        return -1;
    }
    if (q->type == RPP_PARAM_CHOICE) {
        for (c = 0; q->choices && c < RPH_MAX_CHOICES && q->choices[c]; c++)
            ;
        if (!q->choices || c == 0 || c == RPH_MAX_CHOICES) {
            snprintf(err, n, "descriptor '%s': parameter '%s' has no list of choices, or one "
                     "of %d or more", d->label, q->id, RPH_MAX_CHOICES);
            return -1;
        }
    }
    return 0;
}

int rph_has_drain64(const rpp_descriptor *d)
{
    return d->struct_size >= RPP_DESCRIPTOR_SIZE_1_1 && d->drain64 != NULL;
}

int rph_check(const rpp_descriptor *d, char *err, size_t n)
{
    /* struct_size and the version are the first fields in every version */
    if (d->struct_size < RPP_DESCRIPTOR_SIZE_1_0) {
        snprintf(err, n, "its descriptor is %u bytes; ABI %d.0 needs at least %u",
                 (unsigned)d->struct_size, RPP_ABI_MAJOR, (unsigned)RPP_DESCRIPTOR_SIZE_1_0);
        return -1;
    }
    if (d->abi_major != RPP_ABI_MAJOR) {
        snprintf(err, n, "it was built for plugin ABI %u.%u; this host takes %d.x",
                 (unsigned)d->abi_major, (unsigned)d->abi_minor, RPP_ABI_MAJOR);
        return -1;
    }
    if (!d->label || !d->name || !d->create || !d->destroy || !d->set_param || !d->start ||
        !d->process || !d->drain || !d->output_length || !d->reset || !d->stop ||
        !d->error_detail || (d->param_count && !d->params)) {
        snprintf(err, n, "descriptor '%s' lacks a field that ABI %d.0 requires",
                 d->label ? d->label : "?", RPP_ABI_MAJOR);
        return -1;
    }
    if (!*d->label || strlen(d->label) > RPH_MAX_TEXT) {
        snprintf(err, n, "its label is empty or longer than %d bytes", RPH_MAX_TEXT);
        return -1;
    }
    if (d->param_count > RPH_MAX_PARAMS) {
        snprintf(err, n, "descriptor '%s' has %u parameters (a host takes at most %d)",
                 d->label, (unsigned)d->param_count, RPH_MAX_PARAMS);
        return -1;
    }
    {
        uint32_t k;
        for (k = 0; k < d->param_count; k++)
            if (check_param(d, k, err, n) < 0)
                return -1;
    }
    return 0;
}

/* The i-th directory of the search path into buf; 0 past the last. */
static int search_dir(int i, char *buf, size_t n)
{
    const char *env = getenv("REPARAM_PLUGIN_PATH"), *home = getenv("HOME");
    int k = 0;
    if (env && *env) {
        const char *s = env;
        while (*s) {
            const char *e = strchr(s, ':');
            size_t len = e ? (size_t)(e - s) : strlen(s);
            if (len > 0) {
                if (k == i) {
                    snprintf(buf, n, "%.*s", (int)len, s);
                    return 1;
                }
                k++;
            }
            if (!e)
                break;
            s = e + 1;
        }
    }
    if (home && *home) {
        if (k == i) {
            snprintf(buf, n, "%s/.reparam/plugins", home);
            return 1;
        }
        k++;
    }
    if (k == i) {
        snprintf(buf, n, "%s", RPI_PLUGIN_DIR);
        return 1;
    }
    return 0;
}

/* dir + "/" + name + suffix into dst; 0, or -1 if it does not fit. */
static int join(char *dst, size_t n, const char *dir, const char *name, const char *suffix)
{
    size_t a = strlen(dir), b = strlen(name), c = strlen(suffix);
    if (a + 1 + b + c + 1 > n)
        return -1;
    memcpy(dst, dir, a);
    dst[a] = '/';
    memcpy(dst + a + 1, name, b);
    memcpy(dst + a + 1 + b, suffix, c + 1);
    return 0;
}

static int exists(const char *p)
{
    struct stat sb;
    return stat(p, &sb) == 0 && S_ISREG(sb.st_mode);
}

/* dlopen and the discovery function; NULL with err set. */
static rpp_discovery_fn open_file(const char *path, void **handle, char *err, size_t n)
{
    void *sym;
    rpp_discovery_fn fn;
    *handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!*handle) {
        snprintf(err, n, "%s", dlerror());
        return NULL;
    }
    sym = dlsym(*handle, RPP_DISCOVERY_SYMBOL);
    if (!sym) {
        snprintf(err, n, "%.400s: no function %s: not a reparam plugin", path,
                 RPP_DISCOVERY_SYMBOL);
        dlclose(*handle);
        *handle = NULL;
        return NULL;
    }
    /* POSIX: a data pointer from dlsym converts to a function pointer */
    memcpy(&fn, &sym, sizeof fn);
    return fn;
}

/* Whether discovery ends: NULL at index RPH_MAX_DESCRIPTORS at the
 * latest (every loop over the indices below stops there). */
static int discovery_ends(rpp_discovery_fn fn)
{
    uint32_t i;
    for (i = 0; i <= RPH_MAX_DESCRIPTORS; i++)
        if (!fn(i))
            return 1;
    return 0;
}

int rph_open(const char *spec, rph_plugin *p, char *err, size_t n)
{
    char file[4096], dir[4096];
    const char *colon = strrchr(spec, ':'), *slash = strrchr(spec, '/'), *label = NULL;
    rpp_discovery_fn fn;
    uint32_t i;
    size_t len;
    memset(p, 0, sizeof *p);
    if (colon && (!slash || colon > slash)) {
        label = colon + 1;
        len = (size_t)(colon - spec);
    } else {
        len = strlen(spec);
    }
    if (len == 0 || len >= sizeof file) {
        snprintf(err, n, "'%s': no plugin file", spec);
        return -1;
    }
    memcpy(file, spec, len);
    file[len] = '\0';
    if (strchr(file, '/')) {
        snprintf(p->path, sizeof p->path, "%s", file);
    } else {
        int d, found = 0;
        for (d = 0; !found && search_dir(d, dir, sizeof dir); d++) {
            if (join(p->path, sizeof p->path, dir, file, "") == 0 && exists(p->path))
                found = 1;
            else if (!strstr(file, ".so"))
                found = join(p->path, sizeof p->path, dir, file, ".so") == 0 && exists(p->path);
        }
        if (!found) {
            snprintf(err, n, "%s: not found on REPARAM_PLUGIN_PATH, ~/.reparam/plugins or %s",
                     file, RPI_PLUGIN_DIR);
            return -1;
        }
    }
    if (!exists(p->path)) {
        struct stat sb;
        if (stat(p->path, &sb) == 0 && S_ISDIR(sb.st_mode))
            snprintf(err, n, "%s: a directory, not a plugin file (give the .so in it, or "
                     "put the directory on REPARAM_PLUGIN_PATH)", p->path);
        else if (stat(p->path, &sb) == 0)
            snprintf(err, n, "%s: not a regular file", p->path);
        else
            snprintf(err, n, "%s: no such plugin file", p->path);
        return -1;
    }
    fn = open_file(p->path, &p->handle, err, n);
    if (!fn)
        return -1;
    if (!discovery_ends(fn)) {
        snprintf(err, n, "%s: its discovery function gives descriptors past index %d: it "
                 "must return NULL after the last", p->path, RPH_MAX_DESCRIPTORS - 1);
        rph_close(p);
        return -1;
    }
    for (i = 0;; i++) {
        const rpp_descriptor *d = fn(i);
        char why[256];
        if (!d)
            break;
        if (label && (d->struct_size < RPP_DESCRIPTOR_SIZE_1_0 ||
                      d->abi_major != RPP_ABI_MAJOR)) {
            /* a label cannot be read safely from a foreign struct */
            rph_check(d, why, sizeof why);
            snprintf(err, n, "%s: descriptor %u: %s", p->path, (unsigned)i, why);
            rph_close(p);
            return -1;
        }
        if (label && strcmp(d->label, label) != 0)
            continue;
        if (rph_check(d, why, sizeof why) < 0) {
            snprintf(err, n, "%s: descriptor %u: %s", p->path, (unsigned)i, why);
            rph_close(p);
            return -1;
        }
        p->desc = d;
        return 0;
    }
    if (label) {
        char labels[512] = "";
        for (i = 0; fn(i); i++) {
            size_t used = strlen(labels);
            snprintf(labels + used, sizeof labels - used, "%s%s", i ? ", " : "", fn(i)->label);
        }
        snprintf(err, n, "%s: no label '%s' (it has: %s)", p->path, label,
                 *labels ? labels : "none");
    } else {
        snprintf(err, n, "%s: the plugin has no descriptors", p->path);
    }
    rph_close(p);
    return -1;
}

void rph_close(rph_plugin *p)
{
    if (p->handle)
        dlclose(p->handle);
    p->handle = NULL;
    p->desc = NULL;
}

int rph_param_index(const rpp_descriptor *d, const char *id)
{
    uint32_t i;
    for (i = 0; i < d->param_count; i++)
        if (strcmp(d->params[i].id, id) == 0)
            return (int)i;
    return -1;
}

static const char *type_name(uint32_t t)
{
    switch (t) {
    case RPP_PARAM_NUMBER: return "number";
    case RPP_PARAM_INTEGER: return "integer";
    case RPP_PARAM_CHOICE: return "choice";
    case RPP_PARAM_TEXT: return "text";
    case RPP_PARAM_PATH: return "path";
    default: return "?";
    }
}

static void list_file(FILE *out, const char *path, int *count)
{
    void *h;
    char err[512];
    rpp_discovery_fn fn = open_file(path, &h, err, sizeof err);
    uint32_t i, k;
    if (!fn) {
        fprintf(out, "# %s: %s\n", path, err);
        return;
    }
    if (!discovery_ends(fn)) {
        fprintf(out, "# %s: its discovery function gives descriptors past index %d: it must "
                "return NULL after the last\n", path, RPH_MAX_DESCRIPTORS - 1);
        dlclose(h);
        return;
    }
    for (i = 0; fn(i); i++) {
        const rpp_descriptor *d = fn(i);
        if (rph_check(d, err, sizeof err) < 0) {
            fprintf(out, "# %s: descriptor %u: %s\n", path, (unsigned)i, err);
            continue;
        }
        fprintf(out, "%-12s %s  (%s)\n", d->label, d->name, path);
        for (k = 0; k < d->param_count; k++) {
            const rpp_param *q = &d->params[k];
            fprintf(out, "    %-14s %-8s%s %s\n", q->id, type_name(q->type),
                    q->flags & RPP_PARAM_REQUIRED ? " required" : "", q->help ? q->help : "");
        }
        (*count)++;
    }
    dlclose(h);
}

int rph_list(FILE *out)
{
    char dir[4096], path[8192];
    /* a directory on the path twice (or the install directory named in
     * REPARAM_PLUGIN_PATH too) is listed once */
    struct { dev_t dev; ino_t ino; } seen[64];
    int d, count = 0, n_seen = 0;
    for (d = 0; search_dir(d, dir, sizeof dir); d++) {
        DIR *dp;
        struct dirent *e;
        struct stat sb;
        int k, dup = 0;
        if (stat(dir, &sb) != 0)
            continue;
        for (k = 0; k < n_seen; k++)
            dup |= seen[k].dev == sb.st_dev && seen[k].ino == sb.st_ino;
        if (dup)
            continue;
        if (n_seen < 64) {
            seen[n_seen].dev = sb.st_dev;
            seen[n_seen++].ino = sb.st_ino;
        }
        dp = opendir(dir);
        if (!dp)
            continue;
        while ((e = readdir(dp)) != NULL) {
            size_t len = strlen(e->d_name);
            if (len < 4 || strcmp(e->d_name + len - 3, ".so") != 0)
                continue;
            if (join(path, sizeof path, dir, e->d_name, "") == 0 && exists(path))
                list_file(out, path, &count);
        }
        closedir(dp);
    }
    return count;
}
