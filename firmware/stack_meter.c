/*
 * stack_meter.c - stack painting (see stack_meter.h). The two helpers that
 * touch the stack pointer are naked and use only r0-r2, so they paint and
 * read without a frame of their own: stack_paint() runs on the caller's
 * stack pointer and paints everything below it.
 */
#include "stack_meter.h"

#define STACK_PATTERN 0xC5AC5AC5U

extern uint32_t __stack_limit__[]; /* firmware/mps2.ld */

void stack_paint(void) __attribute__((naked));
uint32_t stack_pointer(void) __attribute__((naked));

void stack_paint(void)
{
    __asm__ volatile("ldr r0, =__stack_limit__\n"
                     "ldr r2, =0xC5AC5AC5\n"
                     "mov r1, sp\n"
                     "1:\n"
                     "cmp r0, r1\n"
                     "bhs 2f\n"
                     "str r2, [r0], #4\n"
                     "b 1b\n"
                     "2:\n"
                     "bx lr\n"
                     ".ltorg\n");
}

uint32_t stack_pointer(void)
{
    __asm__ volatile("mov r0, sp\n"
                     "bx lr\n");
}

uint32_t stack_used_below(uint32_t sp)
{
    const uint32_t *p = __stack_limit__;
    while (((uint32_t)p < sp) && (*p == STACK_PATTERN)) {
        p++;
    }
    return sp - (uint32_t)p;
}
