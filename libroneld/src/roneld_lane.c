/*
 * roneld_lane.c - spec 2.3: building one lane from one map's points, in the
 * spec's order: extract (2.2) -> discard short lanes -> curve test ->
 * confidence-weighted fit (2.4) -> outlier removal (straight lanes) ->
 * confidence-weighted refit -> point variance along that line's normal
 * (2.5) -> final refit with the RONELDv2 weights c_i / s_i^2.
 */
#include <string.h>

#include "roneld_internal.h"

/* Remove point i of the lane, keeping the order. */
static void lane_remove(roneld_work_t *w, uint32_t n, uint32_t i)
{
    for (uint32_t j = i; j + 1U < n; ++j) {
        w->x[j] = w->x[j + 1U];
        w->y[j] = w->y[j + 1U];
        w->c[j] = w->c[j + 1U];
        w->s[j] = w->s[j + 1U];
    }
}

/* Curve test (2.3): n >= 9 and r^2 of all points below r^2 without the top three. */
static uint8_t lane_is_curve(const roneld_work_t *w, uint32_t n)
{
    if (n < RONELD_MIN_CURVE) {
        return 0U;
    }
    float r2_all = 1.0f;
    float r2_low = 1.0f;
    (void)roneld_r2_f32(w->x, w->y, n, &r2_all);
    (void)roneld_r2_f32(w->x + RONELD_CURVE_TOP_SKIP, w->y + RONELD_CURVE_TOP_SKIP,
                        n - RONELD_CURVE_TOP_SKIP, &r2_low);
    return r2_all < r2_low ? 1U : 0U;
}

/* Outlier removal (2.3): drop the trunc(0.2 n) + 1 points farthest
 * (horizontally) from the line, never below 3 points. Ties: the later point
 * goes first, as a stable ascending sort with the tail removed does. */
static uint32_t lane_drop_outliers(roneld_work_t *w, uint32_t n, float a, float b)
{
    uint32_t drop = (uint32_t)(RONELD_OUTLIER_SHARE * (float)n) + 1U;
    if (n <= RONELD_MIN_STRAIGHT) {
        return n;
    }
    if (drop > n - RONELD_MIN_STRAIGHT) {
        drop = n - RONELD_MIN_STRAIGHT;
    }
    for (uint32_t k = 0U; k < drop; ++k) {
        uint32_t worst = 0U;
        float worst_d = -1.0f;
        for (uint32_t i = 0U; i < n; ++i) {
            float d = fabsf(w->x[i] - (a * w->y[i] + b));
            if (d >= worst_d) {
                worst_d = d;
                worst = i;
            }
        }
        lane_remove(w, n, worst);
        --n;
    }
    return n;
}

/* Unit normal of the direction (dx, dy), oriented with a positive x
 * component; (1, 0) for a zero direction. */
static void lane_normal(float dx, float dy, float *nx, float *ny)
{
    float len = sqrtf(dx * dx + dy * dy);
    if (!(len > 0.0f)) {
        dx = 0.0f;
        dy = 1.0f;
        len = 1.0f;
    }
    /* normal to (dx, dy) is (dy, -dx) */
    *nx = dy / len;
    *ny = -dx / len;
    if (*nx < 0.0f) {
        *nx = -*nx;
        *ny = -*ny;
    }
}

/* Keep points ordered top to bottom after the variance step moved them. */
static void lane_sort_rows(roneld_work_t *w, uint32_t n)
{
    for (uint32_t i = 1U; i < n; ++i) {
        float x = w->x[i];
        float y = w->y[i];
        float c = w->c[i];
        float s = w->s[i];
        uint32_t j = i;
        while (j > 0U && w->y[j - 1U] > y) {
            w->x[j] = w->x[j - 1U];
            w->y[j] = w->y[j - 1U];
            w->c[j] = w->c[j - 1U];
            w->s[j] = w->s[j - 1U];
            --j;
        }
        w->x[j] = x;
        w->y[j] = y;
        w->c[j] = c;
        w->s[j] = s;
    }
}

/* Walk flags of roneld_point_sigma() from the configuration. */
static uint8_t lane_walk_flags(const roneld_config_t *cfg)
{
    uint8_t flags = 0U;
    flags |= cfg->use_variance ? RONELD_WALK_MOVE : 0U;
    flags |= (cfg->use_variance && cfg->use_subpixel) ? RONELD_WALK_SUBPIXEL : 0U;
    flags |= cfg->use_row_walk ? RONELD_WALK_ROWS : 0U;
    return flags;
}

/* The variance walk (2.5) of every point of the lane x = a*y + b. */
static void lane_walk_points(const roneld_maps_t *maps, uint32_t map, const roneld_config_t *cfg,
                             roneld_work_t *w, uint32_t n, uint8_t curve, float a)
{
    float limit = cfg->search_limit_ratio * (float)maps->width;
    uint8_t flags = lane_walk_flags(cfg);
    float nx;
    float ny;
    lane_normal(a, 1.0f, &nx, &ny); /* straight lanes: the line's normal */
    /* curves: the normal of p[i+1] - p[i-1] from the points as extracted, before
     * any of them moved; (px, py) keeps point i-1's original position */
    float px = w->x[0];
    float py = w->y[0];
    for (uint32_t i = 0U; i < n; ++i) {
        if (curve) {
            uint32_t hi = i + 1U < n ? i + 1U : i;
            float lo_x = i > 0U ? px : w->x[i];
            float lo_y = i > 0U ? py : w->y[i];
            lane_normal(w->x[hi] - lo_x, w->y[hi] - lo_y, &nx, &ny);
        }
        px = w->x[i];
        py = w->y[i];
        roneld_point_t p;
        p.x = w->x[i];
        p.y = w->y[i];
        p.confidence = w->c[i];
        p.sigma = 0.0f;
        roneld_point_sigma_unchecked(maps, map, nx, ny, limit, flags, &p);
        w->x[i] = p.x;
        w->y[i] = p.y;
        w->c[i] = p.confidence;
        w->s[i] = p.sigma;
    }
}

/* Point variance (2.5) of every point, then the sigma-weighted refit. */
static void lane_variance(const roneld_maps_t *maps, uint32_t map, const roneld_config_t *cfg,
                          roneld_work_t *w, uint32_t n, uint8_t curve, float *a, float *b,
                          float *sigma)
{
    lane_walk_points(maps, map, cfg, w, n, curve, *a);
    *sigma = roneld_rms_f32(w->s, n);
    if (!cfg->use_variance) {
        return;
    }
    lane_sort_rows(w, n);
    roneld_lane_sigma_fit_unchecked(w, n, a, b);
}

void roneld_lane_sigma_fit_unchecked(const roneld_work_t *w, uint32_t n, float *a, float *b)
{
    /* Decision (spec 2.5): s_i = max(sigma_i, median sigma, 0.5 px) caps each
     * point's weight at the lane's median, so an isolated noise pixel (sigma
     * near 0) cannot tip the lane. */
    float med = roneld_median_f32(w->s, n);
    float wt[RONELD_MAX_POINTS];
    for (uint32_t i = 0U; i < n; ++i) {
        float s = w->s[i] > med ? w->s[i] : med;
        s = s > RONELD_SIGMA_FLOOR_PX ? s : RONELD_SIGMA_FLOOR_PX;
        wt[i] = w->c[i] / (s * s);
    }
    (void)roneld_fit_line_f32(w->x, w->y, wt, n, a, b);
}

uint32_t roneld_lane_shape_unchecked(roneld_work_t *work, uint32_t n, uint8_t *curve, float *a,
                                     float *b)
{
    *curve = lane_is_curve(work, n);
    /* confidences are > 0, so the fit cannot fail */
    (void)roneld_fit_line_f32(work->x, work->y, work->c, n, a, b);
    if (!*curve) {
        n = lane_drop_outliers(work, n, *a, *b);
        (void)roneld_fit_line_f32(work->x, work->y, work->c, n, a, b);
    }
    return n;
}

uint32_t roneld_lane_build_unchecked(const roneld_maps_t *maps, uint32_t map,
                                     const roneld_scan_t *scan, const roneld_config_t *cfg,
                                     roneld_work_t *work, roneld_lane_info_t *info)
{
    uint32_t n = roneld_extract_points_unchecked(maps, map, scan, work);
    info->n_extracted = n;
    info->n = 0U;
    if (n <= RONELD_MIN_STRAIGHT) {
        return 0U;
    }
    uint8_t curve;
    float a;
    float b;
    /* confidences are >= T > 0 */
    n = roneld_lane_shape_unchecked(work, n, &curve, &a, &b);
    float sigma;
    lane_variance(maps, map, cfg, work, n, curve, &a, &b, &sigma);
    float conf = roneld_rms_f32(work->c, n);
    float psi = (map == cfg->ego_left_map || map == cfg->ego_right_map) ? cfg->ego_psi : 1.0f;
    info->a = a;
    info->b = b;
    info->sigma = sigma;
    info->confidence = conf;
    info->frame_weight = psi * conf * (float)n;
    info->curve = curve;
    info->n = n;
    return n;
}

/* A lane just built (work + info) as a caller-facing lane, its extent its
 * own points; every byte 0 when info->n is 0 (no lane). */
static void lane_export(const roneld_work_t *work, const roneld_lane_info_t *info, uint32_t map,
                        roneld_lane_t *lane)
{
    uint32_t n = info->n;
    (void)memset(lane, 0, sizeof(*lane)); /* padding too: results compare bytewise */
    if (n == 0U) {
        return;
    }
    lane->present = 1U;
    lane->a = info->a;
    lane->b = info->b;
    roneld_line_to_hesse_f32(info->a, info->b, &lane->r, &lane->theta);
    lane->sigma = info->sigma;
    lane->confidence = info->confidence;
    lane->weight = info->frame_weight;
    lane->is_curve = info->curve;
    lane->seen = 1U;
    lane->map_index = (uint8_t)map;
    lane->n_points = (uint8_t)n;
    for (uint32_t i = 0U; i < n; ++i) {
        lane->points[i].x = work->x[i];
        lane->points[i].y = work->y[i];
        lane->points[i].confidence = work->c[i];
        lane->points[i].sigma = work->s[i];
    }
    lane->top_y = work->y[0];
    lane->bottom_y = work->y[n - 1U];
}

roneld_status_t roneld_lane_build(const roneld_maps_t *maps, uint32_t map, float threshold_raw,
                                  const roneld_config_t *cfg, roneld_work_t *work,
                                  roneld_lane_t *lane)
{
    roneld_scan_t scan;
    roneld_status_t st = roneld_stage_scan(maps, map, threshold_raw, &scan);
    if (st != RONELD_OK) {
        return st;
    }
    st = roneld_config_check(cfg);
    if (st != RONELD_OK) {
        return st;
    }
    if (lane == NULL || work == NULL) {
        return RONELD_ERR_NULL;
    }
    roneld_lane_info_t info;
    (void)roneld_lane_build_unchecked(maps, map, &scan, cfg, work, &info);
    lane_export(work, &info, map, lane);
    return RONELD_OK;
}
