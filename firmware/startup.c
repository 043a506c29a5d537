/*
 * startup.c - bare-metal start-up for the QEMU MPS2 boards (mps2-an500
 * Cortex-M7, mps2-an386 Cortex-M4): vector table, reset handler, fault
 * handler.
 *
 * Reset order matters: the FPU is enabled in a naked assembly stub before any
 * C code runs (the compiler may use float registers anywhere in C), then .data
 * is copied from its load address, .bss is zeroed and main() runs. Its return
 * value becomes QEMU's exit status. Every fault reports the fault status
 * registers over semihosting and exits, so a crash never hangs QEMU.
 * Register addresses: ARMv7-M Architecture Reference Manual (DDI 0403E),
 * B3.2 "System Control Space".
 */
#include <stdint.h>

#include "semihost.h"

#define FW_CPACR      0xE000ED88U /* Coprocessor Access Control Register (B3.2.20) */
#define FW_CFSR       0xE000ED28U /* Configurable Fault Status Register (B3.2.15) */
#define FW_HFSR       0xE000ED2CU /* HardFault Status Register (B3.2.16) */
#define FW_MMFAR      0xE000ED34U /* MemManage Fault Address Register (B3.2.17) */
#define FW_BFAR       0xE000ED38U /* BusFault Address Register (B3.2.18) */
#define FW_FAULT_EXIT 99          /* exit status of a fault */
#define FW_VECTORS    16U         /* the ARMv7-M system exceptions (B1.5.2); no IRQs used */

/* Symbols of firmware/mps2.ld. */
extern uint32_t __data_load__[], __data_start__[], __data_end__[];
extern uint32_t __bss_start__[], __bss_end__[], __stack_top__[];

int main(void);
void fw_reset(void) __attribute__((naked, noreturn));
void fw_start(void) __attribute__((noreturn, used));
void fw_fault(void);

/* newlib's libc references these when linked with -nostartfiles. */
void _init(void) __attribute__((weak));
void _fini(void) __attribute__((weak));
void _init(void) {}
void _fini(void) {}

/* CPACR bits 20-23: full access to CP10 and CP11 (the FPU), then barriers. */
void fw_reset(void)
{
    __asm__ volatile("ldr r0, =0xE000ED88\n"
                     "ldr r1, [r0]\n"
                     "orr r1, r1, #0x00F00000\n"
                     "str r1, [r0]\n"
                     "dsb\n"
                     "isb\n"
                     "b fw_start\n");
}

void fw_start(void)
{
    uint32_t *src = __data_load__;
    for (uint32_t *dst = __data_start__; dst < __data_end__; dst++) {
        *dst = *src++;
    }
    for (uint32_t *dst = __bss_start__; dst < __bss_end__; dst++) {
        *dst = 0U;
    }
    sh_exit(main());
}

static uint32_t fw_reg(uint32_t address)
{
    return *(volatile const uint32_t *)address;
}

void fw_fault(void)
{
    uint32_t ipsr;
    __asm__ volatile("mrs %0, ipsr" : "=r"(ipsr));
    sh_puts("FAULT: exception ");
    sh_put_int((int32_t)(ipsr & 0x1FFU));
    sh_puts(" CFSR=");
    sh_put_hex(fw_reg(FW_CFSR));
    sh_puts(" HFSR=");
    sh_put_hex(fw_reg(FW_HFSR));
    sh_puts(" MMFAR=");
    sh_put_hex(fw_reg(FW_MMFAR));
    sh_puts(" BFAR=");
    sh_put_hex(fw_reg(FW_BFAR));
    sh_puts(" CPACR=");
    sh_put_hex(fw_reg(FW_CPACR));
    sh_puts("\n");
    sh_exit(FW_FAULT_EXIT);
}

/* The ARMv7-M vector table (B1.5.3): initial stack pointer, then handlers. */
typedef struct fw_vector_table_s {
    uint32_t *initial_sp;
    void (*handler[FW_VECTORS - 1U])(void);
} fw_vector_table_t;

/* Reset, then NMI..SysTick: every exception reports and exits. */
__attribute__((section(".vectors"), used)) static const fw_vector_table_t fw_vectors = {
    __stack_top__,
    {fw_reset, fw_fault, fw_fault, fw_fault, fw_fault, fw_fault, 0, 0, 0, 0, fw_fault, fw_fault, 0,
     fw_fault, fw_fault},
};
