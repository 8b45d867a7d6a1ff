/*
 * kernel.c - the kernels' names and supports. The functions themselves are
 * inline in kernel.h; the windowed-sinc kernels will add their tables here.
 */
#include <string.h>

#include "kernel.h"

static const struct {
    rp_kernel id;
    const char *name;
    double support; /* 0: not built yet */
} kernels[] = {
    { RP_KERNEL_LINEAR, "linear", 1.0 },
    { RP_KERNEL_CUBIC, "cubic", 2.0 },
    { RP_KERNEL_SINC, "sinc", 0.0 },
    { RP_KERNEL_SINC_BEST, "sinc-best", 0.0 },
};

#define N_KERNELS (sizeof kernels / sizeof kernels[0])

double rpi_kernel_support(rp_kernel kernel)
{
    size_t i;
    for (i = 0; i < N_KERNELS; i++)
        if (kernels[i].id == kernel)
            return kernels[i].support;
    return 0.0;
}

const char *rp_kernel_name(rp_kernel kernel)
{
    size_t i;
    for (i = 0; i < N_KERNELS; i++)
        if (kernels[i].id == kernel)
            return kernels[i].name;
    return NULL;
}

int rp_kernel_from_name(const char *name, rp_kernel *kernel)
{
    size_t i;
    if (!name || !kernel)
        return RP_ERR_ARG;
    for (i = 0; i < N_KERNELS; i++)
        if (strcmp(kernels[i].name, name) == 0) {
            *kernel = kernels[i].id;
            return kernels[i].support > 0 ? RP_OK : RP_ERR_UNSUPPORTED;
        }
    return RP_ERR_ARG;
}
