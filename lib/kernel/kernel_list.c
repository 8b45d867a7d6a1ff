/*
 * kernel_list.c - the table of kernel descriptors, and the short kernels' own
 * (the tent and Keys, whose functions are inline in kernel.h). The sinc
 * family lives in kernel_sinc.c, Lanczos in kernel_lanczos.c. A new kernel
 * is one new file with its descriptor, one line in the table below, one in
 * the Makefile's LIB_SRC, and its value in include/reparam.h's rp_kernel
 * (CONTRIBUTING.md, "A new kernel").
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "kernel.h"

static double tent_weight(const kernel *k, double x)
{
    (void)k;
    return rpi_tent(x);
}

static double keys_weight(const kernel *k, double x)
{
    (void)k;
    return rpi_keys(x);
}

static const kernel_desc kernel_tent = {
    RP_KERNEL_LINEAR, "linear", "the paper's tent: linear interpolation, widened where "
    "compressed", RPI_FAMILY_TENT, 1.0, 1, NULL, tent_weight, NULL
};
static const kernel_desc kernel_keys = {
    RP_KERNEL_CUBIC, "cubic", "Keys' cubic (Catmull-Rom at speed <= 1): smooth, for motion",
    RPI_FAMILY_KEYS, 2.0, 1, NULL, keys_weight, NULL
};

/* The list, in the order --help and the plugin's menu show it; a new
 * kernel's extern goes with the others and its entry at the end
 * (CONTRIBUTING.md, "A new kernel"). */
extern const kernel_desc rpi_kernel_sinc;
extern const kernel_desc rpi_kernel_sinc_best;
extern const kernel_desc rpi_kernel_lanczos3;
static const kernel_desc *const kernels[] = {
    &kernel_tent,
    &kernel_keys,
    &rpi_kernel_lanczos3,
    &rpi_kernel_sinc,
    &rpi_kernel_sinc_best,
};

#define N_KERNELS (sizeof kernels / sizeof kernels[0])

const kernel_desc *rpi_kernel_at(size_t index)
{
    return index < N_KERNELS ? kernels[index] : NULL;
}

size_t rp_kernel_count(void)
{
    return N_KERNELS;
}

int rp_kernel_info_at(size_t index, rp_kernel_info *info)
{
    const kernel_desc *d = rpi_kernel_at(index);
    if (!d || !info)
        return RP_ERR_ARG;
    info->id = d->id;
    info->name = d->name;
    info->summary = d->summary;
    info->support = d->support;
    return RP_OK;
}

const kernel_desc *rpi_kernel_find(rp_kernel id)
{
    size_t i;
    for (i = 0; i < N_KERNELS; i++)
        if (kernels[i]->id == id)
            return kernels[i];
    return NULL;
}

int rpi_kernel_init(kernel *k, const kernel_desc *d)
{
    int rc;
    memset(k, 0, sizeof *k);
    k->d = d;
    rc = d->init ? d->init(k) : RP_OK;
    return rc == RP_OK ? rpi_kernel_run_table(k) : rc;
}

void rpi_kernel_fini(kernel *k)
{
    free(k->table);
    free(k->by_sub);
    free(k->btab);
    free(k->bsum);
    k->table = NULL;
    k->by_sub = NULL;
    k->btab = NULL;
    k->bsum = NULL;
}


size_t rpi_kernel_memory(const kernel *k)
{
    size_t one = k->units * (size_t)k->sub * 4 * sizeof(double);
    return (k->table ? one : 0) + (k->by_sub ? one + 4 * sizeof(double) : 0) +
           (k->btab ? (size_t)k->bsub * 4 * ((size_t)k->btaps + 1) * sizeof(double) : 0);
}

long long rpi_kernel_max_taps(const kernel_desc *d, double w)
{
    return 2 * (long long)ceil(d->support * (w > 1.0 ? w : 1.0)) + 2;
}

rp_kernel rp_kernel_default(double rate)
{
    return rate >= 8000.0 ? RP_KERNEL_SINC : RP_KERNEL_CUBIC;
}

const char *rp_kernel_name(rp_kernel id)
{
    const kernel_desc *d = rpi_kernel_find(id);
    return d ? d->name : NULL;
}

int rp_kernel_from_name(const char *name, rp_kernel *id)
{
    size_t i;
    if (!name || !id)
        return RP_ERR_ARG;
    for (i = 0; i < N_KERNELS; i++)
        if (strcmp(kernels[i]->name, name) == 0) {
            *id = kernels[i]->id;
            return RP_OK;
        }
    return RP_ERR_ARG;
}
