/*
 * roneld_threshold.c - spec 2.1: the adaptive confidence threshold
 * T = max / 3 over all K maps, found in the one pass that reads every map
 * element. The same pass checks every float value and records an upper
 * bound of the maximum of every pair of rows (on the 8-bit scale), so that
 * the point extraction (spec 2.2) can skip rows and blocks that cannot reach
 * T or beat the best pixel so far without reading them again.
 */
#include <string.h>

#include "roneld_internal.h"
#include "roneld_rowmax.h"

/* Bits of 1.0f: for non-negative floats, the order of the bit patterns as
 * unsigned integers is the numeric order, and every NaN, infinity or negative
 * value (sign bit set) has bits above this. */
#define THRESHOLD_ONE_BITS 0x3F800000UL
/* Mask of roneld_rowmax_f32_bits() that keeps every bit, the sign included. */
#define THRESHOLD_ALL_BITS 0xFFFFFFFFU

/* Largest element of a contiguous 8-bit row (the dispatched copy of the loop). */
RONELD_KERNEL static uint8_t threshold_row_u8(const uint8_t *row, uint32_t width)
{
    return roneld_rowmax_u8(row, width);
}

#if RONELD_USE_DSP
/* Maxima of `n` consecutive segments of `len` bytes (pairs of contiguous rows)
 * into out[0..n-1]; returns the largest. One call per map. */
static uint8_t threshold_segments_u8(const uint8_t *p, uint32_t n, uint32_t len, uint8_t *out)
{
    uint8_t best = 0U;
    for (uint32_t j = 0U; j < n; ++j) {
        uint8_t m = roneld_rowmax_u8(p + (size_t)j * len, len);
        out[j] = m;
        best = m > best ? m : best;
    }
    return best;
}
#endif

/* Largest bit pattern of a contiguous float row, read as unsigned integers
 * with the sign bit kept (so that a negative value is above 1.0f). */
RONELD_KERNEL static uint32_t threshold_row_f32(const float *row, uint32_t width)
{
    return roneld_rowmax_f32_bits(row, width, THRESHOLD_ALL_BITS);
}

/* The same for a strided float row. */
static uint32_t threshold_row_f32_strided(const float *row, uint32_t width, size_t stride)
{
    uint32_t m = 0U;
    for (uint32_t c = 0U; c < width; ++c) {
        uint32_t u;
        (void)memcpy(&u, &row[(size_t)c * stride], sizeof(u));
        m = u > m ? u : m;
    }
    return m;
}

/* Exact maximum of a float row with the value check, for the rare rows whose
 * fast maximum is not a valid probability (-0.0 is valid and equals 0). */
static float threshold_row_f32_checked(const float *row, uint32_t width, size_t stride, int *bad)
{
    float m = 0.0f;
    for (uint32_t c = 0U; c < width; ++c) {
        float v = row[(size_t)c * stride];
        if (!(v >= 0.0f) || !(v <= 1.0f)) {
            *bad = 1;
        }
        m = v > m ? v : m;
    }
    return m;
}

/* The 8-bit-scale bound of float value v in [0, 1]: the least b with
 * b / 255.0f >= v, as the extraction compares it (so a map of 8-bit values
 * divided by 255 gets the 8-bit maxima themselves, exact bounds). (Values
 * outside [0, 1] only occur in frames that are then rejected; they are kept
 * in range so the conversion below is always defined.) */
static uint8_t threshold_bound_u8(float v)
{
    if (!(v > 0.0f)) {
        return 0U;
    }
    if (!(v < 1.0f)) {
        return (uint8_t)RONELD_U8_MAX;
    }
    /* the floor of the rounded product, then up while below v: at most two
     * steps, and 255 / 255.0f = 1 > v ends it */
    uint32_t b = (uint32_t)(v * RONELD_U8_MAX_F);
    while ((float)b / RONELD_U8_MAX_F < v) {
        ++b;
    }
    return (uint8_t)b;
}

/* T on the 8-bit scale: max(1, max / 3) with integer division (spec 2.1). */
static uint32_t threshold_u8_rule(uint32_t max_value)
{
    uint32_t t = max_value / RONELD_THRESHOLD_DIVISOR;
    return t < 1U ? 1U : t;
}

/* Maximum of row `r` of map `k`, as an 8-bit bound; updates *max_u8 (U8)
 * or *max_f (F32) and *bad. */
static uint8_t threshold_row(const roneld_maps_t *maps, uint32_t k, uint32_t r, uint32_t *max_u8,
                             float *max_f, int *bad)
{
    size_t off = roneld_map_offset(maps, k, r, 0U);
    if (maps->dtype == RONELD_DTYPE_U8) {
        const uint8_t *row = (const uint8_t *)maps->data + off;
        uint8_t m = maps->col_stride == 1U
                        ? threshold_row_u8(row, maps->width)
                        : roneld_rowmax_u8_strided(row, maps->width, maps->col_stride);
        *max_u8 = m > *max_u8 ? m : *max_u8;
        return m;
    }
    const float *row = (const float *)maps->data + off;
    uint32_t bits = maps->col_stride == 1U
                        ? threshold_row_f32(row, maps->width)
                        : threshold_row_f32_strided(row, maps->width, maps->col_stride);
    float m;
    if (bits <= THRESHOLD_ONE_BITS) {
        (void)memcpy(&m, &bits, sizeof(m));
    } else {
        m = threshold_row_f32_checked(row, maps->width, maps->col_stride, bad);
    }
    *max_f = m > *max_f ? m : *max_f;
    return threshold_bound_u8(m);
}

/* Maximum of rows r and r + 1 (or r alone at the bottom) of map k, as an
 * 8-bit bound. Contiguous rows of 8-bit maps (CHW tensors) are read as one
 * segment in one vectorised pass. */
static uint8_t threshold_pair(const roneld_maps_t *maps, uint32_t k, uint32_t r, uint32_t *max_u8,
                              float *max_f, int *bad)
{
    int two = r + 1U < maps->height;
    if (two && maps->col_stride == 1U && maps->row_stride == maps->width) {
        /* two contiguous rows: one segment */
        size_t off = roneld_map_offset(maps, k, r, 0U);
        uint32_t len = 2U * maps->width;
        if (maps->dtype == RONELD_DTYPE_U8) {
            uint8_t m = threshold_row_u8((const uint8_t *)maps->data + off, len);
            *max_u8 = m > *max_u8 ? m : *max_u8;
            return m;
        }
        const float *row = (const float *)maps->data + off;
        uint32_t bits = threshold_row_f32(row, len);
        float m;
        if (bits <= THRESHOLD_ONE_BITS) {
            (void)memcpy(&m, &bits, sizeof(m));
        } else {
            m = threshold_row_f32_checked(row, len, 1U, bad);
        }
        *max_f = m > *max_f ? m : *max_f;
        return threshold_bound_u8(m);
    }
    uint8_t m = threshold_row(maps, k, r, max_u8, max_f, bad);
    if (two) {
        uint8_t m2 = threshold_row(maps, k, r + 1U, max_u8, max_f, bad);
        m = m2 > m ? m2 : m;
    }
    return m;
}

#if !RONELD_USE_DSP
/* Bytes of a map the host pass reads at most before turning to the next map:
 * the K maps are read together, a chunk of each in turn, so that K streams of
 * memory are in flight instead of one; a pair of rows longer than this is
 * read in equal chunks. On the benchmark machine a cold 4 x 351 x 976 uint8
 * frame (pairs of 1952 B) was read so in 0.91-0.94 of the time map after map
 * takes (the C driver), and in tools/bench/streams.c 2 KiB chunks took 0.83
 * of one stream's time, 4 KiB and 8 KiB chunks longer than one stream
 * (docs/BENCHMARKS.md, "Reading the maps together"). Groups of four maps are
 * read in one loop instead (threshold_pairs4_u8 / _f32: a 32-byte step of
 * each 8-bit map, eight 8-float steps of each float map, in turn): no call
 * per chunk, and each map's maximum stays in a register; the chunks are for
 * the maps beyond a multiple of four. */
#define THRESHOLD_CHUNK_BYTES 2048U

/* Host: the maxima of the n bytes at p + k * stride of four 8-bit maps k,
 * read a 32-byte step of each in turn (the dispatched copy of the loop). */
RONELD_KERNEL static void threshold_pairs4_u8(const uint8_t *p, size_t stride, uint32_t n,
                                              uint32_t *out)
{
    roneld_rowmax4_u8(p, stride, n, out);
}

/* Host: the largest bit patterns, sign kept, of the n floats at p + k *
 * stride of four float maps k (the dispatched copy of the loop). */
RONELD_KERNEL static void threshold_pairs4_f32(const float *p, size_t stride, uint32_t n,
                                               uint32_t *out)
{
    roneld_rowmax4_f32_bits(p, stride, n, THRESHOLD_ALL_BITS, out);
}

/* Host: best[k] = the maximum (U8) or the largest bit pattern, sign kept
 * (F32), of the `len` elements from element `off` of every map k (a pair of
 * rows). Four maps at a time by threshold_pairs4_u8 / _f32; the maps beyond a
 * multiple of four a chunk of `part` elements of each map in turn. */
static void threshold_pair_maxima(const roneld_maps_t *maps, size_t off, uint32_t len,
                                  uint32_t part, uint32_t *best)
{
    uint32_t k0 = 0U;
    for (; k0 + RONELD_HOST_STREAMS <= maps->count; k0 += RONELD_HOST_STREAMS) {
        size_t at = off + (size_t)k0 * maps->map_stride;
        if (maps->dtype == RONELD_DTYPE_U8) {
            threshold_pairs4_u8((const uint8_t *)maps->data + at, maps->map_stride, len, &best[k0]);
        } else {
            threshold_pairs4_f32((const float *)maps->data + at, maps->map_stride, len, &best[k0]);
        }
    }
    for (uint32_t k = k0; k < maps->count; ++k) {
        best[k] = 0U;
    }
    for (uint32_t c = 0U; c < len && k0 < maps->count; c += part) {
        uint32_t n = len - c < part ? len - c : part;
        for (uint32_t k = k0; k < maps->count; ++k) {
            size_t at = off + (size_t)k * maps->map_stride + c;
            uint32_t m = maps->dtype == RONELD_DTYPE_U8
                             ? threshold_row_u8((const uint8_t *)maps->data + at, n)
                             : threshold_row_f32((const float *)maps->data + at, n);
            best[k] = m > best[k] ? m : best[k];
        }
    }
}

/* Host: the 8-bit bound of a pair of float rows (`len` elements from element
 * `at`) whose largest bit pattern, sign kept, is `best`, with *max_f and *bad
 * updated as threshold_pair() does. */
static uint8_t threshold_pair_bound_f32(const roneld_maps_t *maps, size_t at, uint32_t len,
                                        uint32_t best, float *max_f, int *bad)
{
    float m;
    if (best <= THRESHOLD_ONE_BITS) {
        (void)memcpy(&m, &best, sizeof(m));
    } else {
        m = threshold_row_f32_checked((const float *)maps->data + at, len, 1U, bad);
    }
    *max_f = m > *max_f ? m : *max_f;
    return threshold_bound_u8(m);
}

/* Host: every whole pair of rows of contiguous (CHW) maps, the K maps read
 * together (threshold_pair_maxima), with the same results as threshold_pair()
 * map by map (a maximum of maxima). Returns the rows done. */
static uint32_t threshold_pass_together(const roneld_maps_t *maps, uint8_t *rowmax,
                                        uint32_t *max_u8, float *max_f, int *bad)
{
    uint32_t pairs = maps->height / RONELD_ROWMAX_ROWS;
    uint32_t len = RONELD_ROWMAX_ROWS * maps->width; /* elements of a pair */
    size_t element = maps->dtype == RONELD_DTYPE_U8 ? sizeof(uint8_t) : sizeof(float);
    uint32_t chunks =
        (uint32_t)(((size_t)len * element + THRESHOLD_CHUNK_BYTES - 1U) / THRESHOLD_CHUNK_BYTES);
    uint32_t part = (len + chunks - 1U) / chunks; /* elements of a chunk */
    for (uint32_t j = 0U; j < pairs; ++j) {
        size_t off = roneld_map_offset(maps, 0U, j * RONELD_ROWMAX_ROWS, 0U);
        uint32_t best[RONELD_MAX_MAPS]; /* U8: the maximum; F32: its bits */
        threshold_pair_maxima(maps, off, len, part, best);
        if (maps->dtype == RONELD_DTYPE_U8) { /* the maxima are the bounds */
            uint32_t top = *max_u8;
            for (uint32_t k = 0U; k < maps->count; ++k) {
                rowmax[(size_t)k * RONELD_ROWMAX_LEN + j] = (uint8_t)best[k];
                top = best[k] > top ? best[k] : top;
            }
            *max_u8 = top;
        } else {
            for (uint32_t k = 0U; k < maps->count; ++k) {
                size_t at = off + (size_t)k * maps->map_stride;
                rowmax[(size_t)k * RONELD_ROWMAX_LEN + j] =
                    threshold_pair_bound_f32(maps, at, len, best[k], max_f, bad);
            }
        }
    }
    return pairs * RONELD_ROWMAX_ROWS;
}
#endif

/* The one pass over every element of every map: the largest value (*max_u8
 * for U8, *max_f for F32), *bad for an invalid float, and (when rowmax is not
 * NULL) the 8-bit bound of every pair of rows. On the host, contiguous maps
 * are read together (threshold_pass_together); on Cortex-M, which has no
 * memory streams to overlap, and for strided maps, one map after the other. */
static void threshold_pass(const roneld_maps_t *maps, uint8_t *rowmax, uint32_t *max_u8,
                           float *max_f, int *bad)
{
    int contiguous = maps->col_stride == 1U && maps->row_stride == maps->width && rowmax != NULL;
    uint32_t done = 0U; /* rows of every map read together */
#if !RONELD_USE_DSP
    if (contiguous) {
        done = threshold_pass_together(maps, rowmax, max_u8, max_f, bad);
    }
#endif
    /* maps in reverse order: the extraction then starts with the maps read
     * last, which are still in cache */
    for (uint32_t kk = maps->count; kk > 0U; --kk) {
        uint32_t k = kk - 1U;
        uint32_t r0 = done;
#if RONELD_USE_DSP
        if (contiguous && maps->dtype == RONELD_DTYPE_U8) {
            /* whole pairs of rows of a CHW map in one call */
            const uint8_t *p = (const uint8_t *)maps->data + roneld_map_offset(maps, k, 0U, 0U);
            uint32_t pairs = maps->height / RONELD_ROWMAX_ROWS;
            uint8_t m = threshold_segments_u8(p, pairs, RONELD_ROWMAX_ROWS * maps->width,
                                              rowmax + (size_t)k * RONELD_ROWMAX_LEN);
            *max_u8 = m > *max_u8 ? m : *max_u8;
            r0 = pairs * RONELD_ROWMAX_ROWS;
        }
#endif
        for (uint32_t r = r0; r < maps->height; r += RONELD_ROWMAX_ROWS) {
            uint8_t m = threshold_pair(maps, k, r, max_u8, max_f, bad);
            if (rowmax != NULL) {
                rowmax[(size_t)k * RONELD_ROWMAX_LEN + r / RONELD_ROWMAX_ROWS] = m;
            }
        }
    }
}

roneld_status_t roneld_threshold_unchecked(const roneld_maps_t *maps, roneld_scan_t *scan,
                                           uint8_t *rowmax)
{
    uint32_t max_u8 = 0U;
    float max_f = 0.0f;
    int bad = 0;
    threshold_pass(maps, rowmax, &max_u8, &max_f, &bad);
    if (bad) {
        return RONELD_ERR_MAP_VALUE;
    }
    uint32_t t;
    if (maps->dtype == RONELD_DTYPE_U8) {
        t = threshold_u8_rule(max_u8);
        scan->threshold_raw = (float)t;
        scan->threshold = (float)t / RONELD_U8_MAX_F;
    } else {
        /* Decision (docs/ALGORITHM.md): the 8-bit rule on the 255 scale, so an
         * 8-bit map divided by 255 gets exactly the same threshold. */
        t = threshold_u8_rule((uint32_t)(max_f * RONELD_U8_MAX_F + 0.5f));
        scan->threshold_raw = (float)t / RONELD_U8_MAX_F;
        scan->threshold = scan->threshold_raw;
    }
    /* rows whose 8-bit bound is below `row_skip` cannot hold a value >= T */
    uint32_t b = 0U;
    if (maps->dtype == RONELD_DTYPE_U8) {
        b = t;
    } else {
        while (b < RONELD_U8_MAX && (float)b / RONELD_U8_MAX_F < scan->threshold_raw) {
            ++b;
        }
    }
    scan->row_skip = (uint8_t)b;
    scan->rowmax = rowmax;
    return RONELD_OK;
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
    roneld_scan_t scan;
    st = roneld_threshold_unchecked(maps, &scan, NULL);
    if (st != RONELD_OK) {
        return st;
    }
    *threshold = scan.threshold;
    if (threshold_raw != NULL) {
        *threshold_raw = scan.threshold_raw;
    }
    return RONELD_OK;
}
