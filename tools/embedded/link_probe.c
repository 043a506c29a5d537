/*
 * link_probe.c - a firmware image that references every public function of
 * libroneld, linked by `make firmware` with firmware/startup.c and newlib
 * exactly as firmware would. Never run: footprint.py reads the linked image
 * to see what the library pulls in from newlib and libgcc (heap, double
 * helpers) and how deep those functions go into the stack.
 */
#include <stddef.h>

#include "roneld.h"
#include "roneld_stages.h"

static roneld_tracker_t probe_tracker;
static roneld_result_t probe_result;
static roneld_lane_t probe_lane;
static roneld_point_t probe_points[RONELD_MAX_POINTS];
static float probe_xy[2U * (RONELD_MAX_HEIGHT + 2U)];
static float probe_f[RONELD_MAX_POINTS];
static const uint8_t probe_map[1];
volatile int32_t probe_sink;

int main(void);
int main(void)
{
    roneld_config_t cfg;
    roneld_maps_t maps;
    float a = 0.0f, b = 0.0f, t = 0.0f, r = 0.0f;
    uint32_t n = 0U;
    size_t count = 0U;
    int32_t s = 0;
    s += (int32_t)roneld_config_default(&cfg, RONELD_PRESET_RONELDV2);
    s += (int32_t)roneld_config_check(&cfg);
    s += (int32_t)roneld_init(&probe_tracker, &cfg);
    s += (int32_t)roneld_maps_chw(&maps, RONELD_DTYPE_U8, probe_map, 1U, 1U, 1U);
    s += (int32_t)roneld_maps_hwc(&maps, RONELD_DTYPE_U8, probe_map, 1U, 1U, 1U);
    s += (int32_t)roneld_maps_check(&maps);
    s += (int32_t)roneld_process(&probe_tracker, &maps, &probe_result);
    s += (int32_t)roneld_tracker_track_count(&probe_tracker);
    s += (int32_t)roneld_tracker_track(&probe_tracker, 0U, &probe_lane);
    s += (int32_t)roneld_lane_polyline(&probe_lane, 0.0f, probe_xy, RONELD_MAX_HEIGHT, &count);
    s += (int32_t)roneld_reset(&probe_tracker);
    s += (int32_t)roneld_status_str(RONELD_OK)[0];
    s += (int32_t)roneld_threshold(&maps, &t, &r);
    s += (int32_t)roneld_extract_points(&maps, 0U, 1.0f, probe_points, RONELD_MAX_POINTS, &n);
    s += (int32_t)roneld_fit_line_f32(probe_f, probe_f, probe_f, 1U, &a, &b);
    s += (int32_t)roneld_r2_f32(probe_f, probe_f, 1U, &r);
    roneld_line_to_hesse_f32(a, b, &r, &t);
    roneld_hesse_to_line_f32(r, t, &a, &b);
    s += (int32_t)roneld_point_sigma(&maps, 0U, 1.0f, 0.0f, 1.0f, RONELD_WALK_MOVE, probe_points);
    s += (int32_t)roneld_lane_build(&maps, 0U, 1.0f, &cfg, &probe_tracker.work, &probe_lane);
    s += (int32_t)roneld_lane_distance_f32(a, b, a, b, 1.0f);
    s += (int32_t)roneld_weight_next_f32(&cfg, RONELD_WEIGHT_NEW, 0.0f, 1.0f, &a);
    s += (int32_t)roneld_merge_zeta_f32(1.0f, 1.0f, 1.0f, 1.0f);
    probe_sink = s;
    return 0;
}
