/*
 * main.c - processes one synthetic frame with libroneld and prints what it found.
 *
 * Two straight ego-lane lines are drawn into maps 1 and 2 (of 4) as 3 px ridges; the tracker
 * must return RONELD_OK and both ego lanes. The output lines are read by
 * tools/cmake_check.sh: "sizeof_tracker N" (the memory budget this build sees, which follows
 * the limits the library was built with), "left x_bottom" and "right x_bottom" in map px.
 * Exit status 0 when both lanes were found where they were drawn, 1 otherwise.
 */
#include <stdio.h>
#include <string.h>

#include "roneld.h"

#define MAP_COUNT 4U
#define MAP_H     176U
#define MAP_W     488U

static uint8_t maps_data[MAP_COUNT * MAP_H * MAP_W];
static roneld_tracker_t tracker;

/* x of the line drawn in `map` at row `y`: both lines converge towards the top. */
static float consumer_line_x(uint32_t map, uint32_t y)
{
    const float bottom = (map == 1U) ? 140.0f : 340.0f;
    const float top = (map == 1U) ? 230.0f : 260.0f;
    const float t = (float)y / (float)(MAP_H - 1U);
    return top + (bottom - top) * t;
}

static void consumer_draw(void)
{
    uint32_t map;
    uint32_t y;
    memset(maps_data, 0, sizeof maps_data);
    for (map = 1U; map <= 2U; ++map) {
        for (y = MAP_H / 3U; y < MAP_H; ++y) {
            const int x = (int)(consumer_line_x(map, y) + 0.5f);
            int dx;
            for (dx = -1; dx <= 1; ++dx) {
                maps_data[(map * MAP_H + y) * MAP_W + (uint32_t)(x + dx)] = (dx == 0) ? 250U : 180U;
            }
        }
    }
}

int main(void)
{
    roneld_config_t cfg;
    roneld_maps_t maps;
    roneld_result_t res;
    roneld_status_t st;
    int ok = 1;
    uint32_t side;

    printf("sizeof_tracker %u\n", (unsigned)sizeof(roneld_tracker_t));
    consumer_draw();
    st = roneld_config_default(&cfg, RONELD_PRESET_RONELDV2);
    if (st == RONELD_OK) {
        st = roneld_init(&tracker, &cfg);
    }
    if (st == RONELD_OK) {
        st = roneld_maps_chw(&maps, RONELD_DTYPE_U8, maps_data, MAP_COUNT, MAP_H, MAP_W);
    }
    if (st == RONELD_OK) {
        st = roneld_process(&tracker, &maps, &res);
    }
    printf("status %s\n", roneld_status_str(st));
    if (st != RONELD_OK) {
        return 1;
    }
    for (side = 0U; side < 2U; ++side) {
        const roneld_lane_t *lane = &res.lanes[side];
        const char *name = (side == (uint32_t)RONELD_SIDE_LEFT) ? "left" : "right";
        const float drawn = consumer_line_x(side + 1U, MAP_H - 1U);
        if (!lane->present) {
            printf("%s missing\n", name);
            ok = 0;
        } else {
            /* x = a * y + b at the bottom row */
            const float x = lane->a * (float)(MAP_H - 1U) + lane->b;
            printf("%s %.1f (drawn at %.1f)\n", name, (double)x, (double)drawn);
            if (x < drawn - 3.0f || x > drawn + 3.0f) {
                ok = 0;
            }
        }
    }
    return ok ? 0 : 1;
}
