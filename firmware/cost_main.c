/*
 * cost_main.c - instructions per frame of roneld_process() on the Cortex-M
 * target, for docs/EMBEDDED.md's per-frame cost at 400 MHz (make m7-cost).
 *
 * QEMU run with `-icount shift=0` advances its virtual clock by exactly 1 ns
 * per executed instruction, and SysTick counts that clock; a loop of known
 * length calibrates instructions per SysTick tick, so the count does not
 * depend on the board's clock. The frames are the synthetic ones of the host
 * worst-case check (tools/embedded/synth_maps.c), made on the target at the
 * CULane sample's map size. Also roneld_process_lanes() on four CULane-like
 * lanes of 30 points in a 1640 x 590 frame (as tools/bench_lanes_in.c times on
 * the host). Without -icount the numbers are meaningless.
 */
#include <stdint.h>

#include "roneld.h"
#include "semihost.h"
#include "synth_maps.h"

#define COST_K             4U
#define COST_H             351U /* CULane sample maps: 4 x 351 x 976 */
#define COST_W             976U
#define COST_WARMUP        3U
#define COST_WARMUP_CACHE  40U /* scattered lanes: 40 frames fill the 32-lane cache */
#define COST_MEASURED      3U
#define COST_CAL_LOOPS     1000000U /* calibration: 2 instructions per iteration */
#define SYST_CSR           (*(volatile uint32_t *)0xE000E010U) /* ARMv7-M ARM B3.3.3 */
#define SYST_RVR           (*(volatile uint32_t *)0xE000E014U)
#define SYST_CVR           (*(volatile uint32_t *)0xE000E018U)
#define SYST_ENABLE_CPUCLK 5U          /* ENABLE | CLKSOURCE = processor clock */
#define SYST_MASK          0x00FFFFFFU /* 24-bit down-counter */

static uint8_t cost_maps[COST_K * COST_H * COST_W];
static roneld_tracker_t cost_tracker;
static float cost_xy[4][60];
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

int main(void)
{
    roneld_config_t cfg;
    roneld_maps_t maps;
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
    (void)roneld_maps_chw(&maps, RONELD_DTYPE_U8, cost_maps, COST_K, COST_H, COST_W);
    for (uint32_t kind = 0U; kind < (uint32_t)SYNTH_KIND_COUNT; kind++) {
        uint32_t warmup =
            (kind == (uint32_t)SYNTH_SCATTERED_LANES) ? COST_WARMUP_CACHE : COST_WARMUP;
        float worst = 0.0f;
        float sum = 0.0f;
        (void)roneld_config_default(&cfg, RONELD_PRESET_RONELDV2);
        (void)roneld_init(&cost_tracker, &cfg);
        for (uint32_t i = 0U; i < warmup + COST_MEASURED; i++) {
            synth_frame(cost_maps, COST_K, COST_H, COST_W, (synth_kind_t)kind, i, 1U);
            uint32_t start = cost_ticks();
            roneld_status_t st = roneld_process(&cost_tracker, &maps, &cost_result);
            float insns = (float)cost_elapsed(start, cost_ticks()) * per_tick;
            if (st != RONELD_OK) {
                sh_puts("m7-cost: roneld_process failed\n");
                return 1;
            }
            if (i >= warmup) {
                sum += insns;
                worst = (insns > worst) ? insns : worst;
            }
        }
        sh_puts("m7-cost: ");
        sh_puts(synth_kind_name((synth_kind_t)kind));
        sh_puts(" 4x351x976 instructions per frame: mean ");
        sh_put_int((int32_t)(sum / (float)COST_MEASURED));
        sh_puts(" max ");
        sh_put_int((int32_t)worst);
        sh_puts(" tracks ");
        sh_put_int((int32_t)cost_result.n_tracked);
        sh_puts("\n");
    }
    /* lanes in: four lanes of 30 points, moving a quarter pixel per frame */
    (void)roneld_config_default(&cfg, RONELD_PRESET_RONELDV2);
    (void)roneld_init(&cost_tracker, &cfg);
    static const float bottoms[4] = {150.0f, 600.0f, 1040.0f, 1490.0f};
    roneld_lane_in_t lanes[4];
    float worst = 0.0f;
    float sum = 0.0f;
    for (uint32_t f = 0U; f < COST_WARMUP + COST_MEASURED; f++) {
        for (uint32_t i = 0U; i < 4U; i++) {
            for (uint32_t j = 0U; j < 30U; j++) {
                float y = 299.0f + 10.0f * (float)j;
                float x = 820.0f + (bottoms[i] + 0.25f * (float)f - 820.0f) * (y - 250.0f) / 339.0f;
                cost_xy[i][2U * j] = x + (float)((j * 7U + i * 3U + f) % 5U) - 2.0f;
                cost_xy[i][2U * j + 1U] = y;
            }
            lanes[i].xy = cost_xy[i];
            lanes[i].confidence = NULL;
            lanes[i].sigma = NULL;
            lanes[i].n_points = 30U;
            lanes[i].slot = RONELD_SLOT_UNKNOWN;
        }
        uint32_t start = cost_ticks();
        roneld_status_t st =
            roneld_process_lanes(&cost_tracker, lanes, 4U, 1640U, 590U, &cost_result);
        float insns = (float)cost_elapsed(start, cost_ticks()) * per_tick;
        if (st != RONELD_OK) {
            sh_puts("m7-cost: roneld_process_lanes failed\n");
            return 1;
        }
        if (f >= COST_WARMUP) {
            sum += insns;
            worst = (insns > worst) ? insns : worst;
        }
    }
    sh_puts("m7-cost: lanes-in 4 lanes x 30 points instructions per frame: mean ");
    sh_put_int((int32_t)(sum / (float)COST_MEASURED));
    sh_puts(" max ");
    sh_put_int((int32_t)worst);
    sh_puts(" lanes out ");
    sh_put_int((int32_t)cost_result.n_lanes);
    sh_puts("\n");
    return 0;
}
