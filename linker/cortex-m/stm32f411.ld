/* SPDX-License-Identifier: MIT */
/* STM32F411xE (Cortex-M4F, e.g. the "Black Pill" and NUCLEO-F411RE boards): 512 KB flash at
 * 0x08000000 (aliased at 0 when booting from flash), 128 KB SRAM at 0x20000000. The map fits
 * inside the STM32F405's (1 MB flash at 0x08000000, 128 KB SRAM at 0x20000000 + 64 KB CCM), so
 * the panel image runs on QEMU's netduinoplus2 (an F405) as linked. It uses the reset clock
 * (16 MHz HSI); clock tree, flash wait states and the panel's SPI are the application's. */
ENTRY(qs_reset_handler)
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 512K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}
INCLUDE qshade_sections.ld /* found through -L <qshade>/linker/cortex-m */
