/* SPDX-License-Identifier: MIT */
/* qshade/exec.h - the draw-command executor shared by text scripts (sim) and CAN (proto).
 *
 * A command is validated completely before anything changes: qs_exec_apply either applies it
 * whole and returns QS_OK or returns an error and leaves the state and the pixels untouched.
 * qs_exec_check is the same validation as a dry run (state updated, no pixel written), so a
 * list of commands can be checked on a copy of the executor and then applied all or nothing.
 * All memory is the caller's: the frame (or band) buffer is given to qs_exec_init, the mesh
 * pipeline's scratch and z-buffer to qs_exec_set_scene_mem. */
#ifndef QSHADE_EXEC_H
#define QSHADE_EXEC_H

#include <stddef.h>
#include <stdint.h>
#include "qshade/err.h"
#include "qshade/fb.h"
#include "qshade/light.h"
#include "qshade/scene.h"
#include "qshade/shade.h"

#ifdef __cplusplus
extern "C" {
#endif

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
    QS_CMD_MESH,         /* u.mesh: a mesh through the 3-D pipeline (scene.h), exec's light,
                            material and method; needs qs_exec_set_scene_mem */
    QS_CMD_RESET,        /* no argument: the defaults of qs_exec_init, buffer cleared to black
                            (scene memory and the counters are kept) */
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
        struct {
            const qs_mesh *mesh; /* checked with qs_mesh_check */
            qs_xform mv;         /* model-view; every row of r of length <= 1 + 2^-21 */
            qs_bangle_t fovy;    /* camera: qs_camera_perspective(fovy, near, far, viewport);
                                    any far plane it takes (eye-space range: qs_scene_prepare) */
            q16_16_t near_q16, far_q16;
            uint8_t cull;        /* qs_cull */
            uint8_t flags;       /* QS_EXEC_MESH_* */
        } mesh;
    } u;
} qs_cmd;

#define QS_EXEC_MESH_ZTEST 1u  /* depth test against the z-buffer (and update it) */
#define QS_EXEC_MESH_ZCLEAR 2u /* clear the z-buffer to 0 (farthest) before drawing */
#define QS_EXEC_MESH_FLAGS 3u  /* every flag bit defined */

typedef struct {
    uint8_t *buf;
    size_t buf_bytes;
    uint16_t band_y0, band_rows; /* band of the frame held in buf (band_rows 0 = whole frame) */
    qs_fb fb;
    qs_method method;
    qs_light light;
    int32_t light_dir[3], view_dir[3];
    qs_material mat;
    void *scratch;          /* QS_CMD_MESH vertex pass, QS_SCENE_VTX_BYTES per vertex */
    size_t scratch_bytes;
    uint16_t *zbuf;         /* optional z-buffer, zbuf_px entries (>= band pixels to be used) */
    size_t zbuf_px;
    uint32_t tris_drawn, cmds_failed; /* triangles drawn (mesh triangles too), failed applies */
    const qs_shade_opts *opts; /* method parameters (e.g. auto's max_error_q8) for PTRI and MESH
                                  draws; NULL = the defaults. Set by the caller after
                                  qs_exec_init (which sets NULL), kept over RESET; the struct
                                  must outlive the executor's use */
} qs_exec;

/* Defaults: viewport 320x240, rgb888, method gouraud-incr (or the first compiled in), light
 * and view (0, 0, 1), material ka 0.2 kd 0.8 ks 0.5 n 32 colour white; buffer cleared to
 * black. band_rows 0 holds the whole frame, otherwise rows [band_y0, band_y0 + band_rows).
 * QS_ENOSPC if buf cannot hold the default viewport's band. */
qs_err qs_exec_init(qs_exec *ex, void *buf, size_t buf_bytes, uint16_t band_y0,
                    uint16_t band_rows);

/* Memory for QS_CMD_MESH: scratch of QS_SCENE_VTX_BYTES per vertex of the largest mesh
 * (4-byte aligned) and an optional z-buffer of zbuf_px entries (QS_EXEC_MESH_ZTEST/ZCLEAR need
 * >= width * band rows). NULL / 0 removes either. QS_EINVAL for NULL ex, misaligned scratch or
 * a NULL pointer with a nonzero size. O(1). */
qs_err qs_exec_set_scene_mem(qs_exec *ex, void *scratch, size_t scratch_bytes, uint16_t *zbuf,
                             size_t zbuf_px);

/* Validate and apply one command (see qs_cmd_type). Errors: QS_EINVAL (bad type or enum, tri
 * with a Phong-family method, NULL mesh), QS_ERANGE (value out of range: coordinates, n, ka..,
 * camera, eye-space overflow of a mesh), QS_ENOSPC (viewport too big for the buffer, scratch or
 * z-buffer too small or absent), QS_ENOTSUP (compiled out), QS_EDEGEN (zero direction, light
 * opposite to view), errors of qs_mesh_check. On error nothing changes but cmds_failed.
 * Time: O(1) for state commands, O(pixels) for clear and triangles, O(n_vert + n_tri +
 * pixels) for QS_CMD_MESH. */
qs_err qs_exec_apply(qs_exec *ex, const qs_cmd *cmd);

/* Dry run of qs_exec_apply: the same validation with the same error, and on success *ex's
 * state (viewport, format, method, light, material) updated as apply would, but no pixel and
 * no z-buffer entry written (QS_CMD_MESH does run the vertex pass into the scratch, which is
 * not state). tris_drawn and cmds_failed are untouched. Meant for a copy of the executor:
 * check a command list on the copy, then apply it to the original, which cannot fail then.
 * Time: O(1), QS_CMD_MESH O(n_vert + n_tri). */
qs_err qs_exec_check(qs_exec *ex, const qs_cmd *cmd);

#ifdef __cplusplus
}
#endif

#endif
