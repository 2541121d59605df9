/* SPDX-License-Identifier: MIT */
/* Generic Cortex-M memory map: flash at 0x00000000, RAM at 0x20000000. QEMU's mps2-an385
 * (M3), mps2-an386 (M4) and mps2-an500 (M7) have 4 MB of RAM at both addresses (code at 0 is
 * RAM there, loaded by QEMU like flash); the lengths are what those boards provide. Also used
 * by the check image of tests/freestanding/check.sh. */
ENTRY(qs_reset_handler)
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
INCLUDE qshade_sections.ld /* found through -L <qshade>/linker/cortex-m */
