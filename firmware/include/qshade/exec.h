/* qshade/exec.h - the draw-command executor shared by text scripts (sim) and CAN (proto).
 *
 * A command is validated completely before anything changes: qs_exec_apply either applies it
 * whole and returns QS_OK or returns an error and leaves the state and the pixels untouched.
 * All memory is the caller's: the frame (or band) buffer is given to qs_exec_init. */
#ifndef QSHADE_EXEC_H
#define QSHADE_EXEC_H

#include <stddef.h>
#include <stdint.h>
#include "qshade/err.h"
#include "qshade/fb.h"
#include "qshade/light.h"
#include "qshade/shade.h"

typedef enum {
    QS_CMD_VIEWPORT = 0, /* u.viewport: w, h in 1..2048; re-describes the buffer */
    QS_CMD_FORMAT,       /* u.format */
    QS_CMD_CLEAR,        /* u.rgb */
    QS_CMD_METHOD,       /* u.method */
    QS_CMD_LIGHT,        /* u.dir: direction to the light, any nonzero int32 vector */
    QS_CMD_VIEW,         /* u.dir: direction to the viewer */
    QS_CMD_MATERIAL,     /* u.material */
    QS_CMD_COLOR,        /* u.rgb: base colour of the material */
    QS_CMD_TRI,          /* u.tri */
    QS_CMD_PTRI,         /* u.ptri */
    QS_CMD_COUNT
} qs_cmd_type;

typedef struct {
    qs_cmd_type type;
    union {
        struct { uint16_t w, h; } viewport;
        qs_format format;
        uint8_t rgb[3];
        qs_method method;
        int32_t dir[3];
        struct { q16_16_t ka, kd, ks; uint32_t n; } material;
        qs_cvtx tri[3];
        qs_nvtx ptri[3];
    } u;
} qs_cmd;

typedef struct {
    uint8_t *buf;
    size_t buf_bytes;
    uint16_t band_y0, band_rows; /* band of the frame held in buf (band_rows 0 = whole frame) */
    qs_fb fb;
    qs_method method;
    qs_light light;
    int32_t light_dir[3], view_dir[3];
    qs_material mat;
    uint32_t tris_drawn, cmds_failed;
} qs_exec;

/* Defaults: viewport 320x240, rgb888, method gouraud-incr (or the first compiled in), light
 * and view (0, 0, 1), material ka 0.2 kd 0.8 ks 0.5 n 32 colour white; buffer cleared to
 * black. band_rows 0 holds the whole frame, otherwise rows [band_y0, band_y0 + band_rows).
 * QS_ENOSPC if buf cannot hold the default viewport's band. */
qs_err qs_exec_init(qs_exec *ex, void *buf, size_t buf_bytes, uint16_t band_y0,
                    uint16_t band_rows);

/* Validate and apply one command (see qs_cmd_type). Errors: QS_EINVAL (bad type or enum),
 * QS_ERANGE (value out of range), QS_ENOSPC (viewport too big for the buffer), QS_ENOTSUP
 * (compiled out), QS_EDEGEN (zero direction). On error nothing changes. */
qs_err qs_exec_apply(qs_exec *ex, const qs_cmd *cmd);

#endif
