/*
 * bad_plugin.c - plugins the loader must refuse, one per build flag:
 *   BAD_MAJOR  a descriptor from ABI 0 (an old major version)
 *   BAD_SIZE   a descriptor shorter than the version 1.0 struct
 *   NO_SYMBOL  no discovery function at all
 * Their functions are never called: the loader stops at the checks.
 * And plugins the host must stop while they run:
 *   STALL      process() returns OK but takes and gives nothing
 *   BAD_STATUS process() returns 7, a status the ABI does not have
 *   NO_DETAIL  process() fails with an empty detail text
 * And plugins whose descriptors the host must refuse before any call:
 *   NULL_ID    a parameter without an id
 *   ENDLESS    a discovery function that never returns NULL
 * And one the host must still run as it is:
 *   OLD_FLOAT  an ABI 1.0 plugin (a 1.0 descriptor, floats only) that
 *              copies its input: the host must not ask it for doubles, nor
 *              read the drain64 its descriptor is too short to have
 */
#include <stdlib.h>
#include <string.h>

#include "reparam_plugin.h"

#if defined(STALL) || defined(BAD_STATUS) || defined(NO_DETAIL) || defined(NULL_ID) || \
    defined(ENDLESS) || defined(OLD_FLOAT)
struct rpp_instance {
    uint32_t channels;
};
static rpp_instance the_one;
static rpp_instance *create(const rpp_descriptor *d, int *error)
{
    (void)d;
    if (error)
        *error = RPP_OK;
    return &the_one;
}
static void destroy(rpp_instance *in)
{
    (void)in;
}
static int set_param(rpp_instance *in, uint32_t i, double x, const char *t)
{
    (void)in, (void)i, (void)x, (void)t;
    return RPP_ERR_ARG;
}
static int start(rpp_instance *in, const rpp_format *fi, rpp_format *fo)
{
    /* what a 1.0 plugin knows of the format: floats, the sample type left
     * as the host preset it */
    in->channels = fi->channels;
    fo->channels = fi->channels;
    fo->rate = fi->rate;
    fo->frames = fi->frames;
    return RPP_OK;
}
static int process(rpp_instance *in, rpp_process *b)
{
#if defined(OLD_FLOAT)
    uint64_t k = b->in_frames < b->out_capacity ? b->in_frames : b->out_capacity;
    if (k)
        memcpy(b->out, b->in, (size_t)(k * in->channels) * sizeof(float));
    b->in_used = b->out_made = k;
    return b->end_of_input && k == b->in_frames ? RPP_END : RPP_OK;
#else
    (void)in;
    b->in_used = 0;
    b->out_made = 0;
#if defined(STALL)
    return RPP_OK;
#elif defined(BAD_STATUS)
    return 7;
#else
    return RPP_ERR_PROCESS;
#endif
#endif
}
static int drain(rpp_instance *in, float *out, uint64_t cap, uint64_t *made)
{
    (void)in, (void)out, (void)cap;
    *made = 0;
    return RPP_END;
}
static int64_t output_length(const rpp_instance *in, int64_t frames)
{
    (void)in;
    return frames;
}
static int reset(rpp_instance *in)
{
    (void)in;
    return RPP_OK;
}
static int stop(rpp_instance *in)
{
    (void)in;
    return RPP_OK;
}
static const char *detail(const rpp_instance *in)
{
    (void)in;
    return "";
}
static const void *extension(const rpp_descriptor *d, const char *id)
{
    (void)d, (void)id;
    return NULL;
}
#if defined(OLD_FLOAT)
static int trap64(rpp_instance *in, double *out, uint64_t cap, uint64_t *made)
{
    (void)in, (void)out, (void)cap, (void)made;
    abort();   /* past the 1.0 descriptor: a host must never call it */
}
/* a 1.0 descriptor: its size says drain64 is not there */
static const rpp_descriptor running = {
    RPP_DESCRIPTOR_SIZE_1_0, RPP_ABI_MAJOR, 0, "copy", "A 1.0 plugin that copies", "tests",
    "0", 0, 0, NULL, create, destroy, set_param, start, process, drain, output_length,
    reset, stop, detail, extension, trap64
};
#else
#ifdef NULL_ID
static const rpp_param params[] = {
    { sizeof(rpp_param), RPP_PARAM_NUMBER, 0, NULL, "No id", "", 0, 1, 0, NULL, NULL },
};
#define N_PARAMS 1
#else
static const rpp_param *const params = NULL;
#define N_PARAMS 0
#endif
static const rpp_descriptor running = {
    sizeof(rpp_descriptor), RPP_ABI_MAJOR, RPP_ABI_MINOR, "bad", "A plugin that misbehaves",
    "tests", "0", 0, N_PARAMS, params, create, destroy, set_param, start, process, drain,
    output_length, reset, stop, detail, extension, NULL
};
#endif
const rpp_descriptor *reparam_plugin_descriptor(uint32_t index);
const rpp_descriptor *reparam_plugin_descriptor(uint32_t index)
{
#ifdef ENDLESS
    (void)index;
    return &running;
#else
    return index == 0 ? &running : NULL;
#endif
}
#elif defined(NO_SYMBOL)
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
