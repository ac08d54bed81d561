/* SPDX-License-Identifier: Apache-2.0 */
/*
 * STM32F405RG/VG/ZG: 1 MB flash at 0x08000000 (sectors 0..11, RM0090
 * table 5), 128 KB SRAM at 0x20000000 (the 64 KB CCM RAM is not used).
 * The program takes sectors 0..10 (896 KB); sector 11 (128 KB at
 * 0x080E0000) holds the profile in its binary form (firmware/profile_bin.h),
 * written by `ankle-profile pack` and flashed on its own. No heap: the
 * stack is the rest of SRAM above .bss, at least STACK_MIN bytes.
 */
ENTRY(reset_handler)

MEMORY
{
    FLASH   (rx)  : ORIGIN = 0x08000000, LENGTH = 896K
    PROFILE (r)   : ORIGIN = 0x080E0000, LENGTH = 128K
    SRAM    (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}

STACK_MIN = 8K;
_estack = ORIGIN(SRAM) + LENGTH(SRAM);
profile_flash = ORIGIN(PROFILE);

SECTIONS
{
    .isr_vector : { KEEP(*(.isr_vector)) } > FLASH
    .text : {
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > FLASH
    .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH
    _sidata = LOADADDR(.data);
    .data : {
        . = ALIGN(4);
        _sdata = .;
        *(.data .data.*)
        . = ALIGN(4);
        _edata = .;
    } > SRAM AT > FLASH
    .bss (NOLOAD) : {
        . = ALIGN(4);
        _sbss = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(4);
        _ebss = .;
    } > SRAM
    ASSERT(_estack - _ebss >= STACK_MIN, "stm32f405.ld: less than STACK_MIN bytes left for the stack")
    /DISCARD/ : { *(.heap) }
}
