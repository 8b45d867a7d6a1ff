/*
 * reparam.h - retime sampled signals by a velocity curve.
 *
 * The whole public API of libreparam. Two objects:
 *
 *   rp_map     the exact time map built from velocity breakpoints: source
 *              position s -> output position tau(s), and its inverse p(k).
 *   rp_stream  a streaming resampler that turns input frames into output
 *              frames along a map, block by block, in bounded memory, with
 *              the same bytes for every way of cutting the blocks.
 *
 * Conventions (as in libsamplerate and libsndfile):
 *   - every fallible call returns an int status: RP_OK (0) or a negative
 *     RP_ERR_* code; rp_strerror() turns a code into text;
 *   - constructors return NULL on failure and store the code in *error
 *     (error may be NULL);
 *   - rp_map_error() gives a detail text such as "fig3.vel:7: time 0.40 is
 *     before the previous 0.55" for the map's last failed call;
 *   - destructors accept NULL;
 *   - the library never prints, never exits and keeps no global state. One
 *     object's calls are not thread-safe; distinct objects are independent.
 *   - samples are interleaved; counts are in frames (one sample per channel).
 */
#ifndef REPARAM_H
#define REPARAM_H

#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

#define RP_VERSION_MAJOR 0
#define RP_VERSION_MINOR 9
#define RP_VERSION_PATCH 0
#define RP_VERSION_STRING "0.9.0"

/* The library's version as a string, e.g. "0.1.0" (may differ from the
 * header's RP_VERSION_STRING when linked against another build). */
const char *rp_version(void);

/* ------------------------------------------------------------------ */
/* Status codes                                                        */

enum {
    RP_OK = 0,
    RP_END = 1,                /* rp_stream_process: the last frame is out  */
    RP_ERR_NOMEM = -1,         /* out of memory                             */
    RP_ERR_ARG = -2,           /* a NULL pointer or an argument out of range */
    RP_ERR_SYNTAX = -3,        /* a velocity line that does not parse       */
    RP_ERR_VALUE = -4,         /* a value out of range, times that decrease */
    RP_ERR_IO = -5,            /* a velocity file cannot be read            */
    RP_ERR_NEEDS_LENGTH = -6,  /* % times or a rescale need the input length */
    RP_ERR_NEEDS_RATE = -7,    /* times in s or ms need the sample rate     */
    RP_ERR_UNSUPPORTED = -8,   /* a mode, curve or kernel not built yet     */
    RP_ERR_STATE = -9,         /* a call out of order (e.g. input after end) */
    RP_ERR_LENGTH = -10,       /* input length differs from the map's N     */
    RP_ERR_TYPE = -11,         /* float call on a double stream or reverse  */
    RP_ERR_INTERNAL = -12      /* a limit the stream cannot meet (a bug)    */
};

/* A static English text for any code, "unknown error" for others. */
const char *rp_strerror(int code);

/* ------------------------------------------------------------------ */
/* The time map                                                        */

/* The velocities a map takes: in source and paper mode [RP_VELOCITY_MIN,
 * RP_VELOCITY_MAX]; in output mode [-RP_VELOCITY_MAX, RP_VELOCITY_MAX]
 * (0 holds a frame, below 0 plays backwards). A value outside is
 * RP_ERR_VALUE with the file and line. */
#define RP_VELOCITY_MIN 1e-6
#define RP_VELOCITY_MAX 1e6

typedef enum {
    RP_MODE_SOURCE = 0,   /* curve over the source timeline, tau = int du/v   */
    RP_MODE_OUTPUT = 1,   /* curve over the output timeline, p = int v dt:    */
                          /* v = 0 freezes, v < 0 plays backwards             */
    RP_MODE_PAPER = 2     /* the paper's per-region rule Delta_c / Delta_n    */
} rp_mode;

typedef enum {
    RP_CURVE_LINEAR = 0,  /* velocity linear between breakpoints              */
    RP_CURVE_SMOOTH = 1   /* monotone cubic through the points (PCHIP): no  */
                          /* overshoot, steps kept; every mode               */
} rp_curve;

typedef enum {
    RP_RESCALE_NONE = 0,
    RP_RESCALE_LENGTH = 1,     /* scale tau so that the output has `length`  */
                               /* (output mode: cut or hold at `length`)    */
    RP_RESCALE_KEEP_ENDS = 2   /* output frame M-1 sits on input frame N-1;  */
                               /* with length > 0, M = length                */
} rp_rescale;

/* A plain value struct, filled by rp_map_config_init() and then adjusted.
 * struct_size lets later versions add fields at the end. */
typedef struct rp_map_config {
    size_t struct_size;   /* sizeof(rp_map_config), set by _init          */
    rp_mode mode;         /* default RP_MODE_SOURCE                       */
    rp_curve curve;       /* default RP_CURVE_LINEAR                      */
    double rate;          /* frames per second; 0 = unknown (default)     */
    long long frames;     /* input length N; -1 = unknown (default)       */
    rp_rescale rescale;   /* default RP_RESCALE_NONE                      */
    long long length;     /* target M for RP_RESCALE_LENGTH (or KEEP_ENDS) */
} rp_map_config;

void rp_map_config_init(rp_map_config *config);

typedef struct rp_map rp_map;

/* A new map that is the identity (v = 1 everywhere) until a load succeeds.
 * Returns NULL with *error = RP_ERR_ARG for a bad config (rate < 0,
 * frames < -1, an unknown mode or curve, RP_RESCALE_KEEP_ENDS in output
 * mode), RP_ERR_NEEDS_LENGTH (a rescale without `frames`) or RP_ERR_NOMEM.
 * In output mode times are output times (a % time is RP_ERR_VALUE) and
 * velocities may be in [-1e6, 1e6]. */
rp_map *rp_map_new(const rp_map_config *config, int *error);
void rp_map_free(rp_map *map);

/* Load breakpoints. On failure the map is unchanged and rp_map_error()
 * names the place: "NAME:LINE: message". Returns RP_OK, RP_ERR_IO (file),
 * RP_ERR_SYNTAX, RP_ERR_VALUE, RP_ERR_NEEDS_LENGTH (a % time without
 * frames), RP_ERR_NEEDS_RATE (s or ms without rate), RP_ERR_NOMEM,
 * RP_ERR_ARG (NULL). The grammar is in README and doc/reparam.1.
 * rp_map_load_string uses `name` in messages ("<string>" if NULL). */
int rp_map_load_file(rp_map *map, const char *path);
int rp_map_load_string(rp_map *map, const char *text, const char *name);

/* Load n breakpoints given in frames: times[] never decreasing, at most two
 * equal in a row; velocities in [1e-6, 1e6] ([-1e6, 1e6] in output mode).
 * Messages name "point I". */
int rp_map_set_points(rp_map *map, const double *times, const double *velocity,
                      size_t n);

/* The detail text of the last failed call on this map ("" if none). */
const char *rp_map_error(const rp_map *map);

/* Warp keys instead of a velocity curve, for a map made in output mode:
 * "OUTPUT_TIME SOURCE_TIME" lines (both times with the velocity file's
 * units: s, ms, f, %, end-, m:ss; output times rise), or arrays in frames.
 * The position is a straight line between keys, or with RP_CURVE_SMOOTH a
 * monotone cubic (it rises, falls and holds as the keys do and never
 * overshoots one); at a key's frame it is the key's source frame exactly;
 * the first source frame is held before the first key, the last after
 * the last; the last key is the last output frame (the length floor(t) +
 * 1, or the config's); positions are clamped into [0, N-1] as output
 * mode's are. A --map table (its "k,position,step" header, in frames)
 * reads as keys, each key's slope the table's step, and replays its
 * positions and steps bit for bit (inside the input), and with them the
 * samples of every kernel of one stage (not the sinc kernels': their
 * filters follow the curve's constant pieces, which a table lacks). The step h is the
 * warp's slope. Errors as for the velocity loaders, and
 * RP_ERR_ARG for a map not in output mode. */
int rp_map_load_warp_file(rp_map *map, const char *path);
int rp_map_load_warp_string(rp_map *map, const char *text, const char *name);
int rp_map_set_warp(rp_map *map, const double *out_frames, const double *src_frames,
                    size_t n);

/* The config the map was made with (struct_size as at creation). */
const rp_map_config *rp_map_get_config(const rp_map *map);

/* The map, all in frames. tau(s) is the output position of source position
 * s; p(k) the source position of output position k (tau^-1); h(k) = p'(k);
 * v(s) the velocity curve. Defined for s, k >= 0; beyond the input the map
 * continues with the last velocity. In output mode v is over output time
 * (rp_map_velocity takes an output time), p(k) is clamped into [0, N-1]
 * (into [0, inf) when N is unknown) with h = 0 where it is held and h < 0
 * backwards, and tau(s) is the first output time at which p passes s (NaN
 * if it never does; rp_map_output_times gives every one). */
double rp_map_tau(const rp_map *map, double s);
double rp_map_position(const rp_map *map, double k);
double rp_map_step(const rp_map *map, double k);
double rp_map_velocity(const rp_map *map, double s);

/* p(k) and h(k) for the integer output frames first .. first+count-1, the
 * same values rp_map_position/step give. h may be NULL. */
void rp_map_positions(const rp_map *map, long long first, size_t count,
                      double *p, double *h);

/* A new output frame rate, in one pass with the retime (a 120 Hz capture
 * to a 30 fps clip; 48 kHz a semitone up into 44.1 kHz): output frame k
 * is at time k / out_rate, so p(k) and h(k) are the input-rate map's at
 * k * rate / out_rate (the kernel widens where the rate falls: it is
 * anti-aliased), and the length floor(tau(N) out_rate / rate + 1/2) (a
 * rescale's length is in output frames at out_rate). Call it before a
 * load; loads keep it. Source and paper modes. RP_OK, RP_ERR_ARG (NULL),
 * RP_ERR_NEEDS_RATE (no rate), RP_ERR_VALUE (out_rate not in (0, 1e9],
 * or output mode). */
int rp_map_set_output_rate(rp_map *map, double out_rate);

/* An LFO added to the velocity (vibrato, wow, flutter): the step becomes
 * h(k) + depth * shape(2 pi hz t), t = k / rate the output time in seconds
 * from output frame 0 (a sine or a triangle, both rising from 0), and
 * p(k) gains its integral in closed form (sine: depth (1 - cos(2 pi hz
 * t)) / (2 pi hz / rate)), exact to 1e-9 frames over hours. rp_map_position,
 * _step, _positions, the stream and the renderer see it; tau, the regions
 * and the companion times follow the curve alone, and a load removes it.
 * depth 0: off. In source and paper modes depth must stay below the
 * curve's slowest step (the playback never stops or turns back); output
 * mode takes any. RP_OK, RP_ERR_ARG (NULL), RP_ERR_NEEDS_RATE (the config
 * has no rate), RP_ERR_VALUE (hz not in (0, rate / 2], depth past 1e6 or
 * too deep; rp_map_error says which). */
typedef enum { RP_LFO_SINE = 0, RP_LFO_TRIANGLE = 1 } rp_lfo_shape;
int rp_map_set_lfo(rp_map *map, double hz, double depth, rp_lfo_shape shape);

/* The anti-alias rule (on by default): where the map compresses time
 * (|h| > 1) the kernel widens by |h|, so that what it stops does not fold
 * back. Off: it never widens (w = 1 everywhere), so an output at an
 * integral position reads that input frame exactly (with linear, cubic
 * and lanczos3: 120 Hz to 30 fps gives every 4th captured pose, bit for
 * bit), and content above the output's Nyquist folds back. Streams and
 * renderers made from the map follow it (a load keeps it). RP_OK, or
 * RP_ERR_ARG (NULL). rp_map_antialias: 1 on, 0 off, -1 for NULL. */
int rp_map_set_antialias(rp_map *map, int on);
int rp_map_antialias(const rp_map *map);

/* The output length M for an input of `frames` frames (the length rule
 * M = floor(tau(N) + 1/2), or the rescale's; in output mode floor(T) + 1
 * for the first T where p reaches N-1 if the curve never turns back after
 * it, else for the T where the held end velocity takes p to 0 (or to N-1),
 * else the last breakpoint rounded, or the config's length; for warp keys
 * the last key's frame + 1). -1 if frames < 0 or map is NULL; RP_ERR_VALUE when
 * M would not fit a long long (2^63 frames and more: -v 1e-6 over 1e13
 * frames). Never any other negative value. */
long long rp_map_output_length(const rp_map *map, long long frames);

/* The scale factor that the rescale applied to tau (1 without one). */
double rp_map_scale(const rp_map *map);

/* Where the last breakpoint is, in source frames (% and seconds resolved;
 * before any rescale): 0 for the identity a new map starts with, NaN for
 * NULL. A host can tell a user that breakpoints past the input's end change
 * nothing. */
double rp_map_last_breakpoint(const rp_map *map);

/* The breakpoints the map was built from, times in frames (units
 * resolved; output frames in output mode) and velocities as given: the
 * first `cap` into times and velocity (either may be NULL), the count
 * returned (0 for NULL; the identity a new map starts with is one point,
 * 0 f 1). For drawing the curve. */
size_t rp_map_breakpoints(const rp_map *map, double *times, double *velocity, size_t cap);

/* Companion times: event and label times through the same map as the
 * signal. rp_map_to_output takes n source times to output times (tau),
 * rp_map_to_source n output times back to source times (p = tau^-1), in
 * frames or in seconds (the config's rate); src and out may be the same
 * array. Exact as the positions are (1e-9 frames); before 0 and past the
 * input the map goes on with its held end velocities. RP_OK, RP_ERR_ARG (a
 * NULL, an unknown unit), RP_ERR_NEEDS_RATE (seconds without a rate),
 * RP_ERR_VALUE (a time that is not finite; nothing is written). */
typedef enum { RP_UNIT_FRAMES = 0, RP_UNIT_SECONDS = 1 } rp_unit;
int rp_map_to_output(const rp_map *map, const double *src, size_t n, double *out,
                     rp_unit unit);
int rp_map_to_source(const rp_map *map, const double *out, size_t n, double *src,
                     rp_unit unit);

/* Every output time, in frames, at which the map passes source position s,
 * ascending, below the output's end when the map knows its length: the
 * first `cap` stored in times, the count returned. In source and paper
 * modes that is tau(s) alone; in output mode a position can be passed
 * several times (a reversed stretch passes it again; a frozen one counts
 * once, at its start) or never (0). */
size_t rp_map_output_times(const rp_map *map, double s, double *times, size_t cap);

/* The region table: the pieces of the curve between breakpoints and the
 * held stretches at the ends, clipped to [0, N) (to [0, last breakpoint]
 * and one held region after it when N is unknown). In output mode a region
 * is a piece of the curve over output time: start and end are output
 * frames, clipped to [0, M); delta_c = out_frames = end - start, delta_n
 * the source frames travelled (signed), delta_r their ratio, out_source and
 * out_paper NaN. */
typedef struct rp_region {
    double start, end;     /* source frames                                */
    long long frames_in;   /* input frames i with start <= i < end (n_i)   */
    double delta_c;        /* end - start: area under v = 1                */
    double delta_n;        /* integral of v over the region                */
    double delta_r;        /* delta_c / delta_n                            */
    double out_frames;     /* output span under this map (mode and rescale) */
    double out_source;     /* span under the source rule: integral of 1/v  */
    double out_paper;      /* span under the paper's rule: delta_c*delta_r */
} rp_region;

size_t rp_map_region_count(const rp_map *map);
/* RP_OK, or RP_ERR_ARG for a NULL or an index past the end. */
int rp_map_region(const rp_map *map, size_t index, rp_region *region);

/* ------------------------------------------------------------------ */
/* The stream                                                          */
/*
 * Output frame k is the kernel's normalized weighted sum of the input
 * around p(k), frames beyond the ends repeating the end frames; except
 * that an output whose position is at or before the first frame is that
 * frame, and one at or past the last frame N-1 is the last frame, bit for
 * bit (no extrapolation, for every kernel). The same holds for rp_render
 * and rp_retime.
 */

/* The kernels. rp_kernel_count and rp_kernel_info list them (a host
 * builds its menus from that list, not from these values); a new kernel
 * takes the next value. */
typedef enum {
    RP_KERNEL_DEFAULT = -1,   /* rp_kernel_default(the map's rate)           */
    RP_KERNEL_LINEAR = 0,     /* tent, width max(1, h): the paper's method   */
    RP_KERNEL_CUBIC = 1,      /* Keys a = -0.5, width max(1, h)              */
    RP_KERNEL_SINC = 2,       /* Kaiser-windowed sinc, 164 taps at w = 1:    */
                              /* passband 0.9, for audio                     */
    RP_KERNEL_SINC_BEST = 3,  /* 384 taps, passband 0.95, mastering grade    */
    RP_KERNEL_LANCZOS3 = 4,   /* sinc(x) sinc(x/3), 6 taps: sharper than     */
                              /* Keys for images and smooth signals          */
} rp_kernel;

/* One kernel as the list gives it. */
typedef struct rp_kernel_info {
    rp_kernel id;
    const char *name;         /* "linear", "cubic", "sinc", ... (-q's)       */
    const char *summary;      /* one line: what it is and what it is for     */
    double support;           /* half-width in units of w = max(1, h): an    */
                              /* output weighs 2 support w input frames      */
} rp_kernel_info;

/* How many kernels there are; rp_kernel_info(i) for i below that. */
size_t rp_kernel_count(void);
/* Kernel i of the list into *info: RP_OK, or RP_ERR_ARG (NULL, or i past
 * the end). */
int rp_kernel_info_at(size_t index, rp_kernel_info *info);
/* A kernel's name; NULL for an unknown value (and for RP_KERNEL_DEFAULT,
 * which stands for one of them). */
const char *rp_kernel_name(rp_kernel kernel);
/* By name: RP_OK, or RP_ERR_ARG (unknown name or NULL). */
int rp_kernel_from_name(const char *name, rp_kernel *kernel);
/* The default kernel for a signal of `rate` Hz: RP_KERNEL_SINC at 8000 Hz
 * and above (audio), RP_KERNEL_CUBIC below or when the rate is unknown (0:
 * motion capture, sensors). rp_stream_new and rp_retime take
 * RP_KERNEL_DEFAULT to mean this for their map's rate. */
rp_kernel rp_kernel_default(double rate);

typedef enum {
    RP_SAMPLE_FLOAT = 0,
    RP_SAMPLE_DOUBLE = 1
} rp_sample;

typedef struct rp_stream rp_stream;

/* Finite input gives finite output: float samples are held inside
 * float's range (a sum past FLT_MAX, an overshoot of a full-scale signal,
 * is written as +-FLT_MAX); double input is held within +-2^1000 (about
 * 1.07e301) as it is read, so that no sum leaves double's range (values
 * within are untouched). An infinity or NaN in the
 * input reaches the outputs that weigh it (and, for the sinc kernels, the
 * block of stage A around it). */
/* A stream over a copy of `map` (the map may be freed or reloaded after).
 * channels in 1 .. RP_MAX_CHANNELS. Errors: RP_ERR_ARG, RP_ERR_NOMEM,
 * RP_ERR_UNSUPPORTED (an output-mode map, which may read the input out of
 * order: render it with rp_render). All memory is allocated
 * here (the sinc kernels' tables too: about 330 KiB and 1.6 MiB, built in
 * a few milliseconds); rp_stream_process never allocates. */
#define RP_MAX_CHANNELS 65536
rp_stream *rp_stream_new(const rp_map *map, int channels, rp_kernel kernel,
                         rp_sample sample, int *error);
void rp_stream_free(rp_stream *stream);

/* Consume up to in_frames frames of `in` and produce up to out_capacity
 * frames into `out`; *used and *made say how many. It returns when the
 * input is used up or the output is full (backpressure): call again with
 * the rest of the input (in + *used) and room in the output. Pass
 * end_of_input = 1 with the last input (and on every later call); the
 * stream then drains. in may be NULL when in_frames is 0.
 * Returns RP_OK (more to come), RP_END (every output frame has been
 * produced; later calls produce nothing), RP_ERR_ARG, RP_ERR_TYPE (float
 * call on a double stream), RP_ERR_LENGTH (the map was made for N frames
 * and the input is longer, or ended shorter), RP_ERR_STATE (input after
 * the end, or end_of_input = 0 after a call that passed 1; the rest of
 * the last input after a full output is no error), RP_ERR_VALUE (the
 * output would reach 2^63 frames). RP_ERR_ARG and RP_ERR_TYPE refuse the
 * call and change nothing; after any other error the stream stays in
 * error (every later call returns it) until rp_stream_reset. */
int rp_stream_process(rp_stream *stream, const float *in, size_t in_frames,
                      size_t *used, float *out, size_t out_capacity,
                      size_t *made, int end_of_input);
int rp_stream_process_double(rp_stream *stream, const double *in,
                             size_t in_frames, size_t *used, double *out,
                             size_t out_capacity, size_t *made,
                             int end_of_input);

/* Back to the state after rp_stream_new. RP_OK or RP_ERR_ARG. */
int rp_stream_reset(rp_stream *stream);

/* Frames consumed and produced since creation or reset. */
long long rp_stream_frames_in(const rp_stream *stream);
long long rp_stream_frames_out(const rp_stream *stream);

/* Bytes the stream holds (its fixed working memory). */
size_t rp_stream_memory(const rp_stream *stream);

/* ------------------------------------------------------------------ */
/* The pull renderer                                                   */

/* The host's reader: put frames first .. first+count-1 (0 <= first, first
 * + count <= N; interleaved, in the renderer's sample type) at `frames`.
 * Return 0, or nonzero for a failure (the renderer then returns
 * RP_ERR_IO). It may be asked for frames in any order, and for some more
 * than once. */
typedef int (*rp_read_frames)(void *user, long long first, size_t count, void *frames);

typedef struct rp_render rp_render;

/* Renders the output of any map from an input of `frames` frames that the
 * host can read in any order: what an output-mode map that freezes or
 * plays backwards needs, since it reads the input out of order. It reads
 * only the frames each output's kernel covers, through a window of fixed
 * size (memory bounded by the kernel, not by N), and gives each output
 * the same bytes rp_stream gives for a map both take. Kernels follow |h|:
 * reverse is anti-aliased as forward is, a frozen stretch repeats one
 * value exactly. Errors: RP_ERR_ARG, RP_ERR_NOMEM, RP_ERR_LENGTH (the map
 * was made for another N). */
rp_render *rp_render_new(const rp_map *map, long long frames, int channels,
                         rp_kernel kernel, rp_sample sample, rp_read_frames read,
                         void *user, int *error);
void rp_render_free(rp_render *render);

/* Up to `capacity` next output frames into out (float or double, as made);
 * *made says how many. RP_OK (more to come), RP_END (all
 * rp_render_length() frames are out), RP_ERR_ARG, RP_ERR_IO (the reader
 * failed; the renderer stays in error). */
int rp_render_process(rp_render *render, void *out, size_t capacity, size_t *made);

/* Make output frame `frame` (0 <= frame <= rp_render_length()) the next
 * one rp_render_process gives: any range [k0, k1) of the output renders
 * on its own, by seeking to k0 and stopping after k1 - k0 frames, with the
 * single run's bytes for that range (an output frame depends on its index
 * alone: the map is exact, and its taps and weights follow from p(k) and
 * h(k)), for every kernel, mode, curve and rescale. It reads only the
 * frames the range's outputs cover; the memory is rp_render_memory's,
 * whatever the range. So a long render can be split across threads or
 * machines, one renderer per range. RP_OK, or RP_ERR_ARG (no renderer,
 * frame out of range, or a renderer in error). */
int rp_render_seek(rp_render *render, long long frame);

/* The output length (rp_map_output_length for its N), the index of the
 * next output frame (the frames produced so far, when it was not sought),
 * the bytes it holds. */
long long rp_render_length(const rp_render *render);
long long rp_render_frames_out(const rp_render *render);
size_t rp_render_memory(const rp_render *render);

/* ------------------------------------------------------------------ */
/* The live stream                                                      */

/* Varispeed whose output keeps pace with its input, as a host's plugin
 * runs it: each call takes n input frames and gives n output frames,
 * read by a head that moves through a buffer of past input at a speed set
 * while running (doc/DESIGN.md, "The live stream"). The speed is over
 * output time (1: pace, 0.5: half speed, 0: stopped, < 0: backwards) and
 * changes by ramps: rp_live_set_speed from the next frame on; a built-in
 * LFO adds to it (wow, vibrato). The head's position is the exact
 * integral of that speed (closed forms, in long double: no drift however
 * long it runs), held between the newest frame the kernel can use and the
 * oldest the buffer keeps (max_lag frames behind the input): above speed
 * 1 the head eats the lag, below it builds lag up to max_lag, and there it
 * waits at pace. Frames before the first input are silence. The same
 * control events at the same frames give the same bytes for any split of
 * the input into calls. The kernel widens with |speed| above 1 (up to
 * RP_LIVE_MAX_SPEED), as the stream's does. */
typedef struct rp_live rp_live;

#define RP_LIVE_MAX_SPEED 4.0

/* A live stream of `channels` interleaved float channels through `kernel`
 * (RP_KERNEL_DEFAULT: by `rate`, as rp_kernel_default), its head starting
 * `latency` frames behind the input (raised to the kernel's least, see
 * rp_live_latency), the buffer keeping max_lag frames (>= latency; the
 * memory is about max_lag x channels doubles). NULL with *error =
 * RP_ERR_ARG (channels, rate <= 0, latency < 0, max_lag < latency or past
 * 2^31 frames) or RP_ERR_NOMEM. */
rp_live *rp_live_new(int channels, rp_kernel kernel, double rate, long long latency,
                     long long max_lag, int *error);
void rp_live_free(rp_live *live);

/* From the next frame on, ramp the speed linearly to `speed` (in
 * [-RP_LIVE_MAX_SPEED, RP_LIVE_MAX_SPEED]) over `ramp` frames (0: at
 * once), from the speed it has there. RP_OK or RP_ERR_ARG. */
int rp_live_set_speed(rp_live *live, double speed, long long ramp);
/* The LFO: speed + depth shape(hz t), t in seconds from the stream's
 * first frame, shape the map's (rp_map_set_lfo: a sine, or a triangle
 * rising from 0 as the sine does); 0 <= hz <= rate / 4, 0 <= depth <= 1
 * (depth 0: off); from the next frame on. RP_OK or RP_ERR_ARG. */
int rp_live_set_lfo(rp_live *live, double hz, double depth, rp_lfo_shape shape);
/* on: the output's level follows the speed below 1 (min(1, |speed|)), as
 * a tape's does, so that a stop ends in silence, not in a held sample. */
int rp_live_set_tape(rp_live *live, int on);

/* n frames of `in` in, n frames into `out` (interleaved; out may be in).
 * RP_OK or RP_ERR_ARG. */
int rp_live_process(rp_live *live, const float *in, float *out, size_t n);

/* The head's lag at pace (frames): what a host reports as the plugin's
 * latency. The head's position for the next output frame (in input frames,
 * 0 the first input frame; before it is held at an end of the buffer), as
 * a double, and exactly: its whole frame and the fraction in [0, 1)
 * (RP_OK or RP_ERR_ARG); the speed there; the bytes it holds. */
long long rp_live_latency(const rp_live *live);
double rp_live_position(const rp_live *live);
int rp_live_head(const rp_live *live, long long *frame, double *fraction);
double rp_live_speed(const rp_live *live);
size_t rp_live_memory(const rp_live *live);

/* ------------------------------------------------------------------ */
/* Channels that are not plain numbers: angles, rotations, held values  */

/* A plan for the channels of a signal that the stream should not blend as
 * plain numbers (doc/DESIGN.md, "Angles and held channels"): run around a
 * stream (or rp_retime), it makes the resampling of
 * - an angle channel that of the motion: unwrapped as it is read (each
 *   frame moved by whole turns to within half a turn of the one before)
 *   and wrapped back into the input's own range [lo, hi] as it is written;
 * - a channel the input holds constant exactly that value;
 * - a joint of three Euler angles (in degrees, applied in the order of its
 *   axes, 'X' 'Y' 'Z') a rotation: its quaternion, on the hemisphere of
 *   the frame before, is resampled beside the angles in 4 more channels,
 *   and the angles written are the renormalized quaternion's nearest the
 *   angles blended on their own (those themselves where both are one
 *   rotation: v = 1 gives the input back).
 * The command line's BVH and --unwrap, Python's retime(unwrap=...,
 * rotations=...) and the Blender add-on are this.
 *
 * Use: rp_channels_new; set the kinds (held values first, then angles and
 * rotations); the stream then takes rp_channels_wide(plan) channels. Each
 * block of input frames: rp_channels_in (in place), rp_channels_expand (to
 * the wide frames, doubles); each block of output frames:
 * rp_channels_reduce (wide to the input's channels), rp_channels_out (in
 * place). in and expand keep a frame of state each (the last value read):
 * give them the input's frames in order, once. reduce and out are a
 * function of each frame alone, so any range of the output is the whole
 * run's. */
typedef struct rp_channels rp_channels;
enum { RP_CHANNEL_PLAIN = 0, RP_CHANNEL_ANGLE = 1, RP_CHANNEL_HELD = 2, RP_CHANNEL_QUATERNION = 3 };

/* A plan of `channels` plain channels (1 .. RP_MAX_CHANNELS); NULL when
 * out of memory or outside that range. rp_channels_free accepts NULL. */
rp_channels *rp_channels_new(int channels);
void rp_channels_free(rp_channels *plan);
/* Channel c an angle of `period` (360 for degrees) whose input lies in
 * [lo, hi] (lo <= hi): outputs are wrapped back into that range. A side
 * may be unbounded (lo = -HUGE_VAL, hi = HUGE_VAL): outputs past it stay
 * unwrapped. RP_OK, or RP_ERR_ARG (and nothing set): c out of range or a
 * quaternion's, a bad period or range, or after the first frame. */
int rp_channels_set_angle(rp_channels *plan, int c, double period, double lo, double hi);
/* Channel c constant at v in the input: written as v. Before angles are
 * joined as rotations (a joint that moves on any axis is one rotation).
 * RP_OK or RP_ERR_ARG. */
int rp_channels_set_held(rp_channels *plan, int c, double v);
/* `joints` joints of three angle channels each, idx[3 j + m] in the order
 * their rotations apply, about axes[3 j + m]. Once. RP_OK, RP_ERR_NOMEM,
 * or RP_ERR_ARG (a channel out of range, an axis not X, Y or Z). */
int rp_channels_set_rotations(rp_channels *plan, int joints, const int *idx, const char *axes);
/* `groups` groups of four channels, idx[4 g + m], that hold a rotation's
 * quaternion (its four components in any fixed order): each frame is read
 * on the side of the one before (q and -q are one rotation: the kernel
 * then blends the short way) and written as a unit quaternion. Once,
 * before the first frame. RP_OK, RP_ERR_NOMEM, or RP_ERR_ARG (a channel
 * out of range, in two groups, held or an angle). */
int rp_channels_set_quaternions(rp_channels *plan, int groups, const int *idx);
/* RP_CHANNEL_PLAIN, _ANGLE, _HELD or _QUATERNION; RP_ERR_ARG for a channel
 * out of range. */
int rp_channels_kind(const rp_channels *plan, int c);
/* The channels the stream takes: the input's and 4 a moving joint. */
int rp_channels_wide(const rp_channels *plan);
/* n input frames of the input's channels, unwrapped in place (float or
 * double samples); then to n wide frames of doubles (dst may not be src). */
void rp_channels_in(rp_channels *plan, void *frames, long n, rp_sample type);
void rp_channels_expand(rp_channels *plan, const double *src, double *dst, long n);
/* n output frames of the wide channels to the input's (src, dst of type);
 * then in place: angles wrapped into their range, held channels restored. */
void rp_channels_reduce(const rp_channels *plan, const void *src, void *dst, long n,
                        rp_sample type);
void rp_channels_out(const rp_channels *plan, void *frames, long n, rp_sample type);

/* ------------------------------------------------------------------ */
/* BVH clips (motion capture): read and written as the command line does */

/* A clip: its hierarchy and frames, and what it keeps of its file so that
 * a clip written back at v = 1 is the file byte for byte (the hierarchy
 * verbatim, each channel's number format, the rows' layout). Reading is
 * two passes: rp_bvh_open reads the file through once, checking every
 * value (a bad file is refused with "FILE:LINE: what" before any frame is
 * given) and learning the formats and ranges; rp_bvh_read then gives the
 * frames. Memory is one row, whatever the clip's length. Every function
 * taking a clip returns RP_ERR_ARG for NULL or a clip not open.
 *
 * rp_bvh_new: an empty clip (NULL when out of memory); rp_bvh_free accepts
 * NULL. */
typedef struct rp_bvh rp_bvh;
rp_bvh *rp_bvh_new(void);
void rp_bvh_free(rp_bvh *clip);
/* Open path (name for messages; NULL: the path) and read it through.
 * RP_OK; RP_ERR_IO (the file cannot be read), RP_ERR_VALUE (it is not a
 * BVH clip this reads: rp_bvh_error says where and why), RP_ERR_NOMEM.
 * rp_bvh_open_file takes f (opened "rb", seekable) and closes it. */
int rp_bvh_open(rp_bvh *clip, const char *path, const char *name);
int rp_bvh_open_file(rp_bvh *clip, FILE *f, const char *name);
/* The last failure's message ("walk.bvh:12: ..."), or "". */
const char *rp_bvh_error(const rp_bvh *clip);
/* Channels (1 .. 8192), frames, the rate in Hz (1 / Frame Time, a whole
 * rate where the written time rounds it: 0.0083333 is 120). */
int rp_bvh_channels(const rp_bvh *clip);
long long rp_bvh_frames(const rp_bvh *clip);
double rp_bvh_rate(const rp_bvh *clip);
/* Channel c's name, "Hips.Xrotation" (NULL when out of range); its
 * rotation axis 'X', 'Y' or 'Z', or 0 for a position. */
const char *rp_bvh_channel_name(const rp_bvh *clip, int c);
int rp_bvh_channel_axis(const rp_bvh *clip, int c);
/* How channel c's numbers are written: decimals after the point, the
 * exponent (0 none, 1 'e', 2 'E'), significant digits. RP_OK. */
int rp_bvh_number_style(const rp_bvh *clip, int c, int *decimals, int *exponent, int *sig);
/* The joints whose rotation is three channels: their count; *channels
 * gets 3 a joint (file order), *axes their axes: as
 * rp_channels_set_rotations takes them. */
int rp_bvh_joints(const rp_bvh *clip, const int **channels, const char **axes);
/* The clip's channel kinds on plan (rp_channels_new(channels)): channels
 * constant over the clip held, the others' rotations angles of 360 in
 * their range (the joints are the caller's choice: rp_bvh_joints). */
int rp_bvh_plan(const rp_bvh *clip, rp_channels *plan);
/* Up to n frames (channels doubles each) into frames, in order: frames
 * given, 0 after the last; RP_ERR_IO when the file changed since it was
 * opened. */
long rp_bvh_read(rp_bvh *clip, double *frames, long n);
/* Writing a clip's file with other frames: the head with the count of
 * frames (out_rate > 0: the Frame Time of that rate; 0: as written), n
 * frames (first: how many were written before them), then the tail
 * (written: the frames in all). RP_OK, or RP_ERR_IO (errno says why). */
int rp_bvh_write_head(const rp_bvh *clip, FILE *f, long long frames, double out_rate);
int rp_bvh_write_frames(const rp_bvh *clip, FILE *f, const double *frames, long n,
                        long long first);
int rp_bvh_write_tail(const rp_bvh *clip, FILE *f, long long written);
/* All of that to path, through a temporary file beside it renamed onto
 * it when whole (mode 0644): nothing half-written. RP_OK, RP_ERR_IO or
 * RP_ERR_NOMEM with rp_bvh_error's message. */
int rp_bvh_save(rp_bvh *clip, const char *path, const double *frames, long long n,
                double out_rate);

/* ------------------------------------------------------------------ */
/* Batch helpers for whole arrays in memory                            */

/* Retime all n_in frames of `in` into `out`. out_capacity must be at least
 * rp_map_output_length(map, n_in); *made gets that length. If the map was
 * made with frames = N, n_in must equal N (RP_ERR_LENGTH otherwise).
 * Returns RP_OK or an error of rp_stream_new / rp_stream_process;
 * RP_ERR_ARG if out is too small. */
int rp_retime(const rp_map *map, int channels, rp_kernel kernel,
              const float *in, size_t n_in, float *out, size_t out_capacity,
              size_t *made);
int rp_retime_double(const rp_map *map, int channels, rp_kernel kernel,
                     const double *in, size_t n_in, double *out,
                     size_t out_capacity, size_t *made);

#ifdef __cplusplus
}
#endif

#endif /* REPARAM_H */
