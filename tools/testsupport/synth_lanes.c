/*
 * synth_lanes.c - the lane-output frame of synth_lanes.h: straight lanes from
 * fixed bottom points to the horizon at (820, 250), sampled every 10 rows
 * from row 299, each point jittered by -2..+2 px in a pattern of lane, point
 * and frame.
 */
#include "synth_lanes.h"

#define SYNTH_HORIZON_X   820.0f
#define SYNTH_HORIZON_Y   250.0f
#define SYNTH_FIRST_ROW   299.0f
#define SYNTH_ROW_STEP    10.0f
#define SYNTH_JITTER_SPAN 5U /* -2..+2 px */

void synth_lanes_frame(synth_lanes_xy_t xy, roneld_lane_in_t *lanes, uint32_t frame, float shift)
{
    /* bottom x of each lane, px */
    static const float bottoms[SYNTH_LANES] = {150.0f, 600.0f, 1040.0f, 1490.0f};
    const float rows = (float)SYNTH_LANE_FRAME_H - 1.0f - SYNTH_HORIZON_Y; /* 339 */
    for (uint32_t i = 0U; i < SYNTH_LANES; i++) {
        for (uint32_t j = 0U; j < SYNTH_LANE_POINTS; j++) {
            float y = SYNTH_FIRST_ROW + SYNTH_ROW_STEP * (float)j;
            float x = SYNTH_HORIZON_X +
                      (bottoms[i] + shift - SYNTH_HORIZON_X) * (y - SYNTH_HORIZON_Y) / rows;
            uint32_t jitter = (j * 7U + i * 3U + frame) % SYNTH_JITTER_SPAN;
            xy[i][2U * j] = x + (float)jitter - 2.0f;
            xy[i][2U * j + 1U] = y;
        }
        lanes[i].xy = xy[i];
        lanes[i].confidence = NULL;
        lanes[i].sigma = NULL;
        lanes[i].n_points = SYNTH_LANE_POINTS;
        lanes[i].slot = RONELD_SLOT_UNKNOWN;
    }
}
