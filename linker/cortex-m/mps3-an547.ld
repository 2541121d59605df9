/* SPDX-License-Identifier: MIT */
/* QEMU `mps3-an547` (Arm AN547: Cortex-M55, Armv8.1-M mainline with MVE, on the SSE-300
 * subsystem). The core resets in Secure state with the Secure VTOR at 0x00000000 (QEMU's
 * init-svtor for this board), so the vector table is at the start of the ITCM:
 *   FLASH  0x00000000, 512 KB: ITCM (Secure alias 0x10000000), loaded by QEMU like flash
 *   RAM    0x20000000, 512 KB: DTCM (Secure alias 0x30000000)
 * With the SAU off (reset) every address is Secure to the core; the TCMs have no MPC in front.
 * Not used: the 2 x 2 MB SRAM at 0x21000000 (behind MPCs), the 8 MB QSPI ROM at 0x28000000,
 * DDR at 0x60000000. Peripherals sit at 0x40000000..0x4FFFFFFF (Non-secure) / 0x5xxxxxxx (Secure). */
ENTRY(qs_reset_handler)
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 512K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 512K
}
INCLUDE qshade_sections.ld /* found through -L <qshade>/linker/cortex-m */
