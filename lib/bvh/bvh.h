/*
 * bvh.h - rp_bvh's inside (lib/bvh/: bvh_hier.c reads the hierarchy,
 * bvh_read.c the frames, bvh_clip.c holds the clip, bvh_write.c writes
 * it back): bytes with line
 * numbers, a growing buffer, numbers as BVH writes them, the hierarchy's
 * state, and what a clip keeps of its file. Private to the library.
 */
#ifndef RPI_BVH_BVH_H
#define RPI_BVH_BVH_H

#include <stdio.h>

#include "reparam.h"

#define BVH_MAX_DEPTH 1024
#define BVH_MAX_CHANNELS 8192      /* the command line's channel limit too */
#define BVH_MSG 512                /* a message's bytes (rp_bvh_error)     */

/* The message of a failure into msg (BVH_MSG bytes): the first one kept,
 * as the one that says what went wrong. */
void bvh_say(char *msg, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Bytes of a file with the line number of the next one (CR, LF and CRLF
 * each end one line). */
typedef struct bvh_src {
    FILE *f;
    const char *name;
    long line;          /* of the next byte                             */
    int prev;           /* the byte before, for CRLF                     */
    long long pos;      /* offset of the next byte                       */
    char *msg;          /* where a failure's message goes (BVH_MSG)      */
} bvh_src;

int bvh_next(bvh_src *s);
int bvh_peek(bvh_src *s);
int bvh_is_blank(int c);

/* A growing byte buffer, always NUL-terminated. */
typedef struct bvh_buf {
    char *p;
    size_t n, cap;
} bvh_buf;

/* Append one byte; 0 or -1 when out of memory. */
int bvh_put(bvh_buf *b, int c);
/* Append a string; 0 or -1 when out of memory. */
int bvh_puts(bvh_buf *b, const char *s);

/* How one value was written: decimals, significant digits, exponent. */
typedef struct bvh_numfmt {
    int decimals, sig;
    char ex;            /* 0, 'e' or 'E'                                 */
} bvh_numfmt;

/* A decimal number filling the whole token (no hex, no inf or nan): 1, or
 * 0 when it is none. */
int bvh_parse_number(const char *t, double *v, bvh_numfmt *nf);

typedef struct bvh_joint {
    char *name;
    int end_site;
} bvh_joint;

/* The hierarchy as it is read: the open joints, and the channels so far
 * (names[], rot[] and joint_of[] hold BVH_MAX_CHANNELS). */
typedef struct bvh_hier {
    char *msg;              /* where a failure's message goes           */
    bvh_joint stack[BVH_MAX_DEPTH];
    int depth;              /* open braces                              */
    char *pending;          /* a joint named, its '{' not yet seen      */
    int pending_end;
    int roots, seen_hierarchy;
    int channels;
    char **names;           /* "Hips.Xrotation"                         */
    char *rot;              /* a rotation channel's axis 'X' 'Y' 'Z', or 0 */
    int *joint_of;          /* which joint with channels it belongs to  */
    int joints;             /* joints with a CHANNELS line              */
    int has_channels[BVH_MAX_DEPTH];
    int has_offset[BVH_MAX_DEPTH];
} bvh_hier;

/* Read from the start of the file through the MOTION line into h, its
 * bytes into *head (malloc'd). 0, or -1 after a message. */
int bvh_read_hierarchy(bvh_src *s, bvh_hier *h, char **head, size_t *head_len);
void bvh_hier_free(bvh_hier *h);

/* What a clip keeps of its file (bvh_read.c), for the writer: the file's
 * own bytes around the frames, so that v = 1 gives the input back byte
 * for byte, and how each channel's values were written. */
typedef struct bvh_meta {
    char *head;            /* from the start to the Frames: count        */
    size_t head_len;
    char *mid;             /* after the count to the first value: the    */
    size_t mid_len;        /* Frame Time line, as written                */
    char *sep;             /* between two values of a frame              */
    char *row_end;         /* from a frame's last value to the next's    */
    char *tail;            /* after the last value, to the end           */
    int channels;
    char **names;          /* "Hips.Xrotation", for messages and headers */
    char *rot;             /* a rotation channel's axis, or 0            */
    int triples;           /* joints with three rotation channels        */
    int *triple;           /* their channels, 3 a joint, in file order   */
    char *axes;            /* and their axes, 'X' 'Y' 'Z', 3 a joint     */
    char *style;           /* 'f' fixed decimals, 't' the same with the  */
                           /* trailing zeros taken off, 'e'/'E' exponent, */
                           /* 'g'/'G' significant digits                 */
    int *digits;           /* decimals ('f', 't', 'e') or significant    */
    int *keep;             /* 't': the decimals always kept ("0.0")      */
    char *neg_zero;        /* the column has "-0.0000": a tiny negative  */
                           /* keeps its sign, as its writer did          */
} bvh_meta;

/* A clip: its file open for the second pass, what the first learned. */
struct rp_bvh {
    bvh_src s;
    bvh_meta meta;
    double rate;
    long long data_pos;   /* offset of the first value                  */
    long data_line;
    int data_prev;
    long long frames;     /* the Frames: count                          */
    int one_line;         /* each frame is one line (else rows wrap)    */
    long long done;       /* frames read in pass 2                      */
    double *first;        /* frame 1, for the held channels             */
    unsigned char *varies; /* a channel not constant over the clip      */
    double *lo, *hi;      /* each channel's range                       */
    bvh_buf tok;          /* the last token, NUL-terminated             */
    char *name;           /* for messages (a copy of the caller's)      */
    int opened;
    char msg[BVH_MSG];
};

/* bvh_clip.c. Close the clip's file and free what it holds, back to a
 * new clip; the same keeping the failure's message for rp_bvh_error. */
void bvh_clip_clear(rp_bvh *b);
void bvh_clip_keep_message(rp_bvh *b);
/* The joints of hierarchy h whose rotation is three channels into m
 * (m->triple, m->axes, m->triples): 0, or -1 when out of memory. */
int bvh_triples_of(bvh_meta *m, const bvh_hier *h);

#endif
