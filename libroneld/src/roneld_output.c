/*
 * roneld_output.c - spec 2.12: the drawn extent of the selected lanes (from
 * the bottom row up to the higher of their top points, or the horizon; with
 * use_own_top each up to its own top point), the
 * curve drawing in curve mode, the lane-absent decision (absent_points:
 * a coasting ego lane over an empty side is not drawn), and sampling a
 * lane's drawn polyline for the caller (a straight line, or the monotone
 * cubic PCHIP curve through its points, as scipy.interpolate.PchipInterpolator
 * defines it). Last, the reported lanes go from map to image pixels (the
 * maps descriptor's scale and offset; PCHIP commutes with that transform, so
 * the polyline of an image lane is the image of the map lane's).
 */
#include <string.h>

#include "roneld_internal.h"

float roneld_output_horizon_unchecked(const roneld_config_t *cfg, float height)
{
    return height * (1.0f - cfg->lane_ratio);
}

/* The selected track of a side if it is drawn, else -1: with absent_points N,
 * an ego lane not seen in this frame is not drawn when its side shows fewer
 * than N points (docs/ALGORITHM.md 7.6); the track itself is kept. */
static int output_drawn(const roneld_tracker_t *t, int selected, uint8_t side_points)
{
    if (selected < 0 || t->cfg.absent_points == 0U) {
        return selected;
    }
    int coasting = t->tracks[selected].unseen != 0U;
    return coasting && side_points < t->cfg.absent_points ? -1 : selected;
}

void roneld_output_lanes(const roneld_tracker_t *t, float height, int left, int right,
                         const uint8_t *side_points, roneld_result_t *result)
{
    const float horizon = roneld_output_horizon_unchecked(&t->cfg, height);
    float top = horizon;
    float own_top[2] = {horizon, horizon};
    const int chosen[2] = {left, right}; /* [RONELD_SIDE_LEFT], [RONELD_SIDE_RIGHT] */
    int sel[2];
    for (uint32_t s = 0U; s < 2U; ++s) {
        sel[s] = output_drawn(t, chosen[s], side_points[s]);
        if (sel[s] >= 0) {
            float y = roneld_unq16(t->tracks[sel[s]].pts[0].y_q4, RONELD_Q_POS);
            own_top[s] = y < horizon ? y : horizon;
            top = y < top ? y : top;
        }
    }
    for (uint32_t s = 0U; s < 2U; ++s) {
        roneld_lane_t *lane = &result->lanes[s];
        if (sel[s] < 0) {
            (void)memset(lane, 0, sizeof(*lane)); /* absent: every byte 0 */
            continue;
        }
        const roneld_track_t *tr = &t->tracks[sel[s]];
        roneld_track_export(tr, lane);
        if (t->curve_mode && tr->n >= RONELD_CURVE_DRAW_MIN) {
            /* a curve between its own top and bottom points */
            lane->drawn_as_curve = 1U;
        } else {
            lane->drawn_as_curve = 0U;
            /* the shared top (spec 2.12), or with use_own_top the lane's own
             * (docs/ALGORITHM.md 7: the lane whose marking ends lower is not
             * drawn past it) */
            lane->top_y = t->cfg.use_own_top ? own_top[s] : top;
            lane->bottom_y = height - 1.0f;
        }
    }
}

void roneld_output_to_image(const roneld_maps_t *maps, roneld_result_t *result)
{
    const float sx = maps->scale_x == 0.0f ? 1.0f : maps->scale_x;
    const float sy = maps->scale_y == 0.0f ? 1.0f : maps->scale_y;
    const float ox = maps->offset_x;
    const float oy = maps->offset_y;
    if (sx == 1.0f && sy == 1.0f && ox == 0.0f && oy == 0.0f) {
        return; /* image = map: the lanes as the tracker drew them, bit for bit */
    }
    const float slope = sx / sy;
    for (uint32_t i = 0U; i < 2U + RONELD_MAX_OUTPUT_LANES; ++i) {
        roneld_lane_t *lane = i < 2U ? &result->lanes[i] : &result->all_lanes[i - 2U];
        if (!lane->present) {
            continue; /* absent lanes stay all 0 */
        }
        /* x = a*y + b in map px is x' = (a sx/sy) y' + sx b + ox - (a sx/sy) oy */
        lane->a *= slope;
        lane->b = sx * lane->b + ox - lane->a * oy;
        roneld_line_to_hesse_f32(lane->a, lane->b, &lane->r, &lane->theta);
        lane->top_y = sy * lane->top_y + oy;
        lane->bottom_y = sy * lane->bottom_y + oy;
        lane->sigma *= sx;
        for (uint32_t j = 0U; j < lane->n_points; ++j) {
            roneld_point_t *p = &lane->points[j];
            p->x = sx * p->x + ox;
            p->y = sy * p->y + oy;
            p->sigma *= sx;
        }
    }
}

static int output_sign(float v)
{
    return (v > 0.0f) - (v < 0.0f);
}

/* PCHIP end slope (scipy's three-point formula with its shape limits). */
static float output_pchip_end(float h0, float h1, float m0, float m1)
{
    float d = ((2.0f * h0 + h1) * m0 - h0 * m1) / (h0 + h1);
    if (output_sign(d) != output_sign(m0)) {
        return 0.0f;
    }
    if (output_sign(m0) != output_sign(m1) && fabsf(d) > 3.0f * fabsf(m0)) {
        return 3.0f * m0;
    }
    return d;
}

/* Knots (y strictly increasing) of a lane's curve and their PCHIP slopes dx/dy. */
static uint32_t output_pchip_setup(const roneld_lane_t *lane, float *ys, float *xs, float *ms)
{
    uint32_t n = 0U;
    for (uint32_t i = 0U; i < lane->n_points; ++i) {
        float y = lane->points[i].y;
        if (n > 0U && !(y > ys[n - 1U])) {
            continue; /* keep y strictly increasing */
        }
        ys[n] = y;
        xs[n] = lane->points[i].x;
        ++n;
    }
    if (n < 2U) {
        return n;
    }
    float del[RONELD_MAX_POINTS];
    float h[RONELD_MAX_POINTS];
    for (uint32_t k = 0U; k + 1U < n; ++k) {
        h[k] = ys[k + 1U] - ys[k];
        del[k] = (xs[k + 1U] - xs[k]) / h[k];
    }
    if (n == 2U) {
        ms[0] = del[0];
        ms[1] = del[0];
        return n;
    }
    for (uint32_t k = 1U; k + 1U < n; ++k) {
        if (del[k - 1U] * del[k] <= 0.0f) {
            ms[k] = 0.0f;
        } else {
            float w1 = 2.0f * h[k] + h[k - 1U];
            float w2 = h[k] + 2.0f * h[k - 1U];
            ms[k] = (w1 + w2) / (w1 / del[k - 1U] + w2 / del[k]);
        }
    }
    ms[0] = output_pchip_end(h[0], h[1], del[0], del[1]);
    ms[n - 1U] = output_pchip_end(h[n - 2U], h[n - 3U], del[n - 2U], del[n - 3U]);
    return n;
}

/* Cubic Hermite value at y on knots ys/xs with slopes ms (n >= 2). */
static float output_pchip_eval(const float *ys, const float *xs, const float *ms, uint32_t n,
                               float y)
{
    uint32_t k = 0U;
    while (k + 2U < n && y > ys[k + 1U]) {
        ++k;
    }
    float h = ys[k + 1U] - ys[k];
    float t = (y - ys[k]) / h;
    float t2 = t * t;
    float t3 = t2 * t;
    float h00 = 2.0f * t3 - 3.0f * t2 + 1.0f;
    float h10 = t3 - 2.0f * t2 + t;
    float h01 = -2.0f * t3 + 3.0f * t2;
    float h11 = t3 - t2;
    return h00 * xs[k] + h10 * h * ms[k] + h01 * xs[k + 1U] + h11 * h * ms[k + 1U];
}

roneld_status_t roneld_lane_polyline(const roneld_lane_t *lane, float row_step, float *xy,
                                     size_t capacity, size_t *count)
{
    if (lane == NULL || count == NULL || (xy == NULL && capacity > 0U)) {
        return RONELD_ERR_NULL;
    }
    float step = row_step == 0.0f ? RONELD_POLYLINE_ROW_STEP : row_step;
    if (!lane->present || !(step > 0.0f) || !(step <= FLT_MAX) ||
        !(lane->top_y <= lane->bottom_y) || !(lane->bottom_y - lane->top_y <= FLT_MAX) ||
        lane->n_points > RONELD_MAX_POINTS) {
        return RONELD_ERR_ARG;
    }
    float ys[RONELD_MAX_POINTS];
    float xs[RONELD_MAX_POINTS];
    float ms[RONELD_MAX_POINTS];
    uint32_t nk = 0U;
    if (lane->drawn_as_curve) {
        nk = output_pchip_setup(lane, ys, xs, ms);
        if (nk < 2U) {
            return RONELD_ERR_ARG;
        }
    }
    float span = lane->bottom_y - lane->top_y;
    float steps_f = span / step;
    if (!(steps_f < (float)SIZE_MAX / 2.0f)) {
        return RONELD_ERR_ARG;
    }
    size_t steps = (size_t)steps_f;
    /* samples at bottom, bottom - step, ...; plus the top end unless it is on the grid */
    size_t need = steps + 1U;
    if (lane->bottom_y - (float)steps * step > lane->top_y) {
        ++need;
    }
    if (need > capacity) {
        *count = need;
        return RONELD_ERR_BUFFER;
    }
    for (size_t i = 0U; i < need; ++i) {
        float y = i + 1U == need ? lane->top_y : lane->bottom_y - (float)i * step;
        float x = nk >= 2U ? output_pchip_eval(ys, xs, ms, nk, y) : lane->a * y + lane->b;
        xy[2U * i] = x;
        xy[2U * i + 1U] = y;
    }
    *count = need;
    return RONELD_OK;
}
