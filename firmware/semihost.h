/*
 * semihost.h - the few ARM semihosting calls the firmware test image needs:
 * text output (SYS_WRITE0) with its own number formatting, and an exit that
 * carries a status code to the host (SYS_EXIT_EXTENDED).
 *
 * newlib's printf family links malloc, so the test image formats numbers
 * itself and stays heap-free like the library. Output appears on QEMU's
 * stderr. Reference: ARM "Semihosting for AArch32 and AArch64", v2.0,
 * operations 0x04 (SYS_WRITE0) and 0x20 (SYS_EXIT_EXTENDED).
 */
#ifndef FIRMWARE_SEMIHOST_H
#define FIRMWARE_SEMIHOST_H

#include <stdint.h>

/* Write a NUL-terminated string to the host console. */
void sh_puts(const char *s);
/* Write a signed decimal integer. */
void sh_put_int(int32_t v);
/* Write an unsigned hexadecimal integer with 0x and 8 digits. */
void sh_put_hex(uint32_t v);
/* Write a float as [-]int.frac with `decimals` (0..6) digits after the point. */
void sh_put_float(float v, uint32_t decimals);
/* End the program with `code` as QEMU's exit status. Never returns. */
void sh_exit(int32_t code) __attribute__((noreturn));

#endif /* FIRMWARE_SEMIHOST_H */
