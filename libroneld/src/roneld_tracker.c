/*
 * roneld_tracker.c - the tracker's entry points: init, reset, process (one
 * frame through spec 2.1 -> 2.12, in that order; 2.6 -> 2.12 are shared with
 * the lanes-in entry) and read access to the lane cache. All checks that can fail happen before any
 * state changes, so an error leaves the tracker and the result as they were.
 */
#include <string.h>

#include "roneld_internal.h"

static void tracker_clear(roneld_tracker_t *t)
{
    t->frame = 0U;
    t->next_id = 1U;
    t->width = 0U;
    t->height = 0U;
    t->curve_mode = 0U;
    t->curve_pos = 0U;
    t->n_tracks = 0U;
    t->n_dets = 0U;
    for (uint32_t i = 0U; i < RONELD_CURVE_HISTORY; ++i) {
        t->curve_hist[i] = 0U;
    }
}

static roneld_status_t tracker_check(const roneld_tracker_t *t)
{
    if (t == NULL) {
        return RONELD_ERR_NULL;
    }
    if (t->magic_ != RONELD_MAGIC || roneld_config_check(&t->cfg) != RONELD_OK ||
        t->n_tracks > t->cfg.cache_capacity || t->curve_pos >= RONELD_CURVE_HISTORY) {
        return RONELD_ERR_STATE;
    }
    return RONELD_OK;
}

/* 2.2 - 2.5: the lane of every map, as this frame's detections; n_points
 * receives the points extracted per map, side_points those of each side's
 * ego map (lane-absent decision, docs/ALGORITHM.md 7.6; a side whose ego map
 * is not in the frame keeps RONELD_SIDE_POINTS_UNKNOWN). */
static void tracker_detect(roneld_tracker_t *t, const roneld_maps_t *maps,
                           const roneld_scan_t *scan, uint8_t *n_points, uint8_t *side_points)
{
    t->n_dets = 0U;
    for (uint32_t k = 0U; k < maps->count; ++k) {
        roneld_lane_info_t info;
        uint32_t n = roneld_lane_build_unchecked(maps, k, scan, &t->cfg, &t->work, &info);
        n_points[k] = (uint8_t)info.n_extracted;
        if (k == t->cfg.ego_left_map) {
            side_points[RONELD_SIDE_LEFT] = n_points[k];
        }
        if (k == t->cfg.ego_right_map) {
            side_points[RONELD_SIDE_RIGHT] = n_points[k];
        }
        if (n > 0U) {
            roneld_track_store(&t->dets[t->n_dets], &t->work, &info, k);
            t->n_dets = (uint8_t)(t->n_dets + 1U);
        }
    }
}

void roneld_tracker_finish(roneld_tracker_t *t, const uint8_t *side_points, const uint8_t *n_points,
                           float threshold, roneld_result_t *result)
{
    float h = (float)t->height;
    float w = (float)t->width;
    roneld_match_detections(t, h, w); /* 2.6 */
    roneld_cache_update(t);           /* 2.7 - 2.9 */
    int left;
    int right;
    roneld_select_ego(t, h, w, &left, &right);                   /* 2.10, 2.11 */
    roneld_output_lanes(t, h, left, right, side_points, result); /* 2.12 */
    roneld_output_all_lanes(t, h, w, left, right, result);
    /* the frame's counters */
    result->frame = t->frame;
    result->threshold = threshold;
    result->curve_mode = t->curve_mode;
    result->n_detected = t->n_dets;
    result->n_tracked = t->n_tracks;
    result->reserved_ = 0U;
    for (uint32_t k = 0U; k < RONELD_MAX_MAPS; ++k) {
        result->n_points[k] = n_points[k];
    }
}

roneld_status_t roneld_init(roneld_tracker_t *tracker, const roneld_config_t *cfg)
{
    if (tracker == NULL || cfg == NULL) {
        return RONELD_ERR_NULL;
    }
    roneld_status_t st = roneld_config_check(cfg);
    if (st != RONELD_OK) {
        return st;
    }
    /* every byte, padding included, so that the state is reproducible bit for bit */
    (void)memset(tracker, 0, sizeof(*tracker));
    tracker->cfg = *cfg;
    tracker_clear(tracker);
    tracker->magic_ = RONELD_MAGIC;
    return RONELD_OK;
}

roneld_status_t roneld_reset(roneld_tracker_t *tracker)
{
    roneld_status_t st = tracker_check(tracker);
    if (st != RONELD_OK) {
        return st;
    }
    tracker_clear(tracker);
    return RONELD_OK;
}

roneld_status_t roneld_process(roneld_tracker_t *tracker, const roneld_maps_t *maps,
                               roneld_result_t *result)
{
    roneld_status_t st = tracker_check(tracker);
    if (st != RONELD_OK) {
        return st;
    }
    if (maps == NULL || result == NULL) {
        return RONELD_ERR_NULL;
    }
    /* every check of the maps (descriptor, then values in the 2.1 pass) */
    st = roneld_maps_check(maps);
    if (st != RONELD_OK) {
        return st;
    }
    if (tracker->width != 0U &&
        (maps->width != tracker->width || maps->height != tracker->height)) {
        return RONELD_ERR_GEOMETRY;
    }
    /* 2.1: the threshold and the row bounds (scratch: not tracker state) */
    roneld_scan_t scan;
    st = roneld_threshold_unchecked(maps, &scan, &tracker->rowmax[0][0]);
    if (st != RONELD_OK) {
        return st;
    }
    /* nothing can fail from here on */
    tracker->width = (uint16_t)maps->width;
    tracker->height = (uint16_t)maps->height;
    tracker->frame += 1U;
    uint8_t n_points[RONELD_MAX_MAPS] = {0};
    uint8_t side_points[2] = {RONELD_SIDE_POINTS_UNKNOWN, RONELD_SIDE_POINTS_UNKNOWN};
    tracker_detect(tracker, maps, &scan, n_points, side_points);                   /* 2.2 - 2.5 */
    roneld_tracker_finish(tracker, side_points, n_points, scan.threshold, result); /* 2.6-2.12 */
    roneld_output_to_image(maps, result); /* map to image pixels */
    return RONELD_OK;
}

uint32_t roneld_tracker_track_count(const roneld_tracker_t *tracker)
{
    if (tracker_check(tracker) != RONELD_OK) {
        return 0U;
    }
    return tracker->n_tracks;
}

roneld_status_t roneld_tracker_track(const roneld_tracker_t *tracker, uint32_t index,
                                     roneld_lane_t *lane)
{
    roneld_status_t st = tracker_check(tracker);
    if (st != RONELD_OK) {
        return st;
    }
    if (lane == NULL) {
        return RONELD_ERR_NULL;
    }
    if (index >= tracker->n_tracks) {
        return RONELD_ERR_ARG;
    }
    roneld_track_export(&tracker->tracks[index], lane);
    return RONELD_OK;
}

roneld_status_t roneld_tracker_check_state(const roneld_tracker_t *tracker)
{
    return tracker_check(tracker);
}
