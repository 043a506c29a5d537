/*
 * roneld_extract.c - spec 2.2: lane point extraction from one map. Rows are
 * scanned from the top inside a column window; the first row holding a value
 * >= T opens a block of H/20 rows whose highest pixel is the lane point; the
 * window is re-centred on it (+- W/4) and the scan resumes one row after the
 * block.
 */
#include <string.h>

#include "roneld_internal.h"
#include "roneld_rowmax.h"

/* Sign bit of a float: cleared so that -0.0 compares as 0 in the bit patterns. */
#define EXTRACT_ABS_MASK 0x7FFFFFFFU

/* Largest value of a contiguous 8-bit segment (the dispatched copy of the loop). */
RONELD_KERNEL static uint8_t extract_max_u8(const uint8_t *p, uint32_t n)
{
    return roneld_rowmax_u8(p, n);
}

/* Largest bit pattern of a contiguous segment of valid probabilities (>= 0),
 * the sign cleared so that -0.0 counts as 0. */
RONELD_KERNEL static uint32_t extract_max_f32(const float *p, uint32_t n)
{
    return roneld_rowmax_f32_bits(p, n, EXTRACT_ABS_MASK);
}

/* Elements of a contiguous float segment tested together by extract_find_f32. */
#define EXTRACT_FIND_CHUNK 32U

/* Index of the first element of a contiguous segment of valid probabilities
 * whose bits (sign cleared) equal `bits`, or n, where no element's bits
 * exceed `bits` (it is the segment's maximum, as the block maximum is in its
 * row): a chunk whose largest bits are below it cannot hold it, and is
 * passed over with the vectorised maximum before the element-by-element
 * search. */
RONELD_KERNEL static uint32_t extract_find_f32(const float *p, uint32_t n, uint32_t bits)
{
    uint32_t i = 0U;
    while (i + EXTRACT_FIND_CHUNK <= n &&
           roneld_rowmax_f32_bits(&p[i], EXTRACT_FIND_CHUNK, EXTRACT_ABS_MASK) < bits) {
        i += EXTRACT_FIND_CHUNK;
    }
    for (; i < n; ++i) {
        uint32_t u;
        (void)memcpy(&u, &p[i], sizeof(u));
        if ((u & EXTRACT_ABS_MASK) == bits) {
            return i;
        }
    }
    return n;
}

/* Largest value (maps' units) of row r, columns [left, right); -1 if empty. */
static float extract_seg_max(const roneld_maps_t *maps, uint32_t k, uint32_t r, uint32_t left,
                             uint32_t right)
{
    if (left >= right) {
        return -1.0f;
    }
    size_t off = roneld_map_offset(maps, k, r, left);
    uint32_t n = right - left;
    size_t cs = maps->col_stride;
    if (maps->dtype == RONELD_DTYPE_U8) {
        const uint8_t *p = (const uint8_t *)maps->data + off;
        if (cs == 1U) {
            return (float)extract_max_u8(p, n);
        }
        return (float)roneld_rowmax_u8_strided(p, n, cs);
    }
    const float *p = (const float *)maps->data + off;
    if (cs == 1U) {
        uint32_t bits = extract_max_f32(p, n);
        float v;
        (void)memcpy(&v, &bits, sizeof(v));
        return v;
    }
    /* compared as floats, not as bit patterns: the stage function
     * roneld_extract_points() takes maps whose values were not checked, and a
     * NaN must lose every comparison here as it always has */
    float m = 0.0f;
    for (uint32_t i = 0U; i < n; ++i) {
        m = p[(size_t)i * cs] > m ? p[(size_t)i * cs] : m;
    }
    return m;
}

/* First column of row r in [left, right) whose value (maps' units) is v. */
static uint32_t extract_seg_find(const roneld_maps_t *maps, uint32_t k, uint32_t r, uint32_t left,
                                 uint32_t right, float v)
{
    size_t off = roneld_map_offset(maps, k, r, left);
    size_t cs = maps->col_stride;
    if (maps->dtype == RONELD_DTYPE_U8) {
        const uint8_t *p = (const uint8_t *)maps->data + off;
        uint8_t target = (uint8_t)v;
        if (cs == 1U) {
            const void *hit = memchr(p, target, right - left);
            return hit != NULL ? left + (uint32_t)((const uint8_t *)hit - p) : left;
        }
        for (uint32_t i = 0U; i < right - left; ++i) {
            if (p[(size_t)i * cs] == target) {
                return left + i;
            }
        }
        return left;
    }
    const float *p = (const float *)maps->data + off;
    if (cs == 1U) {
        uint32_t bits;
        (void)memcpy(&bits, &v, sizeof(bits));
        uint32_t i = extract_find_f32(p, right - left, bits & EXTRACT_ABS_MASK);
        return i < right - left ? left + i : left;
    }
    for (uint32_t i = 0U; i < right - left; ++i) {
        if (p[(size_t)i * cs] == v) {
            return left + i;
        }
    }
    return left;
}

/* The first row of the pair after row r's (rows of a pair share one bound). */
static uint32_t extract_next_pair(uint32_t r)
{
    return (r / RONELD_ROWMAX_ROWS + 1U) * RONELD_ROWMAX_ROWS;
}

/* 1 if the bound of row r's pair says no value there can exceed `best`
 * (U8: bounds are exact maxima; F32: bound / 255.0f >= the maximum). */
static int extract_bound_below(const roneld_maps_t *maps, const uint8_t *bounds, uint32_t r,
                               float best)
{
    uint8_t bound = bounds[r / RONELD_ROWMAX_ROWS];
    float b = (float)bound;
    if (maps->dtype == RONELD_DTYPE_U8) {
        return b <= best;
    }
    return b / RONELD_U8_MAX_F <= best;
}

/* Highest pixel of rows [r0, r1) x columns [left, right) (ties: the first in
 * row-major order). Rows whose bound cannot beat the best so far are not read. */
static void extract_block_max(const roneld_maps_t *maps, uint32_t k, const uint8_t *bounds,
                              uint32_t r0, uint32_t r1, uint32_t left, uint32_t right,
                              float first_max, uint32_t *bx, uint32_t *by)
{
    float best = first_max; /* row r0 was read already by the row test */
    uint32_t y = r0;
    uint32_t r = r0 + 1U;
    while (r < r1) {
        if (bounds != NULL && best >= 0.0f && extract_bound_below(maps, bounds, r, best)) {
            /* the rest of the pair shares the bound: on to the next pair */
            r = extract_next_pair(r);
            continue;
        }
        float m = extract_seg_max(maps, k, r, left, right);
        if (m > best) {
            best = m;
            y = r;
        }
        ++r;
    }
    *by = y;
    *bx = extract_seg_find(maps, k, y, left, right, best);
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
static uint32_t extract_scan(const roneld_maps_t *maps, uint32_t map, const roneld_scan_t *scan,
                             float *x_out, float *y_out, float *c_out, size_t stride, uint32_t cap)
{
    uint32_t block = maps->height / RONELD_STRIDE_DIVISOR;
    block = block < 1U ? 1U : block;
    const uint8_t *bounds =
        scan->rowmax != NULL ? scan->rowmax + (size_t)map * RONELD_ROWMAX_LEN : NULL;
    uint32_t left = 0U;
    uint32_t right = maps->width;
    uint32_t n = 0U;
    uint32_t row = 0U;
    while (row < maps->height) {
        if (bounds != NULL && bounds[row / RONELD_ROWMAX_ROWS] < scan->row_skip) {
            row = extract_next_pair(row); /* the whole pair */
            continue;
        }
        float first_max = extract_seg_max(maps, map, row, left, right);
        if (!(first_max >= scan->threshold_raw)) {
            row += 1U;
            continue;
        }
        uint32_t end = row + block < maps->height ? row + block : maps->height;
        uint32_t x;
        uint32_t y;
        extract_block_max(maps, map, bounds, row, end, left, right, first_max, &x, &y);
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

uint32_t roneld_extract_points_unchecked(const roneld_maps_t *maps, uint32_t map,
                                         const roneld_scan_t *scan, roneld_work_t *work)
{
    uint32_t n = extract_scan(maps, map, scan, work->x, work->y, work->c, 1U, RONELD_MAX_POINTS);
    /* a block of H/20 rows plus one skipped row per point: at most 20 points */
    RONELD_ASSERT(n <= RONELD_MAX_POINTS);
    for (uint32_t i = 0U; i < n; ++i) {
        work->s[i] = 0.0f;
    }
    return n;
}

roneld_status_t roneld_extract_points(const roneld_maps_t *maps, uint32_t map, float threshold_raw,
                                      roneld_point_t *points, uint32_t capacity, uint32_t *count)
{
    roneld_scan_t scan;
    roneld_status_t st = roneld_stage_scan(maps, map, threshold_raw, &scan);
    if (st != RONELD_OK) {
        return st;
    }
    if (points == NULL || count == NULL) {
        return RONELD_ERR_NULL;
    }
    const size_t stride = sizeof(roneld_point_t) / sizeof(float);
    uint32_t n = extract_scan(maps, map, &scan, &points[0].x, &points[0].y, &points[0].confidence,
                              stride, capacity);
    uint32_t m = n < capacity ? n : capacity;
    for (uint32_t i = 0U; i < m; ++i) {
        points[i].sigma = 0.0f;
    }
    *count = m;
    return n > capacity ? RONELD_ERR_BUFFER : RONELD_OK;
}
