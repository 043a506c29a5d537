/*
 * roneld_threshold.c - spec 2.1: the adaptive confidence threshold
 * T = max / 3 over all K maps, and the check of every float map value.
 */
#include "roneld_internal.h"

/* Largest value of a U8 map set. */
static uint32_t threshold_max_u8(const roneld_maps_t *maps)
{
    const uint8_t *base = (const uint8_t *)maps->data;
    uint32_t best = 0U;
    for (uint32_t k = 0U; k < maps->count; ++k) {
        for (uint32_t r = 0U; r < maps->height; ++r) {
            const uint8_t *row = base + roneld_map_offset(maps, k, r, 0U);
            uint8_t m = 0U;
            if (maps->col_stride == 1U) {
                for (uint32_t c = 0U; c < maps->width; ++c) {
                    m = row[c] > m ? row[c] : m;
                }
            } else {
                for (uint32_t c = 0U; c < maps->width; ++c) {
                    uint8_t v = row[(size_t)c * maps->col_stride];
                    m = v > m ? v : m;
                }
            }
            best = m > best ? m : best;
        }
    }
    return best;
}

/* Largest value of an F32 map set; 0 in *bad if any value is NaN, infinite
 * or outside [0, 1]. */
static float threshold_max_f32(const roneld_maps_t *maps, int *bad)
{
    const float *base = (const float *)maps->data;
    float best = 0.0f;
    int ok = 1;
    for (uint32_t k = 0U; k < maps->count; ++k) {
        for (uint32_t r = 0U; r < maps->height; ++r) {
            const float *row = base + roneld_map_offset(maps, k, r, 0U);
            float m = 0.0f;
            for (uint32_t c = 0U; c < maps->width; ++c) {
                float v = row[(size_t)c * maps->col_stride];
                /* the negated form is also true for NaN */
                ok &= !(v < 0.0f) && !(v > 1.0f) && (v == v);
                m = v > m ? v : m;
            }
            best = m > best ? m : best;
        }
    }
    *bad = !ok;
    return best;
}

/* T on the 8-bit scale: max(1, max / 3) with integer division (spec 2.1). */
static uint32_t threshold_u8_rule(uint32_t max_value)
{
    uint32_t t = max_value / RONELD_THRESHOLD_DIVISOR;
    return t < 1U ? 1U : t;
}

roneld_status_t roneld_threshold(const roneld_maps_t *maps, float *threshold, float *threshold_raw)
{
    roneld_status_t st = roneld_maps_check(maps);
    if (st != RONELD_OK) {
        return st;
    }
    if (threshold == NULL) {
        return RONELD_ERR_NULL;
    }
    float raw;
    float norm;
    if (maps->dtype == RONELD_DTYPE_U8) {
        uint32_t t = threshold_u8_rule(threshold_max_u8(maps));
        raw = (float)t;
        norm = (float)t / RONELD_U8_MAX_F;
    } else {
        int bad = 0;
        float m = threshold_max_f32(maps, &bad);
        if (bad) {
            return RONELD_ERR_MAP_VALUE;
        }
        /* Decision (docs/ALGORITHM.md): the 8-bit rule on the 255 scale, so an
         * 8-bit map divided by 255 gets exactly the same threshold. */
        uint32_t t = threshold_u8_rule((uint32_t)(m * RONELD_U8_MAX_F + 0.5f));
        raw = (float)t / RONELD_U8_MAX_F;
        norm = raw;
    }
    *threshold = norm;
    if (threshold_raw != NULL) {
        *threshold_raw = raw;
    }
    return RONELD_OK;
}
