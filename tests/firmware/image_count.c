/* SPDX-License-Identifier: MIT */
/* Count image: sphere-bench (frame 0, RGB565 big-endian, z-buffer) with every compiled-in
 * method at six 4:3 sizes, each in 15 bands, and at 320x240 in 1, 5, 15, 30 and 60 bands,
 * between two marker functions whose addresses the instruction-count plugin (count_plugin.c)
 * watches. After every measured region the image prints a note over semihosting, in the
 * order the plugin writes its counts:
 *   R empty                                   (calibration: an empty region)
 *   R METHOD SIZE PART BAND PX TRIS           PART prepare | clear | draw; SIZE WxH for the
 *                                             size sweep, WxHbROWS for the band sweep
 *   S METHOD SIZE CRC PX TRIS                 (frame summary)
 * tests/firmware/count.sh pairs them line by line. Exit status 0, or 1 on a render error. */
#include "fwt.h"
#include "semihost.h"

#define BANDS 15
#define MAX_BAND_PX (320 * 240) /* the one-band 320x240 frame is the largest band */

static uint8_t band_buf[MAX_BAND_PX * 2];
static uint16_t zbuf[MAX_BAND_PX];
static uint32_t scratch[1089 * QS_SCENE_VTX_BYTES / 4];

/* Markers: never inlined, different bodies (so identical-code folding cannot merge them). */
volatile uint32_t fwt_mark_state;
void fwt_mark_begin(void);
void fwt_mark_end(void);
__attribute__((noinline, noipa)) void fwt_mark_begin(void) { fwt_mark_state = 1; }
__attribute__((noinline, noipa)) void fwt_mark_end(void) { fwt_mark_state = 2; }

static const char *cur_method;
static uint16_t cur_w, cur_h, cur_band; /* cur_band 0: the size sweep */

static void size_label(fwt_line *l)
{
    fwt_line_dec(l, cur_w);
    fwt_line_str(l, "x");
    fwt_line_dec(l, cur_h);
    if (cur_band) {
        fwt_line_str(l, "b");
        fwt_line_dec(l, cur_band);
    }
}

static void note(uint32_t part, uint32_t band, uint32_t px, uint32_t tris)
{
    static const char *const parts[3] = {"prepare", "clear", "draw"};
    fwt_line l;
    fwt_line_start(&l, "R ");
    fwt_line_str(&l, cur_method);
    fwt_line_str(&l, " ");
    size_label(&l);
    fwt_line_str(&l, " ");
    fwt_line_str(&l, parts[part < 3 ? part : 2]);
    fwt_line_str(&l, " ");
    fwt_line_dec(&l, band);
    fwt_line_str(&l, " ");
    fwt_line_dec(&l, px);
    fwt_line_str(&l, " ");
    fwt_line_dec(&l, tris);
    fwt_line_emit(&l);
}

static int frame(const qs_mesh *m, qs_method me, uint16_t band_rows)
{
    const fwt_hooks hooks = {fwt_mark_begin, fwt_mark_end, note};
    fwt_scene3d s;
    uint32_t crc = 0, px = 0, tris = 0;
    qs_err e = fwt_sb_setup(&s, cur_w, cur_h, 0, me);
    if (e == QS_OK)
        e = fwt_render_banded(&s, m, QS_FMT_RGB565_BE, false, band_rows, band_buf, sizeof band_buf,
                              zbuf, scratch, sizeof scratch, &hooks, &crc, &px, &tris);
    fwt_line l;
    fwt_line_start(&l, e == QS_OK ? "S " : "E ");
    fwt_line_str(&l, cur_method);
    fwt_line_str(&l, " ");
    size_label(&l);
    fwt_line_str(&l, " ");
    fwt_line_hex(&l, crc);
    fwt_line_str(&l, " ");
    fwt_line_dec(&l, px);
    fwt_line_str(&l, " ");
    fwt_line_dec(&l, tris);
    fwt_line_emit(&l);
    return e == QS_OK ? 0 : 1;
}

int main(void)
{
    static const uint16_t sizes[][2] = {{160, 120}, {240, 180}, {320, 240},
                                        {400, 300}, {480, 360}, {640, 480}};
    static const uint16_t band_rows[] = {240, 48, 16, 8, 4};
    const qs_mesh *m = fwt_sb_mesh();
    if (!m) return 1;
    fwt_mark_begin();
    fwt_mark_end();
    fwt_out("R empty");
    int rc = 0;
    for (int mi = 0; mi < QS_METHOD_COUNT; mi++) {
        qs_method me = (qs_method)mi;
        if (!qs_method_available(me)) continue;
        cur_method = qs_method_name(me);
        cur_band = 0;
        for (unsigned si = 0; si < sizeof sizes / sizeof sizes[0]; si++) {
            cur_w = sizes[si][0], cur_h = sizes[si][1];
            rc |= frame(m, me, (uint16_t)(cur_h / BANDS));
        }
        cur_w = 320, cur_h = 240;
        for (unsigned bi = 0; bi < sizeof band_rows / sizeof band_rows[0]; bi++) {
            cur_band = band_rows[bi];
            rc |= frame(m, me, cur_band);
        }
    }
    return rc;
}
