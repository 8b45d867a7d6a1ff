/*
 * format.c - which format a name means: by extension or by -t TYPE.
 * libsndfile's own list of major formats decides what it handles, so a
 * newer libsndfile brings its formats with it.
 */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <string.h>
#include <strings.h>

#include <sndfile.h>

#include "cli.h"

/* Names libsndfile's table lacks or spells otherwise (its Ogg is "oga",
 * its MPEG audio "m1a"), and the codec a name means inside a container:
 * .ogg and .oga are Ogg Vorbis, .opus is Ogg Opus, .mp3 is Layer III. */
static const struct {
    const char *name;
    int major, sub;
} aliases[] = {
    { "aif", SF_FORMAT_AIFF, 0 },          { "aifc", SF_FORMAT_AIFF, 0 },
    { "snd", SF_FORMAT_AU, 0 },            { "wave", SF_FORMAT_WAV, 0 },
    { "ogg", SF_FORMAT_OGG, SF_FORMAT_VORBIS }, { "oga", SF_FORMAT_OGG, SF_FORMAT_VORBIS },
    { "opus", SF_FORMAT_OGG, SF_FORMAT_OPUS },
    { "mp3", SF_FORMAT_MPEG, SF_FORMAT_MPEG_LAYER_III },
};

int fmt_from_type(const char *type, fmt_spec *spec)
{
    SF_FORMAT_INFO info;
    int i, count = 0;
    memset(spec, 0, sizeof *spec);
    if (!type || !*type)
        return -1;
    if (!strcasecmp(type, "csv") || !strcasecmp(type, "tsv") || !strcasecmp(type, "txt")) {
        spec->kind = FMT_TEXT;
        spec->delim = !strcasecmp(type, "csv") ? ',' : !strcasecmp(type, "tsv") ? '\t' : ' ';
        return 0;
    }
    if (!strcasecmp(type, "f32") || !strcasecmp(type, "f64") || !strcasecmp(type, "s16")) {
        spec->kind = FMT_RAW;
        spec->raw = !strcasecmp(type, "f32") ? RAW_F32 : !strcasecmp(type, "f64") ? RAW_F64
                                                                                : RAW_S16;
        return 0;
    }
    if (!strcasecmp(type, "bvh")) {
        spec->kind = FMT_BVH;
        return 0;
    }
    for (i = 0; i < (int)(sizeof aliases / sizeof aliases[0]); i++)
        if (!strcasecmp(type, aliases[i].name)) {
            spec->kind = FMT_SNDFILE;
            spec->sf_major = aliases[i].major;
            spec->sf_sub = aliases[i].sub;
            return 0;
        }
    sf_command(NULL, SFC_GET_FORMAT_MAJOR_COUNT, &count, sizeof count);
    for (i = 0; i < count; i++) {
        info.format = i;
        if (sf_command(NULL, SFC_GET_FORMAT_MAJOR, &info, sizeof info) != 0)
            continue;
        if (info.extension && !strcasecmp(type, info.extension)) {
            spec->kind = FMT_SNDFILE;
            spec->sf_major = info.format & SF_FORMAT_TYPEMASK;
            return 0;
        }
    }
    return -1;
}

int fmt_from_name(const char *path, fmt_spec *spec)
{
    const char *base = strrchr(path, '/'), *dot;
    base = base ? base + 1 : path;
    dot = strrchr(base, '.');
    if (!dot || dot == base) {
        memset(spec, 0, sizeof *spec);
        return -1;
    }
    return fmt_from_type(dot + 1, spec);
}
