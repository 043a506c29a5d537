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
    return 0;
}
