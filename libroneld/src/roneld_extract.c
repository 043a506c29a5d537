/*
 * roneld_extract.c - spec 2.2: lane point extraction from one map. Rows are
 * scanned from the top inside a column window; the first row holding a value
 * >= T opens a block of H/20 rows whose highest pixel is the lane point; the
 * window is re-centred on it (+- W/4) and the scan resumes one row after the
 * block.
 */
#include "roneld_internal.h"

/* 1 if row `r` of map `k` has a value >= thr in columns [left, right). */
static int extract_row_has(const roneld_maps_t *maps, uint32_t k, uint32_t r, uint32_t left,
                           uint32_t right, float thr)
{
    for (uint32_t c = left; c < right; ++c) {
        if (roneld_map_raw(maps, k, r, c) >= thr) {
            return 1;
        }
    }
    return 0;
}

/* Highest pixel of rows [r0, r1) x columns [left, right); ties: first in
 * row-major order. */
static void extract_block_max(const roneld_maps_t *maps, uint32_t k, uint32_t r0, uint32_t r1,
                              uint32_t left, uint32_t right, uint32_t *bx, uint32_t *by, float *bv)
{
    float best = -1.0f;
    uint32_t x = left;
    uint32_t y = r0;
    for (uint32_t r = r0; r < r1; ++r) {
        for (uint32_t c = left; c < right; ++c) {
            float v = roneld_map_raw(maps, k, r, c);
            if (v > best) {
                best = v;
                x = c;
                y = r;
            }
        }
    }
    *bx = x;
    *by = y;
    *bv = best;
}

/* Window re-centred on column x: [max(0, trunc(x - W/4)), min(W, trunc(x + W/4))). */
static void extract_window(uint32_t x, uint32_t width, uint32_t *left, uint32_t *right)
{
    float quarter = (float)width / RONELD_WINDOW_DIVISOR;
    float lo = (float)x - quarter;
    float hi = (float)x + quarter;
    *left = lo > 0.0f ? (uint32_t)lo : 0U;
    uint32_t h = (uint32_t)hi; /* hi >= 0: trunc */
    *right = h < width ? h : width;
}

/* The scan of spec 2.2. Writes the first `cap` points through the strided
 * pointers x/y/c (stride in floats) and returns how many points the map has. */
static uint32_t extract_scan(const roneld_maps_t *maps, uint32_t map, float threshold_raw,
                             float *x_out, float *y_out, float *c_out, size_t stride, uint32_t cap)
{
    uint32_t block = maps->height / RONELD_STRIDE_DIVISOR;
    block = block < 1U ? 1U : block;
    uint32_t left = 0U;
    uint32_t right = maps->width;
    uint32_t n = 0U;
    uint32_t row = 0U;
    while (row < maps->height) {
        if (!extract_row_has(maps, map, row, left, right, threshold_raw)) {
            row += 1U;
            continue;
        }
        uint32_t end = row + block < maps->height ? row + block : maps->height;
        uint32_t x;
        uint32_t y;
        float v;
        extract_block_max(maps, map, row, end, left, right, &x, &y, &v);
        if (n < cap) {
            x_out[(size_t)n * stride] = (float)x;
            y_out[(size_t)n * stride] = (float)y;
            c_out[(size_t)n * stride] = roneld_map_value(maps, map, y, x);
        }
        ++n;
        extract_window(x, maps->width, &left, &right);
        row += block + 1U; /* the row after the block is skipped (RONELD's behaviour) */
    }
    return n;
}

uint32_t roneld_extract_work(const roneld_maps_t *maps, uint32_t map, float threshold_raw,
                             roneld_work_t *work)
{
    uint32_t n = extract_scan(maps, map, threshold_raw, work->x, work->y, work->c, 1U,
                              RONELD_MAX_POINTS);
    /* a block of H/20 rows plus one skipped row per point: at most 20 points */
    RONELD_ASSERT(n <= RONELD_MAX_POINTS);
    for (uint32_t i = 0U; i < n; ++i) {
        work->s[i] = 0.0f;
    }
    return n;
}

roneld_status_t roneld_extract_points(const roneld_maps_t *maps, uint32_t map,
                                      float threshold_raw, roneld_point_t *points,
                                      uint32_t capacity, uint32_t *count)
{
    roneld_status_t st = roneld_maps_check(maps);
    if (st != RONELD_OK) {
        return st;
    }
    if (points == NULL || count == NULL) {
        return RONELD_ERR_NULL;
    }
    if (map >= maps->count) {
        return RONELD_ERR_MAP_COUNT;
    }
    if (!(threshold_raw > 0.0f) || !(threshold_raw <= FLT_MAX)) {
        return RONELD_ERR_ARG;
    }
    const size_t stride = sizeof(roneld_point_t) / sizeof(float);
    uint32_t n = extract_scan(maps, map, threshold_raw, &points[0].x, &points[0].y,
                              &points[0].confidence, stride, capacity);
    uint32_t m = n < capacity ? n : capacity;
    for (uint32_t i = 0U; i < m; ++i) {
        points[i].sigma = 0.0f;
    }
    *count = m;
    return n > capacity ? RONELD_ERR_BUFFER : RONELD_OK;
}
