/*
 * fuzz_roneld.c - libFuzzer harness over libroneld's public API: no input crashes it, and a
 * rejected frame leaves tracker and result unchanged.
 *
 * The first FUZZ_HEADER bytes of an input choose the map geometry (K, H, W,
 * some at or just past the compile-time limits), the element type, the
 * layout (CHW, HWC, padded custom strides, zero strides, a buffer one element
 * too short), the preset and config knobs, the float encoding (value / 255,
 * raw bit patterns, injected NaN / infinity / out-of-range values) and the
 * number of frames, and the map-to-image fields (identity, scaled, extreme, or
 * invalid in the first frame); the rest is map content, tiled over the buffer. The
 * buffer is allocated with exactly `length` elements so that AddressSanitizer
 * sees any read outside it.
 *
 * With bit 0x40 of header byte 5 the input feeds roneld_process_lanes()
 * instead: frame size, lane count, point counts, rows, x, confidences, sigmas
 * and slot hints all come from the input (fuzz_lanes()), each lane in a
 * buffer of exactly its size.
 *
 * Oracles (each violation aborts, which libFuzzer reports as a crash):
 *   - on an error, the tracker state and the result are unchanged (roneld.h);
 *   - on success, every reported number is finite and in its documented range;
 *   - every lane of all_lanes is checked as the ego lanes are, they are ordered
 *     left to right at the bottom row, their slots count outwards from the
 *     centre (-2, -1, +1, +2) and the ego lanes are among them with slot -1 / +1;
 *   - roneld_tracker_track() and roneld_lane_polyline() succeed on what
 *     roneld_process() reported, within RONELD_POLYLINE_MAX(), and fail with
 *     the documented codes on bad arguments.
 * Build and run: make fuzz (FUZZ_SECONDS); replay: make fuzz-regress.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "roneld.h"
#include "roneld_stages.h"

#define FUZZ_HEADER     16U
#define FUZZ_SMALL_H    48U /* usual heights 1..48: fast, still >= 20 rows for the stride */
#define FUZZ_SMALL_W    96U /* usual widths 1..96 */
#define FUZZ_MAX_FRAMES 4U
/* Frames of a map at a limit (height > FUZZ_SMALL_H or width > FUZZ_SMALL_W): such inputs
 * were a sixth of a grown corpus but four fifths of its map elements; the tracking across
 * frames is the same code at any size, so two frames of them suffice. */
#define FUZZ_MAX_FRAMES_LARGE 2U
#define FUZZ_MAX_PAD          3U /* extra elements per row / map in padded layouts */
#define FUZZ_HALF_PI          1.57079637f
#define FUZZ_ANGLE_TOL        1e-5f

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define FUZZ_CHECK(cond)                                                                           \
    do {                                                                                           \
        if (!(cond)) {                                                                             \
            fprintf(stderr, "fuzz_roneld: check failed at line %d: %s\n", __LINE__, #cond);        \
            abort();                                                                               \
        }                                                                                          \
    } while (0)

typedef struct fuzz_input_s {
    const uint8_t *head;
    const uint8_t *body;
    size_t body_len;
} fuzz_input_t;

static uint8_t fuzz_byte(const fuzz_input_t *in, size_t i)
{
    return (in->body_len == 0U) ? 0U : in->body[i % in->body_len];
}

static int fuzz_finite(float v)
{
    return isfinite(v) != 0;
}

/* Map geometry from header bytes 0..4: mostly small, sometimes at the limits. */
static void fuzz_geometry(const uint8_t *h, uint32_t *k, uint32_t *height, uint32_t *width)
{
    *k = (uint32_t)(h[0] % (RONELD_MAX_MAPS + 2U)); /* 0 and MAX + 1 are invalid */
    uint32_t hh = (uint32_t)h[1] | ((uint32_t)h[2] << 8);
    uint32_t ww = (uint32_t)h[3] | ((uint32_t)h[4] << 8);
    switch (h[2] >> 6) {
    case 3U:
        *height = RONELD_MAX_HEIGHT + (hh & 1U); /* the limit, or one past it */
        break;
    case 2U:
        *height = 0U;
        break;
    default:
        *height = 1U + hh % FUZZ_SMALL_H;
        break;
    }
    switch (h[4] >> 6) {
    case 3U:
        *width =
            (*height > FUZZ_SMALL_H) ? (1U + ww % FUZZ_SMALL_W) : (RONELD_MAX_WIDTH + (ww & 1U));
        break;
    case 2U:
        *width = 0U;
        break;
    default:
        *width = 1U + ww % FUZZ_SMALL_W;
        break;
    }
}

/* Strides and buffer length from header byte 6 (layout) and 7 (padding). */
static void fuzz_layout(const uint8_t *h, roneld_maps_t *m, uint32_t k, uint32_t height,
                        uint32_t width)
{
    const size_t kk = (k == 0U) ? 1U : k;
    const size_t row_pad = h[7] % (FUZZ_MAX_PAD + 1U);
    const size_t map_pad = (h[7] >> 4) % (FUZZ_MAX_PAD + 1U);
    size_t hh = (height == 0U) ? 1U : height;
    size_t ww = (width == 0U) ? 1U : width;
    switch (h[6] % 5U) {
    case 0U: /* CHW */
        m->col_stride = 1U;
        m->row_stride = ww;
        m->map_stride = ww * hh;
        break;
    case 1U: /* HWC */
        m->col_stride = kk;
        m->row_stride = ww * kk;
        m->map_stride = 1U;
        break;
    case 2U: /* padded CHW, as a cropped tensor */
        m->col_stride = 1U;
        m->row_stride = ww + row_pad;
        m->map_stride = (ww + row_pad) * hh + map_pad;
        break;
    case 3U: /* zero strides: every map / column reads the same elements */
        m->col_stride = (h[7] & 1U) ? 0U : 1U;
        m->row_stride = ww;
        m->map_stride = 0U;
        break;
    default: /* transposed: columns far apart */
        m->col_stride = hh;
        m->row_stride = 1U;
        m->map_stride = ww * hh;
        break;
    }
    size_t last = (kk - 1U) * m->map_stride + (hh - 1U) * m->row_stride + (ww - 1U) * m->col_stride;
    m->length = last + 1U;
    if ((h[6] & 0x80U) && (m->length > 1U)) {
        m->length -= 1U; /* one element short: must be RONELD_ERR_STRIDE */
    }
}

static void fuzz_config(const uint8_t *h, roneld_config_t *cfg)
{
    /* the three presets: roneldv2, roneld, robust */
    const uint32_t preset = ((h[9] & 1U) | ((h[14] >> 1) & 2U)) % 3U;
    FUZZ_CHECK(roneld_config_default(cfg, (roneld_preset_t)preset) == RONELD_OK);
    if (h[9] & 0x02U) {
        cfg->alpha = (float)(h[10] % 101U) / 100.0f; /* 0 is invalid */
    }
    if (h[9] & 0x04U) {
        cfg->match_sigma = (float)h[11] / 8.0f;
    }
    if (h[9] & 0x08U) {
        cfg->cache_capacity = (uint8_t)(h[12] % (RONELD_MAX_TRACKS + 2U)); /* 0, MAX + 1 invalid */
    }
    if (h[9] & 0x10U) {
        cfg->use_variance = (uint8_t)(h[13] & 1U);
        cfg->use_subpixel = (uint8_t)((h[13] >> 1) & 1U);
        cfg->use_sigma_match = (uint8_t)((h[13] >> 2) & 1U);
        cfg->use_merge = (uint8_t)((h[13] >> 3) & 1U);
        cfg->weighting = (uint8_t)((h[13] >> 4) & 1U);
        cfg->use_row_walk = (uint8_t)((h[13] >> 5) & 1U);
    }
    if (h[9] & 0x20U) {
        cfg->center_ratio = (float)h[10] / 255.0f;
        cfg->lane_ratio = (float)(h[11] % 100U) / 100.0f;
        cfg->ego_left_map = (uint8_t)(h[12] % 6U);
        cfg->ego_right_map = (h[12] & 0x80U) ? (uint8_t)RONELD_NO_MAP : (uint8_t)(h[13] % 6U);
    }
    if (h[9] & 0x40U) {
        cfg->search_limit_ratio = (float)(h[10] + 1U) / 256.0f;
        cfg->weight_floor = (float)(h[11] + 1U) / 256.0f;
    }
    if (h[9] & 0x80U) { /* the robust preset's knobs on any preset; 2 is an invalid flag */
        cfg->use_own_top = (uint8_t)((h[14] >> 3) % 3U);
        cfg->use_bias_correction = (uint8_t)((h[14] >> 5) & 1U);
        cfg->coast_limit = (uint8_t)(h[14] >> 6);
        /* lane-absent decision: off, the robust preset's 1, 4, and the largest count */
        static const uint8_t absent[4] = {0U, 1U, 4U, 255U};
        cfg->absent_points = absent[h[14] & 3U];
        cfg->merge_gate = (float)(h[13] >> 6) * 0.75f - 0.25f; /* -0.25 is invalid */
    }
}

/* The map-to-image fields of frame `f` from the top bits of header byte 8: mostly
 * the identity (0, as roneld_maps_chw); choice 4 a bad field in the first frame,
 * picked by header byte 7, which must give RONELD_ERR_ARG and leave everything
 * unchanged, then the identity; 5..7 a downsampled, an anisotropic and an
 * extreme transform (the seeds with byte 8 at 0xFF take the extreme one). */
static void fuzz_map_to_image(const uint8_t *h, uint32_t f, roneld_maps_t *m)
{
    static const float good[3][4] = {
        {2.0f, 2.0f, 0.5f, 0.5f},
        {8.0f, 4.0f, 3.5f, -100.0f},
        {RONELD_MAP_SCALE_MAX, RONELD_MAP_SCALE_MIN, -RONELD_MAP_OFFSET_MAX, RONELD_MAP_OFFSET_MAX},
    };
    /* a field index and its value: -0 is a valid scale (means 1), the others are not */
    static const float bad[8] = {-1.0f,
                                 NAN,
                                 INFINITY,
                                 2.0f * RONELD_MAP_SCALE_MAX,
                                 0.5f * RONELD_MAP_SCALE_MIN,
                                 -0.0f,
                                 2.0f * RONELD_MAP_OFFSET_MAX,
                                 -INFINITY};
    const uint32_t choice = (uint32_t)h[8] >> 5;
    float v[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    if (choice >= 5U) {
        memcpy(v, good[choice - 5U], sizeof(v));
    } else if (choice == 4U && f == 0U) {
        const uint32_t b = (uint32_t)h[7] >> 5;
        v[b < 5U ? (b & 1U) : 2U + (b & 1U)] = bad[b];
    }
    m->scale_x = v[0];
    m->scale_y = v[1];
    m->offset_x = v[2];
    m->offset_y = v[3];
}

/* Fill the buffer for frame `f`: bytes, or floats by the encoding of header byte 15. */
/* Copy `count` elements of `elem` bytes from the cyclic sequence `tile` (tile_len elements),
 * starting at element `start`, with memcpy: a loop per element would be instrumented by
 * -fsanitize=fuzzer's comparison tracing and made the harness, not the library, 85-90 % of a
 * run. */
static void fuzz_tile_copy(uint8_t *dst, size_t count, const uint8_t *tile, size_t tile_len,
                           size_t elem, size_t start)
{
    size_t pos = start % tile_len;
    while (count > 0U) {
        const size_t run = (tile_len - pos < count) ? tile_len - pos : count;
        memcpy(dst, tile + pos * elem, run * elem);
        dst += run * elem;
        count -= run;
        pos = 0U;
    }
}

/* The map content: the body tiled over the buffer from `shift` (element i is what
 * fuzz_byte(in, i + shift) gives, or for raw bit patterns the four bytes from 4 i + shift). */
static void fuzz_fill(const fuzz_input_t *in, void *buf, size_t length, roneld_dtype_t dtype,
                      uint32_t f)
{
    const size_t shift = (size_t)f * 7U; /* frames differ a little */
    const size_t elem = (dtype == RONELD_DTYPE_U8) ? 1U : sizeof(float);
    if (in->body_len == 0U) {
        memset(buf, 0, length * elem); /* all bytes zero: 0 and 0.0f */
        return;
    }
    const uint8_t enc = in->head[15];
    if ((dtype == RONELD_DTYPE_U8) || ((enc & 3U) == 1U)) {
        /* u8, or raw float bit patterns (NaN, infinities, negatives, huge), little-endian */
        fuzz_tile_copy(buf, length * elem, in->body, in->body_len, 1U, shift);
    } else {
        float *scaled = malloc(in->body_len * sizeof(float));
        FUZZ_CHECK(scaled != NULL);
        for (size_t i = 0U; i < in->body_len; i++) {
            scaled[i] = (float)in->body[i] / 255.0f;
        }
        fuzz_tile_copy(buf, length, (const uint8_t *)scaled, in->body_len, sizeof(float), shift);
        free(scaled);
    }
    float *v = buf;
    if ((dtype != RONELD_DTYPE_U8) && ((enc & 3U) == 2U) && (length > 0U)) {
        static const float special[4] = {NAN, INFINITY, -0.25f, 1.0009766f}; /* one special */
        v[(size_t)(enc >> 2) % length] = special[(enc >> 6) & 3U];
    }
}

/* The rows of a lane's frame: its points lie on map rows [-0.5, H - 0.5] through
 * the map-to-image fields (identity for map-pixel lanes), its bottom row is
 * that of map row H - 1, and RONELD_POLYLINE_MAX takes scale_y * H + 1 rows
 * (roneld.h: the 1 covers the rounding of an offset). */
typedef struct fuzz_rows_s {
    float y_lo;
    float y_hi;
    float y_bottom;
    float rows;
} fuzz_rows_t;

static fuzz_rows_t fuzz_rows(uint32_t height, float scale_y, float offset_y)
{
    const float sy = (scale_y == 0.0f) ? 1.0f : scale_y;
    const int image = scale_y != 0.0f || offset_y != 0.0f;
    fuzz_rows_t r;
    r.y_lo = sy * -0.5f + offset_y;
    r.y_hi = sy * ((float)height - 0.5f) + offset_y;
    r.y_bottom = sy * ((float)height - 1.0f) + offset_y;
    r.rows = sy * (float)height + (image ? 1.0f : 0.0f);
    return r;
}

/* `tracked`: the lane comes from the tracker (track id set), not from roneld_lane_build. */
static void fuzz_check_lane(const roneld_lane_t *l, uint32_t k, const fuzz_rows_t *rows, float step,
                            int tracked)
{
    FUZZ_CHECK(l->present <= 1U);
    if (l->present == 0U) {
        return;
    }
    FUZZ_CHECK(l->n_points <= RONELD_MAX_POINTS);
    FUZZ_CHECK(l->map_index < k);
    FUZZ_CHECK(!tracked || l->track_id >= 1U);
    FUZZ_CHECK(l->is_curve <= 1U && l->drawn_as_curve <= 1U && l->seen <= 1U);
    const float f[] = {l->r,        l->theta, l->a,          l->b,     l->top_y,
                       l->bottom_y, l->sigma, l->confidence, l->weight};
    for (size_t i = 0U; i < sizeof(f) / sizeof(f[0]); i++) {
        FUZZ_CHECK(fuzz_finite(f[i]));
    }
    FUZZ_CHECK(l->theta > -FUZZ_HALF_PI - FUZZ_ANGLE_TOL &&
               l->theta <= FUZZ_HALF_PI + FUZZ_ANGLE_TOL);
    FUZZ_CHECK(l->confidence >= 0.0f && l->confidence <= 1.0f);
    FUZZ_CHECK(l->weight >= 0.0f && l->sigma >= 0.0f);
    FUZZ_CHECK(l->top_y <= l->bottom_y);
    for (uint32_t i = 0U; i < l->n_points; i++) {
        const roneld_point_t *p = &l->points[i];
        FUZZ_CHECK(fuzz_finite(p->x) && fuzz_finite(p->y) && fuzz_finite(p->sigma));
        FUZZ_CHECK(p->confidence >= 0.0f && p->confidence <= 1.0f);
        FUZZ_CHECK(p->y >= rows->y_lo && p->y <= rows->y_hi);
    }
    /* the polyline fits in the documented capacity */
    float used_step = (step == 0.0f) ? RONELD_POLYLINE_ROW_STEP : step;
    size_t cap = RONELD_POLYLINE_MAX(rows->rows, used_step);
    float *xy = malloc(2U * cap * sizeof(float));
    FUZZ_CHECK(xy != NULL);
    size_t n = 0U;
    roneld_status_t st = roneld_lane_polyline(l, step, xy, cap, &n);
    FUZZ_CHECK(st == RONELD_OK);
    FUZZ_CHECK(n >= 1U && n <= cap);
    for (size_t i = 0U; i < 2U * n; i++) {
        FUZZ_CHECK(fuzz_finite(xy[i]));
    }
    if (n > 1U) {
        size_t need = 0U;
        FUZZ_CHECK(roneld_lane_polyline(l, step, xy, n - 1U, &need) == RONELD_ERR_BUFFER);
        FUZZ_CHECK(need == n);
    }
    FUZZ_CHECK(roneld_lane_polyline(l, -1.0f, xy, cap, &n) == RONELD_ERR_ARG);
    free(xy);
}

/* all_lanes: checked lanes, left to right, slots ..., -2, -1, +1, +2, ...,
 * the ego lanes among them unchanged. */
static void fuzz_check_all_lanes(const roneld_result_t *res, uint32_t k, const fuzz_rows_t *rows,
                                 float step)
{
    FUZZ_CHECK(res->n_lanes <= RONELD_MAX_OUTPUT_LANES);
    int found[2] = {0, 0};
    float prev_x = -INFINITY;
    float prev_tol = 0.0f;
    int prev_slot = -1000;
    for (uint32_t i = 0U; i < res->n_lanes; i++) {
        const roneld_lane_t *l = &res->all_lanes[i];
        FUZZ_CHECK(l->present == 1U);
        fuzz_check_lane(l, k, rows, step, 1);
        /* left to right at the bottom row (ordered in map pixels: lanes moved to
         * image pixels may swap by rounding where two cross that row at one x); each
         * lane's a y + b carries its own rounding, so both lanes' bounds are allowed */
        float xb = l->a * rows->y_bottom + l->b;
        float tol = 1e-5f * (fabsf(l->a * rows->y_bottom) + fabsf(l->b) + 1.0f);
        FUZZ_CHECK(xb >= prev_x - (tol + prev_tol));
        prev_x = xb;
        prev_tol = tol;
        FUZZ_CHECK(l->slot != 0);
        FUZZ_CHECK(prev_slot == -1000 || l->slot == prev_slot + 1 ||
                   (prev_slot == -1 && l->slot == 1));
        FUZZ_CHECK(prev_slot != -1000 || l->slot < 0 || l->slot == 1);
        prev_slot = l->slot;
        for (uint32_t s = 0U; s < 2U; s++) {
            const roneld_lane_t *ego = &res->lanes[s];
            if (ego->present && ego->track_id == l->track_id) {
                FUZZ_CHECK(l->slot == (s == 0U ? -1 : 1));
                FUZZ_CHECK(ego->slot == l->slot);
                FUZZ_CHECK(memcmp(ego, l, sizeof(*l)) == 0);
                found[s] = 1;
            }
        }
    }
    FUZZ_CHECK(prev_slot == -1000 || prev_slot == -1 || prev_slot > 0);
    for (uint32_t s = 0U; s < 2U; s++) {
        FUZZ_CHECK(found[s] == (int)res->lanes[s].present);
    }
    for (uint32_t i = res->n_lanes; i < RONELD_MAX_OUTPUT_LANES; i++) {
        FUZZ_CHECK(res->all_lanes[i].present == 0U);
    }
}

static void fuzz_check_result(const roneld_tracker_t *t, const roneld_result_t *res,
                              const roneld_config_t *cfg, uint32_t k, const fuzz_rows_t *rows,
                              uint32_t height, float step)
{
    FUZZ_CHECK(res->curve_mode <= 1U);
    FUZZ_CHECK(res->n_detected <= k);
    FUZZ_CHECK(res->n_tracked <= cfg->cache_capacity);
    FUZZ_CHECK(fuzz_finite(res->threshold) && res->threshold >= 0.0f && res->threshold <= 1.0f);
    fuzz_check_lane(&res->lanes[RONELD_SIDE_LEFT], k, rows, step, 1);
    fuzz_check_lane(&res->lanes[RONELD_SIDE_RIGHT], k, rows, step, 1);
    fuzz_check_all_lanes(res, k, rows, step);
    uint32_t count = roneld_tracker_track_count(t);
    FUZZ_CHECK(count == res->n_tracked);
    roneld_lane_t lane;
    const fuzz_rows_t map_rows = fuzz_rows(height, 0.0f, 0.0f); /* the cache: map pixels */
    for (uint32_t i = 0U; i < count; i++) {
        FUZZ_CHECK(roneld_tracker_track(t, i, &lane) == RONELD_OK);
        fuzz_check_lane(&lane, k, &map_rows, step, 1);
    }
    FUZZ_CHECK(roneld_tracker_track(t, count, &lane) == RONELD_ERR_ARG);
}

/* One side of the lanes-in frame from two header bytes: usually CULane-like,
 * sometimes 0 or at / one past RONELD_MAX_FRAME_SIDE. */
static uint32_t fuzz_frame_side(uint8_t lo, uint8_t hi, uint32_t usual)
{
    uint32_t v = (uint32_t)lo | ((uint32_t)(hi & 0x3FU) << 8);
    switch (hi >> 6) {
    case 3U:
        return RONELD_MAX_FRAME_SIDE + (v & 1U);
    case 2U:
        return (v & 1U) ? 0U : 1U;
    default:
        return 1U + v % usual;
    }
}

/* The lanes of frame f into exact-size buffers; returns the lane count. */
static uint32_t fuzz_lanes_fill(const fuzz_input_t *in, uint32_t f, uint32_t count, uint32_t width,
                                uint32_t height, roneld_lane_in_t *lanes, float **bufs)
{
    const uint8_t *h = in->head;
    size_t pos = (size_t)f * 131U;
    for (uint32_t i = 0U; i < count; i++) {
        uint8_t b0 = fuzz_byte(in, pos++);
        uint32_t n = (b0 == 255U)   ? (RONELD_MAX_INPUT_POINTS + 1U)
                     : (b0 == 254U) ? 0U
                                    : 1U + b0 % 48U;
        int with_conf = (h[13] >> (i % 4U)) & 1U;
        int with_sigma = (h[12] >> (i % 4U)) & 1U;
        size_t per = 2U + (with_conf ? 1U : 0U) + (with_sigma ? 1U : 0U);
        bufs[i] = malloc((n > 0U ? n : 1U) * per * sizeof(float));
        FUZZ_CHECK(bufs[i] != NULL);
        float *xy = bufs[i];
        float *conf = with_conf ? xy + 2U * n : NULL;
        float *sig = with_sigma ? xy + (2U + (with_conf ? 1U : 0U)) * n : NULL;
        float y = (float)fuzz_byte(in, pos++) * (float)height / 512.0f;
        float x0 = (float)fuzz_byte(in, pos++) * (float)width / 255.0f;
        float slope = ((float)fuzz_byte(in, pos++) - 128.0f) / 64.0f;
        float dy = 1.0f + (float)(fuzz_byte(in, pos++) % 32U) * (float)height / 256.0f;
        for (uint32_t j = 0U; j < n; j++) {
            uint8_t b = fuzz_byte(in, pos + j);
            xy[2U * j] = x0 + slope * (y - (float)height / 2.0f) + (float)(b % 16U) - 8.0f;
            xy[2U * j + 1U] = y;
            if (conf != NULL) {
                conf[j] = (float)b / 255.0f; /* 0 is out of range */
            }
            if (sig != NULL) {
                sig[j] = (float)(b % 64U) / 4.0f; /* 0 is out of range */
            }
            y += ((h[7] & 1U) && b == 7U) ? 0.0f : dy; /* a repeated row now and then */
        }
        if ((h[15] & 0x10U) && n > 0U) { /* one special value */
            static const float special[4] = {NAN, INFINITY, -1.0f, 1e9f};
            xy[(size_t)(h[15] >> 5) % (2U * n)] = special[(h[15] >> 2) & 3U];
        }
        pos += n;
        lanes[i].xy = xy;
        lanes[i].confidence = conf;
        lanes[i].sigma = sig;
        lanes[i].n_points = n;
        lanes[i].slot = (int32_t)(fuzz_byte(in, pos++) % 7U) - 2; /* -2 and 4 are out of range */
        if (h[6] & 1U) {
            lanes[i].slot = RONELD_SLOT_UNKNOWN;
        }
    }
    return count;
}

/* Lanes-in mode: frames of detected lanes through roneld_process_lanes(). */
static void fuzz_lanes(const fuzz_input_t *in)
{
    static roneld_tracker_t tracker, tracker_copy;
    static roneld_result_t res, res_copy;
    const uint8_t *h = in->head;
    const uint32_t height = fuzz_frame_side(h[1], h[2], 600U);
    const uint32_t width = fuzz_frame_side(h[3], h[4], 1700U);
    const uint32_t count = (uint32_t)(h[0] % (RONELD_MAX_INPUT_LANES + 2U)); /* MAX + 1 invalid */
    roneld_config_t cfg;
    fuzz_config(h, &cfg);
    if (roneld_init(&tracker, &cfg) != RONELD_OK) {
        return;
    }
    const float step = (float)(h[8] % 12U) * 0.75f;
    const uint32_t frames = 1U + h[14] % FUZZ_MAX_FRAMES;
    roneld_lane_in_t lanes[RONELD_MAX_INPUT_LANES + 1U];
    float *bufs[RONELD_MAX_INPUT_LANES + 1U];
    uint32_t ok_frames = 0U;
    for (uint32_t f = 0U; f < frames; f++) {
        uint32_t n = fuzz_lanes_fill(in, f, count, width, height, lanes, bufs);
        memcpy(&tracker_copy, &tracker, sizeof(tracker));
        memcpy(&res_copy, &res, sizeof(res));
        roneld_status_t st =
            roneld_process_lanes(&tracker, (h[5] & 0x20U) ? NULL : lanes, n, width, height, &res);
        if (st != RONELD_OK) {
            FUZZ_CHECK(memcmp(&tracker_copy, &tracker, offsetof(roneld_tracker_t, dets)) == 0);
            FUZZ_CHECK(memcmp(&res_copy, &res, sizeof(res)) == 0);
            FUZZ_CHECK(st == RONELD_ERR_ARG || st == RONELD_ERR_NULL || st == RONELD_ERR_MAP_SIZE ||
                       st == RONELD_ERR_GEOMETRY);
        } else {
            ok_frames++;
            FUZZ_CHECK(res.frame == ok_frames);
            FUZZ_CHECK(res.n_detected <= n);
            const fuzz_rows_t rows = fuzz_rows(height, 0.0f, 0.0f);
            fuzz_check_result(&tracker, &res, &cfg, n > 0U ? n : 1U, &rows, height, step);
            for (uint32_t i = 0U; i < res.n_lanes; i++) {
                FUZZ_CHECK(res.all_lanes[i].map_index < n);
            }
        }
        for (uint32_t i = 0U; i < n; i++) {
            free(bufs[i]);
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static uint8_t zero_head[FUZZ_HEADER];
    static roneld_tracker_t tracker, tracker_copy;
    static roneld_result_t res, res_copy;
    fuzz_input_t in;
    in.head = (size >= FUZZ_HEADER) ? data : zero_head;
    in.body = (size >= FUZZ_HEADER) ? data + FUZZ_HEADER : data;
    in.body_len = (size >= FUZZ_HEADER) ? size - FUZZ_HEADER : size;
    const uint8_t *h = in.head;
    if (h[5] & 0x40U) {
        fuzz_lanes(&in);
        return 0;
    }

    uint32_t k, height, width;
    fuzz_geometry(h, &k, &height, &width);
    roneld_dtype_t dtype = (roneld_dtype_t)(h[5] & 1U);
    roneld_maps_t maps;
    memset(&maps, 0, sizeof(maps));
    fuzz_layout(h, &maps, k, height, width);
    maps.count = k;
    maps.height = height;
    maps.width = width;
    maps.dtype = (h[5] & 0x80U) ? (roneld_dtype_t)(2 + (h[5] & 0x0F)) : dtype;
    const size_t elem = (dtype == RONELD_DTYPE_U8) ? 1U : sizeof(float);
    void *buf = malloc(maps.length * elem);
    FUZZ_CHECK(buf != NULL);
    maps.data = buf;

    roneld_config_t cfg;
    fuzz_config(h, &cfg);
    const float step = (float)(h[8] % 12U) * 0.75f; /* 0 = default step */
    roneld_status_t st = roneld_init(&tracker, &cfg);
    FUZZ_CHECK((st == RONELD_OK) == (roneld_config_check(&cfg) == RONELD_OK));
    if (st != RONELD_OK) {
        FUZZ_CHECK(st == RONELD_ERR_CONFIG);
        free(buf);
        return 0;
    }
    const int large = (height > FUZZ_SMALL_H) || (width > FUZZ_SMALL_W);
    const uint32_t frames = 1U + h[14] % (large ? FUZZ_MAX_FRAMES_LARGE : FUZZ_MAX_FRAMES);
    uint32_t ok_frames = 0U;
    uint32_t last_ok = 0U;
    for (uint32_t f = 0U; f < frames; f++) {
        fuzz_fill(&in, buf, maps.length, dtype, f);
        fuzz_map_to_image(h, f, &maps);
        memcpy(&tracker_copy, &tracker, sizeof(tracker));
        memcpy(&res_copy, &res, sizeof(res));
        st = roneld_process(&tracker, &maps, &res);
        if (st != RONELD_OK) {
            /* roneld.h: on an error the tracker state (every field before the
             * per-frame scratch, which starts at `dets`) and `result` are unchanged */
            FUZZ_CHECK(memcmp(&tracker_copy, &tracker, offsetof(roneld_tracker_t, dets)) == 0);
            FUZZ_CHECK(memcmp(&res_copy, &res, sizeof(res)) == 0);
            FUZZ_CHECK(st < 0 && st >= RONELD_ERR_ARG);
            FUZZ_CHECK(roneld_status_str(st) != NULL);
            continue;
        }
        ok_frames++;
        last_ok = f;
        FUZZ_CHECK(res.frame == ok_frames);
        FUZZ_CHECK(roneld_maps_check(&maps) == RONELD_OK);
        const fuzz_rows_t rows = fuzz_rows(height, maps.scale_y, maps.offset_y);
        fuzz_check_result(&tracker, &res, &cfg, k, &rows, height, step);
    }
    /* a reset forgets the lanes, keeps the config; the next frame counts from 1 */
    FUZZ_CHECK(roneld_reset(&tracker) == RONELD_OK);
    FUZZ_CHECK(roneld_tracker_track_count(&tracker) == 0U);
    if (ok_frames > 0U) {
        fuzz_fill(&in, buf, maps.length, dtype, last_ok); /* a frame it accepted */
        fuzz_map_to_image(h, last_ok, &maps);
        FUZZ_CHECK(roneld_process(&tracker, &maps, &res) == RONELD_OK);
        FUZZ_CHECK(res.frame == 1U);
        /* the stage functions accept what roneld_process accepted */
        float thr = 0.0f, thr_raw = 0.0f;
        FUZZ_CHECK(roneld_threshold(&maps, &thr, &thr_raw) == RONELD_OK);
        roneld_point_t pts[RONELD_MAX_POINTS];
        uint32_t n = 0U;
        st = roneld_extract_points(&maps, 0U, thr_raw, pts, (uint32_t)(h[8] % 4U), &n);
        FUZZ_CHECK(st == RONELD_OK || st == RONELD_ERR_BUFFER);
        roneld_lane_t lane;
        roneld_work_t work;
        FUZZ_CHECK(roneld_lane_build(&maps, k - 1U, thr_raw, &cfg, &work, &lane) == RONELD_OK);
        const fuzz_rows_t map_rows = fuzz_rows(height, 0.0f, 0.0f); /* stages: map pixels */
        fuzz_check_lane(&lane, k, &map_rows, step, 0);
    }
    free(buf);
    return 0;
}
