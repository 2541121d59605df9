/* The draw-command executor (see qshade/exec.h). Each command is validated in full before any
 * state or pixel changes, so a failing command leaves everything as it was. */
#include "qshade/exec.h"

static const int32_t default_dir[3] = {0, 0, 65536};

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

qs_err qs_exec_init(qs_exec *ex, void *buf, size_t buf_bytes, uint16_t band_y0, uint16_t band_rows)
{
    if (!ex || !buf) return QS_EINVAL;
    ex->buf = (uint8_t *)buf;
    ex->buf_bytes = buf_bytes;
    ex->band_y0 = band_y0;
    ex->band_rows = band_rows;
    ex->fb.write_count = 0;
    qs_format fmt = QS_FMT_RGB888;
    for (int f = 0; f < QS_FMT_COUNT; f++) {
        qs_fb probe;
        if (qs_fb_init(&probe, buf, buf_bytes, (qs_format)f, 1, 1, 0, 1, 0) != QS_ENOTSUP) {
            fmt = (qs_format)f;
            break;
        }
    }
    qs_err e = describe(ex, fmt, 320, 240, &ex->fb);
    if (e != QS_OK) return e;
    ex->method = QS_METHOD_COUNT;
    for (int m = QS_METHOD_COUNT - 1; m >= 0; m--)
        if (qs_method_available((qs_method)m) && !qs_method_is_phong_family((qs_method)m))
            ex->method = (qs_method)m;
    if (qs_method_available(QS_METHOD_GOURAUD_INCR)) ex->method = QS_METHOD_GOURAUD_INCR;
    for (int k = 0; k < 3; k++) ex->light_dir[k] = ex->view_dir[k] = default_dir[k];
    (void)qs_light_set(&ex->light, ex->light_dir, ex->view_dir); /* cannot fail: fixed input */
    static const uint8_t white[3] = {255, 255, 255};
    (void)qs_material_set(&ex->mat, 13107 /* 0.2 */, 52429 /* 0.8 */, 32768 /* 0.5 */, 32, white);
    ex->tris_drawn = 0;
    ex->cmds_failed = 0;
    return qs_fb_clear(&ex->fb, 0, 0, 0);
}

static qs_err apply(qs_exec *ex, const qs_cmd *c)
{
    switch (c->type) {
    case QS_CMD_VIEWPORT: {
        qs_fb fb;
        qs_err e = describe(ex, ex->fb.format, c->u.viewport.w, c->u.viewport.h, &fb);
        if (e != QS_OK) return e;
        ex->fb = fb;
        return qs_fb_clear(&ex->fb, 0, 0, 0);
    }
    case QS_CMD_FORMAT: {
        qs_fb fb;
        if ((unsigned)c->u.format >= QS_FMT_COUNT) return QS_EINVAL;
        qs_err e = describe(ex, c->u.format, ex->fb.width_px, ex->fb.height_px, &fb);
        if (e != QS_OK) return e;
        ex->fb = fb;
        return qs_fb_clear(&ex->fb, 0, 0, 0);
    }
    case QS_CMD_CLEAR: return qs_fb_clear(&ex->fb, c->u.rgb[0], c->u.rgb[1], c->u.rgb[2]);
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
        ex->light = l;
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
    case QS_CMD_TRI: {
        qs_err e = qs_draw_tri(&ex->fb, ex->method, c->u.tri);
        if (e == QS_OK) ex->tris_drawn++;
        return e;
    }
    case QS_CMD_PTRI: {
        qs_err e = qs_draw_ptri(&ex->fb, ex->method, &ex->light, &ex->mat, c->u.ptri);
        if (e == QS_OK) ex->tris_drawn++;
        return e;
    }
    default: return QS_EINVAL;
    }
}

qs_err qs_exec_apply(qs_exec *ex, const qs_cmd *cmd)
{
    if (!ex || !cmd) return QS_EINVAL;
    qs_err e = apply(ex, cmd);
    if (e != QS_OK) ex->cmds_failed++;
    return e;
}
