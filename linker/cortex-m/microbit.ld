/* SPDX-License-Identifier: MIT */
/* BBC micro:bit v1 (nRF51822, Cortex-M0; QEMU `microbit`): 256 KB flash at 0, 16 KB RAM at
 * 0x20000000. The Cortex-M0+ test image runs here on a real ARMv6-M core model. */
ENTRY(qs_reset_handler)
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 16K
}
INCLUDE qshade_sections.ld /* found through -L <qshade>/linker/cortex-m */
