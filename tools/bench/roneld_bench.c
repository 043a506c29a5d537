/*
 * roneld_bench.c - host benchmark and profiling driver for libroneld: runs the
 * tracker over frames stored raw in a file and prints the median time per
 * frame of roneld_process and of one streaming pass over the same maps, twice:
 * hot, with the frame already in cache (an untimed pass first); cold, the clip
 * walked as a camera delivers it (each frame read once per walk, walks of the
 * core and of the pass taking turns; a clip smaller than twice
 * BENCH_EVICT_BYTES is walked as that many bytes of copies of itself, each a
 * new clip for the tracker, so that the rest of the walk evicts a frame before
 * it comes round again); and evicted, the clip walked once per walk with an
 * untimed read of an eviction buffer of BENCH_EVICT_BYTES before each reading,
 * so that the tracker's code, state and page tables are cold too. The three
 * walks are those of pyroneld bench. Made for `valgrind --tool=callgrind` and perf (see
 * docs/BENCHMARKS.md).
 *
 * File format (written by tools/bench/dump_frames.py): four little-endian
 * uint32 (frames N, maps K, rows H, columns W), then N*K*H*W uint8 values,
 * each frame in CHW order.
 *
 * usage: roneld_bench FILE [REPEATS] [f32] [cold=WALKS]
 *   REPEATS: the hot repeats per frame (default 10); f32: the maps as float32;
 *   cold=WALKS: walks of the cold and evicted measurements (default
 *   BENCH_COLD_WALKS; 0 for none, e.g. under callgrind, where each frame's
 *   eviction read costs ~1e8 instructions).
 */
#define _POSIX_C_SOURCE 199309L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "_floor.h" /* the floor pass of pyroneld bench, pyroneld/_floor.c */
#include "bench_clock.h"
#include "roneld.h"

/* Bytes the cold walk reads between two readings of one frame, and the evicted
 * walk's eviction buffer: larger than any last-level cache we know of (AMD's 3D
 * V-Cache parts: 96-128 MiB of L3), as COLD_EVICT_BYTES in pyroneld/bench.py. */
#define BENCH_EVICT_BYTES ((size_t)256U * 1024U * 1024U)
/* Walks of the cold measurement (pyroneld bench's --cold-rounds default), and
 * the most that cold=WALKS may ask for. */
#define BENCH_COLD_WALKS 5
#define BENCH_MAX_WALKS  100

static roneld_tracker_t bench_tracker;

/* frames x K x H x W maps, 8-bit or (f32 != NULL) float, in `copies` copies
 * one after the other (frame i of copy c is frame c * frames + i). */
typedef struct {
    const uint8_t *u8;
    const float *f32;
    uint32_t frames, count, height, width;
    size_t copies;
} bench_clip_t;

static void bench_frame(const bench_clip_t *clip, size_t i, roneld_maps_t *maps)
{
    size_t frame = (size_t)clip->count * clip->height * clip->width;
    const void *data = clip->f32 != NULL ? (const void *)(clip->f32 + i * frame)
                                         : (const void *)(clip->u8 + i * frame);
    roneld_maps_chw(maps, clip->f32 != NULL ? RONELD_DTYPE_F32 : RONELD_DTYPE_U8, data, clip->count,
                    clip->height, clip->width);
}

/* An untimed read of every byte of the eviction buffer (NULL: none needed). */
static void bench_evict(const uint8_t *evict)
{
    if (evict != NULL) {
        volatile uint8_t sink = 0U;
        uint64_t acc = 0U;
        for (size_t j = 0U; j < BENCH_EVICT_BYTES; j += sizeof(uint64_t)) {
            uint64_t v;
            memcpy(&v, evict + j, sizeof(v));
            acc ^= v;
        }
        sink = (uint8_t)acc;
        (void)sink;
    }
}

/* What a timed reading runs: the tracker, the floor, or the floor's reading in
 * the order of libroneld's host pass. */
typedef enum { BENCH_CORE, BENCH_FLOOR, BENCH_TOGETHER } bench_reader_t;

/* Bytes of a map libroneld's host pass reads before the next map's
 * (THRESHOLD_CHUNK_BYTES in libroneld/src/roneld_threshold.c). */
#define BENCH_CHUNK_BYTES 2048U

/* The floor's reading (the largest value) in the order of libroneld's host pass
 * over CHW maps: a pair of rows of each map in turn, a pair longer than
 * BENCH_CHUNK_BYTES in equal chunks, then each map's last row of an odd height. */
static float bench_together_pass(const roneld_maps_t *m)
{
    size_t es = m->dtype == RONELD_DTYPE_U8 ? 1U : sizeof(float);
    uint32_t len = 2U * m->width;
    uint32_t chunks = (uint32_t)(((size_t)len * es + BENCH_CHUNK_BYTES - 1U) / BENCH_CHUNK_BYTES);
    uint32_t part = (len + chunks - 1U) / chunks;
    float best = 0.0f;
    for (uint32_t r = 0U; r < m->height; r += 2U) {
        uint32_t n_row = r + 1U < m->height ? len : m->width;
        for (uint32_t c = 0U; c < n_row; c += part) {
            for (uint32_t k = 0U; k < m->count; ++k) {
                roneld_maps_t piece;
                size_t at = (size_t)k * m->map_stride + (size_t)r * m->width + c;
                roneld_maps_chw(&piece, m->dtype, (const uint8_t *)m->data + at * es, 1U, 1U,
                                n_row - c < part ? n_row - c : part);
                float v = pyroneld_floor_pass(&piece);
                best = v > best ? v : best;
            }
        }
    }
    return best;
}

/* One timed reading of frame t (of all the copies) by `who` (the tracker reset
 * at the start of each copy), an untimed read of `evict` (NULL: none) first,
 * stored in out at the frame's slot for walk r. Returns 0, or 1 when the core
 * fails. */
static int bench_read(const bench_clip_t *clip, size_t t, int r, const uint8_t *evict,
                      bench_reader_t who, double *out)
{
    size_t n = clip->frames;
    size_t slot =
        (t % n) * (size_t)BENCH_MAX_WALKS * clip->copies + (size_t)r * clip->copies + t / n;
    roneld_maps_t maps;
    bench_frame(clip, t, &maps);
    if (who == BENCH_CORE && t % n == 0U) {
        roneld_reset(&bench_tracker); /* each copy a new clip */
    }
    bench_evict(evict);
    double t0 = bench_now();
    if (who != BENCH_CORE) {
        volatile float sink =
            who == BENCH_FLOOR ? pyroneld_floor_pass(&maps) : bench_together_pass(&maps);
        out[slot] = bench_now() - t0;
        (void)sink;
        return 0;
    }
    roneld_result_t res;
    roneld_status_t st = roneld_process(&bench_tracker, &maps, &res);
    out[slot] = bench_now() - t0;
    if (st != RONELD_OK) {
        fprintf(stderr, "frame %u: %s\n", (unsigned)(t % n), roneld_status_str(st));
        return 1;
    }
    return 0;
}

/* A cold walk: per frame, the median over `walks` walks and the clip's copies of
 * one cold reading by `first` (t1) and by the floor (ts), the two taking turns
 * often, so that both see the machine as it is at the time. With `evict` (not
 * NULL) each reads each frame after an untimed read of the eviction buffer, in
 * turn frame by frame. Without, they take turns copy by copy, so that only one
 * of them runs through a copy (the core's code stays cached, as in a camera
 * loop): `first` reads copy c, then the floor copy c + copies / 2, half the
 * walk away (the clip is in enough copies for that to be BENCH_EVICT_BYTES).
 * Returns 0, or 1 when the core fails. */
static int bench_cold(const bench_clip_t *clip, int walks, const uint8_t *evict,
                      bench_reader_t first, double *t1, double *ts)
{
    size_t n = clip->frames;
    size_t c_all = clip->copies;
    size_t per_frame = (size_t)BENCH_MAX_WALKS * c_all;
    double *a = malloc(per_frame * n * sizeof(double));
    double *b = malloc(per_frame * n * sizeof(double));
    if (a == NULL || b == NULL) {
        fprintf(stderr, "out of memory\n");
        return 1;
    }
    int failed = 0;
    for (int r = 0; r < walks && !failed; ++r) {
        for (size_t c = 0U; c < c_all && !failed; ++c) {
            size_t other = evict != NULL ? c : (c + c_all / 2U) % c_all;
            for (size_t i = 0U; i < n && !failed; ++i) {
                failed = bench_read(clip, c * n + i, r, evict, first, a);
                if (evict != NULL) { /* frame by frame */
                    (void)bench_read(clip, other * n + i, r, evict, BENCH_FLOOR, b);
                }
            }
            for (size_t i = 0U; i < n && evict == NULL; ++i) { /* copy by copy */
                (void)bench_read(clip, other * n + i, r, evict, BENCH_FLOOR, b);
            }
        }
    }
    size_t used = (size_t)walks * c_all; /* each frame's median over the walks and copies */
    for (size_t i = 0U; i < n && !failed; ++i) {
        qsort(a + i * per_frame, used, sizeof(double), bench_cmp);
        qsort(b + i * per_frame, used, sizeof(double), bench_cmp);
        t1[i] = a[i * per_frame + used / 2U];
        ts[i] = b[i * per_frame + used / 2U];
    }
    free(a);
    free(b);
    return failed;
}

/* The clip in enough copies for half of them to be BENCH_EVICT_BYTES (`bytes`
 * the clip's size); *walk_u8 / *walk_f32 own what was allocated (NULL when one
 * copy is enough). Returns 0, or 1 when out of memory. */
static int bench_stream_clip(const bench_clip_t *clip, size_t bytes, bench_clip_t *stream,
                             uint8_t **walk_u8, float **walk_f32)
{
    *stream = *clip;
    *walk_u8 = NULL;
    *walk_f32 = NULL;
    size_t walk = 2U * BENCH_EVICT_BYTES;
    size_t copies = bytes < walk ? (walk + bytes - 1U) / bytes : 1U;
    if (copies == 1U) {
        return 0;
    }
    size_t elems = (size_t)clip->frames * clip->count * clip->height * clip->width;
    if (clip->f32 != NULL) {
        *walk_f32 = malloc(copies * elems * sizeof(float));
        if (*walk_f32 == NULL) {
            return 1;
        }
        for (size_t c = 0U; c < copies; ++c) {
            memcpy(*walk_f32 + c * elems, clip->f32, elems * sizeof(float));
        }
        stream->f32 = *walk_f32;
    } else {
        *walk_u8 = malloc(copies * elems);
        if (*walk_u8 == NULL) {
            return 1;
        }
        for (size_t c = 0U; c < copies; ++c) {
            memcpy(*walk_u8 + c * elems, clip->u8, elems);
        }
        stream->u8 = *walk_u8;
    }
    stream->copies = copies;
    return 0;
}

/* One line of the cold or evicted figures. */
static void bench_print_walk(const char *dtype, const char *walk, const char *how, size_t n,
                             double *tc, double *ts)
{
    qsort(tc, n, sizeof(double), bench_cmp);
    qsort(ts, n, sizeof(double), bench_cmp);
    printf("%s %s (%s): core median %.1f us p95 %.1f us, stream median %.1f us, ratio %.2f\n",
           dtype, walk, how, 1e6 * tc[n / 2U], 1e6 * tc[(n * 95U) / 100U], 1e6 * ts[n / 2U],
           tc[n / 2U] / ts[n / 2U]);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: %s FILE [REPEATS] [f32] [cold=WALKS]\n", argv[0]);
        return 2;
    }
    int repeats = argc > 2 ? atoi(argv[2]) : 10;
    int use_f32 = 0;
    int walks = BENCH_COLD_WALKS;
    for (int a = 3; a < argc; ++a) {
        if (strcmp(argv[a], "f32") == 0) {
            use_f32 = 1;
        } else if (strncmp(argv[a], "cold=", 5U) == 0) {
            walks = atoi(argv[a] + 5);
        } else {
            fprintf(stderr, "unknown argument %s\n", argv[a]);
            return 2;
        }
    }
    if (repeats < 1 || walks < 0 || walks > BENCH_MAX_WALKS) {
        fprintf(stderr, "REPEATS must be >= 1 and WALKS 0..%d\n", BENCH_MAX_WALKS);
        return 2;
    }
    FILE *f = fopen(argv[1], "rb");
    uint32_t hdr[4];
    if (f == NULL || fread(hdr, sizeof(uint32_t), 4U, f) != 4U) {
        fprintf(stderr, "cannot read %s\n", argv[1]);
        return 2;
    }
    size_t frame = (size_t)hdr[1] * hdr[2] * hdr[3];
    size_t total = frame * hdr[0];
    uint8_t *u8 = malloc(total);
    float *f32 = use_f32 ? malloc(total * sizeof(float)) : NULL;
    if (u8 == NULL || fread(u8, 1U, total, f) != total || (use_f32 && f32 == NULL)) {
        fprintf(stderr, "cannot read the frames of %s\n", argv[1]);
        return 2;
    }
    fclose(f);
    if (use_f32) {
        for (size_t i = 0U; i < total; ++i) {
            f32[i] = (float)u8[i] / 255.0f;
        }
    }
    roneld_config_t cfg;
    roneld_config_default(&cfg, RONELD_PRESET_RONELDV2);
    roneld_init(&bench_tracker, &cfg);
    const bench_clip_t clip = {u8, f32, hdr[0], hdr[1], hdr[2], hdr[3], 1U};
    size_t runs = (size_t)hdr[0] * (size_t)repeats;
    double *tc = malloc(runs * sizeof(double));
    double *ts = malloc(runs * sizeof(double));
    double *cc = malloc((size_t)hdr[0] * sizeof(double));
    double *cs = malloc((size_t)hdr[0] * sizeof(double));
    size_t bytes = total * (use_f32 ? sizeof(float) : 1U);
    uint8_t *evict = walks > 0 ? malloc(BENCH_EVICT_BYTES) : NULL;
    bench_clip_t stream = clip;
    uint8_t *walk_u8 = NULL;
    float *walk_f32 = NULL;
    if (tc == NULL || ts == NULL || cc == NULL || cs == NULL || (walks > 0 && evict == NULL) ||
        (walks > 0 && bench_stream_clip(&clip, bytes, &stream, &walk_u8, &walk_f32) != 0)) {
        fprintf(stderr, "out of memory\n");
        return 2;
    }
    if (evict != NULL) {
        memset(evict, 1, BENCH_EVICT_BYTES);
    }
    volatile float sink = 0.0f;
    size_t k = 0U;
    for (int r = 0; r < repeats; ++r) {
        roneld_reset(&bench_tracker);
        for (uint32_t i = 0U; i < hdr[0]; ++i, ++k) {
            roneld_maps_t maps;
            bench_frame(&clip, i, &maps);
            roneld_result_t res;
            /* both timings with the frame in cache (as when the network has just
             * written it): one untimed pass first */
            sink = pyroneld_floor_pass(&maps);
            double t0 = bench_now();
            roneld_status_t st = roneld_process(&bench_tracker, &maps, &res);
            tc[k] = bench_now() - t0;
            if (st != RONELD_OK) {
                fprintf(stderr, "frame %u: %s\n", (unsigned)i, roneld_status_str(st));
                return 1;
            }
            t0 = bench_now();
            sink = pyroneld_floor_pass(&maps);
            ts[k] = bench_now() - t0;
        }
    }
    qsort(tc, runs, sizeof(double), bench_cmp);
    qsort(ts, runs, sizeof(double), bench_cmp);
    printf("%s frames=%u K=%u H=%u W=%u: core median %.1f us p95 %.1f us, stream median %.1f us, "
           "ratio %.2f\n",
           use_f32 ? "f32" : "u8", (unsigned)hdr[0], (unsigned)hdr[1], (unsigned)hdr[2],
           (unsigned)hdr[3], 1e6 * tc[runs / 2U], 1e6 * tc[(runs * 95U) / 100U],
           1e6 * ts[runs / 2U], tc[runs / 2U] / ts[runs / 2U]);
    if (walks > 0) {
        const char *dtype = use_f32 ? "f32" : "u8";
        char how[96];
        if (bench_cold(&stream, walks, NULL, BENCH_CORE, cc, cs) != 0) {
            return 1;
        }
        (void)snprintf(how, sizeof(how), "%d walks of %zu cop%s", walks, stream.copies,
                       stream.copies == 1U ? "y" : "ies");
        bench_print_walk(dtype, "cold", how, hdr[0], cc, cs);
        if (bench_cold(&clip, walks, evict, BENCH_CORE, cc, cs) != 0) {
            return 1;
        }
        (void)snprintf(how, sizeof(how), "%d walks, eviction read", walks);
        bench_print_walk(dtype, "evicted", how, hdr[0], cc, cs);
        /* the floor's reading in the order of the library's host pass, against the floor */
        (void)bench_cold(&stream, walks, NULL, BENCH_TOGETHER, cc, cs);
        (void)snprintf(how, sizeof(how), "%d walks of %zu cop%s; 'core' = the maps read together",
                       walks, stream.copies, stream.copies == 1U ? "y" : "ies");
        bench_print_walk(dtype, "cold", how, hdr[0], cc, cs);
        free(walk_u8);
        free(walk_f32);
    }
    (void)sink;
    free(tc);
    free(ts);
    free(cc);
    free(cs);
    free(evict);
    free(u8);
    free(f32);
    return 0;
}
