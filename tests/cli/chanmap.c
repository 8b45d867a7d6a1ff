/*
 * chanmap.c - what libsndfile reads of a file's speakers, for
 * tests/cli/audio.sh: "FORMAT-HEX MAP..." (the major format and each
 * channel's SF_CHANNEL_MAP_* number), or "FORMAT-HEX none" where the file
 * names no speakers. Exit 1 when the file cannot be opened.
 */
#include <stdio.h>
#include <stdlib.h>

#include <sndfile.h>

int main(int argc, char **argv)
{
    SF_INFO info = { 0 };
    SNDFILE *sf;
    int *map, c;
    if (argc != 2) {
        fprintf(stderr, "usage: chanmap FILE\n");
        return 2;
    }
    sf = sf_open(argv[1], SFM_READ, &info);
    if (!sf) {
        fprintf(stderr, "chanmap: %s: %s\n", argv[1], sf_strerror(NULL));
        return 1;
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
