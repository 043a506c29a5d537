/*
 * cost_main.c - instructions per frame of roneld_process() on the Cortex-M
 * target, for docs/EMBEDDED.md's per-frame cost at 400 MHz (make m7-cost).
 *
 * QEMU run with `-icount shift=0` advances its virtual clock by exactly 1 ns
 * per executed instruction, and SysTick counts that clock; a loop of known
 * length calibrates instructions per SysTick tick, so the count does not
 * depend on the board's clock. The frames are the synthetic ones of the host
 * worst-case check (tools/testsupport/synth_maps.c), made on the target at the
 * CULane sample's map size. Without -icount the numbers are meaningless.
 *
 * It also prints roneld_process_lanes() on four CULane-like lanes of 30 points
 * in a 1640 x 590 frame (as tools/bench/bench_lanes_in.c times on the host).
 *
 * Per kind it prints the whole roneld_process() frame, the threshold pass
 * alone (roneld_threshold() on the same maps: the one read of every element)
 * and the same frames as float32 (value / 255). The float maps (5.5 MB) do
 * not fit the 4 MiB RAM of the image; they live in the boards' 16 MiB PSRAM
 * (QEMU hw/arm/mps2.c: 0x21000000 on the AN386, 0x60000000 on the AN500),
 * outside the linker map.
 */
#include <stdint.h>

#include "roneld.h"
#include "roneld_stages.h"
#include "semihost.h"
#include "synth_lanes.h"
#include "synth_maps.h"

#define COST_K            4U
#define COST_H            351U /* CULane sample maps: 4 x 351 x 976 */
#define COST_W            976U
#define COST_WARMUP       3U
#define COST_WARMUP_CACHE 40U /* scattered lanes: 40 frames fill the 32-lane cache */
#define COST_MEASURED     3U
#define COST_CAL_LOOPS    1000000U /* calibration: 2 instructions per iteration */
#ifndef COST_F32_BASE
#define COST_F32_BASE 0x21000000U /* PSRAM of the AN386, 16 MiB (mk/firmware.mk sets it) */
#endif
#define COST_F32_SENTINEL  0x5A5AA5A5U
#define SYST_CSR           (*(volatile uint32_t *)0xE000E010U) /* ARMv7-M ARM B3.3.3 */
#define SYST_RVR           (*(volatile uint32_t *)0xE000E014U)
#define SYST_CVR           (*(volatile uint32_t *)0xE000E018U)
#define SYST_ENABLE_CPUCLK 5U          /* ENABLE | CLKSOURCE = processor clock */
#define SYST_MASK          0x00FFFFFFU /* 24-bit down-counter */

static uint8_t cost_maps[COST_K * COST_H * COST_W];
static roneld_tracker_t cost_tracker;
static roneld_result_t cost_result;

static uint32_t cost_ticks(void)
{
    return SYST_CVR;
}

static uint32_t cost_elapsed(uint32_t start, uint32_t end)
{
    return (start - end) & SYST_MASK;
}

/* SysTick ticks of a loop of 2 * COST_CAL_LOOPS instructions. */
static uint32_t cost_calibrate(void)
{
    uint32_t start = cost_ticks();
    uint32_t n = COST_CAL_LOOPS;
    __asm__ volatile("1:\n"
                     "subs %0, %0, #1\n"
                     "bne 1b\n"
                     : "+r"(n)
                     :
                     : "cc");
    return cost_elapsed(start, cost_ticks());
}

/* Frame statistics of one measured quantity. */
typedef struct cost_stat_s {
    float sum;
    float worst;
} cost_stat_t;

static void cost_add(cost_stat_t *s, float insns)
{
    s->sum += insns;
    s->worst = (insns > s->worst) ? insns : s->worst;
}

static void cost_print(const char *dtype, const char *kind, const char *what, const cost_stat_t *s)
{
    sh_puts("m7-cost: ");
    sh_puts(dtype);
    sh_puts(kind);
    sh_puts(" 4x351x976 ");
    sh_puts(what);
    sh_puts(": mean ");
    sh_put_int((int32_t)(s->sum / (float)COST_MEASURED));
    sh_puts(" max ");
    sh_put_int((int32_t)s->worst);
}

/* The float copy of cost_maps (value / 255) into the PSRAM. */
static void cost_to_f32(float *dst)
{
    for (uint32_t i = 0U; i < COST_K * COST_H * COST_W; i++) {
        dst[i] = (float)cost_maps[i] / 255.0f;
    }
}

/* Frames of every kind, as uint8 (f32 == 0) or float32 maps. */
static int cost_run(float per_tick, int f32)
{
    roneld_config_t cfg;
    roneld_maps_t maps;
    float *fmaps = (float *)COST_F32_BASE;
    if (f32 != 0) {
        (void)roneld_maps_chw(&maps, RONELD_DTYPE_F32, fmaps, COST_K, COST_H, COST_W);
    } else {
        (void)roneld_maps_chw(&maps, RONELD_DTYPE_U8, cost_maps, COST_K, COST_H, COST_W);
    }
    const char *dtype = (f32 != 0) ? "f32 " : "";
    for (uint32_t kind = 0U; kind < (uint32_t)SYNTH_KIND_COUNT; kind++) {
        uint32_t warmup =
            (kind == (uint32_t)SYNTH_SCATTERED_LANES) ? COST_WARMUP_CACHE : COST_WARMUP;
        cost_stat_t total = {0.0f, 0.0f};
        cost_stat_t thr = {0.0f, 0.0f};
        (void)roneld_config_default(&cfg, RONELD_PRESET_RONELDV2);
        (void)roneld_init(&cost_tracker, &cfg);
        for (uint32_t i = 0U; i < warmup + COST_MEASURED; i++) {
            synth_frame(cost_maps, COST_K, COST_H, COST_W, (synth_kind_t)kind, i, 1U);
            if (f32 != 0) {
                cost_to_f32(fmaps);
            }
            float t;
            uint32_t start = cost_ticks();
            roneld_status_t st = roneld_threshold(&maps, &t, NULL);
            float insns_thr = (float)cost_elapsed(start, cost_ticks()) * per_tick;
            start = cost_ticks();
            roneld_status_t st2 = roneld_process(&cost_tracker, &maps, &cost_result);
            float insns = (float)cost_elapsed(start, cost_ticks()) * per_tick;
            if (st != RONELD_OK || st2 != RONELD_OK) {
                sh_puts("m7-cost: roneld_process failed\n");
                return 1;
            }
            if (i >= warmup) {
                cost_add(&total, insns);
                cost_add(&thr, insns_thr);
            }
        }
        const char *name = synth_kind_name((synth_kind_t)kind);
        cost_print(dtype, name, "instructions per frame", &total);
        sh_puts(" tracks ");
        sh_put_int((int32_t)cost_result.n_tracked);
        sh_puts("\n");
        cost_print(dtype, name, "threshold pass", &thr);
        sh_puts("\n");
    }
    return 0;
}

/* Lanes in: the frame of synth_lanes.h (4 lanes of 30 points in a CULane
 * image), moving a quarter pixel per frame. */
#define COST_LANE_SHIFT_PX 0.25f
static synth_lanes_xy_t cost_xy;

static int cost_lanes_in(float per_tick)
{
    roneld_config_t cfg;
    (void)roneld_config_default(&cfg, RONELD_PRESET_RONELDV2);
    (void)roneld_init(&cost_tracker, &cfg);
    roneld_lane_in_t lanes[SYNTH_LANES];
    cost_stat_t stat = {0.0f, 0.0f};
    for (uint32_t f = 0U; f < COST_WARMUP + COST_MEASURED; f++) {
        synth_lanes_frame(cost_xy, lanes, f, COST_LANE_SHIFT_PX * (float)f);
        uint32_t start = cost_ticks();
        roneld_status_t st =
            roneld_process_lanes(&cost_tracker, lanes, SYNTH_LANES, SYNTH_LANE_FRAME_W,
                                 SYNTH_LANE_FRAME_H, &cost_result);
        float insns = (float)cost_elapsed(start, cost_ticks()) * per_tick;
        if (st != RONELD_OK) {
            sh_puts("m7-cost: roneld_process_lanes failed\n");
            return 1;
        }
        if (f >= COST_WARMUP) {
            cost_add(&stat, insns);
        }
    }
    sh_puts("m7-cost: lanes-in 4 lanes x 30 points instructions per frame: mean ");
    sh_put_int((int32_t)(stat.sum / (float)COST_MEASURED));
    sh_puts(" max ");
    sh_put_int((int32_t)stat.worst);
    sh_puts(" lanes out ");
    sh_put_int((int32_t)cost_result.n_lanes);
    sh_puts("\n");
    return 0;
}

int main(void)
{
    SYST_RVR = SYST_MASK;
    SYST_CVR = 0U;
    SYST_CSR = SYST_ENABLE_CPUCLK;
    const uint32_t cal = cost_calibrate();
    if (cal == 0U) {
        sh_puts("m7-cost: SysTick did not count\n");
        return 1;
    }
    /* instructions per tick as a fraction: 2 * COST_CAL_LOOPS / cal */
    const float per_tick = (2.0f * (float)COST_CAL_LOOPS) / (float)cal;
    sh_puts("m7-cost: instructions per SysTick tick ");
    sh_put_float(per_tick, 3U);
    sh_puts("\n");
    if (cost_run(per_tick, 0) != 0) {
        return 1;
    }
    if (cost_lanes_in(per_tick) != 0) {
        return 1;
    }
    volatile uint32_t *probe = (volatile uint32_t *)COST_F32_BASE;
    *probe = COST_F32_SENTINEL;
    if (*probe != COST_F32_SENTINEL) {
        sh_puts("m7-cost: no PSRAM, float32 frames skipped\n");
        return 0;
    }
    return cost_run(per_tick, 1);
}
