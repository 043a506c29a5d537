/*
 * golden.h - layout of the golden data that tools/embedded/golden_gen.c
 * writes into build/golden/golden_data.c: synthetic frames, and what the host
 * build of libroneld returned for them. firmware/test_main.c replays the
 * frames on the Cortex-M target and compares.
 */
#ifndef TESTSUPPORT_GOLDEN_H
#define TESTSUPPORT_GOLDEN_H

#include <stdint.h>

#include "roneld.h"

/* How a run feeds the frames to the tracker. */
typedef struct golden_run_s {
    uint8_t preset;   /* roneld_preset_t */
    uint8_t dtype;    /* roneld_dtype_t: U8 as stored, or F32 = value / 255 */
    uint8_t hwc;      /* 0: CHW as stored, 1: transposed to HWC (strides) */
    uint8_t lanes_in; /* 0: maps; 1: lanes from the maps (golden_feed_lanes) with slot hints */
                      /* and confidences through roneld_process_lanes; 2: without either */
} golden_run_t;

/* Points of the polyline compared per lane (its first ones, bottom up). */
#define GOLDEN_POLY_POINTS 4U

/* One expected lane: roneld_lane_t minus its points, plus polyline samples. */
typedef struct golden_lane_s {
    float r, theta, a, b, top_y, bottom_y, sigma, confidence, weight;
    uint32_t track_id, frames_tracked;
    uint8_t present, is_curve, drawn_as_curve, seen, map_index, n_points;
    float px[RONELD_MAX_POINTS], py[RONELD_MAX_POINTS];
    int32_t poly_status;
    uint32_t poly_count; /* points of the whole polyline at the default step */
    float poly[GOLDEN_POLY_POINTS][2];
    int32_t slot;
} golden_lane_t;

/* One expected frame result. */
typedef struct golden_frame_s {
    int32_t status;
    uint32_t frame;
    float threshold;
    uint8_t curve_mode, n_detected, n_tracked;
    golden_lane_t lanes[2];
    uint32_t n_lanes;
    golden_lane_t all_lanes[RONELD_MAX_OUTPUT_LANES];
} golden_frame_t;

/* A call with a bad argument and the status the host returned for it. */
typedef struct golden_probe_s {
    uint8_t kind; /* enum golden_probe_kind of golden_run.h */
    int32_t status;
} golden_probe_t;

extern const uint32_t golden_count, golden_height, golden_width, golden_frames;
extern const uint32_t golden_run_count, golden_probe_count;
extern const uint8_t golden_maps[];          /* golden_frames x count x height x width, CHW */
extern const golden_run_t golden_runs[];     /* golden_run_count */
extern const golden_frame_t golden_expect[]; /* golden_run_count x golden_frames */
extern const golden_probe_t golden_probes[]; /* golden_probe_count */
extern float golden_scratch[];               /* count x height x width, for F32 / HWC runs */

#endif /* TESTSUPPORT_GOLDEN_H */
