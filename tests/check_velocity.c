/*
 * check_velocity.c - the velocity-file grammar (doc/guide.md): every file of the
 * good corpus parses to the breakpoints in its .expect file; every file of
 * the bad corpus fails with exactly the message in its .err file, from a
 * file and from a string alike, and a failed load changes nothing.
 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <locale.h>

#include "time_map.h"
#include "testutil.h"

#define RATE 100.0
#define FRAMES 1000

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *buf;
    long n;
    ck_assert_msg(f != NULL, "cannot open %s", path);
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    buf = malloc((size_t)n + 1);
    ck_assert(buf != NULL);
    ck_assert_uint_eq(fread(buf, 1, (size_t)n, f), (size_t)n);
    buf[n] = '\0';
    fclose(f);
    *len = (size_t)n;
    return buf;
}

/* Names in dir ending in .vel, sorted, NULL-terminated. */
static char **corpus(const char *dir, size_t *count)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    char **names = NULL;
    size_t n = 0, i, j;
    ck_assert_msg(d != NULL, "cannot open %s", dir);
    while ((e = readdir(d)) != NULL) {
        size_t len = strlen(e->d_name);
        if (len > 4 && strcmp(e->d_name + len - 4, ".vel") == 0) {
            names = realloc(names, (n + 1) * sizeof *names);
            names[n] = malloc(len - 3);
            memcpy(names[n], e->d_name, len - 4);
            names[n][len - 4] = '\0';
            n++;
        }
    }
    closedir(d);
    for (i = 1; i < n; i++)
        for (j = i; j > 0 && strcmp(names[j - 1], names[j]) > 0; j--) {
            char *t = names[j];
            names[j] = names[j - 1];
            names[j - 1] = t;
        }
    *count = n;
    return names;
}

static const char *unit_name(rpi_unit u)
{
    switch (u) {
    case RPI_UNIT_SECONDS: return "s";
    case RPI_UNIT_MS: return "ms";
    case RPI_UNIT_FRAMES: return "f";
    default: return "%";
    }
}

START_TEST(good_corpus_parses)
{
    size_t n, i;
    char **names = corpus(TEST_DATA "/good", &n);
    ck_assert_uint_ge(n, 8);
    for (i = 0; i < n; i++) {
        char path[512], expect_path[512], err[512], line[256];
        size_t len, count, j;
        rpi_point *pts;
        char *text;
        FILE *ex;
        rp_map *map;
        snprintf(path, sizeof path, TEST_DATA "/good/%s.vel", names[i]);
        snprintf(expect_path, sizeof expect_path, TEST_DATA "/good/%s.expect", names[i]);
        text = slurp(path, &len);
        ck_assert_msg(rpi_velocity_parse(text, len, path, &pts, &count, err, sizeof err) == RP_OK,
                      "%s: %s", path, err);
        ex = fopen(expect_path, "r");
        ck_assert_msg(ex != NULL, "no %s", expect_path);
        for (j = 0; fgets(line, sizeof line, ex); j++) {
            double t, v;
            char unit[8];
            long ln;
            ck_assert_int_eq(sscanf(line, "%lf %7s %lf %ld", &t, unit, &v, &ln), 4);
            ck_assert_msg(j < count, "%s: fewer points than expected", path);
            ck_assert_msg(pts[j].time == t && pts[j].velocity == v, "%s: point %zu", path, j);
            ck_assert_str_eq(unit_name(pts[j].unit), unit);
            ck_assert_int_eq(pts[j].line, ln);
        }
        ck_assert_msg(j == count, "%s: %zu points, expected %zu", path, count, j);
        fclose(ex);
        /* and the whole map builds from it */
        map = tu_map(NULL, RP_MODE_SOURCE, RATE, FRAMES);
        ck_assert_msg(rp_map_load_file(map, path) == RP_OK, "%s", rp_map_error(map));
        ck_assert_str_eq(rp_map_error(map), "");
        rp_map_free(map);
        free(pts);
        free(text);
        free(names[i]);
    }
    free(names);
}
END_TEST

START_TEST(bad_corpus_fails_with_exact_message)
{
    size_t n, i;
    char **names = corpus(TEST_DATA "/bad", &n);
    ck_assert_uint_ge(n, 25);
    for (i = 0; i < n; i++) {
        char path[512], err_path[512], expected[1024], *nl;
        size_t len, elen;
        char *text, *msg;
        rp_map *map;
        int rc_file, rc_string;
        double before;
        snprintf(path, sizeof path, TEST_DATA "/bad/%s.vel", names[i]);
        snprintf(err_path, sizeof err_path, TEST_DATA "/bad/%s.err", names[i]);
        msg = slurp(err_path, &elen);
        nl = strchr(msg, '\n');
        if (nl)
            *nl = '\0';
        snprintf(expected, sizeof expected, "%s%s", path, msg);

        map = tu_map("0f 3", RP_MODE_SOURCE, RATE, FRAMES);
        before = rp_map_position(map, 10.0);
        rc_file = rp_map_load_file(map, path);
        ck_assert_msg(rc_file < 0, "%s loaded", path);
        ck_assert_str_eq(rp_map_error(map), expected);
        /* a failed load changes nothing */
        ck_assert(rp_map_position(map, 10.0) == before);
        ck_assert_int_eq(rp_map_output_length(map, FRAMES), 333);

        /* the same grammar from a string, with the name given */
        text = slurp(path, &len);
        if (memchr(text, '\0', len) == NULL) {
            rc_string = rp_map_load_string(map, text, path);
            ck_assert_int_eq(rc_string, rc_file);
            ck_assert_str_eq(rp_map_error(map), expected);
        }
        rp_map_free(map);
        free(text);
        free(msg);
        free(names[i]);
    }
    free(names);
}
END_TEST

START_TEST(error_codes_by_kind)
{
    rp_map *map = tu_map(NULL, RP_MODE_SOURCE, RATE, FRAMES);
    ck_assert_int_eq(rp_map_load_string(map, "0 x", NULL), RP_ERR_SYNTAX);
    ck_assert_str_eq(rp_map_error(map), "<string>:1: velocity 'x' is not a number");
    ck_assert_int_eq(rp_map_load_string(map, "0 0", "v"), RP_ERR_VALUE);
    ck_assert_int_eq(rp_map_load_file(map, TEST_DATA "/no-such-file.vel"), RP_ERR_IO);
    ck_assert_str_eq(rp_map_error(map), TEST_DATA "/no-such-file.vel: No such file or directory");
    ck_assert_int_eq(rp_map_load_string(map, NULL, "v"), RP_ERR_ARG);
    ck_assert_int_eq(rp_map_load_string(NULL, "0 1", "v"), RP_ERR_ARG);
    ck_assert_int_eq(rp_map_load_string(map, "0f 2", "v"), RP_OK);
    ck_assert_str_eq(rp_map_error(map), "");
    rp_map_free(map);
}
END_TEST

START_TEST(units_need_rate_and_length)
{
    rp_map *map = tu_map(NULL, RP_MODE_SOURCE, 0, -1);
    ck_assert_int_eq(rp_map_load_string(map, "0f 1\n1.5 2\n", "v"), RP_ERR_NEEDS_RATE);
    ck_assert_str_eq(rp_map_error(map), "v:2: time 1.5 is in seconds: the sample rate is needed");
    ck_assert_int_eq(rp_map_load_string(map, "0f 1\n20ms 2\n", "v"), RP_ERR_NEEDS_RATE);
    ck_assert_str_eq(rp_map_error(map), "v:2: time 20ms is in ms: the sample rate is needed");
    ck_assert_int_eq(rp_map_load_string(map, "25% 2\n", "v"), RP_ERR_NEEDS_LENGTH);
    ck_assert_str_eq(rp_map_error(map), "v:1: time 25% is a percentage: the input length is needed");
    ck_assert_int_eq(rp_map_load_string(map, "0f 1\n100f 2\n", "v"), RP_OK);
    rp_map_free(map);
}
END_TEST

START_TEST(units_resolve_to_frames)
{
    /* at 100 Hz and N = 1000: 1 s = 250 ms * 4 = 100 f = 10 %: each file
     * below is the same curve, flat 1 then a step to 2 at frame 100 */
    const char *same[] = { "0 1\n1 1\n1 2\n", "0 1\n1000ms 1\n1000ms 2\n",
                           "0 1\n100f 1\n100f 2\n", "0% 1\n10% 1\n10% 2\n",
                           "0,1\n1s,1\n1e2f,2\n",
                           /* clock times, and times counted back from the
                            * end (N = 1000 frames = 10 s) */
                           "0 1\n0:01 1\n0:00:01.0 2\n", "0 1\nend-9s 1\nend-900f 2\n",
                           "0 1\nend-90% 1\nend-0:09 2\n" };
    size_t i;
    for (i = 0; i < sizeof same / sizeof same[0]; i++) {
        rp_map *map = tu_map(same[i], RP_MODE_SOURCE, RATE, FRAMES);
        /* 100 frames at 1, 900 at 2: 100 + 450 */
        ck_assert_int_eq(rp_map_output_length(map, FRAMES), 550);
        ck_assert(rp_map_velocity(map, 99.5) == 1.0);
        ck_assert(rp_map_velocity(map, 100.0) == 2.0);
        rp_map_free(map);
    }
}
END_TEST

/* In output mode % and end- count in the output's length, which only a
 * given length (RP_RESCALE_LENGTH) makes known. */
START_TEST(output_mode_counts_in_the_given_length)
{
    const char *same[] = { "0 1\n500f 1\n500f 2\n", "0 1\n50% 1\n50% 2\n",
                           "0 1\nend-500f 1\nend-50% 2\n" };
    rp_map_config cfg;
    size_t i;
    int err;
    rp_map *map;
    rp_map_config_init(&cfg);
    cfg.mode = RP_MODE_OUTPUT;
    cfg.rate = RATE;
    cfg.frames = FRAMES;
    cfg.rescale = RP_RESCALE_LENGTH;
    cfg.length = 1000;
    for (i = 0; i < sizeof same / sizeof same[0]; i++) {
        map = tu_map_cfg(&cfg, same[i]);
        /* 500 output frames at 1, then 100 at 2 */
        ck_assert(rp_map_position(map, 600.0) == 700.0);
        rp_map_free(map);
    }
    cfg.rescale = RP_RESCALE_NONE;
    map = rp_map_new(&cfg, &err);
    ck_assert_int_eq(rp_map_load_string(map, "0 1\nend-1s 2\n", "v"), RP_ERR_VALUE);
    ck_assert_str_eq(rp_map_error(map),
                     "v:2: time end-1s is counted from the end: in output mode times are output "
                     "times, and the output's length is known only when given (--length or "
                     "--duration; or give s, ms or f)");
    rp_map_free(map);
}
END_TEST

START_TEST(set_points_checks_like_files)
{
    rp_map *map = tu_map(NULL, RP_MODE_SOURCE, 0, -1);
    double t[] = { 0, 10, 5 }, v[] = { 1, 2, 1 }, v0[] = { 1, 0, 1 };
    double t2[] = { 0, 10 }, v2[] = { 1, 2 };
    ck_assert_int_eq(rp_map_set_points(map, t, v, 3), RP_ERR_VALUE);
    ck_assert_str_eq(rp_map_error(map), "points:3: time 5 is before the previous 10");
    ck_assert_int_eq(rp_map_set_points(map, t2, v0, 2), RP_ERR_VALUE);
    ck_assert_int_eq(rp_map_set_points(map, t2, v2, 0), RP_ERR_ARG);
    ck_assert_int_eq(rp_map_set_points(map, t2, v2, 2), RP_OK);
    ck_assert(rp_map_velocity(map, 5) == 1.5);
    rp_map_free(map);
}
END_TEST

START_TEST(comma_locale_does_not_matter)
{
    /* the library must not read numbers through the host's locale; with
     * the C locale this checks the same text parses, and where a comma
     * locale is installed (de_DE.UTF-8) it checks that too */
    const char *locales[] = { "de_DE.UTF-8", "fr_FR.UTF-8", "C" };
    size_t i;
    for (i = 0; i < 3; i++) {
        rp_map *map;
        if (!setlocale(LC_NUMERIC, locales[i]))
            continue;
        map = tu_map("0f 0.5\n", RP_MODE_SOURCE, 0, 10);
        ck_assert_int_eq(rp_map_output_length(map, 10), 20);
        rp_map_free(map);
    }
    setlocale(LC_NUMERIC, "C");
}
END_TEST

int main(void)
{
    const tu_test tests[] = {
        { good_corpus_parses, 0 },
        { bad_corpus_fails_with_exact_message, 0 },
        { error_codes_by_kind, 0 },
        { units_need_rate_and_length, 0 },
        { units_resolve_to_frames, 0 },
        { output_mode_counts_in_the_given_length, 0 },
        { set_points_checks_like_files, 0 },
        { comma_locale_does_not_matter, 0 }
    };
    return tu_main("velocity", 60, TU_TESTS(tests));
}
