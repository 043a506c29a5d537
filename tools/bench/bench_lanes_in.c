/*
 * bench_lanes_in.c - host time per frame of roneld_process_lanes(): four
 * CULane-like lanes of 30 points each (a CULane .lines.txt frame) in a
 * 1640 x 590 frame, moving a little from frame to frame, no sigmas or
 * confidences given.
 *
 *   make bench (its last step), or:
 *   cc -std=c99 -O2 -Ilibroneld/include -Itools/testsupport tools/bench/bench_lanes_in.c \
 *      tools/testsupport/synth_lanes.c build/host/libroneld.a -lm \
 *      -o build/host/bench_lanes_in && build/host/bench_lanes_in [FRAMES]
 */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>

#include "bench_clock.h"
#include "roneld.h"
#include "synth_lanes.h"

/* frames before the lanes' quarter-pixel drift starts again */
#define BENCH_SHIFT_PERIOD 200UL
#define BENCH_SHIFT_PX     0.25f

int main(int argc, char **argv)
{
    static roneld_tracker_t tracker;
    static roneld_result_t res;
    static synth_lanes_xy_t xy;
    unsigned long frames = (argc > 1) ? strtoul(argv[1], NULL, 10) : 100000UL;
    roneld_config_t cfg;
    (void)roneld_config_default(&cfg, RONELD_PRESET_RONELDV2);
    (void)roneld_init(&tracker, &cfg);
    roneld_lane_in_t lanes[SYNTH_LANES];
    double total = 0.0;
    for (unsigned long f = 0UL; f < frames; f++) {
        float shift = (float)(f % BENCH_SHIFT_PERIOD) * BENCH_SHIFT_PX;
        synth_lanes_frame(xy, lanes, (uint32_t)f, shift);
        double t0 = bench_now();
        roneld_status_t st = roneld_process_lanes(&tracker, lanes, SYNTH_LANES, SYNTH_LANE_FRAME_W,
                                                  SYNTH_LANE_FRAME_H, &res);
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
