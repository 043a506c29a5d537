/*
 * roneld_maps.c - the input descriptor: filling it for CHW/HWC tensors,
 * checking it (sizes, dtype, strides against the buffer length, overflow,
 * the map-to-image scales and offsets),
 * and bilinear sampling used by the variance walk (spec 2.5).
 */
#include "roneld_internal.h"

static roneld_status_t maps_fill(roneld_maps_t *maps, roneld_dtype_t dtype, const void *data,
                                 uint32_t count, uint32_t height, uint32_t width)
{
    if (maps == NULL) {
        return RONELD_ERR_NULL;
    }
    maps->data = data;
    maps->dtype = dtype;
    maps->count = count;
    maps->height = height;
    maps->width = width;
    maps->length = (size_t)count * (size_t)height * (size_t)width;
    maps->scale_x = 0.0f; /* image = map */
    maps->scale_y = 0.0f;
    maps->offset_x = 0.0f;
    maps->offset_y = 0.0f;
    return RONELD_OK;
}

roneld_status_t roneld_maps_chw(roneld_maps_t *maps, roneld_dtype_t dtype, const void *data,
                                uint32_t count, uint32_t height, uint32_t width)
{
    roneld_status_t st = maps_fill(maps, dtype, data, count, height, width);
    if (st == RONELD_OK) {
        maps->map_stride = (size_t)height * (size_t)width;
        maps->row_stride = width;
        maps->col_stride = 1U;
    }
    return st;
}

roneld_status_t roneld_maps_hwc(roneld_maps_t *maps, roneld_dtype_t dtype, const void *data,
                                uint32_t count, uint32_t height, uint32_t width)
{
    /* the CHW descriptor with the strides of HWC (one fill in the code) */
    roneld_status_t st = roneld_maps_chw(maps, dtype, data, count, height, width);
    if (st == RONELD_OK) {
        maps->map_stride = 1U;
        maps->row_stride = (size_t)width * (size_t)count;
        maps->col_stride = count;
    }
    return st;
}

/* *acc += n * stride, reporting overflow of size_t. */
static int maps_add_span(size_t *acc, uint32_t n, size_t stride)
{
    if (n != 0U && stride > SIZE_MAX / n) {
        return 0;
    }
    size_t span = (size_t)n * stride;
    if (*acc > SIZE_MAX - span) {
        return 0;
    }
    *acc += span;
    return 1;
}

/* 1 if a map-to-image scale is 0 (means 1) or in its range; 0 for NaN too. */
static int maps_scale_ok(float s)
{
    return s == 0.0f || roneld_in_range_f32(s, RONELD_MAP_SCALE_MIN, RONELD_MAP_SCALE_MAX);
}

roneld_status_t roneld_maps_check(const roneld_maps_t *maps)
{
    if (maps == NULL) {
        return RONELD_ERR_NULL;
    }
    if (maps->dtype != RONELD_DTYPE_U8 && maps->dtype != RONELD_DTYPE_F32) {
        return RONELD_ERR_DTYPE;
    }
    if (maps->count == 0U || maps->count > RONELD_MAX_MAPS) {
        return RONELD_ERR_MAP_COUNT;
    }
    if (maps->width == 0U || maps->height == 0U || maps->width > RONELD_MAX_WIDTH ||
        maps->height > RONELD_MAX_HEIGHT) {
        return RONELD_ERR_MAP_SIZE;
    }
    if (maps->data == NULL) {
        return RONELD_ERR_NULL;
    }
    /* float data must be aligned for float loads */
    if (maps->dtype == RONELD_DTYPE_F32 && ((uintptr_t)maps->data % sizeof(float)) != 0U) {
        return RONELD_ERR_STRIDE;
    }
    size_t last = 0U; /* offset of the farthest element the strides address */
    if (!maps_add_span(&last, maps->count - 1U, maps->map_stride) ||
        !maps_add_span(&last, maps->height - 1U, maps->row_stride) ||
        !maps_add_span(&last, maps->width - 1U, maps->col_stride)) {
        return RONELD_ERR_STRIDE;
    }
    if (last >= maps->length) {
        return RONELD_ERR_STRIDE;
    }
    /* byte offsets must also fit (the element pointer arithmetic multiplies by the size) */
    size_t elem = maps->dtype == RONELD_DTYPE_F32 ? sizeof(float) : 1U;
    if (maps->length > SIZE_MAX / elem) {
        return RONELD_ERR_STRIDE;
    }
    if (!maps_scale_ok(maps->scale_x) || !maps_scale_ok(maps->scale_y) ||
        !roneld_in_range_f32(maps->offset_x, -RONELD_MAP_OFFSET_MAX, RONELD_MAP_OFFSET_MAX) ||
        !roneld_in_range_f32(maps->offset_y, -RONELD_MAP_OFFSET_MAX, RONELD_MAP_OFFSET_MAX)) {
        return RONELD_ERR_ARG;
    }
    return RONELD_OK;
}

/* v / 255 for every 8-bit value, computed by the division itself (so that the
 * result is bit for bit numpy's float32(v) / 255) but without a division per
 * sample: the variance walk samples four values per step. */
#define MAPS_N(v)   ((float)(v) / 255.0f)
#define MAPS_N4(v)  MAPS_N(v), MAPS_N((v) + 1), MAPS_N((v) + 2), MAPS_N((v) + 3)
#define MAPS_N16(v) MAPS_N4(v), MAPS_N4((v) + 4), MAPS_N4((v) + 8), MAPS_N4((v) + 12)

float roneld_map_bilinear(const roneld_maps_t *maps, uint32_t map, float x, float y)
{
    static const float u8_norm[256] = {
        MAPS_N16(0),   MAPS_N16(16),  MAPS_N16(32),  MAPS_N16(48),  MAPS_N16(64),  MAPS_N16(80),
        MAPS_N16(96),  MAPS_N16(112), MAPS_N16(128), MAPS_N16(144), MAPS_N16(160), MAPS_N16(176),
        MAPS_N16(192), MAPS_N16(208), MAPS_N16(224), MAPS_N16(240),
    };
    RONELD_ASSERT(roneld_map_inside(maps, x, y));
    uint32_t x0 = (uint32_t)x;
    uint32_t y0 = (uint32_t)y;
    float fx = x - (float)x0;
    float fy = y - (float)y0;
    size_t off = roneld_map_offset(maps, map, y0, x0);
    size_t dx = x0 + 1U < maps->width ? maps->col_stride : 0U;
    size_t dy = y0 + 1U < maps->height ? maps->row_stride : 0U;
    float v00;
    float v01;
    float v10;
    float v11;
    if (maps->dtype == RONELD_DTYPE_U8) {
        const uint8_t *p = (const uint8_t *)maps->data + off;
        v00 = u8_norm[p[0]];
        v01 = u8_norm[p[dx]];
        v10 = u8_norm[p[dy]];
        v11 = u8_norm[p[dy + dx]];
    } else {
        const float *p = (const float *)maps->data + off;
        v00 = p[0];
        v01 = p[dx];
        v10 = p[dy];
        v11 = p[dy + dx];
    }
    float top = v00 + (v01 - v00) * fx;
    float bot = v10 + (v11 - v10) * fx;
    return top + (bot - top) * fy;
}
