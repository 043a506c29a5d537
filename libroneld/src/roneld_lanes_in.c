/*
 * roneld_lanes_in.c - the tracker's second entry: one frame of a detector
 * that outputs lanes as points (UFLD, LaneATT, CLRNet, ...) instead of
 * probability maps. Every input is checked before any state changes; then
 * each lane takes the steps of spec 2.3-2.4 that need no map (at most
 * RONELD_MAX_POINTS evenly spaced points, discard short lanes, curve test,
 * fit, outlier removal, refit), its sigma is the caller's or decided here
 * (the map's variance walk of spec 2.5 cannot run), and the frame goes
 * through the same matching, weights, merging, cache, ego selection and
 * output as roneld_process() (spec 2.6-2.12).
 */
#include "roneld_internal.h"

/* Check one lane: pointers, point count, values, frame, row order. */
static roneld_status_t lanes_in_check_lane(const roneld_lane_in_t *lane, float width, float height)
{
    if (lane->xy == NULL) {
        return RONELD_ERR_NULL;
    }
    if (lane->n_points == 0U || lane->n_points > RONELD_MAX_INPUT_POINTS) {
        return RONELD_ERR_ARG;
    }
    if (lane->slot < RONELD_SLOT_UNKNOWN || lane->slot > RONELD_SLOT_FAR_RIGHT) {
        return RONELD_ERR_ARG;
    }
    float prev_y = -1.0f;
    for (uint32_t i = 0U; i < lane->n_points; ++i) {
        size_t at = (size_t)2U * i;
        float x = lane->xy[at];
        float y = lane->xy[at + 1U];
        /* the comparisons are false for NaN, so NaN fails them */
        if (!roneld_in_range_f32(x, 0.0f, width - 1.0f) ||
            !roneld_in_range_f32(y, 0.0f, height - 1.0f)) {
            return RONELD_ERR_ARG;
        }
        if (!(y > prev_y)) {
            return RONELD_ERR_ARG; /* rows unsorted or repeated */
        }
        prev_y = y;
        if (lane->confidence != NULL &&
            (!(lane->confidence[i] > 0.0f) || !(lane->confidence[i] <= 1.0f))) {
            return RONELD_ERR_ARG;
        }
        if (lane->sigma != NULL &&
            (!(lane->sigma[i] > 0.0f) || !(lane->sigma[i] <= RONELD_MAX_POINT_SIGMA))) {
            return RONELD_ERR_ARG;
        }
    }
    return RONELD_OK;
}

/* Every check of the call, before anything changes. */
static roneld_status_t lanes_in_check(const roneld_tracker_t *t, const roneld_lane_in_t *lanes,
                                      uint32_t count, uint32_t width, uint32_t height)
{
    if (width == 0U || height == 0U || width > RONELD_MAX_FRAME_SIDE ||
        height > RONELD_MAX_FRAME_SIDE) {
        return RONELD_ERR_MAP_SIZE;
    }
    if (t->width != 0U && (width != t->width || height != t->height)) {
        return RONELD_ERR_GEOMETRY;
    }
    if (count > RONELD_MAX_INPUT_LANES) {
        return RONELD_ERR_ARG;
    }
    if (count > 0U && lanes == NULL) {
        return RONELD_ERR_NULL;
    }
    uint32_t slots_used = 0U;
    for (uint32_t i = 0U; i < count; ++i) {
        roneld_status_t st = lanes_in_check_lane(&lanes[i], (float)width, (float)height);
        if (st != RONELD_OK) {
            return st;
        }
        if (lanes[i].slot >= 0) {
            uint32_t bit = 1U << (uint32_t)lanes[i].slot;
            if ((slots_used & bit) != 0U) {
                return RONELD_ERR_ARG; /* two lanes claim one slot */
            }
            slots_used |= bit;
        }
    }
    return RONELD_OK;
}

/* At most RONELD_MAX_POINTS of the lane's points, evenly spaced by index and
 * keeping both ends, into `w`; confidence 1 and sigma 0 where not given. */
static uint32_t lanes_in_sample(const roneld_lane_in_t *lane, roneld_work_t *w)
{
    uint32_t n_in = lane->n_points;
    uint32_t n = n_in;
    if (n > RONELD_MAX_POINTS) {
        n = RONELD_MAX_POINTS;
    }
    for (uint32_t k = 0U; k < n; ++k) {
        /* n == n_in: every point; else round(k (n_in - 1) / (n - 1)), distinct
         * because n_in > n */
        uint32_t i = n == n_in ? k : (k * (n_in - 1U) + (n - 1U) / 2U) / (n - 1U);
        size_t at = (size_t)2U * i;
        w->x[k] = lane->xy[at];
        w->y[k] = lane->xy[at + 1U];
        w->c[k] = lane->confidence != NULL ? lane->confidence[i] : 1.0f;
        w->s[k] = lane->sigma != NULL ? lane->sigma[i] : 0.0f;
    }
    return n;
}

/* Decision (docs/ALGORITHM.md, "Lanes in"): without per-point sigmas every
 * point gets RONELD_LANES_SIGMA_SCATTER_GAIN times the lane's own scatter, the
 * RMS distance along the normal of its points from the fitted line, floored at
 * RONELD_LANES_SIGMA_FLOOR_RATIO W. */
static float lanes_in_sigma(const roneld_work_t *w, uint32_t n, float a, float b, float width)
{
    float ss = 0.0f;
    for (uint32_t i = 0U; i < n; ++i) {
        float d = w->x[i] - (a * w->y[i] + b);
        ss += d * d;
    }
    /* horizontal distance d is d / sqrt(1 + a^2) along the normal */
    float rms = RONELD_LANES_SIGMA_SCATTER_GAIN * sqrtf(ss / ((float)n * (1.0f + a * a)));
    float floor_px = RONELD_LANES_SIGMA_FLOOR_RATIO * width;
    return rms > floor_px ? rms : floor_px;
}

/* Build the detection of one input lane; 0 when it has too few points. */
static uint32_t lanes_in_build(const roneld_lane_in_t *lane, const roneld_config_t *cfg,
                               float width, roneld_work_t *w, roneld_lane_info_t *info)
{
    uint32_t n = lanes_in_sample(lane, w);
    info->n_extracted = n;
    info->n = 0U;
    if (n <= RONELD_MIN_STRAIGHT) {
        return 0U;
    }
    uint8_t curve;
    float a;
    float b;
    n = roneld_lane_shape_unchecked(w, n, &curve, &a, &b);
    float sigma;
    if (lane->sigma != NULL) {
        sigma = roneld_rms_f32(w->s, n);
        if (cfg->use_variance) {
            roneld_lane_sigma_fit_unchecked(w, n, &a, &b);
        }
    } else {
        /* one sigma for every point: the sigma-weighted fit would be the same line */
        sigma = lanes_in_sigma(w, n, a, b, width);
        for (uint32_t i = 0U; i < n; ++i) {
            w->s[i] = sigma;
        }
    }
    info->a = a;
    info->b = b;
    info->sigma = sigma;
    info->confidence = roneld_rms_f32(w->c, n);
    info->frame_weight = info->confidence * (float)n; /* psi applied by the caller */
    info->curve = curve;
    info->n = n;
    return n;
}

/* The ego factor psi (spec 2.7) goes to the lanes with the ego slot hints;
 * a side without a hinted ego lane gives it to the unhinted detection whose
 * line is nearest the camera centre line at the bottom row on that side (a
 * line exactly on it is on neither side). side_points receives the input
 * points of each side's ego lane (0: none), what that side shows for the
 * lane-absent decision (docs/ALGORITHM.md 7.6). */
static void lanes_in_ego_weights(roneld_tracker_t *t, const roneld_lane_in_t *lanes,
                                 const int8_t *det_lane, float height, float width,
                                 uint8_t *side_points)
{
    const roneld_config_t *cfg = &t->cfg;
    float centre = cfg->center_ratio * width;
    int ego[2] = {-1, -1}; /* per side (roneld_side_t): the detection given psi */
    int hinted[2] = {0, 0};
    float near_d[2] = {0.0f, 0.0f};
    for (uint32_t i = 0U; i < t->n_dets; ++i) {
        int32_t slot = lanes[det_lane[i]].slot;
        if (slot == RONELD_SLOT_EGO_LEFT || slot == RONELD_SLOT_EGO_RIGHT) {
            uint32_t s = (slot == RONELD_SLOT_EGO_RIGHT) ? (uint32_t)RONELD_SIDE_RIGHT
                                                         : (uint32_t)RONELD_SIDE_LEFT;
            ego[s] = (int)i;
            hinted[s] = 1;
            continue;
        }
        float a;
        float b;
        roneld_track_line(&t->dets[i], &a, &b);
        float d = a * (height - 1.0f) + b - centre;
        if (slot != RONELD_SLOT_UNKNOWN || d == 0.0f) {
            continue;
        }
        uint32_t s = (d > 0.0f) ? (uint32_t)RONELD_SIDE_RIGHT : (uint32_t)RONELD_SIDE_LEFT;
        float dist = fabsf(d);
        if (!hinted[s] && (ego[s] < 0 || dist < near_d[s])) {
            ego[s] = (int)i;
            near_d[s] = dist;
        }
    }
    for (uint32_t s = 0U; s < 2U; ++s) {
        if (ego[s] >= 0) {
            t->dets[ego[s]].weight *= cfg->ego_psi;
            uint32_t n = lanes[det_lane[ego[s]]].n_points;
            side_points[s] = n < RONELD_U8_MAX ? (uint8_t)n : (uint8_t)RONELD_U8_MAX;
        }
    }
}

roneld_status_t roneld_process_lanes(roneld_tracker_t *tracker, const roneld_lane_in_t *lanes,
                                     uint32_t count, uint32_t width, uint32_t height,
                                     roneld_result_t *result)
{
    roneld_status_t st = roneld_tracker_check_state(tracker);
    if (st != RONELD_OK) {
        return st;
    }
    if (result == NULL) {
        return RONELD_ERR_NULL;
    }
    st = lanes_in_check(tracker, lanes, count, width, height);
    if (st != RONELD_OK) {
        return st;
    }
    /* nothing can fail from here on */
    roneld_tracker_t *t = tracker;
    t->width = (uint16_t)width;
    t->height = (uint16_t)height;
    t->frame += 1U;
    float h = (float)height;
    float w = (float)width;

    uint8_t n_points[RONELD_MAX_MAPS] = {0};
    int8_t det_lane[RONELD_MAX_DETS];
    t->n_dets = 0U;
    for (uint32_t i = 0U; i < count; ++i) {
        roneld_lane_info_t info;
        uint32_t n = lanes_in_build(&lanes[i], &t->cfg, w, &t->work, &info);
        if (i < RONELD_MAX_MAPS) {
            n_points[i] = (uint8_t)info.n_extracted;
        }
        if (n > 0U) {
            roneld_track_store(&t->dets[t->n_dets], &t->work, &info, i);
            det_lane[t->n_dets] = (int8_t)i;
            t->n_dets = (uint8_t)(t->n_dets + 1U);
        }
    }
    uint8_t side_points[2] = {0U, 0U};
    lanes_in_ego_weights(t, lanes, det_lane, h, w, side_points);
    /* 2.6 - 2.12 as for maps; no maps, no threshold */
    roneld_tracker_finish(t, side_points, n_points, 0.0f, result);
    return RONELD_OK;
}
