/*
 * streams.c - how fast one core reads a cold frame of K maps as one stream (map
 * after map, as pyroneld/_floor.c does) and as K streams (a chunk of each map
 * in turn, as libroneld's host pass does, libroneld/src/roneld_threshold.c),
 * for chunk sizes from 512 B to 8 KiB: the measurement behind the pass's
 * THRESHOLD_CHUNK_BYTES (docs/BENCHMARKS.md, "Reading the maps together").
 *
 * Frames of synthetic bytes, 512 MiB together (larger than any last-level
 * cache we know of, twice over), are walked in order by every reader, the
 * readers taking turns frame by frame, each a sixth of the walk ahead of the
 * last, so that the whole walk is read between two readings of a frame and
 * each comes from memory. Prints the median microseconds per frame of each.
 *
 * usage: streams [K H W]   (default 4 351 976, the CULane sample's maps)
 */
#define _POSIX_C_SOURCE 199309L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_clock.h"

/* Bytes walked: each frame is read again only after this many others. */
#define STREAMS_WALK_BYTES ((size_t)512U * 1024U * 1024U)
/* Walks; a frame's figure is its median over them. */
#define STREAMS_WALKS 3
/* Chunk sizes tried (0: one stream, map after map). */
static const size_t streams_chunks[] = {0U, 512U, 1024U, 2048U, 4096U, 8192U};
#define STREAMS_READERS (sizeof(streams_chunks) / sizeof(streams_chunks[0]))

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define STREAMS_KERNEL __attribute__((target_clones("avx2", "default")))
#else
#define STREAMS_KERNEL
#endif

/* Largest of n bytes: the loop of pyroneld/_floor.c, copied rather than called
 * through pyroneld_floor_pass(), whose descriptor and checks per call would
 * weigh on the 512 B chunks and blur what is measured (the memory's). */
STREAMS_KERNEL static uint8_t streams_max(const uint8_t *p, size_t n)
{
    uint8_t m = 0U;
    for (size_t i = 0U; i < n; ++i) {
        m = p[i] > m ? p[i] : m;
    }
    return m;
}

/* Largest byte of k maps of `map` bytes each: map after map (chunk 0), or a
 * chunk of each map in turn. */
static uint8_t streams_read(const uint8_t *p, size_t k, size_t map, size_t chunk)
{
    uint8_t m = 0U;
    if (chunk == 0U) {
        return streams_max(p, k * map);
    }
    for (size_t at = 0U; at < map; at += chunk) {
        size_t n = map - at < chunk ? map - at : chunk;
        for (size_t j = 0U; j < k; ++j) {
            uint8_t v = streams_max(p + j * map + at, n);
            m = v > m ? v : m;
        }
    }
    return m;
}

int main(int argc, char **argv)
{
    size_t k = 4U;
    size_t h = 351U;
    size_t w = 976U;
    if (argc == 4) {
        k = (size_t)strtoul(argv[1], NULL, 10);
        h = (size_t)strtoul(argv[2], NULL, 10);
        w = (size_t)strtoul(argv[3], NULL, 10);
    }
    size_t map = h * w;
    size_t frame = k * map;
    if (argc != 1 && argc != 4) {
        fprintf(stderr, "usage: %s [K H W]\n", argv[0]);
        return 2;
    }
    if (frame == 0U) {
        fprintf(stderr, "K, H and W must be at least 1\n");
        return 2;
    }
    size_t frames = (STREAMS_WALK_BYTES + frame - 1U) / frame;
    frames = frames < STREAMS_READERS ? STREAMS_READERS : frames;
    uint8_t *data = malloc(frames * frame);
    double *t = malloc(STREAMS_READERS * frames * STREAMS_WALKS * sizeof(double));
    if (data == NULL || t == NULL) {
        fprintf(stderr, "out of memory\n");
        return 2;
    }
    for (size_t i = 0U; i < frames * frame; ++i) {
        data[i] = (uint8_t)(i * 7U);
    }
    volatile uint8_t sink = 0U;
    for (size_t r = 0U; r < STREAMS_WALKS; ++r) {
        for (size_t f = 0U; f < frames; ++f) {
            for (size_t c = 0U; c < STREAMS_READERS; ++c) {
                /* reader c is frames / READERS frames ahead of reader c - 1: between two
                 * readings of a frame, the whole walk is read */
                size_t at = (f + c * (frames / STREAMS_READERS)) % frames;
                const uint8_t *p = data + at * frame;
                double t0 = bench_now();
                sink = streams_read(p, k, map, streams_chunks[c]);
                t[(c * STREAMS_WALKS + r) * frames + f] = bench_now() - t0;
            }
        }
    }
    printf("%zu x %zu x %zu uint8 maps (%zu bytes), %zu frames, %d walks, median us per frame:\n",
           k, h, w, frame, frames, STREAMS_WALKS);
    for (size_t c = 0U; c < STREAMS_READERS; ++c) {
        double *tc = t + c * STREAMS_WALKS * frames;
        qsort(tc, STREAMS_WALKS * frames, sizeof(double), bench_cmp);
        double med = tc[STREAMS_WALKS * frames / 2U];
        if (streams_chunks[c] == 0U) {
            printf("  one stream (map after map)   %8.1f\n", 1e6 * med);
        } else {
            printf("  %zu streams, %5zu B chunks    %8.1f\n", k, streams_chunks[c], 1e6 * med);
        }
    }
    (void)sink;
    free(data);
    free(t);
    return 0;
}
