/*
 * bench_lanes_in.c - host time per frame of roneld_process_lanes(): four
 * CULane-like lanes of 30 points each (a CULane .lines.txt frame) in a
 * 1640 x 590 frame, moving a little from frame to frame, no sigmas or
 * confidences given.
 *
 *   make bench (its last step), or:
 *   cc -std=c99 -O2 -Ilibroneld/include tools/bench/bench_lanes_in.c build/host/libroneld.a -lm \
 *      -o build/host/bench_lanes_in && build/host/bench_lanes_in [FRAMES]
 */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "roneld.h"

#define BENCH_LANES  4U
#define BENCH_POINTS 30U
#define BENCH_W      1640U
#define BENCH_H      590U

static double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    static roneld_tracker_t tracker;
    static roneld_result_t res;
    static float xy[BENCH_LANES][2U * BENCH_POINTS];
    const float bottoms[BENCH_LANES] = {150.0f, 600.0f, 1040.0f, 1490.0f};
    unsigned long frames = (argc > 1) ? strtoul(argv[1], NULL, 10) : 100000UL;
    roneld_config_t cfg;
    (void)roneld_config_default(&cfg, RONELD_PRESET_RONELDV2);
    (void)roneld_init(&tracker, &cfg);
    roneld_lane_in_t lanes[BENCH_LANES];
    double total = 0.0;
    for (unsigned long f = 0UL; f < frames; f++) {
        float shift = (float)(f % 200UL) * 0.25f;
        for (uint32_t i = 0U; i < BENCH_LANES; i++) {
            for (uint32_t j = 0U; j < BENCH_POINTS; j++) {
                float y = 299.0f + 10.0f * (float)j;
                float x = 820.0f + (bottoms[i] + shift - 820.0f) * (y - 250.0f) / 339.0f;
                xy[i][2U * j] = x + (float)((j * 7U + i * 3U + (uint32_t)f) % 5U) - 2.0f;
                xy[i][2U * j + 1U] = y;
            }
            lanes[i].xy = xy[i];
            lanes[i].confidence = NULL;
            lanes[i].sigma = NULL;
            lanes[i].n_points = BENCH_POINTS;
            lanes[i].slot = RONELD_SLOT_UNKNOWN;
        }
        double t0 = bench_now();
        roneld_status_t st =
            roneld_process_lanes(&tracker, lanes, BENCH_LANES, BENCH_W, BENCH_H, &res);
        total += bench_now() - t0;
        if (st != RONELD_OK) {
            fprintf(stderr, "bench_lanes_in: status %d\n", (int)st);
            return 1;
        }
    }
    printf("roneld_process_lanes: %lu frames, %.2f us per frame, %u lanes out\n", frames,
           1e6 * total / (double)frames, (unsigned)res.n_lanes);
    return 0;
}
