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

/* RONELD_USE_DSP: 1 takes the Armv7E-M SIMD kernels below (Cortex-M4/M7
 * DSP extension, 4 bytes per instruction), 0 the portable loops. On by
 * default where the compiler says the instructions exist; -DRONELD_USE_DSP=0
 * forces the portable C, which is the reference the kernels must equal. */
#ifndef RONELD_USE_DSP
#if defined(__ARM_FEATURE_SIMD32) && (__ARM_FEATURE_SIMD32 == 1)
#define RONELD_USE_DSP 1
#else
#define RONELD_USE_DSP 0
#endif
#endif

/* Largest of n contiguous bytes (0 for n == 0): the portable reference. */
static inline uint8_t roneld_rowmax_u8_ref(const uint8_t *p, uint32_t n)
{
    uint8_t m = 0U;
    for (uint32_t i = 0U; i < n; ++i) {
        m = p[i] > m ? p[i] : m;
    }
    return m;
}

#if RONELD_USE_DSP
/* Bytes per step of the word loop (roneld_dsp_block_max8). */
#define RONELD_DSP_BLOCK 32U

/* Byte-wise maximum of two words: USUB8 sets GE[i] where a[i] >= b[i] and
 * SEL takes a's byte there, b's elsewhere (the CMSIS __USUB8 and __SEL). One
 * asm statement, so nothing can come between the flags and their use (no
 * compiler-generated instruction writes the GE flags anyway). */
static inline uint32_t roneld_dsp_max8(uint32_t a, uint32_t b)
{
    uint32_t m = a;
    uint32_t t;
    __asm__("usub8 %[t], %[m], %[b]\n\t"
            "sel %[m], %[m], %[b]"
            : [m] "+r"(m), [t] "=&r"(t)
            : [b] "r"(b));
    return m;
}

/* One step of the word loop: *acc = byte-wise max of *acc and the 32 bytes
 * at the 4-aligned address a (four post-incremented LDRDs, each followed by
 * USUB8 + SEL twice: 20 instructions); returns a + 32. In asm because the
 * compiler at -Os neither pairs the loads nor keeps the words in registers.
 * LDRD needs the word alignment that roneld_rowmax_u8 establishes. */
static inline const uint8_t *roneld_dsp_block_max8(const uint8_t *a, uint32_t *acc)
{
    uint32_t m = *acc;
    uint32_t w0;
    uint32_t w1;
    uint32_t t;
    __asm__("ldrd %[w0], %[w1], [%[p]], #8\n\t"
            "usub8 %[t], %[m], %[w0]\n\t"
            "sel %[m], %[m], %[w0]\n\t"
            "usub8 %[t], %[m], %[w1]\n\t"
            "sel %[m], %[m], %[w1]\n\t"
            "ldrd %[w0], %[w1], [%[p]], #8\n\t"
            "usub8 %[t], %[m], %[w0]\n\t"
            "sel %[m], %[m], %[w0]\n\t"
            "usub8 %[t], %[m], %[w1]\n\t"
            "sel %[m], %[m], %[w1]\n\t"
            "ldrd %[w0], %[w1], [%[p]], #8\n\t"
            "usub8 %[t], %[m], %[w0]\n\t"
            "sel %[m], %[m], %[w0]\n\t"
            "usub8 %[t], %[m], %[w1]\n\t"
            "sel %[m], %[m], %[w1]\n\t"
            "ldrd %[w0], %[w1], [%[p]], #8\n\t"
            "usub8 %[t], %[m], %[w0]\n\t"
            "sel %[m], %[m], %[w0]\n\t"
            "usub8 %[t], %[m], %[w1]\n\t"
            "sel %[m], %[m], %[w1]"
            : [m] "+r"(m), [p] "+r"(a), [w0] "=&r"(w0), [w1] "=&r"(w1), [t] "=&r"(t)
            :
            : "memory");
    *acc = m;
    return a;
}

/* Largest byte of a word. */
static inline uint8_t roneld_dsp_fold8(uint32_t m)
{
    uint32_t h = roneld_dsp_max8(m, m >> 16U);
    h = roneld_dsp_max8(h, h >> 8U);
    return (uint8_t)(h & 0xFFU);
}

/* Largest of n contiguous bytes: bytes up to a word boundary, then 32 bytes
 * per step (roneld_dsp_block_max8), then words (memcpy from a 4-aligned
 * address compiles to one LDR), then the tail bytes. Equals roneld_rowmax_u8_ref. */
static inline uint8_t roneld_rowmax_u8(const uint8_t *p, uint32_t n)
{
    uint32_t i = 0U;
    uint8_t m = 0U;
    while (i < n && ((uintptr_t)&p[i] & 3U) != 0U) {
        m = p[i] > m ? p[i] : m;
        ++i;
    }
    uint32_t acc = 0U;
    const uint8_t *a = (const uint8_t *)__builtin_assume_aligned(&p[i], 4U);
    uint32_t blocks = (n - i) / RONELD_DSP_BLOCK;
    for (uint32_t b = 0U; b < blocks; ++b) {
        a = roneld_dsp_block_max8(a, &acc);
    }
    i += blocks * RONELD_DSP_BLOCK;
    for (; i + 4U <= n; i += 4U) {
        uint32_t w;
        (void)memcpy(&w, a, sizeof(w));
        a += 4U;
        acc = roneld_dsp_max8(acc, w);
    }
    for (; i < n; ++i) {
        m = p[i] > m ? p[i] : m;
    }
    uint8_t f = roneld_dsp_fold8(acc);
    return f > m ? f : m;
}
#else
/* Bytes per step of the host loop: one 256-bit vector (AVX2), which the
 * compiler makes of the fixed inner loop below. */
#define RONELD_HOST_U8_STEP 32U

/* Largest of n contiguous bytes: whole steps into a step-wide accumulator,
 * then, when n is not a whole number of steps, the last step's worth of bytes
 * again, overlapping the steps already read (a maximum may see a byte twice),
 * so that no scalar tail loop runs for the n % 32 bytes left over; n below
 * one step takes the reference loop. Equals roneld_rowmax_u8_ref. */
static inline uint8_t roneld_rowmax_u8(const uint8_t *p, uint32_t n)
{
    if (n < RONELD_HOST_U8_STEP) {
        return roneld_rowmax_u8_ref(p, n);
    }
    uint8_t acc[RONELD_HOST_U8_STEP];
    (void)memset(acc, 0, sizeof(acc));
    uint32_t steps = n / RONELD_HOST_U8_STEP;
    for (uint32_t s = 0U; s < steps; ++s) {
        const uint8_t *q = p + (size_t)s * RONELD_HOST_U8_STEP;
        for (uint32_t j = 0U; j < RONELD_HOST_U8_STEP; ++j) {
            acc[j] = q[j] > acc[j] ? q[j] : acc[j];
        }
    }
    if (n % RONELD_HOST_U8_STEP != 0U) {
        const uint8_t *tail = p + (n - RONELD_HOST_U8_STEP);
        for (uint32_t j = 0U; j < RONELD_HOST_U8_STEP; ++j) {
            acc[j] = tail[j] > acc[j] ? tail[j] : acc[j];
        }
    }
    return roneld_rowmax_u8_ref(acc, RONELD_HOST_U8_STEP);
}
#endif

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
 * or infinity shows up as a pattern above that of 1.0f. The portable reference. */
static inline uint32_t roneld_rowmax_f32_bits_ref(const float *p, uint32_t n, uint32_t mask)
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

#if RONELD_USE_DSP
/* Floats per step of the Cortex-M float loop (roneld_dsp_block_max32). */
#define RONELD_DSP_F32_BLOCK 8U

/* *acc = the largest of *acc and the 8 words at p (4-aligned, as every
 * float is) as unsigned integers: per word CMP, IT HI, MOVHI (3 instructions,
 * against 6 to 7 of the compiled loop); returns p + 8. */
static inline const float *roneld_dsp_block_max32(const float *p, uint32_t *acc)
{
    uint32_t m = *acc;
    uint32_t w0;
    uint32_t w1;
    __asm__("ldrd %[w0], %[w1], [%[p]], #8\n\t"
            "cmp %[w0], %[m]\n\t"
            "it hi\n\t"
            "movhi %[m], %[w0]\n\t"
            "cmp %[w1], %[m]\n\t"
            "it hi\n\t"
            "movhi %[m], %[w1]\n\t"
            "ldrd %[w0], %[w1], [%[p]], #8\n\t"
            "cmp %[w0], %[m]\n\t"
            "it hi\n\t"
            "movhi %[m], %[w0]\n\t"
            "cmp %[w1], %[m]\n\t"
            "it hi\n\t"
            "movhi %[m], %[w1]\n\t"
            "ldrd %[w0], %[w1], [%[p]], #8\n\t"
            "cmp %[w0], %[m]\n\t"
            "it hi\n\t"
            "movhi %[m], %[w0]\n\t"
            "cmp %[w1], %[m]\n\t"
            "it hi\n\t"
            "movhi %[m], %[w1]\n\t"
            "ldrd %[w0], %[w1], [%[p]], #8\n\t"
            "cmp %[w0], %[m]\n\t"
            "it hi\n\t"
            "movhi %[m], %[w0]\n\t"
            "cmp %[w1], %[m]\n\t"
            "it hi\n\t"
            "movhi %[m], %[w1]"
            : [m] "+r"(m), [p] "+r"(p), [w0] "=&r"(w0), [w1] "=&r"(w1)
            :
            : "cc", "memory");
    *acc = m;
    return p;
}

/* roneld_rowmax_f32_bits_ref; the mask that keeps every bit (the threshold
 * pass) takes the 8-word asm step, others the portable loop. */
static inline uint32_t roneld_rowmax_f32_bits(const float *p, uint32_t n, uint32_t mask)
{
    if (mask != 0xFFFFFFFFU) {
        return roneld_rowmax_f32_bits_ref(p, n, mask);
    }
    uint32_t m = 0U;
    const float *a = p;
    uint32_t blocks = n / RONELD_DSP_F32_BLOCK;
    for (uint32_t b = 0U; b < blocks; ++b) {
        a = roneld_dsp_block_max32(a, &m);
    }
    uint32_t t = roneld_rowmax_f32_bits_ref(a, n - blocks * RONELD_DSP_F32_BLOCK, mask);
    return t > m ? t : m;
}
#else
/* Floats per step of the host loop: one 256-bit vector (AVX2). */
#define RONELD_HOST_F32_STEP      8U

/* acc = the elementwise largest of acc and the `steps` steps of floats at p,
 * their bits with `mask` applied: the loop of roneld_rowmax_f32_bits and one
 * run's share of roneld_rowmax4_f32_bits. A local accumulator and one
 * dimension are what let GCC keep it in a vector register. */
static inline void roneld_rowmax_f32_run(const float *p, uint32_t steps, uint32_t mask,
                                         uint32_t *acc)
{
    uint32_t a[RONELD_HOST_F32_STEP];
    (void)memcpy(a, acc, sizeof(a));
    for (uint32_t s = 0U; s < steps; ++s) {
        for (uint32_t j = 0U; j < RONELD_HOST_F32_STEP; ++j) {
            uint32_t u;
            (void)memcpy(&u, &p[(size_t)s * RONELD_HOST_F32_STEP + j], sizeof(u));
            u &= mask;
            a[j] = u > a[j] ? u : a[j];
        }
    }
    (void)memcpy(acc, a, sizeof(a));
}

/* The largest of the RONELD_HOST_F32_STEP lanes of a float accumulator. */
static inline uint32_t roneld_rowmax_f32_fold(const uint32_t *acc)
{
    uint32_t m = 0U;
    for (uint32_t j = 0U; j < RONELD_HOST_F32_STEP; ++j) {
        m = acc[j] > m ? acc[j] : m;
    }
    return m;
}

/* roneld_rowmax_f32_bits_ref, with the overlapping last step of
 * roneld_rowmax_u8 (when n is not a whole number of steps) instead of a
 * scalar tail loop. */
static inline uint32_t roneld_rowmax_f32_bits(const float *p, uint32_t n, uint32_t mask)
{
    if (n < RONELD_HOST_F32_STEP) {
        return roneld_rowmax_f32_bits_ref(p, n, mask);
    }
    uint32_t acc[RONELD_HOST_F32_STEP];
    (void)memset(acc, 0, sizeof(acc));
    roneld_rowmax_f32_run(p, n / RONELD_HOST_F32_STEP, mask, acc);
    if (n % RONELD_HOST_F32_STEP != 0U) {
        roneld_rowmax_f32_run(p + (n - RONELD_HOST_F32_STEP), 1U, mask, acc);
    }
    return roneld_rowmax_f32_fold(acc);
}

/* Runs read together by roneld_rowmax4_u8 and roneld_rowmax4_f32_bits. */
#define RONELD_HOST_STREAMS       4U

/* out[k] = roneld_rowmax_u8 of the n contiguous bytes at p + k * stride, for
 * the RONELD_HOST_STREAMS runs k, read a step of each run in turn into an
 * accumulator per run: that many memory streams at once, the accumulators in
 * registers (kept across calls in memory, they stalled on store forwarding). */
static inline void roneld_rowmax4_u8(const uint8_t *p, size_t stride, uint32_t n, uint32_t *out)
{
    const uint8_t *q[RONELD_HOST_STREAMS] = {p, p + stride, p + 2U * stride, p + 3U * stride};
    if (n < RONELD_HOST_U8_STEP) {
        for (uint32_t k = 0U; k < RONELD_HOST_STREAMS; ++k) {
            out[k] = roneld_rowmax_u8_ref(q[k], n);
        }
        return;
    }
    uint8_t acc[RONELD_HOST_STREAMS][RONELD_HOST_U8_STEP];
    (void)memset(acc, 0, sizeof(acc));
    uint32_t steps = n / RONELD_HOST_U8_STEP;
    uint32_t reads = n % RONELD_HOST_U8_STEP != 0U ? steps + 1U : steps;
    for (uint32_t s = 0U; s < reads; ++s) {
        /* step `steps`: the last step's worth of bytes again, overlapping */
        size_t o = s < steps ? (size_t)s * RONELD_HOST_U8_STEP : (size_t)n - RONELD_HOST_U8_STEP;
        for (uint32_t k = 0U; k < RONELD_HOST_STREAMS; ++k) {
            for (uint32_t j = 0U; j < RONELD_HOST_U8_STEP; ++j) {
                uint8_t v = q[k][o + j];
                acc[k][j] = v > acc[k][j] ? v : acc[k][j];
            }
        }
    }
    for (uint32_t k = 0U; k < RONELD_HOST_STREAMS; ++k) {
        out[k] = roneld_rowmax_u8_ref(acc[k], RONELD_HOST_U8_STEP);
    }
}

/* Steps of one run that roneld_rowmax4_f32_bits reads before turning to the
 * next run: 8 x 32 bytes. */
#define RONELD_HOST_F32_RUN_STEPS 8U

/* out[k] = roneld_rowmax_f32_bits of the n contiguous floats at p + k *
 * stride (floats), for the RONELD_HOST_STREAMS runs k: RONELD_HOST_F32_RUN_STEPS
 * steps of each run in turn (the float loop written step by step across the
 * runs, as roneld_rowmax4_u8 is, does not vectorise with GCC 12), then, when
 * n is not a whole number of steps, each run's last step again, overlapping. */
static inline void roneld_rowmax4_f32_bits(const float *p, size_t stride, uint32_t n, uint32_t mask,
                                           uint32_t *out)
{
    if (n < RONELD_HOST_F32_STEP) {
        for (uint32_t k = 0U; k < RONELD_HOST_STREAMS; ++k) {
            out[k] = roneld_rowmax_f32_bits_ref(p + k * stride, n, mask);
        }
        return;
    }
    uint32_t acc[RONELD_HOST_STREAMS][RONELD_HOST_F32_STEP];
    (void)memset(acc, 0, sizeof(acc));
    uint32_t steps = n / RONELD_HOST_F32_STEP;
    uint32_t s = 0U;
    for (; s + RONELD_HOST_F32_RUN_STEPS <= steps; s += RONELD_HOST_F32_RUN_STEPS) {
        for (uint32_t k = 0U; k < RONELD_HOST_STREAMS; ++k) {
            roneld_rowmax_f32_run(p + k * stride + (size_t)s * RONELD_HOST_F32_STEP,
                                  RONELD_HOST_F32_RUN_STEPS, mask, acc[k]);
        }
    }
    for (uint32_t k = 0U; k < RONELD_HOST_STREAMS; ++k) {
        const float *q = p + k * stride;
        roneld_rowmax_f32_run(q + (size_t)s * RONELD_HOST_F32_STEP, steps - s, mask, acc[k]);
        if (n % RONELD_HOST_F32_STEP != 0U) {
            roneld_rowmax_f32_run(q + (n - RONELD_HOST_F32_STEP), 1U, mask, acc[k]);
        }
        out[k] = roneld_rowmax_f32_fold(acc[k]);
    }
}
#endif

#endif /* RONELD_ROWMAX_H */
