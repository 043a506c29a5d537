/*
 * golden_run.h - the replay logic shared by the host golden generator
 * (tools/embedded/golden_gen.c) and the Cortex-M test (firmware/test_main.c):
 * the same code turns a stored frame into roneld_maps_t, records a result,
 * and makes the bad-argument calls, so that host and target differ only in
 * the compiler, the FPU and libm.
 */
#ifndef TESTSUPPORT_GOLDEN_RUN_H
#define TESTSUPPORT_GOLDEN_RUN_H

#include <stddef.h>
#include <stdint.h>

#include "golden.h"
#include "roneld.h"

/* The bad-argument calls, one per kind; each must return an error. */
enum golden_probe_kind {
    GOLDEN_PROBE_NULL_MAPS = 0,
    GOLDEN_PROBE_COUNT_ZERO,
    GOLDEN_PROBE_COUNT_BIG,
    GOLDEN_PROBE_HEIGHT_BIG,
    GOLDEN_PROBE_WIDTH_ZERO,
    GOLDEN_PROBE_STRIDE_OUTSIDE,
    GOLDEN_PROBE_DTYPE,
    GOLDEN_PROBE_F32_NAN,
    GOLDEN_PROBE_F32_ABOVE_ONE,
    GOLDEN_PROBE_GEOMETRY,
    GOLDEN_PROBE_CONFIG,
    GOLDEN_PROBE_UNINITIALISED,
    GOLDEN_PROBE_POLYLINE_BUFFER,
    GOLDEN_PROBE_KIND_COUNT
};

/*
 * Describe frame `chw` (count x height x width bytes) for `run` in `maps`.
 * F32 and HWC runs convert into `scratch` (count * height * width floats).
 */
void golden_feed(const uint8_t *chw, const golden_run_t *run, uint32_t count, uint32_t height,
                 uint32_t width, float *scratch, roneld_maps_t *maps);

/*
 * For a lanes-in run: the lanes of frame `chw` as a simple lane-output
 * detector would give them (per map, every 4th row, the column of the row's
 * maximum where it reaches 128), into `lanes` (*n of them) backed by static
 * buffers; slots and confidences as run->lanes_in says.
 */
void golden_feed_lanes(const uint8_t *chw, const golden_run_t *run, uint32_t count, uint32_t height,
                       uint32_t width, roneld_lane_in_t *lanes, uint32_t *n);

/* Record `status` and `res` (and each lane's polyline) into `out`. */
void golden_capture(roneld_status_t status, const roneld_result_t *res, golden_frame_t *out);

/*
 * Make the bad-argument call `kind` on `tracker` (re-initialised first) with
 * frame `chw` and `scratch` as above; returns the status of the call.
 */
int32_t golden_probe(uint32_t kind, roneld_tracker_t *tracker, const uint8_t *chw, uint32_t count,
                     uint32_t height, uint32_t width, float *scratch);

#endif /* TESTSUPPORT_GOLDEN_RUN_H */
