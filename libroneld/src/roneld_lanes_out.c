/*
 * roneld_lanes_out.c - every tracked lane out: after the ego lanes are drawn
 * (spec 2.12), the result also lists every lane the tracker draws this
 * frame, left to right at the bottom row, each with its slot relative to the
 * ego lanes. Which tracks are reported (docs/ALGORITHM.md, "Every tracked
 * lane out"): the drawn ego lanes always; other tracks only if detected within the
 * last RONELD_REPORT_COAST_FRAMES frames (stale tracks dropped), weighing at
 * least RONELD_REPORT_WEIGHT_SHARE of the heavier ego lane (established
 * lanes, not a frame's false detection), not lying between an ego lane and
 * the centre line, and not within RONELD_REPORT_DUP_RATIO W of a heavier
 * reported lane (one marking, one lane); at most RONELD_MAX_OUTPUT_LANES,
 * the heaviest first.
 */
#include <string.h>

#include "roneld_internal.h"

/* A reported lane before it is written: cache slot and bottom-row x. */
typedef struct lanes_out_pick_s {
    int slot_index; /* cache slot */
    int side;       /* -1 ego-left, +1 ego-right, 0 another lane */
    float x_bottom; /* px at row H - 1 */
} lanes_out_pick_t;

static float lanes_out_x_bottom(const roneld_track_t *tr, float height)
{
    float a;
    float b;
    roneld_track_line(tr, &a, &b);
    return a * (height - 1.0f) + b;
}

/* 1 if track j is within the duplicate distance of a lane already picked. */
static int lanes_out_is_duplicate(const roneld_tracker_t *t, const lanes_out_pick_t *picks,
                                  uint32_t n_picks, uint32_t j, float height, float width)
{
    float a;
    float b;
    roneld_track_line(&t->tracks[j], &a, &b);
    for (uint32_t p = 0U; p < n_picks; ++p) {
        float pa;
        float pb;
        roneld_track_line(&t->tracks[picks[p].slot_index], &pa, &pb);
        if (roneld_lane_distance_f32(a, b, pa, pb, height) < RONELD_REPORT_DUP_RATIO * width) {
            return 1;
        }
    }
    return 0;
}

/* The reference weight: the heavier ego lane, or the heaviest track. */
static float lanes_out_ref_weight(const roneld_tracker_t *t, int left, int right)
{
    float ref = 0.0f;
    for (uint32_t j = 0U; j < t->n_tracks; ++j) {
        int ego_track = (int)j == left || (int)j == right;
        if ((ego_track || (left < 0 && right < 0)) && t->tracks[j].weight > ref) {
            ref = t->tracks[j].weight;
        }
    }
    return ref;
}

/* The heaviest track not yet taken that may be reported (ties: the older
 * track), or -1. */
static int lanes_out_heaviest(const roneld_tracker_t *t, const uint8_t *taken, int left, int right,
                              float min_weight)
{
    int best = -1;
    for (uint32_t j = 0U; j < t->n_tracks; ++j) {
        const roneld_track_t *tr = &t->tracks[j];
        if (taken[j] || (int)j == left || (int)j == right || tr->n == 0U ||
            tr->unseen > RONELD_REPORT_COAST_FRAMES || tr->weight < min_weight) {
            continue;
        }
        if (best < 0 || tr->weight > t->tracks[best].weight) {
            best = (int)j;
        }
    }
    return best;
}

/* Choose the reported tracks (the drawn ego lanes first, then by weight); a
 * selected ego lane that is not drawn (lane-absent decision) still bounds the
 * others and sets the reference weight. */
static uint32_t lanes_out_choose(const roneld_tracker_t *t, float height, float width, int left,
                                 int right, const roneld_result_t *result, lanes_out_pick_t *picks)
{
    uint32_t n = 0U;
    const int ego[2] = {left, right}; /* [RONELD_SIDE_LEFT], [RONELD_SIDE_RIGHT] */
    const int side[2] = {-1, 1};      /* their picks' side */
    float lim[2];                     /* the ego lanes' bottom x, or the centre line */
    for (uint32_t s = 0U; s < 2U; ++s) {
        lim[s] = t->cfg.center_ratio * width;
        if (ego[s] >= 0) {
            lim[s] = lanes_out_x_bottom(&t->tracks[ego[s]], height);
            if (result->lanes[s].present) {
                picks[n].slot_index = ego[s];
                picks[n].side = side[s];
                picks[n].x_bottom = lim[s];
                ++n;
            }
        }
    }
    float min_weight = RONELD_REPORT_WEIGHT_SHARE * lanes_out_ref_weight(t, left, right);
    uint8_t taken[RONELD_MAX_TRACKS] = {0};
    while (n < RONELD_MAX_OUTPUT_LANES) {
        int best = lanes_out_heaviest(t, taken, left, right, min_weight);
        if (best < 0) {
            break;
        }
        taken[best] = 1U;
        float xb = lanes_out_x_bottom(&t->tracks[best], height);
        if (!(xb < lim[RONELD_SIDE_LEFT]) && !(xb > lim[RONELD_SIDE_RIGHT])) {
            continue; /* between the ego lanes (or an ego lane and the centre line) */
        }
        if (lanes_out_is_duplicate(t, picks, n, (uint32_t)best, height, width)) {
            continue;
        }
        picks[n].slot_index = best;
        picks[n].side = 0;
        picks[n].x_bottom = xb;
        ++n;
    }
    return n;
}

/* Sort the picks left to right at the bottom row (insertion sort, stable) and
 * number them outwards from the centre line, the ego lanes being -1 and +1. */
static void lanes_out_order(lanes_out_pick_t *picks, uint32_t n, float centre, int8_t *slot)
{
    for (uint32_t i = 1U; i < n; ++i) {
        lanes_out_pick_t p = picks[i];
        uint32_t j = i;
        while (j > 0U && picks[j - 1U].x_bottom > p.x_bottom) {
            picks[j] = picks[j - 1U];
            --j;
        }
        picks[j] = p;
    }
    int first_right = (int)n;
    for (uint32_t i = 0U; i < n; ++i) {
        int is_right = picks[i].side > 0 || (picks[i].side == 0 && picks[i].x_bottom > centre);
        if (is_right) {
            first_right = (int)i;
            break;
        }
    }
    for (int i = 0; i < (int)n; ++i) {
        slot[i] = (int8_t)(i < first_right ? i - first_right : i - first_right + 1);
    }
}

void roneld_output_all_lanes(const roneld_tracker_t *t, float height, float width, int left,
                             int right, roneld_result_t *result)
{
    lanes_out_pick_t picks[RONELD_MAX_OUTPUT_LANES];
    int8_t slot[RONELD_MAX_OUTPUT_LANES];
    uint32_t n = lanes_out_choose(t, height, width, left, right, result, picks);
    lanes_out_order(picks, n, t->cfg.center_ratio * width, slot);
    float top = roneld_output_horizon_unchecked(&t->cfg, height);
    for (uint32_t i = 0U; i < n; ++i) {
        roneld_lane_t *lane = &result->all_lanes[i];
        if (picks[i].side != 0) {
            *lane = result->lanes[picks[i].side < 0 ? RONELD_SIDE_LEFT : RONELD_SIDE_RIGHT];
        } else {
            const roneld_track_t *tr = &t->tracks[picks[i].slot_index];
            roneld_track_export(tr, lane);
            /* a curve in curve mode (spec 2.12), else straight from the bottom
             * row up to its own top point */
            lane->drawn_as_curve = (t->curve_mode && tr->n >= RONELD_CURVE_DRAW_MIN) ? 1U : 0U;
            if (!lane->drawn_as_curve) {
                lane->top_y = lane->top_y < top ? lane->top_y : top;
                lane->bottom_y = height - 1.0f;
            }
        }
        lane->slot = slot[i];
    }
    (void)memset(&result->all_lanes[n], 0, (RONELD_MAX_OUTPUT_LANES - n) * sizeof(roneld_lane_t));
    result->lanes[RONELD_SIDE_LEFT].slot = result->lanes[RONELD_SIDE_LEFT].present ? -1 : 0;
    result->lanes[RONELD_SIDE_RIGHT].slot = result->lanes[RONELD_SIDE_RIGHT].present ? 1 : 0;
    result->n_lanes = (uint8_t)n;
    result->reserved2_[0] = 0U;
    result->reserved2_[1] = 0U;
    result->reserved2_[2] = 0U;
}
