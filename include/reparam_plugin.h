/*
 * reparam_plugin.h - an ABI for offline processors whose output length
 * differs from their input length, in the manner of LADSPA.
 *
 * Self-contained C99: no other header of reparam's, nothing to link. A
 * plugin is a shared object that exports one function,
 *
 *     const rpp_descriptor *reparam_plugin_descriptor(uint32_t index);
 *
 * which returns descriptor `index` (0, 1, ...) or NULL past the last. A host
 * finds plugins on REPARAM_PLUGIN_PATH (directories separated by ':'), then
 * $HOME/.reparam/plugins, then PREFIX/lib/reparam/plugins.
 *
 * Why not LADSPA: its run() has one sample count for input and output, no
 * end of stream and no text parameters, so a varispeed driven by a
 * breakpoint file cannot be said in it. What this ABI adds:
 *   - process() with separate input and output counts, what was consumed
 *     and produced, and an end-of-input flag; a drain; an output-length hint;
 *   - typed parameters (number, integer, choice, text, path) with range
 *     hints, defaults and a required flag, set before start;
 *   - a runtime ABI version and the size of every struct, checked by the
 *     host before it reads anything else; extensions looked up by string id
 *     (as CLAP does) for what later minor versions add.
 *
 * Compatibility: a host accepts a descriptor whose abi_major equals its
 * RPP_ABI_MAJOR and whose struct_size is at least the size of the version
 * 1.0 struct (RPP_DESCRIPTOR_SIZE_1_0). Minor versions only append fields
 * at the end of structs; a host reads an appended field only when
 * struct_size says it is there. Structs the host passes in (rpp_format,
 * rpp_process) carry their struct_size too, so a plugin can do the same.
 *
 * Samples are interleaved, any channel count: 32-bit floats, or from
 * version 1.1 64-bit doubles where host and plugin agree on them in
 * start() (rpp_format.sample_type). Counts are in frames (one sample per
 * channel).
 *
 * Threads: one instance's functions are called from one thread at a time;
 * distinct instances are independent. No function may block on I/O other
 * than reading a parameter's file in start().
 */
#ifndef REPARAM_PLUGIN_H
#define REPARAM_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define RPP_ABI_MAJOR 1
#define RPP_ABI_MINOR 1

/* The name of the one exported function, for dlsym(). */
#define RPP_DISCOVERY_SYMBOL "reparam_plugin_descriptor"

/* ---- status codes (every int-returning function) ----------------------- */
enum {
    RPP_OK = 0,
    RPP_END = 1,              /* process/drain: the last output frame is out */
    RPP_ERR_ARG = -1,         /* a NULL pointer, an index out of range      */
    RPP_ERR_STATE = -2,       /* a call out of order (see the lifecycle)    */
    RPP_ERR_PARAM = -3,       /* a parameter value that is not accepted     */
    RPP_ERR_FORMAT = -4,      /* an input format the plugin cannot take     */
    RPP_ERR_NOMEM = -5,       /* out of memory                              */
    RPP_ERR_PROCESS = -6,     /* processing failed (the detail text says)   */
    RPP_ERR_UNSUPPORTED = -7  /* a feature this plugin does not have        */
};

/* ---- parameters ----------------------------------------------------------- */
typedef enum {
    RPP_PARAM_NUMBER = 1,     /* a real number in [min, max]                */
    RPP_PARAM_INTEGER = 2,    /* a whole number in [min, max]               */
    RPP_PARAM_CHOICE = 3,     /* one of the strings in choices[]            */
    RPP_PARAM_TEXT = 4,       /* free text (e.g. velocity breakpoints)      */
    RPP_PARAM_PATH = 5        /* a file name, read in start()               */
} rpp_param_type;

#define RPP_PARAM_REQUIRED 0x1u   /* start() fails until it has been set    */

typedef struct rpp_param {
    uint32_t struct_size;     /* sizeof(rpp_param) of the plugin's build    */
    uint32_t type;            /* rpp_param_type                             */
    uint32_t flags;           /* RPP_PARAM_REQUIRED                         */
    const char *id;           /* stable, [a-z0-9_]+, e.g. "velocity"        */
    const char *name;         /* for people, e.g. "Velocity file"           */
    const char *help;         /* one line                                   */
    double min, max;          /* NUMBER and INTEGER: the accepted range     */
    double default_number;    /* NUMBER and INTEGER                         */
    const char *default_text; /* CHOICE, TEXT, PATH: default, or NULL       */
    const char *const *choices; /* CHOICE: NULL-terminated list           */
} rpp_param;

/* ---- the stream's format ---------------------------------------------------- */
/* Sample types (1.1). */
enum {
    RPP_SAMPLE_FLOAT32 = 0,   /* in, out, drain: what version 1.0 has       */
    RPP_SAMPLE_FLOAT64 = 1    /* in64, out64, drain64                       */
};

typedef struct rpp_format {
    uint32_t struct_size;     /* sizeof(rpp_format), set by whoever fills it */
    uint32_t channels;        /* 1 or more                                  */
    double rate;              /* frames per second, > 0                     */
    int64_t frames;           /* length in frames, -1 if unknown (a pipe)   */
    /* 1.1. In start's input: the type the host would rather give (its
     * data's); in its output, preset by the host to RPP_SAMPLE_FLOAT32: the
     * type the plugin takes and gives. A 1.0 plugin leaves it as preset; a
     * 1.1 plugin that has doubles answers RPP_SAMPLE_FLOAT64 where it was
     * asked for them. Read only where struct_size says it is there. */
    uint32_t sample_type;
} rpp_format;

/* The size of the version 1.0 format: plugins accept it from old hosts. */
#define RPP_FORMAT_SIZE_1_0 (offsetof(rpp_format, frames) + sizeof(int64_t))

/* ---- one process() call ----------------------------------------------------- */
typedef struct rpp_process {
    uint32_t struct_size;     /* sizeof(rpp_process), set by the host       */
    int32_t end_of_input;     /* 1 with the last input and on every later call */
    const float *in;          /* in_frames frames, may be NULL if 0         */
    uint64_t in_frames;
    uint64_t in_used;         /* set by the plugin: frames consumed         */
    float *out;               /* room for out_capacity frames               */
    uint64_t out_capacity;
    uint64_t out_made;        /* set by the plugin: frames produced         */
    /* 1.1, for a stream started with RPP_SAMPLE_FLOAT64: the samples are
     * here, and in and out are NULL */
    const double *in64;
    double *out64;
} rpp_process;

/* The size of the version 1.0 block: plugins accept it from old hosts. */
#define RPP_PROCESS_SIZE_1_0 (offsetof(rpp_process, out_made) + sizeof(uint64_t))

/* ---- the descriptor ------------------------------------------------------------ */
#define RPP_PROP_LENGTH_CHANGES 0x1u  /* output length may differ from input */
#define RPP_PROP_NEEDS_LENGTH   0x2u  /* some settings need frames >= 0      */

typedef struct rpp_instance rpp_instance;   /* the plugin's own, opaque */
typedef struct rpp_descriptor rpp_descriptor;

struct rpp_descriptor {
    uint32_t struct_size;     /* sizeof(rpp_descriptor) of the plugin's build */
    uint16_t abi_major;       /* RPP_ABI_MAJOR the plugin was built with    */
    uint16_t abi_minor;       /* RPP_ABI_MINOR                              */
    const char *label;        /* stable id, unique in its file: "speed"     */
    const char *name;         /* for people: "Constant speed"               */
    const char *maker;
    const char *version;      /* the plugin's own version, e.g. "0.1.0"     */
    uint32_t properties;      /* RPP_PROP_*                                 */
    uint32_t param_count;
    const rpp_param *params;  /* param_count entries                        */

    /* Lifecycle, all called by the host:
     *   create -> set_param* -> start -> process* [-> drain] -> stop
     *   (reset between process calls restarts the same stream; after stop,
     *   set_param and start may come again) -> destroy.
     * Every function but create and destroy takes the instance first and
     * returns RPP_ERR_ARG for a NULL instance. After any error the detail
     * text says what happened. */

    /* A new instance with every parameter at its default. NULL on failure,
     * with *error (may be NULL) set to RPP_ERR_NOMEM. */
    rpp_instance *(*create)(const rpp_descriptor *descriptor, int *error);

    /* Free the instance; NULL is accepted and does nothing. */
    void (*destroy)(rpp_instance *instance);

    /* Set parameter `index` before start (or after stop): `number` for
     * NUMBER and INTEGER, `text` for CHOICE, TEXT and PATH (copied). Returns
     * RPP_OK, RPP_ERR_ARG (index out of range, text NULL where needed),
     * RPP_ERR_PARAM (out of range, not a choice), RPP_ERR_STATE (started). */
    int (*set_param)(rpp_instance *instance, uint32_t index, double number,
                     const char *text);

    /* Begin a stream of format *in; the plugin fills *out (its struct_size
     * set by the host) with the output format, frames = the output length
     * or -1. Reads PATH parameters here. Returns RPP_OK, RPP_ERR_ARG,
     * RPP_ERR_STATE (already started), RPP_ERR_PARAM (a required parameter
     * not set, a file that does not load), RPP_ERR_FORMAT, RPP_ERR_NOMEM. */
    int (*start)(rpp_instance *instance, const rpp_format *in, rpp_format *out);

    /* Consume input and produce output, as much as fits: sets in_used and
     * out_made. Returns when the input is used up or the output is full;
     * the host calls again with the rest. RPP_OK (more to come), RPP_END
     * (the last frame is out), RPP_ERR_ARG, RPP_ERR_STATE (not started, or
     * input after end_of_input), RPP_ERR_PROCESS (e.g. more input than the
     * length given to start). Never allocates. */
    int (*process)(rpp_instance *instance, rpp_process *block);

    /* process() with no input and end_of_input set: what is left of the
     * output, up to capacity frames. RPP_OK (call again), RPP_END, errors
     * as process(). */
    int (*drain)(rpp_instance *instance, float *out, uint64_t capacity, uint64_t *made);

    /* The output length for an input of `frames` frames under the current
     * parameters (after start: of the started stream), or -1 if it cannot
     * be known (e.g. % times without a length). */
    int64_t (*output_length)(const rpp_instance *instance, int64_t frames);

    /* Back to the state just after start (same format). RPP_OK,
     * RPP_ERR_ARG, RPP_ERR_STATE (not started). */
    int (*reset)(rpp_instance *instance);

    /* End the stream; parameters may be set again. RPP_OK, RPP_ERR_ARG,
     * RPP_ERR_STATE (not started). */
    int (*stop)(rpp_instance *instance);

    /* The detail text of the instance's last error, "" if none; never
     * NULL for a non-NULL instance. Valid until the next call on it. */
    const char *(*error_detail)(const rpp_instance *instance);

    /* An extension by string id ("org.example.thing"), or NULL. Version 1.0
     * defines none; it is here so that later ones need no new major. */
    const void *(*extension)(const rpp_descriptor *descriptor, const char *id);

    /* 1.1: drain() for a stream started with RPP_SAMPLE_FLOAT64. NULL in a
     * plugin that never answers RPP_SAMPLE_FLOAT64. */
    int (*drain64)(rpp_instance *instance, double *out, uint64_t capacity, uint64_t *made);
};

/* The size of the version 1.0 descriptor: hosts refuse smaller ones. */
#define RPP_DESCRIPTOR_SIZE_1_0 \
    (offsetof(rpp_descriptor, extension) + sizeof(((rpp_descriptor *)0)->extension))
/* The size of the version 1.1 descriptor, with drain64. */
#define RPP_DESCRIPTOR_SIZE_1_1 \
    (offsetof(rpp_descriptor, drain64) + sizeof(((rpp_descriptor *)0)->drain64))

/* The discovery function's type. */
typedef const rpp_descriptor *(*rpp_discovery_fn)(uint32_t index);

#ifdef __cplusplus
}
#endif

#endif /* REPARAM_PLUGIN_H */
