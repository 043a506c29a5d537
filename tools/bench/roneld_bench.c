/*
 * roneld_bench.c - host benchmark and profiling driver for libroneld: runs the
 * tracker over frames stored raw in a file and prints the median time per
 * frame of roneld_process and of one streaming pass over the same maps.
 * Both are timed with the frame already in cache (an untimed pass first).
 * Made for `valgrind --tool=callgrind` and perf (see docs/BENCHMARKS.md).
 *
 * File format (written by tools/bench/dump_frames.py): four little-endian
 * uint32 (frames N, maps K, rows H, columns W), then N*K*H*W uint8 values,
 * each frame in CHW order.
 *
 * usage: roneld_bench FILE [REPEATS] [f32]
 */
#define _POSIX_C_SOURCE 199309L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "_floor.h" /* the floor pass of pyroneld bench, pyroneld/_floor.c */
#include "roneld.h"

static double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int bench_cmp(const void *a, const void *b)
{
    double x = *(const double *)a;
    double y = *(const double *)b;
    return (x > y) - (x < y);
}

static roneld_tracker_t bench_tracker;

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: %s FILE [REPEATS] [f32]\n", argv[0]);
        return 2;
    }
    int repeats = argc > 2 ? atoi(argv[2]) : 10;
    int use_f32 = argc > 3 && strcmp(argv[3], "f32") == 0;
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
    size_t runs = (size_t)hdr[0] * (size_t)repeats;
    double *tc = malloc(runs * sizeof(double));
    double *ts = malloc(runs * sizeof(double));
    volatile float sink = 0.0f;
    size_t k = 0U;
    for (int r = 0; r < repeats; ++r) {
        roneld_reset(&bench_tracker);
        for (uint32_t i = 0U; i < hdr[0]; ++i, ++k) {
            roneld_maps_t maps;
            const void *data =
                use_f32 ? (const void *)(f32 + i * frame) : (const void *)(u8 + i * frame);
            roneld_maps_chw(&maps, use_f32 ? RONELD_DTYPE_F32 : RONELD_DTYPE_U8, data, hdr[1],
                            hdr[2], hdr[3]);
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
    (void)sink;
    free(tc);
    free(ts);
    free(u8);
    free(f32);
    return 0;
}
