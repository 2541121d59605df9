/* SPDX-License-Identifier: MIT */
/* libFuzzer target for the rasterizer and every method: arbitrary vertices (any int32, also out
 * of range), normals, colours, band and format; checks that nothing is written outside the band
 * and that out-of-range input is refused. Build: make fuzz (clang -fsanitize=fuzzer,...). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/shade.h"

static uint32_t take(const uint8_t **p, size_t *n, unsigned bytes)
{
    uint32_t v = 0;
    for (unsigned k = 0; k < bytes && *n; k++, (*p)++, (*n)--) v |= (uint32_t)**p << (8 * k);
    return v; /* missing bytes read as zero */
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    enum { W = 96, H = 64, GUARD = 32 };
    static uint8_t mem[W * H * 3 + 2 * GUARD];
    const uint8_t *p = data;
    size_t n = size;
    uint32_t sel = take(&p, &n, 2);
    qs_format fmt = (qs_format)(sel % QS_FMT_COUNT);
    qs_method m = (qs_method)((sel >> 2) % QS_METHOD_COUNT);
    uint16_t y0 = (uint16_t)((sel >> 4) % H), rows = (uint16_t)(1 + (sel >> 10) % (H - y0));
    memset(mem, 0xA5, sizeof mem);
    qs_fb fb;
    if (qs_fb_init(&fb, mem + GUARD, W * H * 3, fmt, W, H, y0, rows, 0) != QS_OK) abort();
    fb.dither = (sel >> 15) & 1;
    qs_light light;
    const int32_t l[3] = {(int32_t)take(&p, &n, 4), (int32_t)take(&p, &n, 4), 65536}, v[3] = {0, 0, 1};
    if (qs_light_set(&light, l, v) != QS_OK) return 0;
    qs_material mat;
    const uint8_t rgb[3] = {200, 100, 50};
    if (qs_material_set(&mat, 10000, 50000, 60000, 1 + take(&p, &n, 2) % 1000, rgb) != QS_OK) abort();
    qs_nvtx nv[3];
    qs_cvtx cv[3];
    bool in_range = true;
    for (int k = 0; k < 3; k++) {
        bool wide = take(&p, &n, 1) & 1; /* half the vertices near the band, half anywhere */
        int32_t x = (int32_t)take(&p, &n, 4), y = (int32_t)take(&p, &n, 4);
        if (!wide) x = x % (W * 40), y = y % (H * 40);
        nv[k].p.x_q4 = cv[k].p.x_q4 = x;
        nv[k].p.y_q4 = cv[k].p.y_q4 = y;
        if (x < -QS_COORD_MAX_Q4 || x > QS_COORD_MAX_Q4 || y < -QS_COORD_MAX_Q4 || y > QS_COORD_MAX_Q4)
            in_range = false;
        for (int c = 0; c < 3; c++) {
            nv[k].n[c] = (q1_14_t)take(&p, &n, 2);
            cv[k].rgb[c] = (uint8_t)take(&p, &n, 1);
        }
    }
    qs_err e = qs_method_is_phong_family(m) || (sel & 0x8000) ? qs_draw_ptri(&fb, m, &light, &mat, nv)
                                                            : qs_draw_tri(&fb, m, cv);
    if (in_range != (e == QS_OK) && !(qs_method_is_phong_family(m) && e == QS_EINVAL)) abort();
    size_t used = (size_t)fb.pitch_bytes * rows;
    for (size_t i = 0; i < GUARD; i++)
        if (mem[i] != 0xA5) abort();
    for (size_t i = GUARD + used; i < sizeof mem; i++)
        if (mem[i] != 0xA5) abort();
    return 0;
}
