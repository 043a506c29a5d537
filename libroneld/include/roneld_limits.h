/*
 * roneld_limits.h - compile-time limits of libroneld.
 *
 * Every limit sizes a fixed array inside roneld_tracker_t or roneld_result_t,
 * so sizeof(roneld_tracker_t) follows from these numbers and is the whole
 * memory the tracker needs (there is no heap). Override a limit with -D on
 * the compiler command line, or put the overrides in a header of your own
 * and build with -DRONELD_USER_CONFIG_FILE='"my_roneld_config.h"'.
 *
 * The legal range of each limit is given beside it and enforced with #error.
 * docs/EMBEDDED.md shows what each limit costs in bytes.
 */
#ifndef RONELD_LIMITS_H
#define RONELD_LIMITS_H

#ifdef RONELD_USER_CONFIG_FILE
#include RONELD_USER_CONFIG_FILE
#endif

/*
 * Maximum number of probability maps K per frame. Range 1..16.
 * Default 4: CULane-trained SCNN / ENet-SAD output four lane maps.
 * Cost: one detection slot (sizeof(roneld_track_t)) plus
 * ceil(RONELD_MAX_HEIGHT / 2) bytes of row maxima per map.
 */
#ifndef RONELD_MAX_MAPS
#define RONELD_MAX_MAPS 4U
#endif

/*
 * Maximum map width W in pixels. Range 1..4095 (lane point positions are
 * stored in 1/16 px in 16 bits). Costs no memory.
 */
#ifndef RONELD_MAX_WIDTH
#define RONELD_MAX_WIDTH 2048U
#endif

/*
 * Maximum map height H in rows. Range 1..4095. Default 384 covers CULane
 * (288 or 351 rows at the usual network output sizes) and TuSimple.
 * Cost: RONELD_MAX_MAPS * ceil(RONELD_MAX_HEIGHT / 2) bytes.
 */
#ifndef RONELD_MAX_HEIGHT
#define RONELD_MAX_HEIGHT 384U
#endif

/*
 * Maximum number of points per lane. Range 20..64. The point extraction
 * (spec section 2.2) scans with a stride of H/20 rows and skips one row after
 * each block, so it can never find more than 20 points in a map: 20 is the
 * smallest safe value and the default.
 */
#ifndef RONELD_MAX_POINTS
#define RONELD_MAX_POINTS 20U
#endif

/*
 * Capacity of the lane cache (tracked lanes kept across frames). Range 1..255.
 * Default 32 (spec section 2.9). The run-time capacity
 * (roneld_config_t.cache_capacity) may be set lower, never higher.
 */
#ifndef RONELD_MAX_TRACKS
#define RONELD_MAX_TRACKS 32U
#endif

#if (RONELD_MAX_MAPS < 1) || (RONELD_MAX_MAPS > 16)
#error "RONELD_MAX_MAPS must be in 1..16"
#endif
#if (RONELD_MAX_WIDTH < 1) || (RONELD_MAX_WIDTH > 4095)
#error "RONELD_MAX_WIDTH must be in 1..4095"
#endif
#if (RONELD_MAX_HEIGHT < 1) || (RONELD_MAX_HEIGHT > 4095)
#error "RONELD_MAX_HEIGHT must be in 1..4095"
#endif
#if (RONELD_MAX_POINTS < 20) || (RONELD_MAX_POINTS > 64)
#error "RONELD_MAX_POINTS must be in 20..64 (the extraction can find 20 points)"
#endif
#if (RONELD_MAX_TRACKS < 1) || (RONELD_MAX_TRACKS > 255)
#error "RONELD_MAX_TRACKS must be in 1..255"
#endif

/* Row maxima are kept per pair of rows (see docs/ALGORITHM.md, "Speed"). */
#define RONELD_ROWMAX_ROWS 2U
#define RONELD_ROWMAX_LEN  ((RONELD_MAX_HEIGHT + RONELD_ROWMAX_ROWS - 1U) / RONELD_ROWMAX_ROWS)

/*
 * Maximum number of detected lanes per frame given to roneld_process_lanes().
 * Range 1..16. Default 4: CULane's far-left, ego-left, ego-right, far-right.
 * The frame's detections share one array of max(RONELD_MAX_MAPS,
 * RONELD_MAX_INPUT_LANES) slots, so up to RONELD_MAX_MAPS it costs nothing;
 * every lane above it costs sizeof(roneld_track_t) + 5 bytes of state.
 */
#ifndef RONELD_MAX_INPUT_LANES
#define RONELD_MAX_INPUT_LANES 4U
#endif

/*
 * Maximum number of points per detected lane given to roneld_process_lanes().
 * Range 4..4096. Costs no memory (the lane is read in place; at most
 * RONELD_MAX_POINTS of its points, evenly spaced, are kept), only time.
 * Default 1024: more than any detector's row anchors (CULane files: <= 59,
 * TuSimple: <= 56, UFLD: 18 or 72).
 */
#ifndef RONELD_MAX_INPUT_POINTS
#define RONELD_MAX_INPUT_POINTS 1024U
#endif

/*
 * Maximum number of lanes reported per frame in roneld_result_t.all_lanes.
 * Range 2..32. Default 6 (CULane's four and two to spare). Cost:
 * sizeof(roneld_lane_t) each in the caller's roneld_result_t, none in the
 * tracker.
 */
#ifndef RONELD_MAX_OUTPUT_LANES
#define RONELD_MAX_OUTPUT_LANES 6U
#endif

#if (RONELD_MAX_INPUT_LANES < 1) || (RONELD_MAX_INPUT_LANES > 16)
#error "RONELD_MAX_INPUT_LANES must be in 1..16"
#endif
#if (RONELD_MAX_INPUT_POINTS < 4) || (RONELD_MAX_INPUT_POINTS > 4096)
#error "RONELD_MAX_INPUT_POINTS must be in 4..4096"
#endif
#if (RONELD_MAX_OUTPUT_LANES < 2) || (RONELD_MAX_OUTPUT_LANES > 32)
#error "RONELD_MAX_OUTPUT_LANES must be in 2..32"
#endif

/* Detections of one frame: one per map, or one per input lane. */
#if RONELD_MAX_INPUT_LANES > RONELD_MAX_MAPS
#define RONELD_MAX_DETS RONELD_MAX_INPUT_LANES
#else
#define RONELD_MAX_DETS RONELD_MAX_MAPS
#endif

#endif /* RONELD_LIMITS_H */
