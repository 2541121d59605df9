/* SPDX-License-Identifier: MIT */
/* Cortex-M sections shared by every memory map in this directory (INCLUDEd by bare name after
 * MEMORY). Needs regions FLASH and RAM. ld looks for an INCLUDEd script in the current
 * directory and then in the -L directories, so link from anywhere with
 *   -L <qshade>/linker/cortex-m -T generic.ld    (or microbit.ld, stm32f411.ld, or your own map)
 * A memory map of your own: ENTRY(qs_reset_handler), MEMORY with FLASH and RAM, then
 * INCLUDE qshade_sections.ld (the name is prefixed so that no sections.ld of yours is taken).
 *   .vectors  first word of FLASH (initial SP, reset handler, exceptions, IRQs)
 *   .text/.rodata in FLASH; .data in RAM with its load image in FLASH (copied by the reset
 *   handler); .bss NOLOAD in RAM: no flash load address, so a loader (QEMU's among them) does
 *   not zero-fill flash; the reset handler zeroes it. The stack grows down from the top of RAM
 *   to _bss_end (_stack_limit); at least QS_MIN_STACK bytes must remain. */
QS_MIN_STACK = DEFINED(QS_MIN_STACK) ? QS_MIN_STACK : 2048;
_stack_top = ORIGIN(RAM) + LENGTH(RAM);
SECTIONS
{
  .vectors : { KEEP(*(.vectors)) } > FLASH
  .text : { *(.text .text.*) *(.rodata .rodata.*) . = ALIGN(4); } > FLASH
  .ARM.exidx : { *(.ARM.exidx*) } > FLASH
  _data_load = LOADADDR(.data);
  .data : { _data_start = .; *(.data .data.*) . = ALIGN(4); _data_end = .; } > RAM AT > FLASH
  .bss (NOLOAD) : { _bss_start = .; *(.bss .bss.*) *(COMMON) . = ALIGN(4); _bss_end = .; } > RAM
  _stack_limit = _bss_end;
  ASSERT(_stack_top - _stack_limit >= QS_MIN_STACK, "qshade: less than QS_MIN_STACK bytes of RAM left for the stack")
}
