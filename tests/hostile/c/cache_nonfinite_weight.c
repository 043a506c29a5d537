/*
 * cache_nonfinite_weight.c - a tracked lane whose weight is not finite must
 * leave the cache on the next frame, whatever put the weight there (a caller
 * that changed the maps between validation and reading, or wrote into the
 * caller-owned tracker). Exit status 0 when it does, 1 with a message when not.
 * Built and run by tests/hostile/test_c_cache.py.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "roneld.h"

#define K 4U
#define H 100U
#define W 200U

static unsigned char frame[K * H * W];
static unsigned char empty[K * H * W];

/* One bright lane in map 1 (far left): a 3 px wide diagonal over the lower rows. */
static void draw_lane(void)
{
    for (uint32_t y = 40U; y < H; ++y) {
        uint32_t x = 60U + (H - 1U - y) / 2U;
        for (uint32_t dx = 0U; dx < 3U; ++dx) {
            frame[(0U * H + y) * W + x + dx] = 255U;
        }
    }
}

static int check(float poison, const char *what)
{
    static roneld_tracker_t tracker;
    roneld_config_t cfg;
    roneld_maps_t maps;
    roneld_result_t result;
    if (roneld_config_default(&cfg, RONELD_PRESET_RONELDV2) != RONELD_OK ||
        roneld_init(&tracker, &cfg) != RONELD_OK ||
        roneld_maps_chw(&maps, RONELD_DTYPE_U8, frame, K, H, W) != RONELD_OK ||
        roneld_process(&tracker, &maps, &result) != RONELD_OK) {
        fprintf(stderr, "%s: set-up frame failed\n", what);
        return 1;
    }
    uint32_t n = roneld_tracker_track_count(&tracker);
    if (n == 0U) {
        fprintf(stderr, "%s: the set-up frame tracked no lane\n", what);
        return 1;
    }
    for (uint32_t i = 0U; i < n; ++i) {
        tracker.tracks[i].weight = poison;
    }
    if (roneld_maps_chw(&maps, RONELD_DTYPE_U8, empty, K, H, W) != RONELD_OK ||
        roneld_process(&tracker, &maps, &result) != RONELD_OK) {
        fprintf(stderr, "%s: empty frame failed\n", what);
        return 1;
    }
    n = roneld_tracker_track_count(&tracker);
    for (uint32_t i = 0U; i < n; ++i) {
        roneld_lane_t lane;
        if (roneld_tracker_track(&tracker, i, &lane) != RONELD_OK) {
            fprintf(stderr, "%s: cannot read track %u\n", what, (unsigned)i);
            return 1;
        }
        if (!isfinite(lane.weight)) {
            fprintf(stderr, "%s: track %u kept weight %g after a frame\n", what, (unsigned)i,
                    (double)lane.weight);
            return 1;
        }
    }
    return 0;
}

int main(void)
{
    memset(empty, 0, sizeof(empty));
    draw_lane();
    int failed = check(NAN, "NaN weight");
    failed |= check(INFINITY, "infinite weight");
    failed |= check(-INFINITY, "negative infinite weight");
    if (failed == 0) {
        printf("non-finite weights leave the cache\n");
    }
    return failed;
}
