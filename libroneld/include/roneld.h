/*
 * roneld.h - public API of libroneld, a fixed-memory C99 implementation of
 * the RONELDv2 lane tracker (and of RONELD as a preset).
 *
 * A lane-detection network outputs K probability maps per camera frame (for
 * CULane-trained models: far-left, ego-left, ego-right, far-right). The
 * tracker turns them, frame after frame, into a stable ego-left and ego-right
 * lane. docs/ALGORITHM.md describes every step; section numbers in comments
 * ("spec 2.5") refer to it.
 *
 * Use:
 *
 *     static roneld_tracker_t tracker;      // the whole state, no heap
 *     roneld_config_t cfg;
 *     roneld_config_default(&cfg, RONELD_PRESET_RONELDV2);
 *     roneld_init(&tracker, &cfg);
 *     for each frame:
 *         roneld_maps_t maps;
 *         roneld_maps_chw(&maps, RONELD_DTYPE_U8, net_output, 4, 351, 976);
 *         roneld_result_t res;
 *         if (roneld_process(&tracker, &maps, &res) == RONELD_OK) { ... }
 *     roneld_reset(&tracker);               // before the next clip
 *
 * Conventions: pixel coordinates with the origin at the centre of the top-left
 * map pixel, x to the right (columns), y downwards (rows); the lanes of
 * roneld_process() in image pixels when the maps descriptor says how the
 * maps lie in the image (its map-to-image fields). Confidences are
 * normalised to [0, 1] whatever the input type. Every function that can fail
 * returns a roneld_status_t, and its comment lists the codes; on an error
 * nothing that the caller passed in has been changed: not the output structs,
 * not the tracker's state (only its per-frame scratch, which holds nothing
 * between frames). The functions that cannot fail return their value:
 * roneld_status_str(), roneld_tracker_track_count() (0 for a bad tracker) and,
 * in roneld_stages.h, the Hesse conversions, the lane distance and the merge
 * share.
 *
 * Thread-safety: no global mutable state. Distinct trackers may be used from
 * distinct threads; one tracker must not be used by two threads at once.
 */
#ifndef RONELD_H
#define RONELD_H

#include <stddef.h>
#include <stdint.h>

#include "roneld_limits.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RONELD_VERSION_MAJOR 0
#define RONELD_VERSION_MINOR 1
#define RONELD_VERSION_PATCH 0

/* ------------------------------------------------------------------------ */
/* Status codes                                                             */
/* ------------------------------------------------------------------------ */

/* 0 is success; every error is negative. */
typedef enum roneld_status_e {
    RONELD_OK = 0,
    RONELD_ERR_NULL = -1,      /* a required pointer argument is NULL */
    RONELD_ERR_CONFIG = -2,    /* a config field is outside its documented range */
    RONELD_ERR_MAP_COUNT = -3, /* K is 0 or above RONELD_MAX_MAPS, or map index >= K */
    RONELD_ERR_MAP_SIZE = -4,  /* width or height is 0 or above its compile-time limit */
    RONELD_ERR_STRIDE = -5,    /* strides reach outside the buffer, or overflow */
    RONELD_ERR_DTYPE = -6,     /* unknown element type */
    RONELD_ERR_MAP_VALUE = -7, /* a float map value is NaN, infinite or outside [0, 1] */
    RONELD_ERR_GEOMETRY = -8,  /* map size differs from the clip's; call roneld_reset */
    RONELD_ERR_STATE = -9,     /* tracker not initialised, or its memory was overwritten */
    RONELD_ERR_BUFFER = -10,   /* output buffer too small (required size is reported) */
    RONELD_ERR_ARG = -11       /* another argument is out of range (see the function) */
} roneld_status_t;

/* A short English description of a status code (static storage, never NULL). */
const char *roneld_status_str(roneld_status_t status);

/* ------------------------------------------------------------------------ */
/* Input: K probability maps read in place through strides                  */
/* ------------------------------------------------------------------------ */

typedef enum roneld_dtype_e {
    RONELD_DTYPE_U8 = 0, /* uint8_t, 0..255 (the models' PNG outputs) */
    RONELD_DTYPE_F32 = 1 /* float, probability in [0, 1] */
} roneld_dtype_t;

/*
 * Describes K maps of H x W elements. Element (k, row, col) is read at
 * data[k * map_stride + row * row_stride + col * col_stride] (strides in
 * elements, not bytes), so a CHW tensor (map_stride = H*W, row_stride = W,
 * col_stride = 1) and an HWC tensor (map_stride = 1, row_stride = W*K,
 * col_stride = K) are both used without a copy. `length` is the number of
 * elements readable from `data`; every element the strides can address must
 * lie inside it.
 *
 * Map to image: networks produce their maps at a fraction of the image size.
 * The four map-to-image fields say where a map pixel lies in the image,
 *     x_img = scale_x * x + offset_x,  y_img = scale_y * y + offset_y
 * (pixel centres, as everywhere), and roneld_process() reports its lanes in
 * image pixels; the tracking itself runs in map pixels (docs/ALGORITHM.md 1).
 * A map of an image downsampled f times by area averaging (or by any resize
 * that keeps pixel centres aligned) has scale f and offset (f - 1) / 2. A
 * scale of 0 means 1, so a zero-initialised descriptor and roneld_maps_chw()
 * / roneld_maps_hwc() (which set all four to 0) report map pixels.
 */
#define RONELD_MAP_SCALE_MIN  (1.0f / 64.0f) /* smallest scale other than 0 */
#define RONELD_MAP_SCALE_MAX  64.0f          /* largest scale: 64 image px per map px */
#define RONELD_MAP_OFFSET_MAX 262144.0f      /* largest |offset|, px: 64 x 4096 */

typedef struct roneld_maps_s {
    const void *data;     /* element (0, 0, 0); uint8_t or float, see dtype */
    size_t length;        /* elements readable from data */
    roneld_dtype_t dtype; /* element type */
    uint32_t count;       /* K, number of maps: 1..RONELD_MAX_MAPS */
    uint32_t height;      /* H, rows: 1..RONELD_MAX_HEIGHT */
    uint32_t width;       /* W, columns: 1..RONELD_MAX_WIDTH */
    size_t map_stride;    /* elements between maps */
    size_t row_stride;    /* elements between rows */
    size_t col_stride;    /* elements between columns */
    float scale_x;        /* image px per map column: 0 (means 1) or RONELD_MAP_SCALE_MIN.. */
                          /* RONELD_MAP_SCALE_MAX; 0 */
    float scale_y;        /* image px per map row, as scale_x; 0 */
    float offset_x;       /* image x of map column 0, px, in [-RONELD_MAP_OFFSET_MAX, */
                          /* RONELD_MAP_OFFSET_MAX]; 0 */
    float offset_y;       /* image y of map row 0, px, as offset_x; 0 */
} roneld_maps_t;

/*
 * Fill `maps` for a contiguous CHW (maps, rows, columns) or HWC (rows,
 * columns, maps) buffer of count*height*width elements, map-to-image fields
 * 0 (image = map; set them afterwards for smaller maps). Only fills the
 * struct; roneld_process() validates it.
 * Returns RONELD_OK or RONELD_ERR_NULL.
 */
roneld_status_t roneld_maps_chw(roneld_maps_t *maps, roneld_dtype_t dtype, const void *data,
                                uint32_t count, uint32_t height, uint32_t width);
roneld_status_t roneld_maps_hwc(roneld_maps_t *maps, roneld_dtype_t dtype, const void *data,
                                uint32_t count, uint32_t height, uint32_t width);

/*
 * Check a map descriptor without reading the map values: K, H and W within
 * limits, a known dtype, strides that stay inside `length` without overflow,
 * map-to-image scales and offsets in their ranges (finite).
 * Returns RONELD_OK, RONELD_ERR_NULL, RONELD_ERR_MAP_COUNT, RONELD_ERR_MAP_SIZE,
 * RONELD_ERR_DTYPE, RONELD_ERR_STRIDE or RONELD_ERR_ARG (a scale or offset
 * out of range or not finite).
 */
roneld_status_t roneld_maps_check(const roneld_maps_t *maps);

/* ------------------------------------------------------------------------ */
/* Configuration                                                            */
/* ------------------------------------------------------------------------ */

typedef enum roneld_preset_e {
    RONELD_PRESET_RONELDV2 = 0, /* sigma fit, k-sigma matching, EWMA weights, merging */
    RONELD_PRESET_RONELD = 1,   /* confidence fit, W/200 matching, linear weights */
    RONELD_PRESET_ROBUST = 2    /* RONELDv2 and the project's fixes (docs/ALGORITHM.md 7) */
} roneld_preset_t;

typedef enum roneld_weighting_e {
    RONELD_WEIGHTING_EWMA = 0,  /* RONELDv2: W = alpha*w + (1-alpha)*W_prev (spec 2.7) */
    RONELD_WEIGHTING_LINEAR = 1 /* RONELD: W = W_prev + w; unseen lanes divided by e */
} roneld_weighting_t;

/* Value of an ego map index that means "no map gets the ego factor". */
#define RONELD_NO_MAP 255U

/*
 * Tracker settings. Fill with roneld_config_default(), then change fields.
 * Flags are 0 or 1. Defaults are those of the preset (RONELDv2 shown).
 */
typedef struct roneld_config_s {
    float alpha;              /* EWMA smoothing, (0, 1]; 0.5 (spec 2.7) */
    float match_sigma;        /* k of k-sigma matching, [0, 100] sigmas; 2 (spec 2.6) */
    float match_width_ratio;  /* RONELD match distance, share of W, (0, 1]; 1/200 */
    float center_ratio;       /* camera centre line at the bottom row, share of W, [0, 1]; 0.5 */
    float lane_ratio;         /* horizon height, share of H from the bottom, [0, 1); 0 (CULane) */
    float weight_floor;       /* tracks below this weight are dropped, (0, 1]; e^-10 (spec 2.9) */
    float ego_psi;            /* weight factor of the ego maps, [1, 1000]; e^2 (spec 2.7) */
    float search_limit_ratio; /* variance walk limit, share of W, (0, 1]; 1/32 (spec 2.5) */
    float merge_gate;         /* merge only matches within merge_gate * sigma of the */
                              /* detection, [0, 100] sigmas; 0: every match (spec 2.8), */
                              /* docs/ALGORITHM.md 7.5; 0 */
    uint8_t weighting;        /* roneld_weighting_t; EWMA */
    uint8_t use_variance;     /* 1: hill-climb points, fit with c/s^2 (spec 2.5); 1 */
    uint8_t use_subpixel;     /* 1: sub-pixel peak along the normal (spec 2.5 decision); 1 */
    uint8_t use_sigma_match;  /* 1: match if D <= match_sigma*sigma; 0: D < ratio*W; 1 */
    uint8_t use_merge;        /* 1: merge matched lanes' (r, theta) (spec 2.8); 1 */
    uint8_t ego_left_map;     /* index of the ego-left map, or RONELD_NO_MAP; 1 */
    uint8_t ego_right_map;    /* index of the ego-right map, or RONELD_NO_MAP; 2 */
    uint8_t cache_capacity;   /* tracked lanes kept, 1..RONELD_MAX_TRACKS; RONELD_MAX_TRACKS */
    uint8_t use_row_walk;     /* 1: variance walk along rows (option, docs/ALGORITHM.md 2.5); */
                              /* 0: along the normal, the paper's method; 0 */
    /* The robust preset's fixes (docs/ALGORITHM.md 7); 0 in the papers' presets. */
    uint8_t use_own_top;         /* 1: a straight ego lane is drawn up to its own top point, */
                                 /* not the higher of the two lanes' tops (spec 2.12); 0 */
    uint8_t use_bias_correction; /* 1: ego selection compares EWMA weights divided by */
                                 /* 1 - (1 - alpha)^n, n the frames a track was seen; 0 */
    uint8_t coast_limit;         /* 0: an unseen track stays selectable (the papers); N in */
                                 /* 1..255: not once unseen for N frames (1: seen only); 0 */
    uint8_t absent_points;       /* 0: a selected ego lane is always drawn (the papers); N in */
                                 /* 1..255: an ego lane not seen this frame is not drawn */
                                 /* when its side shows fewer than N points (maps: the ego */
                                 /* map's n_points; lanes: the side's ego lane), */
                                 /* docs/ALGORITHM.md 7.6; 0 */
} roneld_config_t;

/*
 * Fill `cfg` with the documented defaults of a preset.
 * Returns RONELD_OK, RONELD_ERR_NULL, or RONELD_ERR_CONFIG (unknown preset).
 */
roneld_status_t roneld_config_default(roneld_config_t *cfg, roneld_preset_t preset);

/*
 * Check every field of `cfg` against its documented range.
 * Returns RONELD_OK, RONELD_ERR_NULL or RONELD_ERR_CONFIG.
 */
roneld_status_t roneld_config_check(const roneld_config_t *cfg);

/* ------------------------------------------------------------------------ */
/* Results                                                                  */
/* ------------------------------------------------------------------------ */

/* One lane point. */
typedef struct roneld_point_s {
    float x;          /* column, px */
    float y;          /* row, px */
    float confidence; /* map value at the point, [0, 1] */
    float sigma;      /* ridge standard deviation along the normal, px (spec 2.5) */
} roneld_point_t;

/* A lane as reported to the caller. */
typedef struct roneld_lane_s {
    float r;           /* Hesse normal form x*cos(theta) + y*sin(theta) = r: r in px (signed) */
    float theta;       /* rad, in (-pi/2, pi/2) */
    float a;           /* the same line as x = a*y + b: px per row */
    float b;           /* px */
    float top_y;       /* drawn extent: top row (px, fractional), <= bottom_y */
    float bottom_y;    /* drawn extent: bottom row (px): H - 1 for a straight lane of a */
                       /* result; else (drawn_as_curve, roneld_lane_build(), */
                       /* roneld_tracker_track()) the row of the lane's bottom point */
    float sigma;       /* lane standard deviation (RMS of point sigmas), px */
    float confidence;  /* RMS of point confidences, [0, 1] */
    float weight;      /* tracking weight (spec 2.7), >= 0 */
    uint32_t track_id; /* stable while the same lane is tracked; >= 1 */
    uint32_t frames_tracked; /* frames in which the track was detected (saturates) */
    uint8_t present;         /* 1 if this lane exists; other fields are 0 otherwise */
    uint8_t is_curve;        /* curve flag of the lane (spec 2.3) */
    uint8_t drawn_as_curve;  /* 1: polyline is the interpolating curve (spec 2.12) */
    uint8_t seen;            /* 1: detected in this frame; 0: carried from earlier ones */
    uint8_t map_index;       /* map the latest detection came from, 0..K-1 */
    uint8_t n_points;        /* points[0 .. n_points-1] valid, ordered top to bottom */
    int8_t slot;             /* place relative to the ego lanes: -1 ego-left, -2 the next */
                             /* lane to its left, ...; +1 ego-right, +2, ...; 0 not present */
    uint8_t reserved_;
    roneld_point_t points[RONELD_MAX_POINTS];
} roneld_lane_t;

typedef enum roneld_side_e { RONELD_SIDE_LEFT = 0, RONELD_SIDE_RIGHT = 1 } roneld_side_t;

/* Output of one frame. */
typedef struct roneld_result_s {
    roneld_lane_t lanes[2]; /* [RONELD_SIDE_LEFT], [RONELD_SIDE_RIGHT] */
    uint32_t frame;         /* frame number since init/reset, first frame 1 */
    float threshold;        /* confidence threshold of this frame, [0, 1] (spec 2.1) */
    uint8_t curve_mode;     /* tracker curve mode after this frame (spec 2.11) */
    uint8_t n_detected;     /* lanes built from this frame's maps, 0..K */
    uint8_t n_tracked;      /* lanes in the cache after this frame */
    uint8_t reserved_;
    uint8_t n_points[RONELD_MAX_MAPS]; /* points extracted per map, before outlier removal */
    /* Every lane drawn this frame, ordered left to right at the bottom row
     * (docs/ALGORITHM.md, "Every tracked lane out"); the ego lanes are among
     * them with the same fields as lanes[] (slot -1 and +1). */
    uint8_t n_lanes; /* all_lanes[0 .. n_lanes-1] valid, 0..RONELD_MAX_OUTPUT_LANES */
    uint8_t reserved2_[3];
    roneld_lane_t all_lanes[RONELD_MAX_OUTPUT_LANES];
} roneld_result_t;

/* ------------------------------------------------------------------------ */
/* The tracker                                                              */
/* ------------------------------------------------------------------------ */

/*
 * A lane point as stored in the cache: 8 bytes (positions in 1/16 px,
 * confidence in 1/65535, sigma in 1/256 px), so that 32 tracked lanes fit in
 * about 6 KiB. Quantisation error: 1/32 px, 1e-5, 1/512 px.
 * Internal: read lanes through roneld_tracker_track() instead.
 */
typedef struct roneld_qpoint_s {
    uint16_t x_q4;
    uint16_t y_q4;
    uint16_t conf_q16;
    uint16_t sigma_q8;
} roneld_qpoint_t;

/* A tracked lane (internal; read through roneld_tracker_track()). */
typedef struct roneld_track_s {
    float r, theta;  /* Hesse form of the track line */
    float sigma;     /* px */
    float weight;    /* tracking weight; for a detection: its frame weight w_f */
    uint32_t id;     /* track id */
    uint16_t frames; /* frames detected, saturating */
    uint8_t n;       /* points */
    uint8_t map;     /* map index of the latest detection */
    uint8_t curve;   /* curve flag */
    uint8_t seen;    /* detected in the latest frame */
    uint8_t unseen;  /* frames since the latest detection, saturating at 255 */
    uint8_t reserved_;
    roneld_qpoint_t pts[RONELD_MAX_POINTS];
} roneld_track_t;

/* Per-frame scratch for building one lane (internal). */
typedef struct roneld_work_s {
    float x[RONELD_MAX_POINTS];
    float y[RONELD_MAX_POINTS];
    float c[RONELD_MAX_POINTS];
    float s[RONELD_MAX_POINTS];
} roneld_work_t;

/* Frames of curve counts kept for the curve-mode vote (spec 2.11). */
#define RONELD_CURVE_HISTORY 10U

/*
 * The whole tracker state: the caller owns it (static or on its own stack)
 * and never touches its fields; sizeof(roneld_tracker_t) is all the memory
 * the tracker uses.
 */
typedef struct roneld_tracker_s {
    uint32_t magic_;     /* set by roneld_init */
    roneld_config_t cfg; /* copy of the configuration */
    uint32_t frame;      /* frames processed since init/reset */
    uint32_t next_id;    /* next track id */
    uint16_t width;      /* geometry of the current clip, 0 before its first frame */
    uint16_t height;
    uint8_t curve_mode;
    uint8_t curve_pos;
    uint8_t n_tracks;
    uint8_t n_dets;
    uint8_t curve_hist[RONELD_CURVE_HISTORY];
    uint8_t reserved_[2];
    roneld_track_t tracks[RONELD_MAX_TRACKS]; /* the lane cache, oldest first */
    /* Per-frame scratch from here to the end (not state: nothing in it is read
     * before it is written within a frame, and a rejected frame may leave it
     * changed). Kept in the struct so the stack stays small. */
    roneld_track_t dets[RONELD_MAX_DETS]; /* this frame's detections */
    roneld_work_t work;                   /* scratch for one lane */
    float det_dist[RONELD_MAX_DETS];      /* distance to the matched slot, px */
    int8_t det_match[RONELD_MAX_DETS];    /* matched cache slot per detection, -1: new */
    uint8_t rowmax[RONELD_MAX_MAPS][RONELD_ROWMAX_LEN]; /* per row-pair maxima (8-bit scale) */
} roneld_tracker_t;

/*
 * Initialise a tracker with a copy of `cfg` (which the caller may then
 * discard). The tracker starts empty, as after roneld_reset().
 * Returns RONELD_OK, RONELD_ERR_NULL or RONELD_ERR_CONFIG; on an error the
 * tracker is left uninitialised (or as it was).
 */
roneld_status_t roneld_init(roneld_tracker_t *tracker, const roneld_config_t *cfg);

/*
 * Forget every tracked lane, the curve mode and the clip geometry; keep the
 * configuration. Call it between clips.
 * Returns RONELD_OK, RONELD_ERR_NULL or RONELD_ERR_STATE.
 */
roneld_status_t roneld_reset(roneld_tracker_t *tracker);

/*
 * Process one frame: detect lanes in `maps`, track them, select the ego lanes.
 * `result` receives the ego-left and ego-right lane (each present or not) and
 * the curve mode. Maps must keep one size within a clip. Its lanes are in
 * image pixels by the descriptor's map-to-image fields: points, extent, line
 * (a, b and the Hesse form of the image line), and the sigmas (lane and
 * points) times scale_x, as horizontal image px; the cache stays in map
 * pixels (roneld_tracker_track()).
 * Returns RONELD_OK, RONELD_ERR_NULL, RONELD_ERR_STATE, RONELD_ERR_MAP_COUNT,
 * RONELD_ERR_MAP_SIZE, RONELD_ERR_DTYPE, RONELD_ERR_STRIDE, RONELD_ERR_ARG
 * (map-to-image field), RONELD_ERR_MAP_VALUE or RONELD_ERR_GEOMETRY. On an
 * error the tracker state and `result` are unchanged (its per-frame scratch
 * may not be).
 */
roneld_status_t roneld_process(roneld_tracker_t *tracker, const roneld_maps_t *maps,
                               roneld_result_t *result);

/* Number of lanes in the cache (0..cache_capacity), or 0 for a bad tracker. */
uint32_t roneld_tracker_track_count(const roneld_tracker_t *tracker);

/*
 * Copy cache entry `index` (0 = oldest) into `lane` (extent = the lane's own
 * points, drawn_as_curve = 0), in map pixels: the cache keeps no
 * map-to-image transform.
 * Returns RONELD_OK, RONELD_ERR_NULL, RONELD_ERR_STATE or RONELD_ERR_ARG
 * (index >= roneld_tracker_track_count()).
 */
roneld_status_t roneld_tracker_track(const roneld_tracker_t *tracker, uint32_t index,
                                     roneld_lane_t *lane);

/* ------------------------------------------------------------------------ */
/* Drawing a lane                                                           */
/* ------------------------------------------------------------------------ */

/* Default row step of roneld_lane_polyline(): RONELD sampled curves every 5 rows. */
#define RONELD_POLYLINE_ROW_STEP 5.0f

/* Points that a polyline of `height` rows at `row_step` can need (upper bound);
 * for a lane in image pixels (maps with map-to-image fields) `height` is
 * scale_y * H + 1 (the 1 covers the rounding of the offset). */
#define RONELD_POLYLINE_MAX(height, row_step) ((size_t)((float)(height) / (row_step)) + 2U)

/*
 * Sample the drawn lane into `xy` (x0, y0, x1, y1, ...; the lane's pixels) from the
 * bottom of its extent upwards: a straight lane is its line over
 * [top_y, bottom_y]; a lane with drawn_as_curve is the monotone cubic
 * (PCHIP) curve through its points between its own top and bottom points.
 * Rows are sampled every `row_step` rows (0 for RONELD_POLYLINE_ROW_STEP),
 * both ends included. x is not clipped to the image.
 * `capacity` is the number of points (pairs) `xy` holds; `count` receives the
 * number written, or the number needed when it returns RONELD_ERR_BUFFER.
 * Returns RONELD_OK, RONELD_ERR_NULL, RONELD_ERR_ARG (lane not present,
 * row_step negative or not finite, or an inconsistent lane), RONELD_ERR_BUFFER.
 */
roneld_status_t roneld_lane_polyline(const roneld_lane_t *lane, float row_step, float *xy,
                                     size_t capacity, size_t *count);

/* ------------------------------------------------------------------------ */
/* Lanes in: tracking for detectors that output lanes as points             */
/* ------------------------------------------------------------------------ */

/* Slot hint of a detected lane: CULane's order (SCNN's maps, UFLD's lanes,
 * the order of CULane's files), or unknown. */
#define RONELD_SLOT_UNKNOWN   (-1)
#define RONELD_SLOT_FAR_LEFT  0
#define RONELD_SLOT_EGO_LEFT  1
#define RONELD_SLOT_EGO_RIGHT 2
#define RONELD_SLOT_FAR_RIGHT 3

/* Largest frame side of roneld_process_lanes(), px (cache points are 1/16 px
 * in 16 bits). Costs no memory. */
#define RONELD_MAX_FRAME_SIDE 4095U

/* Largest per-point sigma a caller may give, px (cache sigmas are 1/256 px in
 * 16 bits). */
#define RONELD_MAX_POINT_SIGMA 255.0f

/*
 * One detected lane, read in place (nothing is copied beyond the
 * RONELD_MAX_POINTS points the tracker keeps).
 */
typedef struct roneld_lane_in_s {
    const float *xy;         /* n_points (x, y) pairs, px of the W x H frame, inside */
                             /* [0, W-1] x [0, H-1], rows y strictly increasing (top first) */
    const float *confidence; /* n_points values in (0, 1], or NULL: every point 1 */
    const float *sigma;      /* n_points values in (0, RONELD_MAX_POINT_SIGMA] px along the */
                             /* lane's normal, or NULL: the tracker decides (docs/ALGORITHM.md) */
    uint32_t n_points;       /* 1..RONELD_MAX_INPUT_POINTS */
    int32_t slot;            /* RONELD_SLOT_UNKNOWN or RONELD_SLOT_FAR_LEFT..FAR_RIGHT; */
                             /* two lanes of one frame cannot share a slot */
} roneld_lane_in_t;

/*
 * Process one frame of a lane-output detector (UFLD, LaneATT, CLRNet, ...):
 * the same tracker as roneld_process(), fed with `count` detected lanes of a
 * `width` x `height` frame instead of maps. Lanes with 3 points or fewer are
 * ignored, as with maps; `count` 0 is a frame in which nothing was detected
 * (the tracked lanes coast). Frames must keep one size within a clip, and
 * one clip must not mix this entry with roneld_process() unless the map and
 * the frame have the same size.
 * Returns RONELD_OK, RONELD_ERR_NULL, RONELD_ERR_STATE, RONELD_ERR_MAP_SIZE
 * (width or height 0 or above RONELD_MAX_FRAME_SIDE), RONELD_ERR_GEOMETRY
 * (size differs from the clip's) or RONELD_ERR_ARG (count above
 * RONELD_MAX_INPUT_LANES; a lane with 0 or more than RONELD_MAX_INPUT_POINTS
 * points; a value not finite; a point outside the frame; rows not strictly
 * increasing; a confidence or sigma out of range; a bad or repeated slot).
 * Everything is checked before anything changes: on an error the tracker
 * state and `result` are unchanged.
 */
roneld_status_t roneld_process_lanes(roneld_tracker_t *tracker, const roneld_lane_in_t *lanes,
                                     uint32_t count, uint32_t width, uint32_t height,
                                     roneld_result_t *result);

#ifdef __cplusplus
}
#endif

#endif /* RONELD_H */
