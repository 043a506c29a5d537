/*
 * synth_maps.h - deterministic synthetic probability maps for the embedded
 * checks (golden data for the Cortex-M run, typical and adversarial frames
 * for the worst-case cost, on the host and on the target).
 *
 * A "drive" frame imitates a CULane-trained network's output (docs/ALGORITHM.md
 * section 1): K maps ordered left to right, each a Gaussian ridge along a
 * lane that converges towards a vanishing point, wider near the vehicle,
 * with weak background noise. The vehicle weaves, the road bends and the
 * far-right lane drops out every few frames, so tracking carries lanes.
 * All maps are CHW uint8, count * height * width bytes.
 */
#ifndef SYNTH_MAPS_H
#define SYNTH_MAPS_H

#include <stdint.h>

/* Kinds of frame; the adversarial ones are listed in docs/EMBEDDED.md. */
typedef enum synth_kind_e {
    SYNTH_DRIVE = 0,       /* typical: lane ridges of a synthetic drive */
    SYNTH_ALL_255,         /* every pixel 255 */
    SYNTH_SALT_PEPPER,     /* a drive frame with 10 % of pixels set to 0 or 255 */
    SYNTH_CHECKERBOARD,    /* alternating 0 / 255 pixels */
    SYNTH_ROWS_ABOVE,      /* every pixel one step above the threshold, one 255 */
    SYNTH_SCATTERED_LANES, /* 4 short lanes at random places: fills the lane cache */
    SYNTH_RAMP,            /* wide left-leaning ridges brightening upwards: long hill-climbs */
    SYNTH_KIND_COUNT
} synth_kind_t;

/* Name of a kind ("drive", "all255", ...), or NULL when out of range. */
const char *synth_kind_name(synth_kind_t kind);

/* Kind with that name, or SYNTH_KIND_COUNT when unknown. */
synth_kind_t synth_kind_parse(const char *name);

/*
 * Fill `maps` (count * height * width bytes, CHW) with frame number `frame`
 * of a sequence of `kind`, from `seed`. Same arguments, same bytes.
 */
void synth_frame(uint8_t *maps, uint32_t count, uint32_t height, uint32_t width, synth_kind_t kind,
                 uint32_t frame, uint32_t seed);

#endif /* SYNTH_MAPS_H */
