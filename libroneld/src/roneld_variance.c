/*
 * roneld_variance.c - spec 2.5 (RONELDv2 "lane point variance"): walk along
 * the normal of the lane through a point, hill-climb to the local maximum
 * c_d, and measure on each side the distance at which the confidence falls to
 * exp(-1/2) c_d (one standard deviation of a Gaussian ridge). sigma is the
 * mean of the two distances. Optionally the peak is refined to sub-pixel by a
 * parabola through the logarithms of the three samples around it.
 */
#include "roneld_internal.h"

/* Length tolerance of the unit normal argument. */
#define VARIANCE_UNIT_TOL 1e-3f

typedef struct variance_walk_s {
    const roneld_maps_t *maps;
    uint32_t map;
    float x0, y0;  /* original point */
    float dx, dy;  /* one step: the unit normal, or one column along the row */
    int32_t limit; /* steps */
} variance_walk_t;

/* Sample at offset s (steps) along the normal; 0 if outside the map. */
static int variance_sample(const variance_walk_t *w, int32_t s, float *v)
{
    float x = w->x0 + (float)s * w->dx;
    float y = w->y0 + (float)s * w->dy;
    if (!roneld_map_inside(w->maps, x, y)) {
        return 0;
    }
    *v = roneld_map_bilinear(w->maps, w->map, x, y);
    return 1;
}

/* One side of the walk (spec 2.5) from offset s0 with peak confidence cd.
 * Returns 1 when, with `move` set, a sample higher than cd comes before the
 * crossing below `level` within the limit of the original point: the point
 * moves there (*s0, *cd updated) and the walk must start again. Otherwise
 * returns 0 with *dist the distance at which the confidence falls to `level`,
 * interpolated linearly between the bracketing samples, or the distance
 * reached at the limit or the map edge; *near is the sample one step away
 * (-1 when outside the map), for the sub-pixel peak. */
static int variance_side(const variance_walk_t *w, int32_t side, int move, int32_t *s0, float *cd,
                         float *dist, float *near)
{
    float level = RONELD_EXP_M_HALF_F * *cd;
    float prev = *cd;
    *near = -1.0f;
    for (int32_t t = 1; t <= w->limit; ++t) {
        int32_t s = *s0 + side * t;
        float v;
        if (!variance_sample(w, s, &v)) {
            *dist = (float)(t - 1);
            return 0;
        }
        if (t == 1) {
            *near = v;
        }
        if (move && v > *cd && s <= w->limit && s >= -w->limit) {
            *s0 = s;
            *cd = v;
            return 1;
        }
        if (v <= level) {
            float drop = prev - v;
            float frac = drop > 0.0f ? (prev - level) / drop : 0.0f;
            *dist = (float)(t - 1) + frac;
            return 0;
        }
        prev = v;
    }
    *dist = (float)w->limit;
    return 0;
}

/* Sub-pixel peak offset in [-0.5, 0.5] steps from the log-parabola through
 * the samples vm, cd, vp at s0 - 1, s0, s0 + 1; 0 when a sample is missing or
 * 0, or the parabola is not concave. */
static float variance_subpixel(float vm, float cd, float vp)
{
    if (!(cd > 0.0f) || !(vm > 0.0f) || !(vp > 0.0f)) {
        return 0.0f;
    }
    float lm = logf(vm);
    float l0 = logf(cd);
    float lp = logf(vp);
    float curv = lm - 2.0f * l0 + lp;
    if (!(curv < 0.0f)) {
        return 0.0f;
    }
    float d = 0.5f * (lm - lp) / curv;
    d = d > RONELD_SUBPIXEL_CLAMP_PX ? RONELD_SUBPIXEL_CLAMP_PX : d;
    return d < -RONELD_SUBPIXEL_CLAMP_PX ? -RONELD_SUBPIXEL_CLAMP_PX : d;
}

roneld_status_t roneld_point_sigma(const roneld_maps_t *maps, uint32_t map, float nx, float ny,
                                   float limit, uint8_t flags, roneld_point_t *point)
{
    roneld_status_t st = roneld_maps_check(maps);
    if (st != RONELD_OK) {
        return st;
    }
    if (point == NULL) {
        return RONELD_ERR_NULL;
    }
    if (map >= maps->count) {
        return RONELD_ERR_MAP_COUNT;
    }
    float len2 = nx * nx + ny * ny;
    const uint8_t known = (uint8_t)(RONELD_WALK_MOVE | RONELD_WALK_SUBPIXEL | RONELD_WALK_ROWS);
    if (!(fabsf(len2 - 1.0f) <= VARIANCE_UNIT_TOL) ||
        !roneld_map_inside(maps, point->x, point->y) || !(limit >= 0.0f) ||
        !(limit <= (float)RONELD_MAX_WIDTH) || (flags & (uint8_t)~known) != 0U) {
        return RONELD_ERR_ARG;
    }
    roneld_point_sigma_unchecked(maps, map, nx, ny, limit, flags, point);
    return RONELD_OK;
}

void roneld_point_sigma_unchecked(const roneld_maps_t *maps, uint32_t map, float nx, float ny,
                                  float limit, uint8_t flags, roneld_point_t *point)
{
    int move = (flags & RONELD_WALK_MOVE) != 0U;
    int subpixel = move && (flags & RONELD_WALK_SUBPIXEL) != 0U;
    /* Option (docs/ALGORITHM.md 2.5): the walk may follow the point's row, where
     * a lane's confidence does not change along the lane (it does along the
     * normal of a slanted lane: perspective fading, the network's border
     * filter); a row step of 1 px is `scale` = |nx| px along the normal. */
    float anx = fabsf(nx);
    int rows = (flags & RONELD_WALK_ROWS) != 0U && anx >= RONELD_ROW_WALK_MIN_NX;
    float scale = rows ? anx : 1.0f;
    variance_walk_t w;
    w.maps = maps;
    w.map = map;
    w.x0 = point->x;
    w.y0 = point->y;
    w.dx = rows ? 1.0f : nx;
    w.dy = rows ? 0.0f : ny;
    w.limit = (int32_t)(limit / scale);

    int32_t s0 = 0;
    float cd = roneld_map_bilinear(maps, map, point->x, point->y);
    float d_plus = 0.0f;
    float d_minus = 0.0f;
    float v_plus = -1.0f;
    float v_minus = -1.0f;
    /* hill-climb: each move strictly raises cd, so 2L + 1 walks always suffice */
    for (int32_t guard = 2 * w.limit + 2; guard > 0; --guard) {
        if (variance_side(&w, 1, move, &s0, &cd, &d_plus, &v_plus)) {
            continue;
        }
        if (variance_side(&w, -1, move, &s0, &cd, &d_minus, &v_minus)) {
            continue;
        }
        break; /* both sides walked from the final peak without a move */
    }
    float offset = (float)s0;
    if (subpixel) {
        /* both distances shift by the same amount, so sigma is unchanged */
        offset += variance_subpixel(v_minus, cd, v_plus);
    }
    if (move) {
        point->x = w.x0 + offset * w.dx;
        point->y = w.y0 + offset * w.dy;
        point->confidence = cd;
    }
    point->sigma = 0.5f * scale * (d_plus + d_minus);
}
