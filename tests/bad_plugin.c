/*
 * bad_plugin.c - plugins the loader must refuse, one per build flag:
 *   BAD_MAJOR  a descriptor from ABI 0 (an old major version)
 *   BAD_SIZE   a descriptor shorter than the version 1.0 struct
 *   NO_SYMBOL  no discovery function at all
 * Their functions are never called: the loader stops at the checks.
 */
#include <string.h>

#include "reparam_plugin.h"

#ifdef NO_SYMBOL
int not_a_plugin(void);
int not_a_plugin(void)
{
    return 0;
}
#else

#ifdef BAD_SIZE
/* what an early draft's descriptor might have been: size, version, label */
typedef struct short_descriptor {
    uint32_t struct_size;
    uint16_t abi_major, abi_minor;
    const char *label;
} short_descriptor;
static const short_descriptor shorty = { sizeof(short_descriptor), RPP_ABI_MAJOR, 0, "short" };
#else
static rpp_descriptor old;
#endif

const rpp_descriptor *reparam_plugin_descriptor(uint32_t index);
const rpp_descriptor *reparam_plugin_descriptor(uint32_t index)
{
    if (index > 0)
        return NULL;
#ifdef BAD_SIZE
    return (const rpp_descriptor *)(const void *)&shorty;
#else
    old.struct_size = sizeof old;
    old.abi_major = 0;
    old.abi_minor = 9;
    old.label = "old";
    old.name = "An old plugin";
    return &old;
#endif
}
#endif
