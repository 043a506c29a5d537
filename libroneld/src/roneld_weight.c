/*
 * roneld_weight.c - spec 2.7: the tracking weight of a lane from frame to
 * frame (RONELD's linear increments or RONELDv2's EWMA without bias
 * correction).
 */
#include "roneld_internal.h"

float roneld_weight_next_f32_unchecked(const roneld_config_t *cfg, roneld_weight_event_t event,
                                       float prev, float frame_weight)
{
    if (cfg->weighting == (uint8_t)RONELD_WEIGHTING_LINEAR) {
        switch (event) {
        case RONELD_WEIGHT_NEW:
            return frame_weight;
        case RONELD_WEIGHT_MATCHED:
            return prev + frame_weight;
        default:
            return prev / RONELD_E_F;
        }
    }
    switch (event) {
    case RONELD_WEIGHT_NEW:
        return cfg->alpha * frame_weight;
    case RONELD_WEIGHT_MATCHED:
        return cfg->alpha * frame_weight + (1.0f - cfg->alpha) * prev;
    default:
        return (1.0f - cfg->alpha) * prev;
    }
}

roneld_status_t roneld_weight_next_f32(const roneld_config_t *cfg, roneld_weight_event_t event,
                                       float prev, float frame_weight, float *next)
{
    if (cfg == NULL || next == NULL) {
        return RONELD_ERR_NULL;
    }
    roneld_status_t st = roneld_config_check(cfg);
    if (st != RONELD_OK) {
        return st;
    }
    if (event != RONELD_WEIGHT_NEW && event != RONELD_WEIGHT_MATCHED &&
        event != RONELD_WEIGHT_UNSEEN) {
        return RONELD_ERR_ARG;
    }
    if (!(prev >= 0.0f) || !(prev <= FLT_MAX) || !(frame_weight >= 0.0f) ||
        !(frame_weight <= FLT_MAX)) {
        return RONELD_ERR_ARG;
    }
    *next = roneld_weight_next_f32_unchecked(cfg, event, prev, frame_weight);
    return RONELD_OK;
}
