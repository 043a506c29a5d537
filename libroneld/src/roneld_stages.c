/*
 * roneld_stages.c - the argument check shared by the stage functions of
 * roneld_stages.h that work on one map at a threshold the caller gives
 * (roneld_extract_points, roneld_lane_build): it stands in for the pass of
 * spec 2.1 and gives them the roneld_scan_t that roneld_process() gets from
 * roneld_threshold_unchecked(), without row bounds.
 */
#include "roneld_internal.h"

roneld_status_t roneld_stage_scan(const roneld_maps_t *maps, uint32_t map, float threshold_raw,
                                  roneld_scan_t *scan)
{
    roneld_status_t st = roneld_maps_check(maps);
    if (st != RONELD_OK) {
        return st;
    }
    if (map >= maps->count) {
        return RONELD_ERR_MAP_COUNT;
    }
    if (!(threshold_raw > 0.0f) || !(threshold_raw <= FLT_MAX)) {
        return RONELD_ERR_ARG;
    }
    scan->threshold_raw = threshold_raw;
    scan->threshold = 0.0f;
    scan->row_skip = 0U;
    scan->rowmax = NULL; /* no row bounds: every row is read */
    return RONELD_OK;
}
