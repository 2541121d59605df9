/* SPDX-License-Identifier: MIT */
/* sim/panel_sim.h - a model of the ST7789 / ILI9341 / GC9A01 controller and its glass.
 *
 * Fed with the exact (DC level, byte, time) stream and the RESET/CS line changes a driver
 * produces (through hal/sim, or a QSPD dump), it executes what the drivers use: NOP, SWRESET,
 * SLPIN, SLPOUT, NORON, INVOFF, INVON, GAMSET, DISPOFF, DISPON, CASET, RASET, RAMWR, RAMWRC,
 * TEOFF, TEON, MADCTL (MY, MX, MV, BGR), COLMOD (16 and 18 bit), and accepts the vendor
 * registers of each controller with their parameter counts. GRAM is 18-bit (R6 G6 B6), 240x320
 * (240x240 for the GC9A01); a 16-bit pixel is stored as (r5 << 1 | r5 >> 4, g6, b5 << 1 |
 * b5 >> 4), so reading it back as RGB565 is exact.
 *
 * Addressing (datasheet MADCTL): logical column c, row r of the window map to GRAM
 *   MV = 0: x = MX ? W-1-c : c,  y = MY ? H-1-r : r
 *   MV = 1: x = MX ? W-1-r : r,  y = MY ? H-1-c : c        (W x H = GRAM, native)
 * The glass shows GRAM [vis_x, vis_x + vis_w) x [vis_y, vis_y + vis_h), mirrored if the glass
 * says so, with R and B swapped when MADCTL BGR differs from the glass's filter order and
 * inverted when INVON differs from an inverting (IPS) glass; black when off or asleep.
 * A view at rotation R is that glass image turned R degrees counter-clockwise (the driver
 * turns the image R degrees clockwise on the glass), i.e. what a viewer holding the module at
 * that rotation sees upright.
 *
 * Protocol misuse is collected, with the byte offset (bytes since the panel was created) of
 * the command or byte concerned, the way a datasheet cares about it: see qsim_perr. Timing
 * model: RESX low >= 10 us (5..10 us: flagged, < 5 us: ignored); no command within 5 ms of a
 * reset or SWRESET, no SLPOUT within 120 ms of a reset, SWRESET or SLPIN; no command within
 * 120 ms of SLPOUT (the datasheets ask 5 ms for commands and 120 ms for SLPIN; the model asks
 * 120 ms for all, as the ILI9341 loads its factory values meanwhile). A command is executed
 * even when flagged. */
#ifndef QSIM_PANEL_SIM_H
#define QSIM_PANEL_SIM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "qshade_hal_sim.h"

typedef enum { QSIM_CTRL_ST7789 = 0, QSIM_CTRL_ILI9341 = 1, QSIM_CTRL_GC9A01 = 2 } qsim_ctrl;

typedef struct {
    qsim_ctrl ctrl;
    uint16_t vis_w, vis_h, vis_x, vis_y; /* visible GRAM rectangle, native orientation */
    bool mirror_x, mirror_y;             /* the glass shows that rectangle mirrored */
    bool bgr;                            /* colour filter order B, G, R */
    bool inverting;                      /* IPS glass: inverted unless INVON */
} qsim_glass;

typedef enum {
    QSIM_PE_DATA_WITHOUT_CMD = 0, /* DC=1 bytes while no command takes parameters */
    QSIM_PE_NO_WINDOW,            /* RAMWR before both CASET and RASET since reset */
    QSIM_PE_TOO_SOON_AFTER_RESET, /* command < 5 ms after reset / SWRESET */
    QSIM_PE_SLPOUT_TOO_SOON,      /* SLPOUT < 120 ms after reset / SWRESET / SLPIN */
    QSIM_PE_IN_SLPOUT_WAIT,       /* command < 120 ms after SLPOUT */
    QSIM_PE_WINDOW_OUTSIDE_GRAM,  /* RAMWR with a window end beyond the GRAM (pixels dropped) */
    QSIM_PE_WINDOW_INVERTED,      /* RAMWR with start > end */
    QSIM_PE_PARAM_COUNT,          /* a command got too few (not executed) or too many bytes */
    QSIM_PE_UNKNOWN_CMD,          /* not a command of this controller (or a read) */
    QSIM_PE_WINDOW_OVERFLOW,      /* more pixels than the window holds (the counter wrapped) */
    QSIM_PE_PARTIAL_PIXEL,        /* pixel data ended mid-pixel */
    QSIM_PE_BAD_COLMOD,           /* pixel format the model does not support (12 bit) */
    QSIM_PE_RESET_PULSE_SHORT,    /* RESX low < 10 us */
    QSIM_PE_BYTES_IN_RESET,       /* bytes while RESX is low (ignored) */
    QSIM_PE_CS_HIGH,              /* bytes while CS is high (ignored) */
    QSIM_PE_UNMODELED,            /* partial mode, scrolling, idle mode: not shown by the model */
    QSIM_PE_COUNT
} qsim_perr;

typedef struct {
    qsim_perr kind;
    uint64_t offset; /* byte offset in the stream */
    uint8_t cmd;     /* command concerned (0 if none) */
    uint32_t detail; /* e.g. the parameter count received */
} qsim_panel_error;

#define QSIM_PANEL_MAX_ERRORS 64

typedef struct {
    qsim_glass glass;
    uint16_t gram_w, gram_h;
    uint32_t *gram;          /* gram_w * gram_h, (r6 << 12) | (g6 << 6) | b6 */
    /* controller state */
    bool in_reset, cs_high, asleep, display_on, inv_on, caset_seen, raset_seen;
    uint8_t madctl, colmod;
    uint16_t xs, xe, ys, ye; /* window (logical address units) */
    int cmd;                 /* command taking the following DC=1 bytes, -1 none */
    uint8_t cmd_min, cmd_max;
    uint64_t cmd_offset;
    uint32_t nparam;
    uint8_t param[16];
    bool data_err_reported;
    /* RAMWR */
    uint16_t cx, cy;
    bool win_full, overflow_reported, outside;
    uint8_t px[3];
    uint8_t px_n;
    /* time (ns) */
    uint64_t t_reset, t_slpout, t_slpin, t_reset_fall;
    bool slpout_seen, slpin_seen;
    /* counters */
    uint64_t offset, commands, pixels, ramwr;
    /* errors */
    qsim_panel_error errors[QSIM_PANEL_MAX_ERRORS];
    uint32_t n_errors;              /* total, including those not stored */
    uint32_t by_kind[QSIM_PE_COUNT];
} qsim_panel;

/* Power on: GRAM filled with pseudo-random garbage (seeded), asleep, display off, MADCTL 0,
 * COLMOD 18 bit, time 0 = reset release. 0, or -1 (bad glass: visible area outside GRAM;
 * out of memory). */
int qsim_panel_init(qsim_panel *p, const qsim_glass *g);
void qsim_panel_free(qsim_panel *p);
/* The sink that feeds p (for hal/sim). */
qs_sim_sink qsim_panel_sink(qsim_panel *p);
void qsim_panel_bytes(qsim_panel *p, bool dc, const uint8_t *b, size_t n, uint64_t t_ns,
                      uint32_t ns_per_byte);
void qsim_panel_gpio(qsim_panel *p, qs_gpio_line line, bool level, uint64_t t_ns);
/* End of stream: check the last command's parameter count / pixel. Call before reading errors. */
void qsim_panel_finish(qsim_panel *p);

/* Size of the view at rotation rot (0..3 = 0/90/180/270): vis_w x vis_h, swapped for 90/270. */
void qsim_panel_view_size(const qsim_panel *p, int rot, int *w, int *h);
/* The view as RGB565 values (w * h, row-major), and as RGB8 (c6 * 255 / 63 rounded). */
void qsim_panel_view565(const qsim_panel *p, int rot, uint16_t *out);
void qsim_panel_view_rgb8(const qsim_panel *p, int rot, uint8_t *out);
/* Write the view as PNG/PPM (sim/image.h). 0 or -1 with err. */
int qsim_panel_write_image(const qsim_panel *p, int rot, const char *path, char *err, size_t errlen);

const char *qsim_perr_name(qsim_perr k);
/* How many errors of kind k; total over kinds is p->n_errors. */
uint32_t qsim_panel_count(const qsim_panel *p, qsim_perr k);
/* Print up to max errors, one per line ("offset 123: QSIM_PE_... cmd 0x2A detail 3"). */
void qsim_panel_print_errors(const qsim_panel *p, void *file, uint32_t max);

/* Replay a QSPD dump (hal/sim/qshade_hal_sim.h) into sink. 0, or -1 with err for a missing or
 * malformed file. */
int qsim_dump_replay(const char *path, const qs_sim_sink *sink, char *err, size_t errlen);

#endif
