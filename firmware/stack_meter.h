/*
 * stack_meter.h - measures how deep a call goes into the stack on the target:
 * paint the free stack with a pattern, make the call, find the deepest word
 * that changed. Complements the static bound of tools/embedded/footprint.py
 * (which also counts paths that the test frames never take).
 */
#ifndef FIRMWARE_STACK_METER_H
#define FIRMWARE_STACK_METER_H

#include <stdint.h>

/* Fill the stack from its limit up to the caller's stack pointer with the pattern. */
void stack_paint(void);
/* The caller's stack pointer. */
uint32_t stack_pointer(void);
/* Bytes between `sp` and the deepest word below it that no longer holds the pattern. */
uint32_t stack_used_below(uint32_t sp);

#endif /* FIRMWARE_STACK_METER_H */
