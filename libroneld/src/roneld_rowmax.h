/*
 * roneld_rowmax.h - the row-maximum loops of the library, written once: the
 * threshold pass (spec 2.1) and the point extraction (spec 2.2) both take the
 * largest value of a run of map elements. Plain loops that the compiler
 * vectorises; they are inline so that each caller's RONELD_KERNEL function
 * (compiled once per target, AVX2 and default, where dispatch is on) gets
 * its own vectorised copy without a call per row. Not installed.
 */
#ifndef RONELD_ROWMAX_H
#define RONELD_ROWMAX_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

/* Largest of n contiguous bytes (0 for n == 0). */
static inline uint8_t roneld_rowmax_u8(const uint8_t *p, uint32_t n)
{
    uint8_t m = 0U;
    for (uint32_t i = 0U; i < n; ++i) {
        m = p[i] > m ? p[i] : m;
    }
    return m;
}

/* Largest of n bytes `stride` apart (0 for n == 0). */
static inline uint8_t roneld_rowmax_u8_strided(const uint8_t *p, uint32_t n, size_t stride)
{
    uint8_t m = 0U;
    for (uint32_t i = 0U; i < n; ++i) {
        uint8_t v = p[(size_t)i * stride];
        m = v > m ? v : m;
    }
    return m;
}

/* Largest bit pattern, as an unsigned integer, of n contiguous floats with
 * `mask` applied (0 for n == 0). For non-negative floats the order of the
 * bit patterns is the numeric order; mask 0x7FFFFFFF clears the sign so that
 * -0.0 counts as 0, mask 0xFFFFFFFF keeps it so that any negative value, NaN
 * or infinity shows up as a pattern above that of 1.0f. */
static inline uint32_t roneld_rowmax_f32_bits(const float *p, uint32_t n, uint32_t mask)
{
    uint32_t m = 0U;
    for (uint32_t i = 0U; i < n; ++i) {
        uint32_t u;
        (void)memcpy(&u, &p[i], sizeof(u));
        u &= mask;
        m = u > m ? u : m;
    }
    return m;
}

#endif /* RONELD_ROWMAX_H */
