/*
 * roneld_config.c - the presets of spec section 3 and the range check of
 * every configuration field. The defaults are the papers' values; each is
 * named where it is set.
 */
#include "roneld_internal.h"

/* RONELD's match distance: W / 200 (spec 2.6). */
#define RONELD_MATCH_WIDTH_RATIO_DEFAULT (1.0f / 200.0f)
/* Variance walk limit: W / 32 px (spec 2.5). */
#define RONELD_SEARCH_LIMIT_RATIO_DEFAULT (1.0f / 32.0f)
/* EWMA smoothing coefficient (RONELDv2 paper, section III-B). */
#define RONELD_ALPHA_DEFAULT 0.5f
/* k of the k-sigma match (RONELDv2 paper, ablation; spec 2.6). */
#define RONELD_MATCH_SIGMA_DEFAULT 2.0f
/* Upper bounds of the check (sanity limits, not from the papers). */
#define RONELD_MATCH_SIGMA_MAX 100.0f
#define RONELD_EGO_PSI_MAX     1000.0f
/* The robust preset's coasting limit, frames: the shortest of those measured (5, 10, 20, 40)
 * that changes no synthetic scenario family at 20 frames/s nor the CULane sample
 * (docs/ALGORITHM.md 7.3, docs/EVALUATION.md "The robust preset: what we tried"). */
#define ROBUST_COAST_LIMIT 10U
/* The robust preset's merge gate, sigmas of the detection: of those measured (0.5, 1, 1.5),
 * the one that costs no family more than 0.2 points (docs/ALGORITHM.md 7.5). */
#define ROBUST_MERGE_GATE 1.5f
/* The robust preset's lane-absent decision, points: of those measured (1, 4), the one that
 * costs no family more than 0.2 points; 1 is an empty ego map (docs/ALGORITHM.md 7.6). */
#define ROBUST_ABSENT_POINTS 1U
/* CULane-trained models: maps far-left, ego-left, ego-right, far-right. */
#define RONELD_EGO_LEFT_DEFAULT  1U
#define RONELD_EGO_RIGHT_DEFAULT 2U

roneld_status_t roneld_config_default(roneld_config_t *cfg, roneld_preset_t preset)
{
    if (cfg == NULL) {
        return RONELD_ERR_NULL;
    }
    if (preset != RONELD_PRESET_RONELDV2 && preset != RONELD_PRESET_RONELD &&
        preset != RONELD_PRESET_ROBUST) {
        return RONELD_ERR_CONFIG;
    }
    cfg->alpha = RONELD_ALPHA_DEFAULT;
    cfg->match_sigma = RONELD_MATCH_SIGMA_DEFAULT;
    cfg->match_width_ratio = RONELD_MATCH_WIDTH_RATIO_DEFAULT;
    cfg->center_ratio = 0.5f;
    cfg->lane_ratio = 0.0f;
    cfg->weight_floor = RONELD_EXP_M10_F;
    cfg->ego_psi = RONELD_E2_F;
    cfg->search_limit_ratio = RONELD_SEARCH_LIMIT_RATIO_DEFAULT;
    cfg->merge_gate = 0.0f;
    cfg->ego_left_map = (uint8_t)RONELD_EGO_LEFT_DEFAULT;
    cfg->ego_right_map = (uint8_t)RONELD_EGO_RIGHT_DEFAULT;
    cfg->cache_capacity = (uint8_t)RONELD_MAX_TRACKS;
    cfg->use_subpixel = 1U;
    cfg->use_row_walk = 0U; /* the paper's walk along the normal (docs/ALGORITHM.md) */
    cfg->use_own_top = 0U;
    cfg->use_bias_correction = 0U;
    cfg->coast_limit = 0U;
    cfg->absent_points = 0U;
    if (preset == RONELD_PRESET_ROBUST) {
        /* own top and bias correction stay off: each cost accuracy on a scenario family
         * (docs/EVALUATION.md, "The robust preset: what we tried") */
        cfg->coast_limit = ROBUST_COAST_LIMIT;
        cfg->merge_gate = ROBUST_MERGE_GATE;
        cfg->absent_points = ROBUST_ABSENT_POINTS;
    }
    if (preset != RONELD_PRESET_RONELD) {
        cfg->weighting = (uint8_t)RONELD_WEIGHTING_EWMA;
        cfg->use_variance = 1U;
        cfg->use_sigma_match = 1U;
        cfg->use_merge = 1U;
    } else {
        cfg->weighting = (uint8_t)RONELD_WEIGHTING_LINEAR;
        cfg->use_variance = 0U;
        cfg->use_sigma_match = 0U;
        cfg->use_merge = 0U;
    }
    return RONELD_OK;
}

static int config_flag(uint8_t v)
{
    return v <= 1U;
}

roneld_status_t roneld_config_check(const roneld_config_t *cfg)
{
    if (cfg == NULL) {
        return RONELD_ERR_NULL;
    }
    int ok = 1;
    ok &= roneld_in_range_f32(cfg->alpha, FLT_MIN, 1.0f);
    ok &= roneld_in_range_f32(cfg->match_sigma, 0.0f, RONELD_MATCH_SIGMA_MAX);
    ok &= roneld_in_range_f32(cfg->match_width_ratio, FLT_MIN, 1.0f);
    ok &= roneld_in_range_f32(cfg->center_ratio, 0.0f, 1.0f);
    ok &= roneld_in_range_f32(cfg->lane_ratio, 0.0f, 1.0f) && cfg->lane_ratio < 1.0f;
    ok &= roneld_in_range_f32(cfg->weight_floor, FLT_MIN, 1.0f);
    ok &= roneld_in_range_f32(cfg->ego_psi, 1.0f, RONELD_EGO_PSI_MAX);
    ok &= roneld_in_range_f32(cfg->search_limit_ratio, FLT_MIN, 1.0f);
    ok &= roneld_in_range_f32(cfg->merge_gate, 0.0f, RONELD_MATCH_SIGMA_MAX);
    ok &= cfg->weighting == (uint8_t)RONELD_WEIGHTING_EWMA ||
          cfg->weighting == (uint8_t)RONELD_WEIGHTING_LINEAR;
    ok &= config_flag(cfg->use_variance) && config_flag(cfg->use_subpixel);
    ok &= config_flag(cfg->use_sigma_match) && config_flag(cfg->use_merge);
    ok &= config_flag(cfg->use_row_walk) && config_flag(cfg->use_own_top);
    ok &= config_flag(cfg->use_bias_correction);
    ok &= cfg->ego_left_map < RONELD_MAX_MAPS || cfg->ego_left_map == RONELD_NO_MAP;
    ok &= cfg->ego_right_map < RONELD_MAX_MAPS || cfg->ego_right_map == RONELD_NO_MAP;
    ok &= cfg->cache_capacity >= 1U && cfg->cache_capacity <= RONELD_MAX_TRACKS;
    return ok ? RONELD_OK : RONELD_ERR_CONFIG;
}
