/* SPDX-License-Identifier: MIT */
/* QEMU `mps2-an505` (Arm AN505: Cortex-M33, Armv8-M mainline with the DSP and Security
 * extensions, on the SSE-200 / IoT Kit subsystem). The core resets in Secure state with the
 * Secure VTOR at 0x10000000, so the image is linked at the Secure aliases:
 *   FLASH  0x10000000, 4 MB: ZBT SSRAM1 (code memory, loaded by QEMU like flash; Non-secure
 *          alias at 0x00000000)
 *   RAM    0x38000000, 4 MB: ZBT SSRAM2 + SSRAM3 (2 MB each, contiguous; Non-secure alias at
 *          0x28000000)
 * Each SSRAM sits behind a memory protection controller (MPC) whose blocks reset to Secure,
 * and with the SAU off (reset) every address is Secure to the core, so the image runs without
 * configuring the SAU, MPCs or PPCs. Not used: the 32 KB internal SRAM at 0x20000000 / 0x30000000,
 * the 16 MB PSRAM at 0x80000000. Peripherals sit at 0x40000000 (Non-secure) / 0x50000000 (Secure). */
ENTRY(qs_reset_handler)
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x10000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x38000000, LENGTH = 4M
}
INCLUDE qshade_sections.ld /* found through -L <qshade>/linker/cortex-m */
