/*
 * synth_lanes.h - a deterministic lane-output frame for the lanes-in cost
 * checks (firmware/cost_main.c on the Cortex-M targets, tools/bench/
 * bench_lanes_in.c on the host): SYNTH_LANES lanes of SYNTH_LANE_POINTS
 * points each in a CULane image, as a .lines.txt frame gives them, meeting
 * at the horizon, with a few pixels of jitter and no confidences or sigmas.
 */
#ifndef SYNTH_LANES_H
#define SYNTH_LANES_H

#include <stdint.h>

#include "roneld.h"

#define SYNTH_LANES        4U
#define SYNTH_LANE_POINTS  30U
#define SYNTH_LANE_FRAME_W 1640U /* the CULane image */
#define SYNTH_LANE_FRAME_H 590U

/* Point storage of one frame: x, y pairs per lane. */
typedef float synth_lanes_xy_t[SYNTH_LANES][2U * SYNTH_LANE_POINTS];

/*
 * Fill `xy` and `lanes` (SYNTH_LANES entries, pointing into `xy`) with frame
 * `frame` of the sequence: every lane's bottom moved right by `shift` px.
 * Same arguments, same values.
 */
void synth_lanes_frame(synth_lanes_xy_t xy, roneld_lane_in_t *lanes, uint32_t frame, float shift);

#endif /* SYNTH_LANES_H */
