/* SPDX-License-Identifier: MIT */
/* A bare-metal Cortex-M program of an outside project (tests/consumer/cortex_m.sh copies it out
 * of the repository and links it there with linker/cortex-m/startup.c and a memory map found
 * through -L): one Gouraud triangle into a 32x32 RGB565 band, two pixels read back. main's value
 * becomes QEMU's exit status through semihosting (SYS_EXIT_EXTENDED): 0 when both pixels are
 * right, 10..13 for the step that failed, 3 after a fault. */
#include <stdint.h>

#include "qshade.h"

void qs_board_exit(int code);
void qs_board_fault(const char *what, uint32_t pc, uint32_t lr, uint32_t xpsr);

static void sh_exit(int code)
{
    const uint32_t block[2] = {0x20026u /* ADP_Stopped_ApplicationExit */, (uint32_t)code};
    register uint32_t r0 __asm__("r0") = 0x20u; /* SYS_EXIT_EXTENDED */
    register const uint32_t *r1 __asm__("r1") = block;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    for (;;) {
    }
}

/* the startup's weak hooks (they park the core), replaced by the semihosting exit */
void qs_board_exit(int code) { sh_exit(code); }
void qs_board_fault(const char *what, uint32_t pc, uint32_t lr, uint32_t xpsr)
{
    (void)what, (void)pc, (void)lr, (void)xpsr;
    sh_exit(3);
}

static uint8_t band[32 * 32 * 2];

int main(void)
{
    qs_fb fb;
    if (qs_fb_init(&fb, band, sizeof band, QS_FMT_RGB565_BE, 32, 32, 0, 32, 0) != QS_OK) return 10;
    qs_cvtx v[3] = {{{0, 0}, {255, 0, 0}}, {{32 * 16, 0}, {0, 255, 0}}, {{0, 32 * 16}, {0, 0, 255}}};
    if (qs_draw_tri(&fb, QS_METHOD_GOURAUD_INCR, v) != QS_OK) return 11;
    uint8_t near_red[3], outside[3];
    if (qs_fb_get_rgb888(&fb, 1, 1, near_red) != QS_OK || qs_fb_get_rgb888(&fb, 30, 30, outside) != QS_OK) return 12;
    if (near_red[0] < 200 || near_red[1] > 40 || outside[0] | outside[1] | outside[2]) return 13;
    return 0;
}
