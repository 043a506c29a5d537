/*
 * semihost.c - heap-free semihosting console and exit for the firmware test
 * image (see semihost.h). Each call traps into the debugger (here QEMU) with
 * `bkpt 0xAB`, operation number in r0, argument pointer in r1.
 */
#include "semihost.h"

#define SH_SYS_WRITE0           0x04U    /* semihosting v2.0, 5.2.20 */
#define SH_SYS_EXIT_EXTENDED    0x20U    /* semihosting v2.0, 5.2.6 */
#define SH_ADP_STOPPED_APP_EXIT 0x20026U /* reason code "application exit" */
#define SH_DIGITS               12U      /* room for a 32-bit decimal with sign and NUL */

static uint32_t sh_call(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void sh_puts(const char *s)
{
    (void)sh_call(SH_SYS_WRITE0, s);
}

static void sh_put_uint(uint32_t v)
{
    char buf[SH_DIGITS];
    uint32_t i = SH_DIGITS - 1U;
    buf[i] = '\0';
    do {
        buf[--i] = (char)('0' + (v % 10U));
        v /= 10U;
    } while (v != 0U);
    sh_puts(&buf[i]);
}

void sh_put_int(int32_t v)
{
    if (v < 0) {
        sh_puts("-");
        sh_put_uint(0U - (uint32_t)v);
    } else {
        sh_put_uint((uint32_t)v);
    }
}

void sh_put_hex(uint32_t v)
{
    static const char hex[] = "0123456789abcdef";
    char buf[11] = "0x";
    for (uint32_t i = 0U; i < 8U; i++) {
        buf[2U + i] = hex[(v >> (28U - 4U * i)) & 0xFU];
    }
    buf[10] = '\0';
    sh_puts(buf);
}

void sh_put_float(float v, uint32_t decimals)
{
    uint32_t scale = 1U;
    if (v != v) {
        sh_puts("nan");
        return;
    }
    if (v < 0.0f) {
        sh_puts("-");
        v = -v;
    }
    if (v > 2.0e9f) {
        sh_puts("big");
        return;
    }
    for (uint32_t i = 0U; (i < decimals) && (i < 6U); i++) {
        scale *= 10U;
    }
    uint32_t whole = (uint32_t)v;
    uint32_t frac = (uint32_t)((v - (float)whole) * (float)scale + 0.5f);
    if (frac >= scale) { /* rounding carried into the integer part */
        whole += 1U;
        frac -= scale;
    }
    sh_put_uint(whole);
    if (decimals == 0U) {
        return;
    }
    sh_puts(".");
    for (uint32_t d = scale / 10U; d > 1U && frac < d; d /= 10U) {
        sh_puts("0");
    }
    sh_put_uint(frac);
}

void sh_exit(int32_t code)
{
    const uint32_t block[2] = {SH_ADP_STOPPED_APP_EXIT, (uint32_t)code};
    (void)sh_call(SH_SYS_EXIT_EXTENDED, block);
    for (;;) {
    }
}
