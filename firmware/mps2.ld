/*
 * mps2.ld - memory layout of the firmware test image for QEMU's mps2-an500
 * (Cortex-M7) and mps2-an386 (Cortex-M4), which share these two memories
 * (QEMU hw/arm/mps2.c; ARM AN500 / AN386 application notes):
 *   ZBT SSRAM1   4 MiB at 0x00000000: used as "flash": vectors, code,
 *                constants (the golden maps) and the load copy of .data;
 *   ZBT SSRAM2/3 4 MiB at 0x20000000: .data, .bss, stack.
 * QEMU's -kernel loads every segment at its load address; there is no flash.
 */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

/* Stack size; firmware/test_main.c paints it to measure the high-water mark. */
__stack_size__ = 0x4000;

ENTRY(fw_reset)

SECTIONS
{
    .text :
    {
        KEEP(*(.vectors))
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > FLASH

    .ARM.exidx :
    {
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    } > FLASH

    .data : ALIGN(4)
    {
        __data_start__ = .;
        *(.data .data.*)
        . = ALIGN(4);
        __data_end__ = .;
    } > RAM AT > FLASH
    __data_load__ = LOADADDR(.data);

    .bss (NOLOAD) : ALIGN(4)
    {
        __bss_start__ = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(4);
        __bss_end__ = .;
    } > RAM

    .stack (NOLOAD) : ALIGN(8)
    {
        __stack_limit__ = .;
        . = . + __stack_size__;
        . = ALIGN(8);
        __stack_top__ = .;
    } > RAM
}
