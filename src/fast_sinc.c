/*
 * fast_sinc.c - which copy of the sinc loop a stream runs: the table of
 * copies, one per instruction set, indexed by the stream's RPI_SIMD_*
 * level (chosen once in rp_stream_new, forced by REPARAM_SIMD in the
 * tests). All copies give the same bytes.
 */
#include "kernel.h"
#include "stream_impl.h"

void rpi_sinc_run_plain(const rp_stream *st, pos_chunk *pos, void *out, size_t cap,
                        size_t *made);
#if RPI_HAVE_AVX2
void rpi_sinc_run_avx2(const rp_stream *st, pos_chunk *pos, void *out, size_t cap,
                       size_t *made);
void rpi_sinc_run_avx512(const rp_stream *st, pos_chunk *pos, void *out, size_t cap,
                         size_t *made);
#endif

typedef void (*sinc_loop)(const rp_stream *, pos_chunk *, void *, size_t, size_t *);

static const sinc_loop loops[] = {
    rpi_sinc_run_plain,
#if RPI_HAVE_AVX2
    rpi_sinc_run_avx2,
    rpi_sinc_run_avx512,
#endif
};

void rpi_sinc_run(const rp_stream *st, pos_chunk *pos, void *out, size_t cap, size_t *made)
{
    size_t level = (size_t)st->simd;
    if (level >= sizeof loops / sizeof loops[0])
        level = 0;
    loops[level](st, pos, out, cap, made);
}
