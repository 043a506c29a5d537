/*
 * roneld_internal.h - what the library's source files share: map element
 * access, point quantisation, constants, the internal assertion macro, and
 * the prototypes of the functions one file defines for another (each listed
 * with the file that owns it). Not installed; not part of the API.
 *
 * Naming rule:
 * - roneld_<module>_<what>: a public function checks every argument and
 *   returns a roneld_status_t (unless it cannot fail: then it returns its
 *   value). Its twin that does the same work on arguments the caller has
 *   already checked, and that roneld_process() calls, has the same name with
 *   `_unchecked` appended (roneld_threshold -> roneld_threshold_unchecked);
 *   a twin may take working buffers the public function keeps to itself.
 * - Every other function declared here trusts its arguments too (it is only
 *   called from inside the library) and has no suffix.
 * - `_f32`: the function computes on plain single-precision values or
 *   arrays of them (CMSIS-DSP's convention; a config may come along for its
 *   parameters), not on maps, lanes or tracks; a twin keeps the suffix
 *   (roneld_weight_next_f32_unchecked).
 * - static helpers are <file>_<noun>[_<verb>] (lane_remove, cache_victim).
 */
#ifndef RONELD_INTERNAL_H
#define RONELD_INTERNAL_H

#include <float.h>
#include <math.h>

#include "roneld.h"
#include "roneld_stages.h"

/* Invariant checks of the library's own logic: compiled in only with
 * -DRONELD_DEBUG (status codes handle everything a caller can get wrong). */
#ifdef RONELD_DEBUG
#include <assert.h>
#define RONELD_ASSERT(cond) assert(cond)
#else
#define RONELD_ASSERT(cond) ((void)0)
#endif

/* Hot scanning kernels: on x86-64 host builds that define RONELD_X86_DISPATCH
 * (pyroneld's setup.py does), GCC compiles them twice and picks the AVX2
 * version at load time when the CPU has it; elsewhere plain C99. */
#if defined(RONELD_X86_DISPATCH) && defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define RONELD_KERNEL __attribute__((target_clones("avx2", "default")))
#else
#define RONELD_KERNEL
#endif

/* "ROND": roneld_init() stamps it, every entry point checks it. */
#define RONELD_MAGIC 0x524F4E44UL

#define RONELD_E_F          2.71828182845904523536f
#define RONELD_E2_F         7.38905609893064996f    /* e^2, ego-map factor psi (spec 2.7) */
#define RONELD_EXP_M10_F    4.53999297624848515e-5f /* e^-10, weight floor (spec 2.9) */
#define RONELD_EXP_M_HALF_F 0.606530659712633424f   /* e^-1/2, Gaussian 1-sigma level (spec 2.5) */

/* Largest 8-bit map value; float maps are compared on the same scale. */
/* Points of a side that shows nothing known (no ego map in the frame): at or
 * above every absent_points, so the lane-absent decision does not apply. */
#define RONELD_SIDE_POINTS_UNKNOWN 255U
#define RONELD_U8_MAX              255U
#define RONELD_U8_MAX_F            255.0f

/* Fixed-point scales of the cache's points (see roneld_qpoint_t). */
#define RONELD_Q_POS   16.0f
#define RONELD_Q_CONF  65535.0f
#define RONELD_Q_SIGMA 256.0f

/* Row and column of a map element as offsets. */
static inline size_t roneld_map_offset(const roneld_maps_t *maps, uint32_t map, uint32_t row,
                                       uint32_t col)
{
    return (size_t)map * maps->map_stride + (size_t)row * maps->row_stride +
           (size_t)col * maps->col_stride;
}

/* Element value normalised to [0, 1] (8-bit values divided by 255, exactly as
 * numpy's float32(v) / 255 does, so both input types give identical floats). */
static inline float roneld_map_value(const roneld_maps_t *maps, uint32_t map, uint32_t row,
                                     uint32_t col)
{
    size_t off = roneld_map_offset(maps, map, row, col);
    if (maps->dtype == RONELD_DTYPE_U8) {
        return (float)((const uint8_t *)maps->data)[off] / RONELD_U8_MAX_F;
    }
    return ((const float *)maps->data)[off];
}

/* 1 if (x, y) lies inside the map's pixel centres [0, W-1] x [0, H-1]. */
static inline int roneld_map_inside(const roneld_maps_t *maps, float x, float y)
{
    return x >= 0.0f && y >= 0.0f && x <= (float)(maps->width - 1U) &&
           y <= (float)(maps->height - 1U);
}

/* ---- roneld_maps.c ---- */

/* Bilinear sample at (x, y), which must be inside (roneld_map_inside). */
float roneld_map_bilinear(const roneld_maps_t *maps, uint32_t map, float x, float y);

/* Quantisation of cache points (round to nearest, saturating). */
static inline uint16_t roneld_q16(float v, float scale)
{
    float q = v * scale + 0.5f;
    if (!(q > 0.0f)) {
        return 0U;
    }
    if (q >= 65535.0f) {
        return 65535U;
    }
    return (uint16_t)q;
}

static inline float roneld_unq16(uint16_t q, float scale)
{
    return (float)q / scale;
}

/* ---- roneld_math.c: small numerical helpers ---- */

/* sin and cos of x (rad), about 1 ulp for |x| <= 1e5; (0, 1) beyond or for NaN. */
void roneld_sincos_f32(float x, float *s_out, float *c_out);

/* Root mean square of n values (0 for n == 0). */
float roneld_rms_f32(const float *v, uint32_t n);

/* Median of n values (mean of the two middle ones for even n); sorts a copy
 * of at most RONELD_MAX_POINTS values. */
float roneld_median_f32(const float *v, uint32_t n);

/* 1 if lo <= v <= hi, 0 otherwise and for NaN: the range check of the
 * config's float fields, the lanes-in points and the maps' map-to-image
 * offsets (one function, not one inlined comparison pair per field: code
 * size). */
int roneld_in_range_f32(float v, float lo, float hi);

/* What the pass over all maps (spec 2.1) found, for the extraction. */
typedef struct roneld_scan_s {
    float threshold;       /* T normalised to [0, 1] */
    float threshold_raw;   /* T in the maps' units */
    uint8_t row_skip;      /* rows whose 8-bit bound is below this cannot reach T */
    const uint8_t *rowmax; /* bounds per pair of rows, RONELD_ROWMAX_LEN per map, or NULL */
} roneld_scan_t;

/* ---- roneld_threshold.c (spec 2.1) ---- */

/* roneld_threshold() over maps that passed roneld_maps_check(): threshold,
 * float check, and (when rowmax is not NULL) the 8-bit bound of every pair of
 * rows of every map, into rowmax (RONELD_ROWMAX_LEN per map) and scan.
 * Returns RONELD_OK or RONELD_ERR_MAP_VALUE. */
roneld_status_t roneld_threshold_unchecked(const roneld_maps_t *maps, roneld_scan_t *scan,
                                           uint8_t *rowmax);

/* ---- roneld_stages.c ---- */

/* The argument checks of the stage functions that scan one map at a given
 * threshold (maps, map index, threshold > 0), and a scan without row bounds.
 * Returns RONELD_OK or the status of the first failed check. */
roneld_status_t roneld_stage_scan(const roneld_maps_t *maps, uint32_t map, float threshold_raw,
                                  roneld_scan_t *scan);

/* ---- roneld_extract.c (spec 2.2) ---- */

/* Points of one map into work->x/y/c, work->s zeroed; returns their number
 * (<= RONELD_MAX_POINTS, the extraction's own bound). */
uint32_t roneld_extract_points_unchecked(const roneld_maps_t *maps, uint32_t map,
                                         const roneld_scan_t *scan, roneld_work_t *work);

/* What roneld_lane_build_unchecked() found besides the points in `work`. */
typedef struct roneld_lane_info_s {
    float a, b;         /* final line x = a*y + b */
    float sigma;        /* lane sigma, px */
    float confidence;   /* RMS point confidence */
    float frame_weight; /* w_f = psi c N */
    uint32_t n;         /* points kept (0: no lane) */
    uint32_t n_extracted;
    uint8_t curve;
} roneld_lane_info_t;

/* ---- roneld_lane.c (spec 2.3) ---- */

/* Build the lane of one map (spec 2.2-2.5) into `work` and `info`.
 * Returns info->n. */
uint32_t roneld_lane_build_unchecked(const roneld_maps_t *maps, uint32_t map,
                                     const roneld_scan_t *scan, const roneld_config_t *cfg,
                                     roneld_work_t *work, roneld_lane_info_t *info);

/* Curve test, confidence-weighted fit, outlier removal of straight lanes and
 * refit (spec 2.3, 2.4) of the n points in `work` (confidences > 0, n > 3).
 * Returns the points kept. */
uint32_t roneld_lane_shape_unchecked(roneld_work_t *work, uint32_t n, uint8_t *curve, float *a,
                                     float *b);

/* The final fit with weights c_i / s_i^2, s_i capped below at the lane's
 * median sigma and RONELD_SIGMA_FLOOR_PX (spec 2.5). */
void roneld_lane_sigma_fit_unchecked(const roneld_work_t *w, uint32_t n, float *a, float *b);

/* ---- roneld_variance.c (spec 2.5) ---- */

/* roneld_point_sigma() with checked arguments. */
void roneld_point_sigma_unchecked(const roneld_maps_t *maps, uint32_t map, float nx, float ny,
                                  float limit, uint8_t flags, roneld_point_t *point);

/* ---- roneld_track.c: the cache's compact lane ---- */

/* Store a built lane (work + info) as a detection in compact form. */
void roneld_track_store(roneld_track_t *det, const roneld_work_t *work,
                        const roneld_lane_info_t *info, uint32_t map);

/* Copy a cache entry into a caller-facing lane (extent = own points). */
void roneld_track_export(const roneld_track_t *track, roneld_lane_t *lane);

/* Line x = a*y + b of a track. */
void roneld_track_line(const roneld_track_t *track, float *a, float *b);

/* ---- roneld_match.c (spec 2.6) ---- */

/* Match the frame's detections to the cache: fills det_match / det_dist. */
void roneld_match_detections(roneld_tracker_t *t, float height, float width);

/* ---- roneld_weight.c (spec 2.7) ---- */

/* roneld_weight_next_f32() with checked arguments; returns the next weight. */
float roneld_weight_next_f32_unchecked(const roneld_config_t *cfg, roneld_weight_event_t event,
                                       float prev, float frame_weight);

/* ---- roneld_merge.c (spec 2.8) ---- */

/* Merged line (Hesse form) and sigma of `track` and its matched detection
 * `det` (det->weight is the frame weight w_f), each weighted by its share. */
void roneld_merge_line(const roneld_track_t *track, const roneld_track_t *det, float *r,
                       float *theta, float *sigma);

/* ---- roneld_cache.c (spec 2.9, with 2.7 and 2.8 per matched track) ---- */

/* Lane-cache update of one frame. */
void roneld_cache_update(roneld_tracker_t *tracker);

/* ---- roneld_select.c (spec 2.10, 2.11) ---- */

/* Ego selection and curve mode: writes the selected cache slots (-1 for
 * none) and updates the curve mode. */
void roneld_select_ego(roneld_tracker_t *tracker, float height, float width, int *left, int *right);

/* ---- roneld_output.c (spec 2.12) ---- */

/* The row of the horizon, height * (1 - lane_ratio) (spec 2.12): the
 * highest a straight lane is drawn. */
float roneld_output_horizon_unchecked(const roneld_config_t *cfg, float height);

/* Output geometry of the selected lanes into result->lanes; side_points[s]
 * (RONELD_SIDE_LEFT, RONELD_SIDE_RIGHT) are the points side s shows this
 * frame, or RONELD_SIDE_POINTS_UNKNOWN, for the lane-absent decision. */
void roneld_output_lanes(const roneld_tracker_t *tracker, float height, int left, int right,
                         const uint8_t *side_points, roneld_result_t *result);

/* The lanes of `result` (lanes[] and all_lanes[]) from map to image pixels
 * by the map-to-image fields of `maps` (checked); untouched for the identity. */
void roneld_output_to_image(const roneld_maps_t *maps, roneld_result_t *result);

/* ---- roneld_lanes_out.c: every tracked lane out ---- */

/* Every lane drawn this frame into result->all_lanes, and the ego lanes'
 * slots (after roneld_output_lanes; a selected ego lane it did not draw is
 * not reported, and still bounds the other lanes). */
void roneld_output_all_lanes(const roneld_tracker_t *tracker, float height, float width, int left,
                             int right, roneld_result_t *result);

/* ---- roneld_tracker.c ---- */

/* The state check of every entry point (initialised, config in range).
 * Returns RONELD_OK, RONELD_ERR_NULL or RONELD_ERR_STATE. */
roneld_status_t roneld_tracker_check_state(const roneld_tracker_t *tracker);

/* The rest of a frame of either entry, after its clip geometry, frame count
 * and detections (tracker->dets) are set: 2.6 - 2.12 into `result`, and its
 * counters (threshold, n_points[0 .. RONELD_MAX_MAPS-1], side_points as for
 * roneld_output_lanes). */
void roneld_tracker_finish(roneld_tracker_t *tracker, const uint8_t *side_points,
                           const uint8_t *n_points, float threshold, roneld_result_t *result);

#endif /* RONELD_INTERNAL_H */
