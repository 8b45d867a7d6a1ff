/*
 * lv2.c - the live stream as an LV2 plugin (doc/DESIGN.md, "The live
 * stream"): the same ports and processing as the LADSPA plugin
 * (live_ports.c), for the hosts that speak LV2 (ffmpeg's -af lv2,
 * lv2apply, Ardour, Carla). The bundle, reparam-live.lv2, holds this
 * library and the hand-written description of its two plugins
 * (plugins/lv2/manifest.ttl, reparam-live.ttl): urn:reparam:live-mono and
 * urn:reparam:live-stereo,
 * their ports' symbols, ranges and defaults, and the latency port
 * (lv2:reportsLatency, lv2:designation lv2:latency).
 */
#include <lv2/core/lv2.h>
#include <string.h>

#include "live_ports.h"

#define EXPORT __attribute__((visibility("default")))
#define URI_MONO "urn:reparam:live-mono"
#define URI_STEREO "urn:reparam:live-stereo"

static LV2_Handle instantiate(const LV2_Descriptor *d, double rate, const char *bundle,
                              const LV2_Feature *const *features)
{
    (void)bundle;
    (void)features;
    return live_ports_new(strcmp(d->URI, URI_STEREO) == 0 ? 2 : 1, rate);
}

static void connect_port(LV2_Handle h, uint32_t port, void *data)
{
    live_ports_connect(h, port, data);
}

static void activate(LV2_Handle h)
{
    live_ports_activate(h);
}

static void run(LV2_Handle h, uint32_t n)
{
    live_ports_run(h, n);
}

static void cleanup(LV2_Handle h)
{
    live_ports_free(h);
}

static const void *extension_data(const char *uri)
{
    (void)uri;
    return NULL;
}

static const LV2_Descriptor desc[2] = {
    { URI_MONO, instantiate, connect_port, activate, run, NULL, cleanup, extension_data },
    { URI_STEREO, instantiate, connect_port, activate, run, NULL, cleanup, extension_data },
};

EXPORT const LV2_Descriptor *lv2_descriptor(uint32_t index)
{
    return index < 2 ? &desc[index] : NULL;
}
