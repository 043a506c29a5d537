/*
 * _floor.c - the benchmark floor of `pyroneld bench`: one streaming pass that
 * reads every map element once (a maximum), written and compiled like
 * libroneld's own scanning kernels (-O3, AVX2 chosen at load time on x86-64),
 * so that "core / floor" measures the design, not the compiler flags.
 *
 * Its two loops are the same as libroneld's row-maximum loops
 * (libroneld/src/roneld_rowmax.h) on purpose, not by copy-and-forget: the
 * floor is the yardstick the library is measured against, so it must not
 * change when the library's kernels do, and pyroneld uses only libroneld's
 * public headers, never its private ones.
 */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "_floor.h"

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define FLOOR_KERNEL __attribute__((target_clones("avx2", "default")))
#else
#define FLOOR_KERNEL
#endif

FLOOR_KERNEL static uint8_t floor_u8(const uint8_t *p, size_t n)
{
    uint8_t m = 0U;
    for (size_t i = 0U; i < n; ++i) {
        m = p[i] > m ? p[i] : m;
    }
    return m;
}

/* Non-negative floats compare like their bit patterns. */
FLOOR_KERNEL static uint32_t floor_f32(const float *p, size_t n)
{
    uint32_t m = 0U;
    for (size_t i = 0U; i < n; ++i) {
        uint32_t u;
        memcpy(&u, &p[i], sizeof(u));
        m = u > m ? u : m;
    }
    return m;
}

float pyroneld_floor_pass(const roneld_maps_t *m)
{
    uint32_t bits = 0U;
    uint8_t best = 0U;
    int flat = m->col_stride == 1U && m->row_stride == m->width &&
               (m->count == 1U || m->map_stride == (size_t)m->width * m->height);
    size_t rows = flat ? 1U : m->height;
    size_t len = flat ? (size_t)m->count * m->height * m->width : m->width;
    uint32_t maps = flat ? 1U : m->count;
    for (uint32_t k = 0U; k < maps; ++k) {
        for (size_t r = 0U; r < rows; ++r) {
            size_t off = (size_t)k * m->map_stride + r * m->row_stride;
            if (m->col_stride != 1U) {
                /* strided rows: element by element */
                for (size_t c = 0U; c < m->width; ++c) {
                    size_t o = off + c * m->col_stride;
                    if (m->dtype == RONELD_DTYPE_U8) {
                        uint8_t v = ((const uint8_t *)m->data)[o];
                        best = v > best ? v : best;
                    } else {
                        uint32_t u;
                        memcpy(&u, (const float *)m->data + o, sizeof(u));
                        bits = u > bits ? u : bits;
                    }
                }
            } else if (m->dtype == RONELD_DTYPE_U8) {
                uint8_t v = floor_u8((const uint8_t *)m->data + off, len);
                best = v > best ? v : best;
            } else {
                uint32_t u = floor_f32((const float *)m->data + off, len);
                bits = u > bits ? u : bits;
            }
        }
    }
    if (m->dtype == RONELD_DTYPE_U8) {
        return (float)best;
    }
    float f;
    memcpy(&f, &bits, sizeof(f));
    return f;
}
