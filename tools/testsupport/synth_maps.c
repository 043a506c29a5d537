/*
 * synth_maps.c - the synthetic frames of synth_maps.h. The geometry constants
 * below are picked to look like ENet-SAD maps of the CULane sample (lanes
 * from the bottom edge up to about 40 % of the height, ridges a few pixels
 * wide); they are test data, not algorithm parameters.
 */
#include "synth_maps.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#define SYNTH_HORIZON           0.40f   /* vanishing row, share of H from the top */
#define SYNTH_LANE_TOP          0.45f   /* lanes end here, share of H from the top */
#define SYNTH_WEAVE_PX          0.04f   /* lateral weave amplitude, share of W */
#define SYNTH_WEAVE_RATE        0.21f   /* weave phase per frame, rad */
#define SYNTH_BEND              0.10f   /* road bend at the lane top, share of W */
#define SYNTH_BEND_RATE         0.09f   /* bend phase per frame, rad */
#define SYNTH_SIGMA_NEAR        0.006f  /* ridge sigma at the bottom row, share of W */
#define SYNTH_SIGMA_FAR         0.0015f /* ridge sigma at the lane top, share of W */
#define SYNTH_PEAK              230.0f  /* ridge peak value of the ego lanes */
#define SYNTH_NOISE_MAX         24U     /* background noise values are 0..23 */
#define SYNTH_NOISE_SHARE       16U     /* one background pixel in 16 is noisy */
#define SYNTH_DROPOUT_PERIOD    5U      /* the last map is blank every 5th frame */
#define SYNTH_SALT_SHARE        10U     /* salt-and-pepper: 10 % of the pixels */
#define SYNTH_SHORT_LANE        0.30f   /* scattered lanes: length, share of H */
#define SYNTH_RAMP_SIGMA        0.04f   /* ramp: ridge sigma, share of W */
#define SYNTH_RAMP_FLOOR        0.6f    /* ramp: brightness at the bottom row, share of the top's */
#define SYNTH_U8_MAX            255U
#define SYNTH_THRESHOLD_DIVISOR 3U /* docs/ALGORITHM.md 2.1: T = max / 3 */

static const char *const synth_names[SYNTH_KIND_COUNT] = {
    "drive", "all255", "saltpepper", "checkerboard", "rowsabove", "scattered", "ramp",
};

const char *synth_kind_name(synth_kind_t kind)
{
    return ((uint32_t)kind < (uint32_t)SYNTH_KIND_COUNT) ? synth_names[kind] : NULL;
}

synth_kind_t synth_kind_parse(const char *name)
{
    for (uint32_t i = 0U; i < (uint32_t)SYNTH_KIND_COUNT; i++) {
        if (strcmp(name, synth_names[i]) == 0) {
            return (synth_kind_t)i;
        }
    }
    return SYNTH_KIND_COUNT;
}

/* xorshift32 (Marsaglia 2003): a small deterministic generator. */
static uint32_t synth_rand(uint32_t *state)
{
    uint32_t x = *state;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    *state = x;
    return x;
}

static float synth_unit(uint32_t *state)
{
    return (float)(synth_rand(state) >> 8) / 16777216.0f; /* 24 bits -> [0, 1) */
}

static void synth_put_max(uint8_t *px, float v)
{
    if (v > (float)SYNTH_U8_MAX) {
        v = (float)SYNTH_U8_MAX;
    }
    uint8_t q = (uint8_t)(v + 0.5f);
    if (q > *px) {
        *px = q;
    }
}

/* One Gaussian ridge x(row) = x0 + (x1 - x0) * t + bend * t^2 from row_bot up to row_top. */
static void synth_ridge(uint8_t *map, uint32_t height, uint32_t width, float x_bottom, float x_top,
                        float bend, float row_top, float peak, uint32_t dash, uint32_t *state)
{
    const float w = (float)width;
    float row_span = (float)(height - 1U) - row_top;
    if (row_span < 1.0f) {
        row_span = 1.0f;
    }
    for (uint32_t row = 0U; row < height; row++) {
        float t =
            ((float)(height - 1U) - (float)row) / row_span; /* 0 at the bottom, 1 at the top */
        if ((t < 0.0f) || (t > 1.0f)) {
            continue;
        }
        if ((dash != 0U) && (((row / dash) % 3U) == 2U)) {
            continue; /* a gap of a dashed marking */
        }
        float xc = x_bottom + (x_top - x_bottom) * t + bend * t * t;
        float sigma = w * (SYNTH_SIGMA_NEAR + (SYNTH_SIGMA_FAR - SYNTH_SIGMA_NEAR) * t);
        float rowpeak = peak * (0.85f + 0.15f * synth_unit(state));
        int32_t c0 = (int32_t)floorf(xc - 3.0f * sigma);
        int32_t c1 = (int32_t)ceilf(xc + 3.0f * sigma);
        for (int32_t c = c0; c <= c1; c++) {
            if ((c < 0) || (c >= (int32_t)width)) {
                continue;
            }
            float d = ((float)c - xc) / sigma;
            synth_put_max(&map[(size_t)row * width + (size_t)c], rowpeak * expf(-0.5f * d * d));
        }
    }
}

static void synth_noise(uint8_t *maps, size_t n, uint32_t *state)
{
    for (size_t i = 0U; i < n; i++) {
        uint32_t r = synth_rand(state);
        if ((r % SYNTH_NOISE_SHARE) == 0U) {
            uint8_t v = (uint8_t)((r >> 8) % SYNTH_NOISE_MAX);
            if (v > maps[i]) {
                maps[i] = v;
            }
        }
    }
}

static void synth_drive(uint8_t *maps, uint32_t count, uint32_t height, uint32_t width,
                        uint32_t frame, uint32_t *state)
{
    const float w = (float)width;
    const float fr = (float)frame;
    const float weave = SYNTH_WEAVE_PX * w * sinf(SYNTH_WEAVE_RATE * fr);
    const float bend = SYNTH_BEND * w * sinf(SYNTH_BEND_RATE * fr);
    const float vanish_x = 0.5f * w - 0.5f * weave;
    const float row_top = SYNTH_LANE_TOP * (float)height;
    const float t_top = ((float)height - row_top) / ((float)height - SYNTH_HORIZON * (float)height);
    for (uint32_t k = 0U; k < count; k++) {
        uint8_t *map = &maps[(size_t)k * height * width];
        /* lanes spread over [-0.2 W, 1.2 W] at the bottom, left to right */
        float share = (count > 1U) ? ((float)k / (float)(count - 1U)) : 0.5f;
        float x_bottom = (-0.2f + 1.4f * share) * w + weave;
        float x_top = x_bottom + (vanish_x - x_bottom) * t_top;
        uint32_t ego = ((k == 1U) || (k == 2U) || (count < 3U)) ? 1U : 0U;
        float peak = (ego != 0U) ? SYNTH_PEAK : 0.7f * SYNTH_PEAK;
        uint32_t dash = (ego != 0U) ? 0U : (height / 12U + 1U);
        if ((k + 1U == count) && (count > 2U) && ((frame % SYNTH_DROPOUT_PERIOD) == 3U)) {
            continue; /* the network misses the far-right lane in this frame */
        }
        synth_ridge(map, height, width, x_bottom, x_top, bend, row_top, peak, dash, state);
    }
    synth_noise(maps, (size_t)count * height * width, state);
}

static void synth_scattered(uint8_t *maps, uint32_t count, uint32_t height, uint32_t width,
                            uint32_t *state)
{
    const float w = (float)width;
    const float h = (float)height;
    for (uint32_t k = 0U; k < count; k++) {
        uint8_t *map = &maps[(size_t)k * height * width];
        float x_bottom = w * synth_unit(state);
        float x_top = x_bottom + w * (0.4f * synth_unit(state) - 0.2f);
        float row_top = h * (0.1f + 0.5f * synth_unit(state));
        float len = SYNTH_SHORT_LANE * h;
        uint8_t *dst = map;
        /* a short lane: draw it on a blank map, then keep only rows below row_top + len */
        synth_ridge(dst, height, width, x_bottom, x_top, 0.0f, row_top, SYNTH_PEAK, 0U, state);
        uint32_t keep = (uint32_t)(row_top + len);
        if (keep < height) {
            memset(&map[(size_t)keep * width], 0, (size_t)(height - keep) * width);
        }
    }
}

/*
 * Ridges of the left-lane slant (x grows upwards) that are wide and get
 * brighter upwards. The lane normal points right and down (roneld_lane.c
 * lane_normal), so the higher samples lie on the side the variance walk
 * tries second: every hill-climb step first walks the whole search limit on
 * the other side, the most expensive pattern of spec 2.5's climb.
 */
static void synth_ramp(uint8_t *maps, uint32_t count, uint32_t height, uint32_t width)
{
    const float w = (float)width;
    const float h = (float)height;
    for (uint32_t k = 0U; k < count; k++) {
        uint8_t *map = &maps[(size_t)k * height * width];
        float x_bottom = w * (0.1f + 0.8f * (float)k / (float)count);
        float x_top = x_bottom + 0.25f * w;
        float sigma = SYNTH_RAMP_SIGMA * w;
        for (uint32_t row = 0U; row < height; row++) {
            float t = ((h - 1.0f) - (float)row) / (h - 1.0f + 1.0f);
            float xc = x_bottom + (x_top - x_bottom) * t;
            float peak = (float)SYNTH_U8_MAX * (SYNTH_RAMP_FLOOR + (1.0f - SYNTH_RAMP_FLOOR) * t);
            for (uint32_t col = 0U; col < width; col++) {
                float d = ((float)col - xc) / sigma;
                synth_put_max(&map[(size_t)row * width + col], peak * expf(-0.5f * d * d));
            }
        }
    }
}

void synth_frame(uint8_t *maps, uint32_t count, uint32_t height, uint32_t width, synth_kind_t kind,
                 uint32_t frame, uint32_t seed)
{
    const size_t n = (size_t)count * height * width;
    uint32_t state = (seed * 2654435761U) ^ (frame * 40503U) ^ 0x9E3779B9U;
    if (state == 0U) {
        state = 1U;
    }
    memset(maps, 0, n);
    switch (kind) {
    case SYNTH_ALL_255:
        memset(maps, (int)SYNTH_U8_MAX, n);
        break;
    case SYNTH_SALT_PEPPER:
        synth_drive(maps, count, height, width, frame, &state);
        for (size_t i = 0U; i < n; i++) {
            uint32_t r = synth_rand(&state);
            if ((r % SYNTH_SALT_SHARE) == 0U) {
                maps[i] = ((r >> 16) & 1U) ? (uint8_t)SYNTH_U8_MAX : 0U;
            }
        }
        break;
    case SYNTH_CHECKERBOARD:
        for (size_t i = 0U; i < n; i++) {
            size_t row = (i / width) % height;
            size_t col = i % width;
            maps[i] = (((row + col) & 1U) != 0U) ? (uint8_t)SYNTH_U8_MAX : 0U;
        }
        break;
    case SYNTH_ROWS_ABOVE:
        /* T = 255 / 3 = 85; every pixel at 86 is above it, one 255 sets the maximum */
        memset(maps, (int)(SYNTH_U8_MAX / SYNTH_THRESHOLD_DIVISOR + 1U), n);
        maps[n - 1U] = (uint8_t)SYNTH_U8_MAX;
        break;
    case SYNTH_SCATTERED_LANES:
        synth_scattered(maps, count, height, width, &state);
        break;
    case SYNTH_RAMP:
        synth_ramp(maps, count, height, width);
        break;
    case SYNTH_DRIVE:
    default:
        synth_drive(maps, count, height, width, frame, &state);
        break;
    }
}
