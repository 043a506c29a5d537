/*
 * roneld_stages.h - the steps of the RONELD/RONELDv2 pipeline as functions of
 * their own, for tests with known answers, research and ablations.
 *
 * roneld_process() runs the same steps: each function here checks its
 * arguments and then runs the code roneld_process() runs (or is that code),
 * so calling them one by one on a frame gives the intermediate values it
 * uses. None of them keeps state. Section numbers refer to docs/ALGORITHM.md.
 */
#ifndef RONELD_STAGES_H
#define RONELD_STAGES_H

#include "roneld.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Spec constants (docs/ALGORITHM.md; values from RONELD's published method). */
#define RONELD_MIN_STRAIGHT      3U   /* lanes with <= 3 points are discarded (2.3) */
#define RONELD_MIN_CURVE         9U   /* curve test needs >= 9 points (2.3) */
#define RONELD_CURVE_TOP_SKIP    3U   /* r^2 compared without the top three points (2.3) */
#define RONELD_STRIDE_DIVISOR    20U  /* block height = H / 20 rows (2.2) */
#define RONELD_WINDOW_DIVISOR    4.0f /* search window = point +- W/4 (2.2) */
#define RONELD_OUTLIER_SHARE     0.2f /* drop trunc(0.2 n) + 1 points (2.3) */
#define RONELD_THRESHOLD_DIVISOR 3U   /* T = max / 3 (2.1) */
#define RONELD_CURVE_ON_SUM      15U  /* curve mode on at >= 15 curves in 10 frames (2.11) */
#define RONELD_CURVE_OFF_SUM     10U  /* curve mode off at <= 10 (2.11) */
#define RONELD_CURVE_DRAW_MIN    10U  /* in curve mode, lanes with > 9 points are curves (2.12) */
#define RONELD_SIGMA_FLOOR_PX    0.5f /* lowest s_i in the sigma-weighted fit (2.5) */
#define RONELD_SUBPIXEL_CLAMP_PX 0.5f /* sub-pixel offset clamp (2.5) */

/*
 * 2.1: adaptive threshold over all K maps, in normalised units [0, 1].
 * U8 maps: T = max(1, max_value / 3) (integer division) / 255.
 * F32 maps: the same rule on the 255 scale: max(1, round(255 max) / 3) / 255,
 * so that an 8-bit map divided by 255 gets exactly the same threshold.
 * Also checks every float value (NaN, infinity, outside [0, 1]).
 * `threshold_raw` (may be NULL) receives T in the maps' own units
 * (0..255 for U8, [0, 1] for F32).
 * Returns RONELD_OK or an error of roneld_maps_check() or RONELD_ERR_MAP_VALUE.
 */
roneld_status_t roneld_threshold(const roneld_maps_t *maps, float *threshold, float *threshold_raw);

/*
 * 2.2: lane points of map `map` at `threshold_raw` (the maps' own units, as
 * from roneld_threshold()). Writes up to `capacity` points (x, y integer
 * pixels, confidence normalised, sigma 0) top to bottom into `points`.
 * Returns RONELD_OK, an error of roneld_maps_check(), RONELD_ERR_MAP_COUNT
 * (map >= K), RONELD_ERR_ARG (threshold not finite or <= 0) or
 * RONELD_ERR_BUFFER (more points than capacity; the first `capacity` points are
 * written and `count` = capacity).
 */
roneld_status_t roneld_extract_points(const roneld_maps_t *maps, uint32_t map, float threshold_raw,
                                      roneld_point_t *points, uint32_t capacity, uint32_t *count);

/*
 * 2.4: weighted least squares fit of x = a*y + b. Weights must be > 0.
 * If the weighted spread of y is zero the line is vertical through the
 * weighted mean x (a = 0).
 * Returns RONELD_OK, RONELD_ERR_NULL, RONELD_ERR_ARG (n < 1, a weight <= 0 or
 * not finite, a coordinate not finite).
 */
roneld_status_t roneld_fit_line_f32(const float *x, const float *y, const float *w, uint32_t n,
                                    float *a, float *b);

/*
 * 2.3: coefficient of determination r^2 = cov(x,y)^2 / (var x var y) with
 * population moments; 1 when either variance is 0. Coordinates whose moments
 * would overflow are scaled first, so any finite input gives a value in [0, 1].
 * Returns RONELD_OK, RONELD_ERR_NULL or RONELD_ERR_ARG (n < 1, a coordinate
 * not finite).
 */
roneld_status_t roneld_r2_f32(const float *x, const float *y, uint32_t n, float *r2);

/* 2.4: Hesse normal form of x = a*y + b, theta in (-pi/2, pi/2), and back. */
void roneld_line_to_hesse_f32(float a, float b, float *r, float *theta);
void roneld_hesse_to_line_f32(float r, float theta, float *a, float *b);

/* Flags of roneld_point_sigma(). */
#define RONELD_WALK_MOVE     1U /* hill-climb to the local maximum and move the point there */
#define RONELD_WALK_SUBPIXEL 2U /* refine the peak to sub-pixel (with RONELD_WALK_MOVE) */
#define RONELD_WALK_ROWS     4U /* walk along the point's row (decision, docs/ALGORITHM.md) */

/* Lanes flatter than this (|nx| of the unit normal below it) are walked along
 * the normal even with RONELD_WALK_ROWS: a row would cross them too obliquely. */
#define RONELD_ROW_WALK_MIN_NX 0.2f

/*
 * 2.5: the variance walk for one point of map `map`. Samples the map along the
 * unit normal (nx, ny) of the lane from (point->x, point->y), or, with
 * RONELD_WALK_ROWS, along the point's row with distances converted to the
 * normal (row distance times nx). With RONELD_WALK_MOVE it hill-climbs to the
 * local maximum (and with RONELD_WALK_SUBPIXEL refines it to sub-pixel) and
 * updates point->x, y, confidence; it always sets point->sigma, the mean of
 * the two distances (px, along the normal) at which the confidence falls to
 * exp(-1/2) c_d. `limit` is the search limit in px along the normal (>= 0).
 * Returns RONELD_OK, an error of roneld_maps_check(), RONELD_ERR_MAP_COUNT,
 * RONELD_ERR_ARG (point outside the map, normal not of unit length, limit
 * out of range, unknown flag).
 */
roneld_status_t roneld_point_sigma(const roneld_maps_t *maps, uint32_t map, float nx, float ny,
                                   float limit, uint8_t flags, roneld_point_t *point);

/*
 * 2.2-2.5: build the lane of map `map` at `threshold_raw`: extract points,
 * discard short lanes, curve test, outlier removal, fits, point variance.
 * `work` is the caller's scratch (kept off the stack for small targets).
 * `lane` receives points, line, curve flag, sigma, confidence and
 * lane->weight = the frame weight w_f = psi c N (2.7); extent = own points.
 * lane->present is 0 when the map yields no lane (too few points).
 * Returns RONELD_OK or the errors of roneld_extract_points() and
 * roneld_config_check().
 */
roneld_status_t roneld_lane_build(const roneld_maps_t *maps, uint32_t map, float threshold_raw,
                                  const roneld_config_t *cfg, roneld_work_t *work,
                                  roneld_lane_t *lane);

/*
 * 2.6: RMS horizontal distance between lines x = a1*y + b1 and x = a2*y + b2
 * over rows [0, height]: sqrt(da^2 h^2 / 3 + da db h + db^2). NaN when an
 * argument is NaN (so no comparison with a match distance succeeds).
 */
float roneld_lane_distance_f32(float a1, float b1, float a2, float b2, float height);

/* What happened to a lane in a frame, for roneld_weight_next_f32(). */
typedef enum roneld_weight_event_e {
    RONELD_WEIGHT_NEW = 0,     /* first detection of a new track */
    RONELD_WEIGHT_MATCHED = 1, /* track detected again */
    RONELD_WEIGHT_UNSEEN = 2   /* track not detected in this frame */
} roneld_weight_event_t;

/*
 * 2.7: next weight of a lane. `prev` is its weight after the previous frame
 * (ignored for NEW), `frame_weight` the frame weight w_f (ignored for
 * UNSEEN). Uses cfg->weighting and cfg->alpha.
 * Returns RONELD_OK, RONELD_ERR_NULL, RONELD_ERR_CONFIG or RONELD_ERR_ARG.
 */
roneld_status_t roneld_weight_next_f32(const roneld_config_t *cfg, roneld_weight_event_t event,
                                       float prev, float frame_weight, float *next);

/*
 * 2.8: share of the detection in the merged line,
 * zeta = w_f s_prev / (w_f s_prev + W_prev s_f); 1 when the denominator is 0.
 */
float roneld_merge_zeta_f32(float frame_weight, float sigma, float prev_weight, float prev_sigma);

/* Lanes in (docs/ALGORITHM.md, "Lanes in"): the sigma of a lane given without
 * per-point sigmas is this many times the RMS distance of its kept points from
 * its own fitted line (along the normal; outlier removal has taken the
 * farthest points, so the kept ones understate the detector's noise), */
#define RONELD_LANES_SIGMA_SCATTER_GAIN 2.0f
/* but at least this share of the frame width. */
#define RONELD_LANES_SIGMA_FLOOR_RATIO (1.0f / 200.0f)

/* Every tracked lane out (docs/ALGORITHM.md, "Every tracked lane out"): the
 * ego lanes are always reported; another track only if it was detected within
 * the last RONELD_REPORT_COAST_FRAMES frames (0: in this frame), */
#ifndef RONELD_REPORT_COAST_FRAMES
#define RONELD_REPORT_COAST_FRAMES 0U
#endif
/* weighs at least this share of the heavier ego lane (of the heaviest track
 * when there is no ego lane): a steady lane off the ego maps, as long and as
 * confident as the ego lane, reaches 1 / psi = e^-2 = 0.135 of its weight; a
 * far lane that leaves the image at its side, with half the points and less
 * confidence, a median 0.05 (measured on full-truth drives, docs/ALGORITHM.md
 * section 6), while a false lane seen in one frame starts at alpha x w, */
#define RONELD_REPORT_WEIGHT_SHARE 0.02f
/* and is not within this share of W (RMS horizontal distance over the rows,
 * spec 2.6) of a heavier reported lane. */
#define RONELD_REPORT_DUP_RATIO (1.0f / 20.0f)

#ifdef __cplusplus
}
#endif

#endif /* RONELD_STAGES_H */
