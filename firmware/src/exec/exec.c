/* SPDX-License-Identifier: MIT */
/* The draw-command executor (see qshade/exec.h). Each command is validated in full before any
 * state or pixel changes, so a failing command leaves everything as it was. */
#include "qshade/config.h"
#include "qshade/exec.h"

static const int32_t default_dir[3] = {0, 0, 65536};

/* n bytes as a loop: a struct assignment may become a memcpy call (RV32 -Os does it), which
 * freestanding code lacks. */
static QS_NO_LIBC_IDIOMS void copy_bytes(void *d, const void *s, size_t n)
{
    uint8_t *dd = (uint8_t *)d;
    const uint8_t *ss = (const uint8_t *)s;
    for (size_t i = 0; i < n; i++) dd[i] = ss[i];
}

static void fb_copy(qs_fb *d, const qs_fb *s) { copy_bytes(d, s, sizeof *d); }

static qs_err describe(qs_exec *ex, qs_format fmt, uint16_t w, uint16_t h, qs_fb *out)
{
    uint16_t y0 = ex->band_rows ? ex->band_y0 : 0;
    uint16_t rows = ex->band_rows ? ex->band_rows : h;
    if (ex->band_rows && (uint32_t)y0 + rows > h) {
        /* a band below a smaller frame: keep the part that exists (possibly nothing) */
        if (y0 >= h) return QS_ERANGE;
        rows = (uint16_t)(h - y0);
    }
    qs_err e = qs_fb_init(out, ex->buf, ex->buf_bytes, fmt, w, h, y0, rows, 0);
    if (e == QS_OK) out->write_count = ex->fb.write_count;
    return e;
}

/* Default state (320x240 in the first compiled-in format, method, light, material) into *ex;
 * no pixel written. On error (the buffer cannot hold the default band) *ex is unchanged. */
static qs_err set_defaults(qs_exec *ex)
{
    qs_format fmt = QS_FMT_RGB888;
    for (int f = 0; f < QS_FMT_COUNT; f++) {
        qs_fb probe;
        if (qs_fb_init(&probe, ex->buf, ex->buf_bytes, (qs_format)f, 1, 1, 0, 1, 0) != QS_ENOTSUP) {
            fmt = (qs_format)f;
            break;
        }
    }
    qs_fb fb;
    qs_err e = describe(ex, fmt, 320, 240, &fb);
    if (e != QS_OK) return e;
    fb_copy(&ex->fb, &fb);
    ex->method = QS_METHOD_COUNT;
    for (int m = QS_METHOD_COUNT - 1; m >= 0; m--)
        if (qs_method_available((qs_method)m) && !qs_method_is_phong_family((qs_method)m))
            ex->method = (qs_method)m;
    if (qs_method_available(QS_METHOD_GOURAUD_INCR)) ex->method = QS_METHOD_GOURAUD_INCR;
    for (int k = 0; k < 3; k++) ex->light_dir[k] = ex->view_dir[k] = default_dir[k];
    (void)qs_light_set(&ex->light, ex->light_dir, ex->view_dir); /* cannot fail: fixed input */
    static const uint8_t white[3] = {255, 255, 255};
    (void)qs_material_set(&ex->mat, 13107 /* 0.2 */, 52429 /* 0.8 */, 32768 /* 0.5 */, 32, white);
    return QS_OK;
}

qs_err qs_exec_init(qs_exec *ex, void *buf, size_t buf_bytes, uint16_t band_y0, uint16_t band_rows)
{
    if (!ex || !buf) return QS_EINVAL;
    ex->buf = (uint8_t *)buf;
    ex->buf_bytes = buf_bytes;
    ex->band_y0 = band_y0;
    ex->band_rows = band_rows;
    ex->fb.write_count = 0;
    ex->scratch = 0;
    ex->scratch_bytes = 0;
    ex->zbuf = 0;
    ex->zbuf_px = 0;
    ex->tris_drawn = 0;
    ex->cmds_failed = 0;
    ex->opts = 0;
    qs_err e = set_defaults(ex);
    if (e != QS_OK) return e;
    return qs_fb_clear(&ex->fb, 0, 0, 0);
}

qs_err qs_exec_set_scene_mem(qs_exec *ex, void *scratch, size_t scratch_bytes, uint16_t *zbuf,
                             size_t zbuf_px)
{
    if (!ex || ((uintptr_t)scratch & 3u) || (!scratch && scratch_bytes) || (!zbuf && zbuf_px))
        return QS_EINVAL;
    ex->scratch = scratch;
    ex->scratch_bytes = scratch_bytes;
    ex->zbuf = zbuf;
    ex->zbuf_px = zbuf_px;
    return QS_OK;
}

/* The band of ex->fb with no rows: drawing into it runs every check of the draw call and
 * writes nothing (the rasterizer clips everything away), so it validates exactly as drawing. */
static void empty_band(const qs_exec *ex, qs_fb *fb)
{
    fb_copy(fb, &ex->fb);
    fb->band_rows = 0;
    fb->write_count = 0;
}

/* sum of squares of each rotation row <= (2^30 + 2^9)^2: |R n| <= |n| (1 + 2^-21), which keeps
 * the pipeline's Q29 normals (|n| < 2^15.8 in Q14) below 2^31 */
static bool rows_bounded(const qs_xform *x)
{
    const uint64_t lim = ((uint64_t)1 << 60) + ((uint64_t)1 << 40) + ((uint64_t)1 << 18);
    for (int r = 0; r < 3; r++) {
        uint64_t s = 0;
        for (int k = 0; k < 3; k++) {
            int32_t v = x->r[r][k];
            if (v < -QS_Q30_ONE - 512 || v > QS_Q30_ONE + 512) return false;
            s += (uint64_t)((int64_t)v * v); /* each <= 2^60.001, sum < 2^62 */
        }
        if (s > lim) return false;
    }
    return true;
}

/* QS_CMD_MESH: validate (draw = false: vertex pass into the scratch only) or draw. */
static qs_err mesh_cmd(qs_exec *ex, const qs_cmd *c, bool draw)
{
    const qs_mesh *m = c->u.mesh.mesh;
    uint8_t flags = c->u.mesh.flags;
    if (!m || (flags & ~QS_EXEC_MESH_FLAGS) || c->u.mesh.cull > QS_CULL_FRONT) return QS_EINVAL;
    qs_err e = qs_mesh_check(m);
    if (e != QS_OK) return e;
    if (!rows_bounded(&c->u.mesh.mv)) return QS_ERANGE;
    qs_camera cam;
    e = qs_camera_perspective(&cam, c->u.mesh.fovy, c->u.mesh.near_q16, c->u.mesh.far_q16,
                              ex->fb.width_px, ex->fb.height_px);
    if (e != QS_OK) return e;
    size_t band_px = (size_t)ex->fb.width_px * ex->fb.band_rows;
    if (flags && (!ex->zbuf || ex->zbuf_px < band_px)) return QS_ENOSPC;
#if !QS_CFG_SHADE_ZBUF
    if (flags & QS_EXEC_MESH_ZTEST) return QS_ENOTSUP;
#endif
    if (!ex->scratch || (size_t)m->n_vert * QS_SCENE_VTX_BYTES > ex->scratch_bytes) return QS_ENOSPC;
    qs_scene_params sp;
    sp.cam = &cam;
    sp.mv = &c->u.mesh.mv;
    sp.light = &ex->light;
    sp.mat = &ex->mat;
    sp.method = ex->method;
    sp.cull = (qs_cull)c->u.mesh.cull;
    e = qs_scene_prepare(&sp, m, ex->scratch, ex->scratch_bytes); /* eye-space range check */
    if (e != QS_OK || !draw) return e;
    if (flags & QS_EXEC_MESH_ZCLEAR) qs_zbuf_clear(ex->zbuf, band_px);
    qs_target tg;
    tg.fb = &ex->fb;
    tg.zbuf = (flags & QS_EXEC_MESH_ZTEST) ? ex->zbuf : 0;
    tg.opts = ex->opts;
    qs_scene_stats st;
    st.tris_in = st.tris_culled = st.tris_clipped = st.tris_outside = st.tris_drawn = 0;
    e = qs_scene_draw(&tg, &sp, m, ex->scratch, ex->scratch_bytes, &st);
    if (e == QS_OK) ex->tris_drawn += st.tris_drawn;
    return e;
}

/* Validate c and apply it (draw) or only update the state (!draw: no pixel written). */
static qs_err apply(qs_exec *ex, const qs_cmd *c, bool draw)
{
    switch (c->type) {
    case QS_CMD_VIEWPORT: {
        qs_fb fb;
        qs_err e = describe(ex, ex->fb.format, c->u.viewport.w, c->u.viewport.h, &fb);
        if (e != QS_OK) return e;
        fb_copy(&ex->fb, &fb);
        return draw ? qs_fb_clear(&ex->fb, 0, 0, 0) : QS_OK;
    }
    case QS_CMD_FORMAT: {
        qs_fb fb;
        if ((unsigned)c->u.format >= QS_FMT_COUNT) return QS_EINVAL;
        qs_err e = describe(ex, c->u.format, ex->fb.width_px, ex->fb.height_px, &fb);
        if (e != QS_OK) return e;
        fb_copy(&ex->fb, &fb);
        return draw ? qs_fb_clear(&ex->fb, 0, 0, 0) : QS_OK;
    }
    case QS_CMD_CLEAR:
        return draw ? qs_fb_clear(&ex->fb, c->u.rgb[0], c->u.rgb[1], c->u.rgb[2]) : QS_OK;
    case QS_CMD_METHOD:
        if ((unsigned)c->u.method >= QS_METHOD_COUNT) return QS_EINVAL;
        if (!qs_method_available(c->u.method)) return QS_ENOTSUP;
        ex->method = c->u.method;
        return QS_OK;
    case QS_CMD_LIGHT:
    case QS_CMD_VIEW: {
        qs_light l;
        const int32_t *ld = c->type == QS_CMD_LIGHT ? c->u.dir : ex->light_dir;
        const int32_t *vd = c->type == QS_CMD_VIEW ? c->u.dir : ex->view_dir;
        qs_err e = qs_light_set(&l, ld, vd);
        if (e != QS_OK) return e;
        int32_t *dst = c->type == QS_CMD_LIGHT ? ex->light_dir : ex->view_dir;
        for (int k = 0; k < 3; k++) dst[k] = c->u.dir[k];
        copy_bytes(&ex->light, &l, sizeof l);
        return QS_OK;
    }
    case QS_CMD_MATERIAL:
        return qs_material_set(&ex->mat, c->u.material.ka, c->u.material.kd, c->u.material.ks,
                               c->u.material.n, ex->mat.rgb);
    case QS_CMD_COLOR:
        ex->mat.rgb[0] = c->u.rgb[0];
        ex->mat.rgb[1] = c->u.rgb[1];
        ex->mat.rgb[2] = c->u.rgb[2];
        return QS_OK;
    case QS_CMD_TRI:
    case QS_CMD_PTRI: {
        qs_fb none;
        const qs_fb *fb = &ex->fb;
        if (!draw) empty_band(ex, &none), fb = &none;
        qs_target tg = {fb, 0, ex->opts};
        qs_err e = c->type == QS_CMD_TRI ? qs_draw_tri(fb, ex->method, c->u.tri)
                                         : qs_draw_ptri_target(&tg, ex->method, &ex->light, &ex->mat, c->u.ptri);
        if (e == QS_OK && draw) ex->tris_drawn++;
        return e;
    }
    case QS_CMD_MESH: return mesh_cmd(ex, c, draw);
    case QS_CMD_RESET: {
        qs_err e = set_defaults(ex); /* cannot fail after a successful init: same buffer */
        if (e != QS_OK || !draw) return e;
        return qs_fb_clear(&ex->fb, 0, 0, 0);
    }
    default: return QS_EINVAL;
    }
}

qs_err qs_exec_apply(qs_exec *ex, const qs_cmd *cmd)
{
    if (!ex || !cmd) return QS_EINVAL;
    qs_err e = apply(ex, cmd, true);
    if (e != QS_OK) ex->cmds_failed++;
    return e;
}

qs_err qs_exec_check(qs_exec *ex, const qs_cmd *cmd)
{
    if (!ex || !cmd) return QS_EINVAL;
    return apply(ex, cmd, false);
}
