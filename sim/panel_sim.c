/* SPDX-License-Identifier: MIT */
/* sim/panel_sim.c - the simulated controller and glass (panel_sim.h). */
#include "panel_sim.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "image.h"

#define MS 1000000ull
#define US 1000ull
#define ANY 255 /* pixel commands: any count */

typedef struct {
    uint8_t cmd, min, max;
} cmd_info;

/* MIPI DCS commands (all three controllers); reads are not listed (write-only link) */
static const cmd_info dcs_cmds[] = {
    {0x00, 0, 0}, {0x01, 0, 0}, {0x10, 0, 0}, {0x11, 0, 0}, {0x12, 0, 0}, {0x13, 0, 0},
    {0x20, 0, 0}, {0x21, 0, 0}, {0x26, 1, 1}, {0x28, 0, 0}, {0x29, 0, 0}, {0x2A, 4, 4},
    {0x2B, 4, 4}, {0x2C, 0, ANY}, {0x30, 4, 4}, {0x33, 6, 6}, {0x34, 0, 0}, {0x35, 1, 1},
    {0x36, 1, 1}, {0x37, 2, 2}, {0x38, 0, 0}, {0x39, 0, 0}, {0x3A, 1, 1}, {0x3C, 0, ANY},
    {0x44, 2, 2}, {0x51, 1, 1}, {0x53, 1, 1}, {0x55, 1, 1}, {0x5E, 1, 1},
};
/* ST7789V system function command table 2 */
static const cmd_info st7789_cmds[] = {
    {0xB0, 2, 2}, {0xB1, 3, 3}, {0xB2, 5, 5}, {0xB3, 3, 3}, {0xB7, 1, 1}, {0xBA, 1, 1},
    {0xBB, 1, 1}, {0xC0, 1, 1}, {0xC1, 3, 3}, {0xC2, 1, 2}, {0xC3, 1, 1}, {0xC4, 1, 1},
    {0xC5, 1, 1}, {0xC6, 1, 1}, {0xC7, 1, 1}, {0xC8, 1, 1}, {0xCA, 1, 1}, {0xCC, 1, 1},
    {0xD0, 2, 2}, {0xD2, 1, 1}, {0xDF, 4, 4}, {0xE0, 14, 14}, {0xE1, 14, 14}, {0xE2, 64, 64},
    {0xE3, 64, 64}, {0xE4, 3, 3}, {0xE7, 1, 1}, {0xE8, 1, 1}, {0xE9, 3, 3}, {0xEC, 1, 1},
    {0xFA, 4, 4}, {0xFC, 2, 2}, {0xFE, 2, 2},
};
/* ILI9341 extended and level-2 commands (EFh: undocumented, 3 bytes in the vendor init) */
static const cmd_info ili9341_cmds[] = {
    {0xB0, 1, 1}, {0xB1, 2, 2}, {0xB2, 2, 2}, {0xB3, 2, 2}, {0xB4, 1, 1}, {0xB5, 4, 4},
    {0xB6, 3, 4}, {0xB7, 1, 1}, {0xB8, 1, 1}, {0xB9, 1, 1}, {0xBA, 1, 1}, {0xBB, 1, 1},
    {0xBC, 1, 1}, {0xBE, 1, 1}, {0xBF, 1, 1}, {0xC0, 1, 1}, {0xC1, 1, 1}, {0xC5, 2, 2},
    {0xC7, 1, 1}, {0xCB, 5, 5}, {0xCF, 3, 3}, {0xE0, 15, 15}, {0xE1, 15, 15}, {0xE2, 16, 16},
    {0xE3, 64, 64}, {0xE8, 3, 3}, {0xEA, 2, 2}, {0xED, 4, 4}, {0xEF, 3, 3}, {0xF2, 1, 1},
    {0xF6, 3, 3}, {0xF7, 1, 1},
};
/* GC9A01 (inner registers after FEh/EFh, as the vendor init sends them) */
static const cmd_info gc9a01_cmds[] = {
    {0xEF, 0, 0}, {0xFE, 0, 0}, {0xEB, 1, 1}, {0x84, 1, 1}, {0x85, 1, 1}, {0x86, 1, 1},
    {0x87, 1, 1}, {0x88, 1, 1}, {0x89, 1, 1}, {0x8A, 1, 1}, {0x8B, 1, 1}, {0x8C, 1, 1},
    {0x8D, 1, 1}, {0x8E, 1, 1}, {0x8F, 1, 1}, {0xB6, 2, 2}, {0x90, 4, 4}, {0xBD, 1, 1},
    {0xBC, 1, 1}, {0xFF, 3, 3}, {0xC3, 1, 1}, {0xC4, 1, 1}, {0xC9, 1, 1}, {0xBE, 1, 1},
    {0xE1, 2, 2}, {0xDF, 3, 3}, {0xF0, 6, 6}, {0xF1, 6, 6}, {0xF2, 6, 6}, {0xF3, 6, 6},
    {0xED, 2, 2}, {0xAE, 1, 1}, {0xCD, 1, 1}, {0x70, 9, 9}, {0xE8, 1, 1}, {0x62, 12, 12},
    {0x63, 12, 12}, {0x64, 7, 7}, {0x66, 10, 10}, {0x67, 10, 10}, {0x74, 7, 7}, {0x98, 2, 2},
};

static const cmd_info *find_cmd(qsim_ctrl c, uint8_t cmd, cmd_info *tmp)
{
    const cmd_info *t = c == QSIM_CTRL_ST7789 ? st7789_cmds : c == QSIM_CTRL_ILI9341 ? ili9341_cmds : gc9a01_cmds;
    size_t n = c == QSIM_CTRL_ST7789 ? sizeof st7789_cmds / sizeof *t
               : c == QSIM_CTRL_ILI9341 ? sizeof ili9341_cmds / sizeof *t
                                        : sizeof gc9a01_cmds / sizeof *t;
    for (size_t i = 0; i < n; i++)
        if (t[i].cmd == cmd) return &t[i];
    for (size_t i = 0; i < sizeof dcs_cmds / sizeof *dcs_cmds; i++)
        if (dcs_cmds[i].cmd == cmd) {
            *tmp = dcs_cmds[i];
            if (c == QSIM_CTRL_GC9A01 && cmd == 0x35) tmp->min = 0; /* its vendor init sends none */
            return tmp;
        }
    return NULL;
}

const char *qsim_perr_name(qsim_perr k)
{
    static const char *names[QSIM_PE_COUNT] = {
        "DATA_WITHOUT_CMD", "NO_WINDOW", "TOO_SOON_AFTER_RESET", "SLPOUT_TOO_SOON",
        "IN_SLPOUT_WAIT", "WINDOW_OUTSIDE_GRAM", "WINDOW_INVERTED", "PARAM_COUNT",
        "UNKNOWN_CMD", "WINDOW_OVERFLOW", "PARTIAL_PIXEL", "BAD_COLMOD", "RESET_PULSE_SHORT",
        "BYTES_IN_RESET", "CS_HIGH", "UNMODELED"};
    return (unsigned)k < QSIM_PE_COUNT ? names[k] : "?";
}

static void err(qsim_panel *p, qsim_perr k, uint64_t offset, int cmd, uint32_t detail)
{
    if (p->n_errors < QSIM_PANEL_MAX_ERRORS) {
        qsim_panel_error *e = &p->errors[p->n_errors];
        e->kind = k, e->offset = offset, e->cmd = cmd < 0 ? 0 : (uint8_t)cmd, e->detail = detail;
    }
    p->n_errors++;
    p->by_kind[k]++;
}

uint32_t qsim_panel_count(const qsim_panel *p, qsim_perr k)
{
    return (unsigned)k < QSIM_PE_COUNT ? p->by_kind[k] : 0;
}

void qsim_panel_print_errors(const qsim_panel *p, void *file, uint32_t max)
{
    FILE *f = file;
    for (uint32_t i = 0; i < p->n_errors && i < QSIM_PANEL_MAX_ERRORS && i < max; i++) {
        const qsim_panel_error *e = &p->errors[i];
        fprintf(f, "offset %llu: %s cmd 0x%02X detail %u\n", (unsigned long long)e->offset,
                qsim_perr_name(e->kind), e->cmd, (unsigned)e->detail);
    }
    if (p->n_errors > max) fprintf(f, "... %u errors in all\n", (unsigned)p->n_errors);
}

/* datasheet power-on / reset defaults (GRAM kept) */
static void defaults(qsim_panel *p)
{
    p->asleep = true, p->display_on = false, p->inv_on = false;
    p->madctl = 0, p->colmod = 0x66;
    p->caset_seen = p->raset_seen = false;
    p->xs = 0, p->xe = (uint16_t)(p->gram_w - 1), p->ys = 0, p->ye = (uint16_t)(p->gram_h - 1);
    p->cmd = -1, p->nparam = 0, p->px_n = 0;
    p->slpout_seen = p->slpin_seen = false;
}

int qsim_panel_init(qsim_panel *p, const qsim_glass *g)
{
    memset(p, 0, sizeof *p);
    if (!g || (unsigned)g->ctrl > QSIM_CTRL_GC9A01) return -1;
    p->glass = *g;
    p->gram_w = 240;
    p->gram_h = g->ctrl == QSIM_CTRL_GC9A01 ? 240 : 320;
    if (g->vis_w == 0 || g->vis_h == 0 || g->vis_x + g->vis_w > p->gram_w || g->vis_y + g->vis_h > p->gram_h)
        return -1;
    p->gram = malloc((size_t)p->gram_w * p->gram_h * sizeof *p->gram);
    if (!p->gram) return -1;
    uint32_t s = 0x9E3779B9u; /* garbage, as after power on */
    for (size_t i = 0; i < (size_t)p->gram_w * p->gram_h; i++) {
        s = s * 1664525u + 1013904223u;
        p->gram[i] = (s >> 8) & 0x3FFFFu;
    }
    defaults(p);
    p->t_reset = 0;
    return 0;
}

void qsim_panel_free(qsim_panel *p)
{
    free(p->gram);
    p->gram = NULL;
}

/* ---- pixels ------------------------------------------------------------------------------ */
static void limits(const qsim_panel *p, uint32_t *cols, uint32_t *rows)
{
    bool mv = p->madctl & 0x20;
    *cols = mv ? p->gram_h : p->gram_w;
    *rows = mv ? p->gram_w : p->gram_h;
}

static void put_pixel(qsim_panel *p, uint32_t v18, uint64_t first_byte)
{
    if (p->win_full) {
        if (!p->overflow_reported) err(p, QSIM_PE_WINDOW_OVERFLOW, first_byte, p->cmd, 0);
        p->overflow_reported = true;
        p->win_full = false;
    }
    uint32_t cols, rows;
    limits(p, &cols, &rows);
    uint32_t c = p->cx, r = p->cy;
    if (c < cols && r < rows) {
        uint8_t m = p->madctl;
        uint32_t x, y;
        if (m & 0x20) {
            x = (m & 0x40) ? p->gram_w - 1u - r : r;
            y = (m & 0x80) ? p->gram_h - 1u - c : c;
        } else {
            x = (m & 0x40) ? p->gram_w - 1u - c : c;
            y = (m & 0x80) ? p->gram_h - 1u - r : r;
        }
        p->gram[(size_t)y * p->gram_w + x] = v18;
        p->pixels++;
    }
    if (p->cx >= p->xe) {
        p->cx = p->xs;
        if (p->cy >= p->ye) {
            p->cy = p->ys;
            p->win_full = true;
        } else {
            p->cy++;
        }
    } else {
        p->cx++;
    }
}

static void pixel_byte(qsim_panel *p, uint8_t b)
{
    unsigned fmt = p->colmod & 7u;
    if (fmt != 5 && fmt != 6) {
        if (!p->data_err_reported) err(p, QSIM_PE_BAD_COLMOD, p->offset, p->cmd, p->colmod);
        p->data_err_reported = true; /* once per RAMWR */
        return;
    }
    p->px[p->px_n++] = b;
    if (fmt == 5 && p->px_n == 2) {
        uint32_t v = ((uint32_t)p->px[0] << 8) | p->px[1];
        uint32_t r5 = v >> 11, g6 = (v >> 5) & 63u, b5 = v & 31u;
        put_pixel(p, (((r5 << 1) | (r5 >> 4)) << 12) | (g6 << 6) | ((b5 << 1) | (b5 >> 4)), p->offset - 1);
        p->px_n = 0;
    } else if (fmt == 6 && p->px_n == 3) {
        put_pixel(p, ((uint32_t)(p->px[0] >> 2) << 12) | ((uint32_t)(p->px[1] >> 2) << 6) | (p->px[2] >> 2),
                  p->offset - 2);
        p->px_n = 0;
    }
}

static void start_ramwr(qsim_panel *p, bool cont)
{
    p->ramwr++;
    p->px_n = 0;
    p->win_full = false;
    p->overflow_reported = false;
    if (!p->caset_seen || !p->raset_seen) err(p, QSIM_PE_NO_WINDOW, p->offset, p->cmd, 0);
    if (p->xs > p->xe || p->ys > p->ye)
        err(p, QSIM_PE_WINDOW_INVERTED, p->offset, p->cmd, 0);
    uint32_t cols, rows;
    limits(p, &cols, &rows);
    if (p->xe >= cols || p->ye >= rows)
        err(p, QSIM_PE_WINDOW_OUTSIDE_GRAM, p->offset, p->cmd, p->xe >= cols ? p->xe : p->ye);
    if (!cont) p->cx = p->xs, p->cy = p->ys;
}

/* ---- commands ----------------------------------------------------------------------------- */
/* the current command has all its parameters: apply it */
static void apply(qsim_panel *p)
{
    const uint8_t *a = p->param;
    switch (p->cmd) {
    case 0x2A: p->xs = (uint16_t)(a[0] << 8 | a[1]), p->xe = (uint16_t)(a[2] << 8 | a[3]), p->caset_seen = true; break;
    case 0x2B: p->ys = (uint16_t)(a[0] << 8 | a[1]), p->ye = (uint16_t)(a[2] << 8 | a[3]), p->raset_seen = true; break;
    case 0x36: p->madctl = a[0]; break;
    case 0x3A:
        p->colmod = a[0];
        if ((a[0] & 7u) != 5 && (a[0] & 7u) != 6) err(p, QSIM_PE_BAD_COLMOD, p->cmd_offset, p->cmd, a[0]);
        break;
    case 0x37:
        if (a[0] || a[1]) err(p, QSIM_PE_UNMODELED, p->cmd_offset, p->cmd, 0);
        break;
    case 0x30: case 0x33: err(p, QSIM_PE_UNMODELED, p->cmd_offset, p->cmd, 0); break;
    default: break;
    }
}

/* close the command taking parameters: check its count */
static void end_cmd(qsim_panel *p)
{
    if (p->cmd < 0) return;
    if (p->cmd_max == ANY) {
        if (p->px_n) err(p, QSIM_PE_PARTIAL_PIXEL, p->offset, p->cmd, p->px_n);
        p->px_n = 0;
    } else if (p->nparam < p->cmd_min || p->nparam > p->cmd_max) {
        err(p, QSIM_PE_PARAM_COUNT, p->cmd_offset, p->cmd, p->nparam);
    }
    p->cmd = -1;
}

static void command(qsim_panel *p, uint8_t c, uint64_t t)
{
    end_cmd(p);
    p->commands++;
    p->data_err_reported = false;
    if (t < p->t_reset + 5 * MS) err(p, QSIM_PE_TOO_SOON_AFTER_RESET, p->offset, c, (uint32_t)((t - p->t_reset) / US));
    if (p->slpout_seen && t < p->t_slpout + 120 * MS)
        err(p, QSIM_PE_IN_SLPOUT_WAIT, p->offset, c, (uint32_t)((t - p->t_slpout) / US));
    cmd_info tmp;
    const cmd_info *ci = find_cmd(p->glass.ctrl, c, &tmp);
    if (!ci) {
        err(p, QSIM_PE_UNKNOWN_CMD, p->offset, c, 0);
        p->cmd = -2; /* swallow its parameters silently */
        return;
    }
    switch (c) {
    case 0x01: /* SWRESET */
        defaults(p);
        p->t_reset = t;
        return;
    case 0x10: p->asleep = true, p->slpin_seen = true, p->t_slpin = t; break;
    case 0x11:
        if (t < p->t_reset + 120 * MS || (p->slpin_seen && t < p->t_slpin + 120 * MS))
            err(p, QSIM_PE_SLPOUT_TOO_SOON, p->offset, c, 0);
        p->asleep = false, p->slpout_seen = true, p->t_slpout = t;
        break;
    case 0x12: case 0x39: err(p, QSIM_PE_UNMODELED, p->offset, c, 0); break;
    case 0x20: p->inv_on = false; break;
    case 0x21: p->inv_on = true; break;
    case 0x28: p->display_on = false; break;
    case 0x29: p->display_on = true; break;
    default: break;
    }
    if (ci->max == 0) return;
    p->cmd = c, p->cmd_min = ci->min, p->cmd_max = ci->max, p->cmd_offset = p->offset, p->nparam = 0;
    if (c == 0x2C || c == 0x3C) start_ramwr(p, c == 0x3C);
}

static void data(qsim_panel *p, uint8_t b)
{
    if (p->cmd == -2) return;
    if (p->cmd < 0) {
        if (!p->data_err_reported) err(p, QSIM_PE_DATA_WITHOUT_CMD, p->offset, -1, b);
        p->data_err_reported = true;
        return;
    }
    if (p->cmd_max == ANY) {
        pixel_byte(p, b);
        return;
    }
    if (p->nparam < sizeof p->param) p->param[p->nparam] = b;
    p->nparam++;
    if (p->nparam == p->cmd_max) apply(p);
}

void qsim_panel_bytes(qsim_panel *p, bool dc, const uint8_t *b, size_t n, uint64_t t_ns,
                      uint32_t ns_per_byte)
{
    for (size_t i = 0; i < n; i++, p->offset++) {
        uint64_t t = t_ns + (uint64_t)i * ns_per_byte;
        if (p->in_reset) {
            if (i == 0) err(p, QSIM_PE_BYTES_IN_RESET, p->offset, -1, (uint32_t)n);
            continue;
        }
        if (p->cs_high) {
            if (i == 0) err(p, QSIM_PE_CS_HIGH, p->offset, -1, (uint32_t)n);
            continue;
        }
        if (dc) data(p, b[i]);
        else command(p, b[i], t);
    }
}

void qsim_panel_gpio(qsim_panel *p, qs_gpio_line line, bool level, uint64_t t_ns)
{
    if (line == QS_GPIO_CS) {
        p->cs_high = level;
    } else if (line == QS_GPIO_RESET) {
        if (!level && !p->in_reset) {
            p->in_reset = true;
            p->t_reset_fall = t_ns;
        } else if (level && p->in_reset) {
            p->in_reset = false;
            uint64_t w = t_ns - p->t_reset_fall;
            if (w < 10 * US) err(p, QSIM_PE_RESET_PULSE_SHORT, p->offset, -1, (uint32_t)w);
            if (w >= 5 * US) {
                end_cmd(p);
                defaults(p);
                p->t_reset = t_ns;
            }
        }
    }
}

void qsim_panel_finish(qsim_panel *p) { end_cmd(p); }

static void sink_bytes(void *u, bool dc, const uint8_t *b, size_t n, uint64_t t, uint32_t npb)
{
    qsim_panel_bytes(u, dc, b, n, t, npb);
}
static void sink_gpio(void *u, qs_gpio_line line, bool level, uint64_t t) { qsim_panel_gpio(u, line, level, t); }

qs_sim_sink qsim_panel_sink(qsim_panel *p)
{
    qs_sim_sink s = {p, sink_bytes, sink_gpio};
    return s;
}

/* ---- the glass ------------------------------------------------------------------------------ */
void qsim_panel_view_size(const qsim_panel *p, int rot, int *w, int *h)
{
    bool swap = rot & 1;
    *w = swap ? p->glass.vis_h : p->glass.vis_w;
    *h = swap ? p->glass.vis_w : p->glass.vis_h;
}

/* 18-bit colour seen at view pixel (x, y) */
static uint32_t seen(const qsim_panel *p, int rot, int x, int y)
{
    const qsim_glass *g = &p->glass;
    int w = g->vis_w, h = g->vis_h, xg, yg;
    switch (rot & 3) {
    case 0: xg = x, yg = y; break;
    case 1: xg = w - 1 - y, yg = x; break;
    case 2: xg = w - 1 - x, yg = h - 1 - y; break;
    default: xg = y, yg = h - 1 - x; break;
    }
    if (g->mirror_x) xg = w - 1 - xg;
    if (g->mirror_y) yg = h - 1 - yg;
    if (!p->display_on || p->asleep) return 0;
    uint32_t v = p->gram[(size_t)(g->vis_y + yg) * p->gram_w + (size_t)(g->vis_x + xg)];
    uint32_t r = v >> 12, gg = (v >> 6) & 63u, b = v & 63u;
    if (((p->madctl & 0x08) != 0) != g->bgr) {
        uint32_t t = r;
        r = b, b = t;
    }
    if (p->inv_on != g->inverting) r = 63 - r, gg = 63 - gg, b = 63 - b;
    return (r << 12) | (gg << 6) | b;
}

void qsim_panel_view565(const qsim_panel *p, int rot, uint16_t *out)
{
    int w, h;
    qsim_panel_view_size(p, rot, &w, &h);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            uint32_t v = seen(p, rot, x, y);
            out[(size_t)y * w + x] = (uint16_t)(((v >> 13) << 11) | (((v >> 6) & 63u) << 5) | ((v & 63u) >> 1));
        }
}

void qsim_panel_view_rgb8(const qsim_panel *p, int rot, uint8_t *out)
{
    int w, h;
    qsim_panel_view_size(p, rot, &w, &h);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            uint32_t v = seen(p, rot, x, y);
            uint8_t *o = out + ((size_t)y * w + x) * 3;
            o[0] = (uint8_t)(((v >> 12) * 255u + 31u) / 63u);
            o[1] = (uint8_t)((((v >> 6) & 63u) * 255u + 31u) / 63u);
            o[2] = (uint8_t)(((v & 63u) * 255u + 31u) / 63u);
        }
}

int qsim_panel_write_image(const qsim_panel *p, int rot, const char *path, char *errbuf, size_t errlen)
{
    int w, h;
    qsim_panel_view_size(p, rot, &w, &h);
    uint8_t *rgb = malloc((size_t)w * h * 3);
    if (!rgb) {
        if (errbuf) snprintf(errbuf, errlen, "out of memory");
        return -1;
    }
    qsim_panel_view_rgb8(p, rot, rgb);
    int rc = qsim_image_write_rgb8(path, rgb, w, h, errbuf, errlen);
    free(rgb);
    return rc;
}

/* ---- dump replay ------------------------------------------------------------------------------ */
static uint64_t get_le(const uint8_t *b, int n)
{
    uint64_t v = 0;
    for (int i = n - 1; i >= 0; i--) v = v << 8 | b[i];
    return v;
}

int qsim_dump_replay(const char *path, const qs_sim_sink *sink, char *errbuf, size_t errlen)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        if (errbuf) snprintf(errbuf, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    uint8_t hdr[18], *buf = NULL;
    size_t cap = 0;
    int rc = 0;
    long rec = 0;
    if (fread(hdr, 1, 5, f) != 5 || memcmp(hdr, "QSPD\1", 5) != 0) {
        if (errbuf) snprintf(errbuf, errlen, "%s: not a QSPD dump (version 1)", path);
        fclose(f);
        return -1;
    }
    int c;
    while ((c = fgetc(f)) != EOF) {
        rec++;
        if (c == 'B') {
            if (fread(hdr + 1, 1, 17, f) != 17) goto trunc;
            size_t n = (size_t)get_le(hdr + 14, 4);
            if (n > (1u << 28)) goto trunc;
            if (n > cap) {
                uint8_t *nb = realloc(buf, n);
                if (!nb) goto trunc;
                buf = nb, cap = n;
            }
            if (fread(buf, 1, n, f) != n) goto trunc;
            if (n && sink->bytes)
                sink->bytes(sink->user, hdr[1] != 0, buf, n, get_le(hdr + 2, 8), (uint32_t)get_le(hdr + 10, 4));
        } else if (c == 'G') {
            if (fread(hdr + 1, 1, 10, f) != 10 || hdr[1] >= QS_GPIO_COUNT) goto trunc;
            if (sink->gpio) sink->gpio(sink->user, (qs_gpio_line)hdr[1], hdr[2] != 0, get_le(hdr + 3, 8));
        } else {
            goto trunc;
        }
    }
    goto done;
trunc:
    if (errbuf) snprintf(errbuf, errlen, "%s: record %ld is malformed or truncated", path, rec);
    rc = -1;
done:
    free(buf);
    fclose(f);
    return rc;
}
