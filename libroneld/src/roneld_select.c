/*
 * roneld_select.c - spec 2.10 and 2.11: choosing the ego-left and ego-right
 * lanes among all tracked lanes (highest weight first, seen this frame or
 * carried), and the curve-mode vote over the last 10 frames with hysteresis.
 * The robust preset's options (docs/ALGORITHM.md 7): bias-corrected weights
 * and a coasting limit.
 */
#include "roneld_internal.h"

/* 1 if `track` may be the ego lane of `side` (spec 2.10). */
static int select_fits(const roneld_track_t *tr, int side, float height, float centre,
                       uint8_t curve_mode)
{
    if (tr->n == 0U) {
        return 0;
    }
    float a;
    float b;
    roneld_track_line(tr, &a, &b);
    float x_bottom = a * (height - 1.0f) + b;
    uint16_t top_x = tr->pts[0].x_q4;
    uint16_t bottom_x = tr->pts[tr->n - 1U].x_q4;
    if (side == (int)RONELD_SIDE_LEFT) {
        /* left of the centre line, leaning right going up (unless in curve mode) */
        return x_bottom < centre && (curve_mode || top_x >= bottom_x);
    }
    return x_bottom > centre && (curve_mode || top_x <= bottom_x);
}

/* The weight a track is selected by: its tracking weight or, with
 * use_bias_correction and EWMA weights, that weight divided by
 * 1 - (1 - alpha)^n for a track seen n times (the bias correction of Adam's
 * moment estimates): an EWMA started at 0 underweights a young track, so a
 * fresh detection at alpha * w would lose to a track unseen for a frame. */
static float select_weight(const roneld_config_t *cfg, const roneld_track_t *tr)
{
    if (!cfg->use_bias_correction || cfg->weighting != (uint8_t)RONELD_WEIGHTING_EWMA) {
        return tr->weight;
    }
    float debias = 1.0f - powf(1.0f - cfg->alpha, (float)tr->frames);
    return debias > 0.0f ? tr->weight / debias : tr->weight;
}

/* 1 if the coasting limit (0: none) still lets an unseen track be selected. */
static int select_coasting_ok(const roneld_config_t *cfg, const roneld_track_t *tr)
{
    return cfg->coast_limit == 0U || tr->unseen < cfg->coast_limit;
}

/* Highest-weight fitting track (ties: lower index, the older track), or -1. */
static int select_side(const roneld_tracker_t *t, int side, float height, float centre,
                       uint8_t curve_mode)
{
    int best = -1;
    float best_w = 0.0f;
    for (uint32_t j = 0U; j < t->n_tracks; ++j) {
        const roneld_track_t *tr = &t->tracks[j];
        if (!select_fits(tr, side, height, centre, curve_mode) ||
            !select_coasting_ok(&t->cfg, tr)) {
            continue;
        }
        float w = select_weight(&t->cfg, tr);
        if (best < 0 || w > best_w) {
            best = (int)j;
            best_w = w;
        }
    }
    return best;
}

void roneld_select_ego(roneld_tracker_t *t, float height, float width, int *left, int *right)
{
    float centre = t->cfg.center_ratio * width;
    /* the mode used to select is the one left by the previous frame */
    uint8_t mode = t->curve_mode;
    *left = select_side(t, (int)RONELD_SIDE_LEFT, height, centre, mode);
    *right = select_side(t, (int)RONELD_SIDE_RIGHT, height, centre, mode);

    uint8_t curves = 0U;
    if (*left >= 0 && t->tracks[*left].curve) {
        ++curves;
    }
    if (*right >= 0 && t->tracks[*right].curve) {
        ++curves;
    }
    t->curve_hist[t->curve_pos] = curves;
    t->curve_pos = (uint8_t)((t->curve_pos + 1U) % RONELD_CURVE_HISTORY);
    uint32_t sum = 0U;
    for (uint32_t i = 0U; i < RONELD_CURVE_HISTORY; ++i) {
        sum += t->curve_hist[i];
    }
    if (sum >= RONELD_CURVE_ON_SUM) {
        t->curve_mode = 1U;
    } else if (sum <= RONELD_CURVE_OFF_SUM) {
        t->curve_mode = 0U;
    } else {
        /* between the two sums the mode stays as it was (hysteresis) */
    }
}
