/*
 * text.c - delimited columns in: .csv (comma), .tsv (tab), .txt (blanks);
 * the writer is text_write.c. One frame a line; blank lines and lines
 * starting with '#' are skipped; a first line with any non-numeric field is
 * a header, copied to the output (its fields joined by the output's
 * delimiter where that differs). A time column (--time-column N|NAME) is
 * regenerated for the output instead of resampled, and gives the rate when
 * --rate is absent.
 * Everything goes through the double path; each column is written back
 * with as many decimals as it had in the input.
 *
 * The reader makes one pass over the file first: it counts the frames
 * (% times and rescales need N), checks every line, and learns each
 * column's decimals before the first output line is written. Memory stays
 * one line, whatever the file's length.
 */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

#define MAX_COLS TEXT_MAX_COLS

typedef struct text_reader {
    FILE *f;
    text_meta meta;
    char *line;
    size_t line_cap;
    long lineno;
    long long rows_learned; /* data rows of pass 1 so far              */
    double *row;
    char **names;           /* each column's header field (reader.names) */
    num_style *style;       /* each channel's numbers (reader.style)    */
} text_reader;

static int dec_of(const text_reader *t)
{
    return t->meta.decimals[t->meta.time_col];
}

int text_split(char *line, char delim, char **field)
{
    int n = 0;
    char *s = line;
    if (delim == ' ') {
        for (;;) {
            while (*s == ' ' || *s == '\t')
                s++;
            if (!*s)
                return n;
            if (n == MAX_COLS)
                return n + 1;
            field[n++] = s;
            while (*s && *s != ' ' && *s != '\t')
                s++;
            if (*s)
                *s++ = '\0';
        }
    }
    for (;;) {
        char *e = strchr(s, delim);
        if (n == MAX_COLS)
            return n + 1;
        field[n++] = s;
        if (!e)
            return n;
        *e = '\0';
        s = e + 1;
    }
}

/* A number filling the whole field (blanks around allowed); its decimals,
 * its exponent (0 none, 1 'e', 2 'E') and, when sig is given, its
 * significant digits. */
static int number(const char *s, double *v, int *decimals, int *exponent, int *sig)
{
    char *end;
    const char *dot;
    while (*s == ' ' || *s == '\t')
        s++;
    if (!*s)
        return 0;
    errno = 0;
    *v = strtod(s, &end);
    if (end == s || !isfinite(*v))
        return 0;
    while (*end == ' ' || *end == '\t')
        end++;
    if (*end)
        return 0;
    *decimals = 0;
    *exponent = strchr(s, 'E') ? 2 : strchr(s, 'e') ? 1 : 0;
    dot = strchr(s, '.');
    if (dot)
        while (isdigit((unsigned char)dot[1 + *decimals]))
            (*decimals)++;
    if (sig) {
        /* significant digits of the mantissa: leading zeros do not count */
        const char *p = s;
        int lead = 1;
        *sig = 0;
        for (; *p && *p != 'e' && *p != 'E'; p++)
            if (isdigit((unsigned char)*p) && (*p != '0' || !lead))
                lead = 0, (*sig)++;
    }
    return 1;
}

/* Read one line into t->line without its end; 0 at EOF, -1 on error.
 * Sets *crlf when it ended in \r\n. */
static int next_line(text_reader *t, const char *name, int *crlf)
{
    int at_start = ftell(t->f) == 0;
    ssize_t n = getline(&t->line, &t->line_cap, t->f);
    if (n < 0) {
        if (ferror(t->f)) {
            cli_error("%s: %s", name, cli_strerror(errno));
            return -1;
        }
        return 0;
    }
    t->lineno++;
    /* a UTF-8 byte order mark (spreadsheets write one) is not a field's */
    if (at_start && n >= 3 && memcmp(t->line, "\xEF\xBB\xBF", 3) == 0) {
        memmove(t->line, t->line + 3, (size_t)n - 2);
        n -= 3;
    }
    if (memchr(t->line, '\0', (size_t)n)) {
        cli_error("%s:%ld: a NUL byte: this is not a text file", name, t->lineno);
        return -1;
    }
    *crlf = 0;
    if (n > 0 && t->line[n - 1] == '\n') {
        t->line[--n] = '\0';
        if (n > 0 && t->line[n - 1] == '\r') {
            t->line[--n] = '\0';
            *crlf = 1;
        }
    }
    return 1;
}

static int skip(const char *line)
{
    while (*line == ' ' || *line == '\t')
        line++;
    return *line == '\0' || *line == '#';
}

/* Parse a data line into row (all columns); -1 after a message. */
static int parse_row(text_reader *t, const char *name, double *row, int learn)
{
    char *field[MAX_COLS + 1];
    int n = text_split(t->line, t->meta.delim, field), c;
    if (n != t->meta.cols) {
        cli_error("%s:%ld: %d columns, expected %d as on the first line", name, t->lineno,
                  n > MAX_COLS ? MAX_COLS + 1 : n, t->meta.cols);
        return -1;
    }
    for (c = 0; c < n; c++) {
        int dec, ex, sig;
        if (!number(field[c], &row[c], &dec, &ex, &sig)) {
            const char *hint = strchr(field[c], ';')    ? " (';' separates nothing here: "
                                                          "reparam reads ',', tabs or blanks)"
                               : strchr(field[c], '"') ? " (quoted fields are not read)"
                               : !*field[c]             ? " (an empty field)"
                               : strlen(field[c]) > 40  ? " (too long for a number)"
                                                        : "";
            cli_error("%s:%ld: column %d: \"%.40s%s\" is not a number%s", name, t->lineno,
                      c + 1, field[c], strlen(field[c]) > 40 ? "..." : "", hint);
            return -1;
        }
        if (learn) {
            if (t->rows_learned == 0 || row[c] < t->meta.lo[c])
                t->meta.lo[c] = row[c];
            if (t->rows_learned == 0 || row[c] > t->meta.hi[c])
                t->meta.hi[c] = row[c];
            if (dec > t->meta.decimals[c])
                t->meta.decimals[c] = dec;
            if (ex > t->meta.exponent[c])
                t->meta.exponent[c] = ex;
            if (sig > t->meta.sig[c])
                t->meta.sig[c] = sig;
        }
    }
    if (learn)
        t->rows_learned++;
    return 0;
}

static long text_read(reader *r, void *buf, long n)
{
    text_reader *t = r->impl;
    double *out = buf;
    long got = 0;
    int crlf;
    while (got < n) {
        int rc = next_line(t, r->name, &crlf), c, k;
        if (rc < 0)
            return -1;
        if (rc == 0)
            break;
        if (skip(t->line))
            continue;
        if (parse_row(t, r->name, t->row, 0) < 0)
            return -1;
        for (c = 0, k = 0; c < t->meta.cols; c++)
            if (c != t->meta.time_col)
                out[(size_t)got * (size_t)r->channels + (size_t)k++] = t->row[c];
        got++;
    }
    return got;
}

/* Each channel's range, from pass 1. */
static int text_range(reader *r, double *lo, double *hi)
{
    text_reader *t = r->impl;
    int c, k = 0;
    for (c = 0; c < t->meta.cols; c++)
        if (c != t->meta.time_col) {
            lo[k] = t->meta.lo[c];
            hi[k++] = t->meta.hi[c];
        }
    return 0;
}

static void text_rclose(reader *r)
{
    text_reader *t = r->impl;
    if (t) {
        if (t->f)
            fclose(t->f);
        free(t->meta.header);
        free(t->line);
        free(t->row);
        if (t->names) {
            int c;
            for (c = 0; c < t->meta.cols; c++)
                free(t->names[c]);
            free(t->names);
        }
        free(t->style);
        free(t);
    }
    r->impl = NULL;
}

/* The column named by --time-column: a 1-based number or a header name. */
static int find_time_column(const char *spec, const char *header, char delim, int cols,
                            const char *name)
{
    char *end, *copy, *field[MAX_COLS + 1];
    long n = strtol(spec, &end, 10);
    int i, k;
    if (*spec && !*end) {
        if (n < 1) {
            cli_error("%s: --time-column %ld: columns count from 1", name, n);
            return -2;
        }
        if (n > cols) {
            cli_error("%s: --time-column %ld: the file has %d columns", name, n, cols);
            return -2;
        }
        return (int)n - 1;
    }
    if (!header) {
        cli_error("%s: --time-column %s: the file has no header line to name it", name, spec);
        return -2;
    }
    copy = strdup(header);
    if (!copy) {
        cli_error("out of memory");
        return -2;
    }
    k = text_split(copy, delim, field);
    {
        int found = -1, more = 0;
        char list[160] = "";
        for (i = 0; i < k && i < MAX_COLS; i++) {
            char *f = field[i];
            size_t len;
            while (*f == ' ' || *f == '"')
                f++;
            len = strlen(f);
            while (len > 0 && (f[len - 1] == ' ' || f[len - 1] == '"'))
                len--;
            if (len == strlen(spec) && strncmp(f, spec, len) == 0) {
                size_t at = strlen(list);
                if (at < sizeof list - 16)
                    snprintf(list + at, sizeof list - at, "%s%d", found < 0 ? "" : ", ", i + 1);
                more += found >= 0;
                found = found < 0 ? i : found;
            }
        }
        free(copy);
        if (found >= 0 && more) {
            /* two columns of one name: which is time is not ours to guess */
            cli_error("%s: --time-column %s: the header names %d columns so (%s): give the "
                      "column's number", name, spec, more + 1, list);
            return -2;
        }
        if (found >= 0)
            return found;
    }
    cli_error("%s: --time-column %s: no such column in the header", name, spec);
    return -2;
}

/* The first line that counts: a header if any field is not a number
 * (then 0: the data after it decides the count), else the first data
 * line, which sets the columns, the row and the time column (1). -1 after
 * a message. */
static int first_line_that_counts(text_reader *t, const char *name, const read_opts *o)
{
    char *copy = strdup(t->line), *field[MAX_COLS + 1];
    int n, c, is_header = 0;
    if (!copy) {
        cli_error("out of memory");
        return -1;
    }
    n = text_split(copy, t->meta.delim, field);
    for (c = 0; c < n && c < MAX_COLS; c++) {
        double v;
        int d, e;
        if (!number(field[c], &v, &d, &e, NULL))
            is_header = 1;
    }
    free(copy);
    if (n > MAX_COLS) {
        cli_error("%s:%ld: more than %d columns", name, t->lineno, MAX_COLS);
        return -1;
    }
    /* after a header every line is data: its own message says what is
     * wrong with it (parse_row) */
    if (is_header && !t->meta.header) {
        t->meta.header = strdup(t->line);
        if (!t->meta.header) {
            cli_error("out of memory");
            return -1;
        }
        return 0;
    }
    t->meta.cols = n;
    t->row = calloc((size_t)n, sizeof *t->row);
    if (!t->row) {
        cli_error("out of memory");
        return -1;
    }
    if (o->time_column) {
        t->meta.time_col = find_time_column(o->time_column, t->meta.header, t->meta.delim, n,
                                            name);
        if (t->meta.time_col < -1)
            return -1;
    }
    return 1;
}

/* Time tv of data line `frames` (from 1) after t_first .. t_prev: it
 * rises, and (from the third) lies within 2 units of its last decimal of
 * the line through the times so far. 0, or -1 after a message. */
static int time_follows(const text_reader *t, const char *name, double tv, double t_first,
                        double t_prev, long long frames)
{
    if (!(tv > t_prev)) {
        cli_error("%s:%ld: time column: %.*f does not follow %.*f", name, t->lineno,
                  dec_of(t), tv, dec_of(t), t_prev);
        return -1;
    }
    if (frames >= 2) {
        double dt = (t_prev - t_first) / (double)(frames - 1);
        double u = t->meta.exponent[t->meta.time_col] ? 1e-9 * fabs(tv) : pow(10, -dec_of(t));
        if (fabs(tv - (t_first + (double)frames * dt)) > 2 * u + 1e-9 * fabs(tv)) {
            cli_error("%s:%ld: time column: %.*f is off the uniform steps of %.*g", name,
                      t->lineno, dec_of(t), tv, 6, dt);
            return -1;
        }
    }
    return 0;
}

/* The time column's step over `frames` lines. Times are rounded to their
 * decimals: if a whole rate in Hz fits within that rounding, it is the
 * rate (120 Hz, not 119.95). */
static double time_step(const text_reader *t, double t_first, double t_last, long long frames)
{
    int c = t->meta.time_col;
    double dt = (t_last - t_first) / (double)(frames - 1);
    if (!t->meta.exponent[c]) {
        double tol = pow(10, -t->meta.decimals[c]) / (double)(frames - 1);
        double hz = floor(1.0 / dt + 0.5);
        if (hz >= 1 && fabs(1.0 / hz - dt) <= tol)
            dt = 1.0 / hz;
    }
    return dt;
}

/* Field `col` of the header (0-based), without its spaces and quotes,
 * malloc'd ("" where the header is shorter); NULL out of memory. */
static char *header_field(const text_meta *m, int col)
{
    const char *s = m->header;
    int k = 0;
    while (s && *s) {
        const char *e, *f;
        size_t len;
        char *out;
        if (m->delim == ' ') {
            while (*s == ' ' || *s == '\t')
                s++;
            if (!*s)
                break;
            e = s + strcspn(s, " \t");
        } else {
            e = strchr(s, m->delim);
            if (!e)
                e = s + strlen(s);
        }
        if (k++ == col) {
            f = s;
            while (f < e && (*f == ' ' || *f == '"'))
                f++;
            len = (size_t)(e - f);
            while (len > 0 && (f[len - 1] == ' ' || f[len - 1] == '"'))
                len--;
            out = malloc(len + 1);
            if (out) {
                memcpy(out, f, len);
                out[len] = '\0';
            }
            return out;
        }
        s = *e ? e + 1 : NULL;
    }
    return calloc(1, 1);
}

/* The columns as the interface gives them (reader.fields, names,
 * style): a column a field, named by its header, the time column among
 * them; each channel's numbers as its column wrote them. 0, or -1 out of
 * memory. */
static int describe(reader *r, text_reader *t)
{
    const text_meta *m = &t->meta;
    int col, c;
    r->fields = m->cols;
    r->time_column = m->time_col + 1;
    r->t0 = m->time_col >= 0 ? m->t0 : 0.0;
    if (m->header) {
        t->names = calloc((size_t)m->cols, sizeof *t->names);
        if (!t->names)
            return -1;
        for (col = 0; col < m->cols; col++)
            if (!(t->names[col] = header_field(m, col)))
                return -1;
        r->names = (const char *const *)t->names;
    }
    t->style = malloc((size_t)r->channels * sizeof *t->style);
    if (!t->style)
        return -1;
    for (col = 0, c = 0; col < m->cols; col++) {
        if (col == m->time_col)
            continue;
        t->style[c].decimals = m->decimals[col];
        t->style[c].exponent = m->exponent[col];
        t->style[c].sig = m->sig[col];
        c++;
    }
    r->style = t->style;
    return 0;
}

int text_reader_open(reader *r, const char *path, const read_opts *o)
{
    text_reader *t;
    fmt_spec spec;
    long long frames = 0;
    long data_start = 0, first_line = 0;
    double t_first = 0, t_prev = 0, t_last = 0;
    int crlf = 0, first_crlf = -1, rc;
    fmt_from_name(path, &spec);
    t = calloc(1, sizeof *t);
    if (!t) {
        cli_error("out of memory");
        return -1;
    }
    r->impl = t;
    r->text = &t->meta;
    r->close = text_rclose;
    t->meta.delim = spec.delim ? spec.delim : ',';
    t->meta.time_col = -1;
    t->f = fopen(path, "rb");
    if (!t->f) {
        cli_error("%s: %s", r->name, cli_strerror(errno));
        text_rclose(r);
        return -1;
    }
    /* pass 1: header, columns, decimals, frames, the time column */
    for (;;) {
        long here = ftell(t->f);
        rc = next_line(t, r->name, &crlf);
        if (rc <= 0)
            break;
        if (first_crlf < 0)
            first_crlf = crlf;
        if (skip(t->line))
            continue;
        if (t->meta.cols == 0) {
            rc = first_line_that_counts(t, r->name, o);
            if (rc < 0)
                break;
            if (rc == 0)
                continue;   /* a header */
            data_start = here;
            first_line = t->lineno - 1;
        }
        if (parse_row(t, r->name, t->row, 1) < 0) {
            rc = -1;
            break;
        }
        if (t->meta.time_col >= 0) {
            double tv = t->row[t->meta.time_col];
            if (frames == 0)
                t_first = tv;
            else if (time_follows(t, r->name, tv, t_first, t_prev, frames) < 0) {
                rc = -1;
                break;
            }
            t_prev = t_last = tv;
        }
        frames++;
    }
    if (rc < 0) {
        text_rclose(r);
        return -1;
    }
    if (t->meta.cols == 0) {
        cli_error("%s: no data lines", r->name);
        text_rclose(r);
        return -1;
    }
    if (t->meta.time_col >= 0 && t->meta.cols == 1) {
        cli_error("%s: the time column is the only column", r->name);
        text_rclose(r);
        return -1;
    }
    t->meta.eol = first_crlf == 1 ? "\r\n" : "\n";
    t->meta.t0 = t_first;
    if (t->meta.time_col >= 0 && frames > 1)
        t->meta.dt = time_step(t, t_first, t_last, frames);
    /* a rate given and a time column that says another: the output's
     * times would not be the rate it was retimed at */
    if (o->rate > 0 && t->meta.time_col >= 0 && frames > 1 &&
        fabs(1.0 / t->meta.dt - o->rate) > 1e-9 * o->rate) {
        cli_error("%s: --rate %g, but the time column steps at %g Hz: give one of them",
                  r->name, o->rate, 1.0 / t->meta.dt);
        text_rclose(r);
        return -1;
    }
    r->channels = t->meta.cols - (t->meta.time_col >= 0);
    r->frames = frames;
    r->rate = o->rate > 0 ? o->rate : (t->meta.time_col >= 0 && frames > 1 ? 1.0 / t->meta.dt
                                                                            : 0.0);
    if (t->meta.time_col >= 0 && frames == 1 && o->rate > 0)
        t->meta.dt = 1.0 / o->rate;
    r->use_double = 1;
    r->int_bits = 0;
    r->fmt = spec;
    r->read = text_read;
    r->range = text_range;
    if (describe(r, t) < 0) {
        cli_error("out of memory");
        text_rclose(r);
        return -1;
    }
    /* pass 2 starts at the first data line */
    if (fseek(t->f, data_start, SEEK_SET) != 0) {
        cli_error("%s: %s", r->name, cli_strerror(errno));
        text_rclose(r);
        return -1;
    }
    t->lineno = first_line;
    clearerr(t->f);
    return 0;
}
