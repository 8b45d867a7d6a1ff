/*
 * bvh.h - what the BVH reader's two files share (bvh_hier.c reads the
 * hierarchy, bvh_read.c the frames): bytes with line numbers, a growing
 * buffer, numbers as BVH writes them, the hierarchy's state.
 */
#ifndef RPI_CLI_BVH_H
#define RPI_CLI_BVH_H

#include <stdio.h>

#include "cli.h"

#define BVH_MAX_DEPTH 1024

/* Bytes of a file with the line number of the next one (CR, LF and CRLF
 * each end one line). */
typedef struct bvh_src {
    FILE *f;
    const char *name;
    long line;          /* of the next byte                             */
    int prev;           /* the byte before, for CRLF                     */
    long long pos;      /* offset of the next byte                       */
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
 * (names[], rot[] and joint_of[] hold CLI_MAX_CHANNELS). */
typedef struct bvh_hier {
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

#endif
