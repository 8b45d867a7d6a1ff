/*
 * chanmap.c - what libsndfile reads of a file's speakers, for
 * tests/cli/audio.sh: "FORMAT-HEX MAP..." (the major format and each
 * channel's SF_CHANNEL_MAP_* number), or "FORMAT-HEX none" where the file
 * names no speakers; with --tags, the file's strings instead, a line
 * each, "title=...", "artist=..." (none: no line). Exit 1 when the file
 * cannot be opened.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sndfile.h>

int main(int argc, char **argv)
{
    static const char *const names[] = { "title", "copyright", "software", "artist",
                                         "comment", "date", "album", "license",
                                         "tracknumber", "genre" };
    SF_INFO info = { 0 };
    SNDFILE *sf;
    int *map, c, tags = argc == 3 && !strcmp(argv[1], "--tags");
    if (argc != 2 && !tags) {
        fprintf(stderr, "usage: chanmap [--tags] FILE\n");
        return 2;
    }
    sf = sf_open(argv[argc - 1], SFM_READ, &info);
    if (!sf) {
        fprintf(stderr, "chanmap: %s: %s\n", argv[argc - 1], sf_strerror(NULL));
        return 1;
    }
    if (tags) {
        for (c = SF_STR_FIRST; c <= SF_STR_LAST && c - SF_STR_FIRST < 10; c++) {
            const char *t = sf_get_string(sf, c);
            if (t && *t)
                printf("%s=%s\n", names[c - SF_STR_FIRST], t);
        }
        sf_close(sf);
        return 0;
    }
    printf("%x", (unsigned)(info.format & SF_FORMAT_TYPEMASK));
    map = calloc((size_t)info.channels, sizeof *map);
    if (map && sf_command(sf, SFC_GET_CHANNEL_MAP_INFO, map,
                          (int)((size_t)info.channels * sizeof *map)) == SF_TRUE)
        for (c = 0; c < info.channels; c++)
            printf(" %d", map[c]);
    else
        printf(" none");
    printf("\n");
    free(map);
    sf_close(sf);
    return 0;
}
