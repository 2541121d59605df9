/* SPDX-License-Identifier: MIT */
/* aarch64 count program (tests/arm64/count.sh): sphere-bench frame 0 at 320x240, gouraud-incr,
 * z-buffer, in 15 bands of 16 rows, for RGB565 big-endian, RGB565 little-endian and RGB888,
 * each part of each band between two marker functions whose addresses the instruction-count
 * plugin (tests/firmware/count_plugin.c) watches. After every measured region it prints, in the
 * order the plugin writes its counts:
 *   R empty                       (calibration: an empty region)
 *   R FMT PART BAND PX TRIS       PART prepare | clear | draw (image_count.c's notes)
 *   S FMT CRC PX TRIS             (frame summary: the CRC of the whole frame)
 * Linked once with the NEON build of libqshade.a and once with QS_CFG_SHADE_SIMD 0. */
#include <stdio.h>
#include "fwt.h"

#define BANDS 15
#define BAND_ROWS (FWT_SB_H / BANDS)

static uint8_t band_buf[FWT_SB_W * BAND_ROWS * 3];
static uint16_t zbuf[FWT_SB_W * BAND_ROWS];
static uint32_t scratch[1089 * QS_SCENE_VTX_BYTES / 4];

volatile uint32_t count_mark_state;
void count_mark_begin(void);
void count_mark_end(void);
__attribute__((noinline, noipa)) void count_mark_begin(void) { count_mark_state = 1; }
__attribute__((noinline, noipa)) void count_mark_end(void) { count_mark_state = 2; }

/* fwt.c's line output (host_main.c's, unused here: the notes go through printf) */
void fwt_out(const char *s) { fputs(s, stdout); }

static const char *cur_fmt;
static void note(uint32_t part, uint32_t band, uint32_t px, uint32_t tris)
{
    static const char *const parts[3] = {"prepare", "clear", "draw"};
    printf("R %s %s %u %u %u\n", cur_fmt, parts[part < 3 ? part : 2], (unsigned)band, (unsigned)px, (unsigned)tris);
}

int main(void)
{
    static const struct { qs_format fmt; const char *name; } fmts[3] = {
        {QS_FMT_RGB565_BE, "rgb565be"}, {QS_FMT_RGB565_LE, "rgb565le"}, {QS_FMT_RGB888, "rgb888"}};
    const fwt_hooks hooks = {count_mark_begin, count_mark_end, note};
    const qs_mesh *m = fwt_sb_mesh();
    if (!m) return 1;
    count_mark_begin();
    count_mark_end();
    puts("R empty");
    for (int f = 0; f < 3; f++) {
        fwt_scene3d s;
        uint32_t crc = 0, px = 0, tris = 0;
        cur_fmt = fmts[f].name;
        qs_err e = fwt_sb_setup(&s, FWT_SB_W, FWT_SB_H, 0, QS_METHOD_GOURAUD_INCR);
        if (e == QS_OK)
            e = fwt_render_banded(&s, m, fmts[f].fmt, false, BAND_ROWS, band_buf, sizeof band_buf, zbuf, scratch,
                                  sizeof scratch, &hooks, &crc, &px, &tris);
        if (e != QS_OK) return 1;
        printf("S %s %08x %u %u\n", cur_fmt, (unsigned)crc, (unsigned)px, (unsigned)tris);
    }
    return 0;
}
