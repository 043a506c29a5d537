/*
 * golden_run.c - replay logic shared by host and target (see golden_run.h).
 */
#include "golden_run.h"

#include <string.h>

#define GOLDEN_U8_SCALE 255.0f /* U8 -> F32: the library's own normalisation (roneld.h) */
/* Polyline room: one point per row and both ends, more than any row step >= 1 needs. */
#define GOLDEN_POLY_CAP (RONELD_MAX_HEIGHT + 2U)

void golden_feed(const uint8_t *chw, const golden_run_t *run, uint32_t count, uint32_t height,
                 uint32_t width, float *scratch, roneld_maps_t *maps)
{
    const roneld_dtype_t dtype = (roneld_dtype_t)run->dtype;
    if ((dtype == RONELD_DTYPE_U8) && (run->hwc == 0U)) {
        (void)roneld_maps_chw(maps, dtype, chw, count, height, width);
        return;
    }
    const size_t plane = (size_t)height * width;
    uint8_t *bytes = (uint8_t *)scratch;
    for (size_t k = 0U; k < count; k++) {
        for (size_t i = 0U; i < plane; i++) {
            size_t dst = (run->hwc != 0U) ? (i * count + k) : (k * plane + i);
            uint8_t v = chw[k * plane + i];
            if (dtype == RONELD_DTYPE_F32) {
                scratch[dst] = (float)v / GOLDEN_U8_SCALE;
            } else {
                bytes[dst] = v;
            }
        }
    }
    if (run->hwc != 0U) {
        (void)roneld_maps_hwc(maps, dtype, scratch, count, height, width);
    } else {
        (void)roneld_maps_chw(maps, dtype, scratch, count, height, width);
    }
}

/* Rows between the points of a lanes-in lane, and the level a point needs. */
#define GOLDEN_LANE_ROW_STEP 4U
#define GOLDEN_LANE_LEVEL    128U
#define GOLDEN_LANE_ROWS     (RONELD_MAX_HEIGHT / GOLDEN_LANE_ROW_STEP + 1U)

void golden_feed_lanes(const uint8_t *chw, const golden_run_t *run, uint32_t count, uint32_t height,
                       uint32_t width, roneld_lane_in_t *lanes, uint32_t *n)
{
    static float xy[RONELD_MAX_INPUT_LANES][2U * GOLDEN_LANE_ROWS];
    static float conf[RONELD_MAX_INPUT_LANES][GOLDEN_LANE_ROWS];
    const size_t plane = (size_t)height * width;
    uint32_t used = 0U;
    for (uint32_t k = 0U; (k < count) && (used < RONELD_MAX_INPUT_LANES); k++) {
        uint32_t np = 0U;
        for (uint32_t row = 0U; row < height; row += GOLDEN_LANE_ROW_STEP) {
            const uint8_t *line = &chw[k * plane + (size_t)row * width];
            uint32_t best = 0U;
            for (uint32_t c = 1U; c < width; c++) {
                best = (line[c] > line[best]) ? c : best;
            }
            if (line[best] >= GOLDEN_LANE_LEVEL) {
                xy[used][2U * np] = (float)best;
                xy[used][2U * np + 1U] = (float)row;
                conf[used][np] = (float)line[best] / GOLDEN_U8_SCALE;
                np++;
            }
        }
        if (np == 0U) {
            continue;
        }
        lanes[used].xy = xy[used];
        lanes[used].n_points = np;
        lanes[used].sigma = NULL;
        lanes[used].confidence = (run->lanes_in == 1U) ? conf[used] : NULL;
        lanes[used].slot = (run->lanes_in == 1U) ? (int32_t)k : RONELD_SLOT_UNKNOWN;
        used++;
    }
    *n = used;
}

static void golden_capture_lane(const roneld_lane_t *lane, golden_lane_t *out)
{
    static float xy[2U * GOLDEN_POLY_CAP];
    size_t n = 0U;
    memset(out, 0, sizeof(*out));
    out->r = lane->r;
    out->theta = lane->theta;
    out->a = lane->a;
    out->b = lane->b;
    out->top_y = lane->top_y;
    out->bottom_y = lane->bottom_y;
    out->sigma = lane->sigma;
    out->confidence = lane->confidence;
    out->weight = lane->weight;
    out->track_id = lane->track_id;
    out->frames_tracked = lane->frames_tracked;
    out->present = lane->present;
    out->is_curve = lane->is_curve;
    out->drawn_as_curve = lane->drawn_as_curve;
    out->seen = lane->seen;
    out->map_index = lane->map_index;
    out->n_points = lane->n_points;
    for (uint32_t i = 0U; (i < lane->n_points) && (i < RONELD_MAX_POINTS); i++) {
        out->px[i] = lane->points[i].x;
        out->py[i] = lane->points[i].y;
    }
    out->slot = lane->slot;
    out->poly_status = (int32_t)roneld_lane_polyline(lane, 0.0f, xy, GOLDEN_POLY_CAP, &n);
    out->poly_count = (uint32_t)n;
    for (uint32_t i = 0U; (i < GOLDEN_POLY_POINTS) && (i < n); i++) {
        out->poly[i][0] = xy[2U * i];
        out->poly[i][1] = xy[2U * i + 1U];
    }
}

void golden_capture(roneld_status_t status, const roneld_result_t *res, golden_frame_t *out)
{
    memset(out, 0, sizeof(*out));
    out->status = (int32_t)status;
    if (status != RONELD_OK) {
        return;
    }
    out->frame = res->frame;
    out->threshold = res->threshold;
    out->curve_mode = res->curve_mode;
    out->n_detected = res->n_detected;
    out->n_tracked = res->n_tracked;
    golden_capture_lane(&res->lanes[RONELD_SIDE_LEFT], &out->lanes[0]);
    golden_capture_lane(&res->lanes[RONELD_SIDE_RIGHT], &out->lanes[1]);
    out->n_lanes = res->n_lanes;
    for (uint32_t i = 0U; (i < res->n_lanes) && (i < RONELD_MAX_OUTPUT_LANES); i++) {
        golden_capture_lane(&res->all_lanes[i], &out->all_lanes[i]);
    }
}

/* A frame as F32 CHW in scratch, one value replaced by `bad`. */
static void golden_bad_f32(const uint8_t *chw, uint32_t count, uint32_t height, uint32_t width,
                           float *scratch, float bad, roneld_maps_t *maps)
{
    const golden_run_t f32 = {(uint8_t)RONELD_PRESET_RONELDV2, (uint8_t)RONELD_DTYPE_F32, 0U, 0U};
    golden_feed(chw, &f32, count, height, width, scratch, maps);
    scratch[(size_t)count * height * width / 2U] = bad;
}

int32_t golden_probe(uint32_t kind, roneld_tracker_t *tracker, const uint8_t *chw, uint32_t count,
                     uint32_t height, uint32_t width, float *scratch)
{
    static roneld_result_t res;
    roneld_config_t cfg;
    roneld_maps_t maps;
    roneld_status_t st;
    (void)roneld_config_default(&cfg, RONELD_PRESET_RONELDV2);
    (void)roneld_init(tracker, &cfg);
    (void)roneld_maps_chw(&maps, RONELD_DTYPE_U8, chw, count, height, width);
    switch (kind) {
    case GOLDEN_PROBE_NULL_MAPS:
        st = roneld_process(tracker, NULL, &res);
        break;
    case GOLDEN_PROBE_COUNT_ZERO:
        maps.count = 0U;
        st = roneld_process(tracker, &maps, &res);
        break;
    case GOLDEN_PROBE_COUNT_BIG:
        maps.count = RONELD_MAX_MAPS + 1U;
        st = roneld_process(tracker, &maps, &res);
        break;
    case GOLDEN_PROBE_HEIGHT_BIG:
        maps.height = RONELD_MAX_HEIGHT + 1U;
        st = roneld_process(tracker, &maps, &res);
        break;
    case GOLDEN_PROBE_WIDTH_ZERO:
        maps.width = 0U;
        st = roneld_process(tracker, &maps, &res);
        break;
    case GOLDEN_PROBE_STRIDE_OUTSIDE:
        maps.length -= 1U; /* the last element is no longer readable */
        st = roneld_process(tracker, &maps, &res);
        break;
    case GOLDEN_PROBE_DTYPE:
        maps.dtype = (roneld_dtype_t)7;
        st = roneld_process(tracker, &maps, &res);
        break;
    case GOLDEN_PROBE_F32_NAN:
        golden_bad_f32(chw, count, height, width, scratch, __builtin_nanf(""), &maps);
        st = roneld_process(tracker, &maps, &res);
        break;
    case GOLDEN_PROBE_F32_ABOVE_ONE:
        golden_bad_f32(chw, count, height, width, scratch, 1.5f, &maps);
        st = roneld_process(tracker, &maps, &res);
        break;
    case GOLDEN_PROBE_GEOMETRY:
        st = roneld_process(tracker, &maps, &res);
        if (st == RONELD_OK) {
            maps.height -= 1U; /* a smaller frame within the same clip */
            st = roneld_process(tracker, &maps, &res);
        }
        break;
    case GOLDEN_PROBE_CONFIG:
        cfg.alpha = 0.0f;
        st = roneld_init(tracker, &cfg);
        break;
    case GOLDEN_PROBE_UNINITIALISED:
        memset(tracker, 0, sizeof(*tracker));
        st = roneld_process(tracker, &maps, &res);
        break;
    case GOLDEN_PROBE_POLYLINE_BUFFER:
    default: {
        float xy[2];
        size_t n = 0U;
        st = roneld_process(tracker, &maps, &res);
        if (st == RONELD_OK) {
            const roneld_lane_t *lane = &res.lanes[RONELD_SIDE_LEFT];
            if (lane->present == 0U) {
                lane = &res.lanes[RONELD_SIDE_RIGHT];
            }
            st = roneld_lane_polyline(lane, 0.0f, xy, 1U, &n);
        }
        break;
    }
    }
    return (int32_t)st;
}
