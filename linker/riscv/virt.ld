/* SPDX-License-Identifier: MIT */
/* RV32 on QEMU `virt` (qemu-system-riscv32 -M virt -bios none): DRAM at 0x80000000, where
 * the reset ROM jumps with -bios none. The first MB stands in for flash (code, read-only data
 * and the .data load image), RAM follows; .bss NOLOAD as on Cortex-M. Link from the
 * repository root or with -L to it. */
ENTRY(_start)
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x80000000, LENGTH = 1M
  RAM   (rwx) : ORIGIN = 0x80100000, LENGTH = 4M
}
QS_MIN_STACK = DEFINED(QS_MIN_STACK) ? QS_MIN_STACK : 2048;
_stack_top = ORIGIN(RAM) + LENGTH(RAM);
SECTIONS
{
  .text : { KEEP(*(.text.init)) *(.text .text.*) } > FLASH
  .rodata : { *(.rodata .rodata.*) *(.srodata .srodata.*) . = ALIGN(4); } > FLASH
  _data_load = LOADADDR(.data);
  .data : {
    _data_start = .;
    *(.data .data.*)
    __global_pointer$ = . + 0x800;
    *(.sdata .sdata.*)
    . = ALIGN(4);
    _data_end = .;
  } > RAM AT > FLASH
  .bss (NOLOAD) : { _bss_start = .; *(.sbss .sbss.*) *(.bss .bss.*) *(COMMON) . = ALIGN(4); _bss_end = .; } > RAM
  _stack_limit = _bss_end;
  ASSERT(_stack_top - _stack_limit >= QS_MIN_STACK, "qshade: less than QS_MIN_STACK bytes of RAM left for the stack")
}
