/* SPDX-License-Identifier: MIT */
/* Protocol byte codecs (see qshade/proto.h): message reader, record decoders, writer, names.
 * Pure functions over caller buffers; every read is bounds-checked against the record. */
#include "qshade/config.h"
#include "qshade/mesh.h"
#include "qshade/crc.h"
#include "qshade/proto.h"
#include "qshade/raster.h"
#include "proto_wire.h"

QS_NO_LIBC_IDIOMS void qs_wire_copy(void *d, const void *s, size_t n)
{
    uint8_t *dd = (uint8_t *)d;
    const uint8_t *ss = (const uint8_t *)s;
    for (size_t i = 0; i < n; i++) dd[i] = ss[i];
}

/* ---- reader ------------------------------------------------------------------------------- */

qs_err qs_proto_reader_records(qs_proto_reader *r, const uint8_t *records, size_t len)
{
    if (!r || (!records && len)) return QS_EINVAL;
    r->msg = records, r->len = len, r->pos = 0u;
    return QS_OK;
}

qs_err qs_proto_reader_init(qs_proto_reader *r, const uint8_t *msg, size_t len, uint8_t *reason)
{
    if (reason) *reason = QS_PROTO_R_NONE;
    if (!r || (!msg && len)) return QS_EINVAL;
    if (len < QS_PROTO_MSG_MIN || msg[0] != QS_PROTO_VERSION) {
        if (reason) *reason = QS_PROTO_R_VERSION;
        return QS_EPROTO;
    }
    size_t end = len - QS_PROTO_CRC_BYTES;
    if (qs_crc32(msg, end) != qs_wire_u32(msg + end)) {
        if (reason) *reason = QS_PROTO_R_CRC;
        return QS_EPROTO;
    }
    r->msg = msg;
    r->len = end;
    r->pos = 1u;
    return QS_OK;
}

qs_err qs_proto_read(qs_proto_reader *r, qs_proto_rec *rec, bool *got)
{
    if (!r || !rec || !got) return QS_EINVAL;
    *got = false;
    if (r->pos >= r->len) return QS_OK;
    size_t left = r->len - r->pos;
    const uint8_t *h = r->msg + r->pos;
    if (left < QS_PROTO_REC_HDR || left - QS_PROTO_REC_HDR < h[2]) return QS_EPROTO;
    rec->type = h[0];
    rec->seq = h[1];
    rec->len = h[2];
    rec->p = h + QS_PROTO_REC_HDR;
    r->pos += QS_PROTO_REC_HDR + (size_t)h[2];
    *got = true;
    return QS_OK;
}

/* ---- request decoding ---------------------------------------------------------------------- */

static qs_err fail(uint8_t *reason, qs_proto_reason r, qs_err e)
{
    if (reason) *reason = (uint8_t)r;
    return e;
}

/* Payload length of a fixed-size request type, -1 for variable (DATA), -2 for unknown. */
static int req_len(uint8_t type)
{
    switch (type) {
    case QS_PROTO_VIEWPORT: return 4;
    case QS_PROTO_FORMAT: return 1;
    case QS_PROTO_CLEAR: return 3;
    case QS_PROTO_METHOD: return 1;
    case QS_PROTO_LIGHT:
    case QS_PROTO_VIEW: return 12;
    case QS_PROTO_MATERIAL: return 14;
    case QS_PROTO_COLOR: return 3;
    case QS_PROTO_TRI: return 27;
    case QS_PROTO_PTRI: return 36;
    case QS_PROTO_MESH_BEGIN: return 9;
    case QS_PROTO_MESH_DATA: return -1;
    case QS_PROTO_MESH_COMMIT: return 1;
    case QS_PROTO_MESH_DRAW: return QS_WIRE_DRAW_BYTES;
    case QS_PROTO_PRESENT: return 4;
    case QS_PROTO_STATS: return 1;
    case QS_PROTO_RESET: return 1;
    case QS_PROTO_FRAME: return 2;
    default: return -2;
    }
}

/* i24 coordinate -> 28.4; -2^23 is reserved, beyond +-32767 px out of range */
static qs_err coord(const uint8_t *p, int32_t *out, uint8_t *reason)
{
    int32_t v = qs_wire_i24(p);
    if (v == QS_WIRE_I24_NAN) return fail(reason, QS_PROTO_R_NAN, QS_ERANGE);
    if (v < -QS_COORD_MAX_Q4 || v > QS_COORD_MAX_Q4) return fail(reason, QS_PROTO_R_RANGE, QS_ERANGE);
    *out = v;
    return QS_OK;
}

static qs_err i32_field(const uint8_t *p, int32_t *out, uint8_t *reason)
{
    int32_t v = qs_wire_i32(p);
    if (v == INT32_MIN) return fail(reason, QS_PROTO_R_NAN, QS_ERANGE);
    *out = v;
    return QS_OK;
}

static qs_err decode_tri(const qs_proto_rec *rec, qs_cmd *c, uint8_t *reason)
{
    bool lit = rec->type == QS_PROTO_PTRI;
    const uint8_t *p = rec->p;
    c->type = lit ? QS_CMD_PTRI : QS_CMD_TRI;
    for (int v = 0; v < 3; v++) {
        qs_pt_q4 *pt = lit ? &c->u.ptri[v].p : &c->u.tri[v].p;
        qs_err e = coord(p, &pt->x_q4, reason);
        if (e == QS_OK) e = coord(p + 3, &pt->y_q4, reason);
        if (e != QS_OK) return e;
        p += 6;
        for (int k = 0; k < 3; k++) {
            if (lit) {
                int16_t n = qs_wire_i16(p + 2 * k);
                if (n == INT16_MIN) return fail(reason, QS_PROTO_R_NAN, QS_ERANGE);
                c->u.ptri[v].n[k] = n;
            } else {
                c->u.tri[v].rgb[k] = p[k];
            }
        }
        p += lit ? 6 : 3;
    }
    return QS_OK;
}

static qs_err decode_draw(const uint8_t *p, qs_proto_draw *d, uint8_t *reason)
{
    d->slot = p[0];
    d->cull = p[1];
    d->flags = p[2];
    if (d->flags & ~QS_EXEC_MESH_FLAGS) return fail(reason, QS_PROTO_R_RANGE, QS_ERANGE);
    p += 3;
    for (int i = 0; i < 9; i++) {
        qs_err e = i32_field(p + 4 * i, &d->mv.r[i / 3][i % 3], reason);
        if (e != QS_OK) return e;
    }
    p += 36;
    for (int i = 0; i < 3; i++) {
        qs_err e = i32_field(p + 4 * i, &d->mv.t[i], reason);
        if (e != QS_OK) return e;
    }
    p += 12;
    d->fovy = qs_wire_u32(p);
    qs_err e = i32_field(p + 4, &d->near_q16, reason);
    if (e == QS_OK) e = i32_field(p + 8, &d->far_q16, reason);
    return e;
}

qs_err qs_proto_decode_req(const qs_proto_rec *rec, qs_proto_req *out, uint8_t *reason)
{
    if (reason) *reason = QS_PROTO_R_NONE;
    if (!rec || !out || (!rec->p && rec->len)) return QS_EINVAL;
    int want = req_len(rec->type);
    if (want == -2) return fail(reason, QS_PROTO_R_TYPE, QS_EINVAL);
    if (want == -1 ? rec->len < 6u : rec->len != (unsigned)want)
        return fail(reason, QS_PROTO_R_LENGTH, QS_EPROTO);
    const uint8_t *p = rec->p;
    qs_cmd *c = &out->u.cmd;
    out->type = rec->type;
    out->seq = rec->seq;
    switch (rec->type) {
    case QS_PROTO_VIEWPORT:
        c->type = QS_CMD_VIEWPORT;
        c->u.viewport.w = qs_wire_u16(p);
        c->u.viewport.h = qs_wire_u16(p + 2);
        return QS_OK;
    case QS_PROTO_FORMAT:
        c->type = QS_CMD_FORMAT;
        c->u.format = (qs_format)p[0];
        return QS_OK;
    case QS_PROTO_CLEAR:
    case QS_PROTO_COLOR:
        c->type = rec->type == QS_PROTO_CLEAR ? QS_CMD_CLEAR : QS_CMD_COLOR;
        c->u.rgb[0] = p[0], c->u.rgb[1] = p[1], c->u.rgb[2] = p[2];
        return QS_OK;
    case QS_PROTO_METHOD:
        c->type = QS_CMD_METHOD;
        c->u.method = (qs_method)p[0];
        return QS_OK;
    case QS_PROTO_LIGHT:
    case QS_PROTO_VIEW:
        c->type = rec->type == QS_PROTO_LIGHT ? QS_CMD_LIGHT : QS_CMD_VIEW;
        for (int k = 0; k < 3; k++) {
            qs_err e = i32_field(p + 4 * k, &c->u.dir[k], reason);
            if (e != QS_OK) return e;
        }
        return QS_OK;
    case QS_PROTO_MATERIAL: {
        c->type = QS_CMD_MATERIAL;
        qs_err e = i32_field(p, &c->u.material.ka, reason);
        if (e == QS_OK) e = i32_field(p + 4, &c->u.material.kd, reason);
        if (e == QS_OK) e = i32_field(p + 8, &c->u.material.ks, reason);
        c->u.material.n = qs_wire_u16(p + 12);
        return e;
    }
    case QS_PROTO_TRI:
    case QS_PROTO_PTRI: return decode_tri(rec, c, reason);
    case QS_PROTO_MESH_BEGIN:
        out->u.begin.slot = p[0];
        out->u.begin.size = qs_wire_u32(p + 1);
        out->u.begin.crc = qs_wire_u32(p + 5);
        return QS_OK;
    case QS_PROTO_MESH_DATA:
        out->u.data.slot = p[0];
        out->u.data.offset = qs_wire_u32(p + 1);
        out->u.data.data = p + 5;
        out->u.data.n = (uint8_t)(rec->len - 5u);
        return QS_OK;
    case QS_PROTO_MESH_COMMIT: out->u.slot = p[0]; return QS_OK;
    case QS_PROTO_MESH_DRAW: return decode_draw(p, &out->u.draw, reason);
    case QS_PROTO_PRESENT:
        out->u.frame.id = qs_wire_u16(p);
        out->u.frame.n_msgs = qs_wire_u16(p + 2);
        return out->u.frame.n_msgs ? QS_OK : fail(reason, QS_PROTO_R_RANGE, QS_ERANGE); /* it counts itself */
    case QS_PROTO_FRAME:
        out->u.frame.id = qs_wire_u16(p);
        out->u.frame.n_msgs = 0u;
        return QS_OK;
    case QS_PROTO_STATS:
        out->u.flags = p[0];
        return (p[0] & ~QS_PROTO_STATS_CLEAR) ? fail(reason, QS_PROTO_R_RANGE, QS_ERANGE) : QS_OK;
    default: /* QS_PROTO_RESET */
        out->u.flags = p[0];
        return (p[0] & ~7u) ? fail(reason, QS_PROTO_R_RANGE, QS_ERANGE) : QS_OK;
    }
}

qs_err qs_proto_decode_reply(const qs_proto_rec *rec, qs_proto_reply *out)
{
    if (!rec || !out || (!rec->p && rec->len)) return QS_EINVAL;
    const uint8_t *p = rec->p;
    out->type = rec->type;
    out->seq = rec->seq;
    switch (rec->type) {
    case QS_PROTO_ACK:
        if (rec->len != 3u) return QS_EPROTO;
        out->u.ack.first_seq = p[0];
        out->u.ack.n_records = qs_wire_u16(p + 1);
        return QS_OK;
    case QS_PROTO_ERROR:
        if (rec->len != 7u) return QS_EPROTO;
        out->u.error.seq = p[0];
        out->u.error.index = qs_wire_u16(p + 1);
        out->u.error.type = p[3];
        out->u.error.err = p[4];
        out->u.error.reason = p[5];
        out->u.error.next_seq = p[6];
        return QS_OK;
    case QS_PROTO_STATS_REPLY: {
        if (rec->len != 36u) return QS_EPROTO;
        qs_proto_stats *s = &out->u.stats;
        s->frames = qs_wire_u32(p), s->tris = qs_wire_u32(p + 4);
        s->msgs_ok = qs_wire_u32(p + 8), s->msgs_bad = qs_wire_u32(p + 12);
        s->transport_errors = qs_wire_u32(p + 16), s->replies_dropped = qs_wire_u32(p + 20);
        s->render_us_last = qs_wire_u32(p + 24), s->render_us_max = qs_wire_u32(p + 28);
        s->render_us_total = qs_wire_u32(p + 32);
        return QS_OK;
    }
    case QS_PROTO_FLOOR:
        if (rec->len != 8u) return QS_EPROTO;
        out->u.floor = (uint64_t)qs_wire_u32(p + 4) << 32 | qs_wire_u32(p);
        return QS_OK;
    case QS_PROTO_AUTH_STATS: {
        if (rec->len != 28u) return QS_EPROTO;
        qs_proto_auth_stats *a = &out->u.auth;
        a->accepted = qs_wire_u32(p), a->malformed = qs_wire_u32(p + 4), a->crc = qs_wire_u32(p + 8);
        a->forged = qs_wire_u32(p + 12), a->stale = qs_wire_u32(p + 16);
        a->exhausted = qs_wire_u32(p + 20), a->store_failed = qs_wire_u32(p + 24);
        return QS_OK;
    }
    default: return QS_EINVAL;
    }
}

/* ---- writer -------------------------------------------------------------------------------- */

qs_err qs_proto_writer_init(qs_proto_writer *w, uint8_t *buf, size_t cap, uint8_t first_seq)
{
    if (!w || !buf) return QS_EINVAL;
    if (cap < QS_PROTO_MSG_MIN) return QS_ENOSPC;
    w->buf = buf;
    w->cap = cap;
    buf[0] = QS_PROTO_VERSION;
    w->len = 1u;
    w->seq = first_seq;
    w->n_records = 0u;
    return QS_OK;
}

size_t qs_proto_writer_finish(qs_proto_writer *w)
{
    if (!w || w->len == 0u || w->cap - w->len < QS_PROTO_CRC_BYTES) return 0u;
    qs_wire_put_u32(w->buf + w->len, qs_crc32(w->buf, w->len));
    size_t n = w->len + QS_PROTO_CRC_BYTES;
    w->len = 0u;
    return n;
}

/* Reserve a record of len payload bytes (and keep room for the CRC); returns its payload
 * pointer or NULL (no room, or a finished writer). */
static uint8_t *rec_begin(qs_proto_writer *w, uint8_t type, size_t len)
{
    if (!w || w->len == 0u || len > QS_PROTO_REC_MAX ||
        w->cap - w->len < QS_PROTO_REC_HDR + len + QS_PROTO_CRC_BYTES)
        return 0;
    uint8_t *h = w->buf + w->len;
    h[0] = type;
    h[1] = w->seq;
    h[2] = (uint8_t)len;
    w->len += QS_PROTO_REC_HDR + len;
    w->seq = (uint8_t)(w->seq + 1u);
    w->n_records++;
    return h + QS_PROTO_REC_HDR;
}

static qs_err room_err(const qs_proto_writer *w, size_t len)
{
    if (!w) return QS_EINVAL;
    return len > QS_PROTO_REC_MAX ? QS_ERANGE : QS_ENOSPC;
}

qs_err qs_proto_put_raw(qs_proto_writer *w, uint8_t type, const uint8_t *payload, size_t len)
{
    if (!w || (!payload && len)) return QS_EINVAL;
    uint8_t *p = rec_begin(w, type, len);
    if (!p) return room_err(w, len);
    qs_wire_copy(p, payload, len);
    return QS_OK;
}

/* a parameter, not an expression of the enum type: enums may be 1 byte (ARM EABI) */
static bool fits_u8(long v) { return v >= 0 && v <= 255; }

static bool i24_ok(int32_t v) { return v >= -QS_WIRE_I24_MAX - 1 && v <= QS_WIRE_I24_MAX; }

size_t qs_proto_cmd_bytes(const qs_cmd *c)
{
    static const uint8_t len[QS_CMD_COUNT] = {
        [QS_CMD_VIEWPORT] = 4, [QS_CMD_FORMAT] = 1, [QS_CMD_CLEAR] = 3, [QS_CMD_METHOD] = 1,
        [QS_CMD_LIGHT] = 12, [QS_CMD_VIEW] = 12, [QS_CMD_MATERIAL] = 14, [QS_CMD_COLOR] = 3,
        [QS_CMD_TRI] = 27, [QS_CMD_PTRI] = 36, [QS_CMD_MESH] = 0, [QS_CMD_RESET] = 1};
    if (!c || (unsigned)c->type >= QS_CMD_COUNT || len[c->type] == 0u) return 0u;
    return QS_PROTO_REC_HDR + (size_t)len[c->type];
}

qs_err qs_proto_put_cmd(qs_proto_writer *w, const qs_cmd *c)
{
    if (!w || !c) return QS_EINVAL;
    size_t n = qs_proto_cmd_bytes(c);
    if (n == 0u) return QS_EINVAL;
    /* representability first, so nothing is written on error */
    switch (c->type) {
    case QS_CMD_FORMAT: if (!fits_u8((long)c->u.format)) return QS_ERANGE; break;
    case QS_CMD_METHOD: if (!fits_u8((long)c->u.method)) return QS_ERANGE; break;
    case QS_CMD_MATERIAL: if (c->u.material.n > 65535u) return QS_ERANGE; break;
    case QS_CMD_TRI:
    case QS_CMD_PTRI:
        for (int v = 0; v < 3; v++) {
            const qs_pt_q4 *pt = c->type == QS_CMD_TRI ? &c->u.tri[v].p : &c->u.ptri[v].p;
            if (!i24_ok(pt->x_q4) || !i24_ok(pt->y_q4)) return QS_ERANGE;
        }
        break;
    default: break;
    }
    static const uint8_t wire_type[QS_CMD_COUNT] = {
        [QS_CMD_VIEWPORT] = QS_PROTO_VIEWPORT, [QS_CMD_FORMAT] = QS_PROTO_FORMAT,
        [QS_CMD_CLEAR] = QS_PROTO_CLEAR, [QS_CMD_METHOD] = QS_PROTO_METHOD,
        [QS_CMD_LIGHT] = QS_PROTO_LIGHT, [QS_CMD_VIEW] = QS_PROTO_VIEW,
        [QS_CMD_MATERIAL] = QS_PROTO_MATERIAL, [QS_CMD_COLOR] = QS_PROTO_COLOR,
        [QS_CMD_TRI] = QS_PROTO_TRI, [QS_CMD_PTRI] = QS_PROTO_PTRI, [QS_CMD_RESET] = QS_PROTO_RESET};
    uint8_t *p = rec_begin(w, wire_type[c->type], n - QS_PROTO_REC_HDR);
    if (!p) return QS_ENOSPC;
    switch (c->type) {
    case QS_CMD_VIEWPORT:
        qs_wire_put_u16(p, c->u.viewport.w);
        qs_wire_put_u16(p + 2, c->u.viewport.h);
        break;
    case QS_CMD_FORMAT: p[0] = (uint8_t)c->u.format; break;
    case QS_CMD_METHOD: p[0] = (uint8_t)c->u.method; break;
    case QS_CMD_CLEAR:
    case QS_CMD_COLOR: p[0] = c->u.rgb[0], p[1] = c->u.rgb[1], p[2] = c->u.rgb[2]; break;
    case QS_CMD_LIGHT:
    case QS_CMD_VIEW:
        for (int k = 0; k < 3; k++) qs_wire_put_u32(p + 4 * k, (uint32_t)c->u.dir[k]);
        break;
    case QS_CMD_MATERIAL:
        qs_wire_put_u32(p, (uint32_t)c->u.material.ka);
        qs_wire_put_u32(p + 4, (uint32_t)c->u.material.kd);
        qs_wire_put_u32(p + 8, (uint32_t)c->u.material.ks);
        qs_wire_put_u16(p + 12, (uint16_t)c->u.material.n);
        break;
    case QS_CMD_TRI:
        for (int v = 0; v < 3; v++, p += 9) {
            qs_wire_put_i24(p, c->u.tri[v].p.x_q4);
            qs_wire_put_i24(p + 3, c->u.tri[v].p.y_q4);
            p[6] = c->u.tri[v].rgb[0], p[7] = c->u.tri[v].rgb[1], p[8] = c->u.tri[v].rgb[2];
        }
        break;
    case QS_CMD_PTRI:
        for (int v = 0; v < 3; v++, p += 12) {
            qs_wire_put_i24(p, c->u.ptri[v].p.x_q4);
            qs_wire_put_i24(p + 3, c->u.ptri[v].p.y_q4);
            for (int k = 0; k < 3; k++) qs_wire_put_u16(p + 6 + 2 * k, (uint16_t)c->u.ptri[v].n[k]);
        }
        break;
    default: p[0] = QS_PROTO_RESET_EXEC; break; /* QS_CMD_RESET */
    }
    return QS_OK;
}

qs_err qs_proto_put_mesh_begin(qs_proto_writer *w, uint8_t slot, uint32_t size, uint32_t crc)
{
    uint8_t *p = rec_begin(w, QS_PROTO_MESH_BEGIN, 9u);
    if (!p) return room_err(w, 9u);
    p[0] = slot;
    qs_wire_put_u32(p + 1, size);
    qs_wire_put_u32(p + 5, crc);
    return QS_OK;
}

qs_err qs_proto_put_mesh_data(qs_proto_writer *w, uint8_t slot, uint32_t offset,
                              const uint8_t *data, size_t n)
{
    if (!w || !data) return QS_EINVAL;
    if (n == 0u || n > QS_PROTO_DATA_MAX) return QS_ERANGE;
    uint8_t *p = rec_begin(w, QS_PROTO_MESH_DATA, 5u + n);
    if (!p) return QS_ENOSPC;
    p[0] = slot;
    qs_wire_put_u32(p + 1, offset);
    qs_wire_copy(p + 5, data, n);
    return QS_OK;
}

qs_err qs_proto_put_mesh_commit(qs_proto_writer *w, uint8_t slot)
{
    uint8_t *p = rec_begin(w, QS_PROTO_MESH_COMMIT, 1u);
    if (!p) return room_err(w, 1u);
    p[0] = slot;
    return QS_OK;
}

qs_err qs_proto_put_mesh_draw(qs_proto_writer *w, const qs_proto_draw *d)
{
    if (!w || !d) return QS_EINVAL;
    uint8_t *p = rec_begin(w, QS_PROTO_MESH_DRAW, QS_WIRE_DRAW_BYTES);
    if (!p) return QS_ENOSPC;
    p[0] = d->slot, p[1] = d->cull, p[2] = d->flags;
    p += 3;
    for (int i = 0; i < 9; i++) qs_wire_put_u32(p + 4 * i, (uint32_t)d->mv.r[i / 3][i % 3]);
    for (int i = 0; i < 3; i++) qs_wire_put_u32(p + 36 + 4 * i, (uint32_t)d->mv.t[i]);
    qs_wire_put_u32(p + 48, d->fovy);
    qs_wire_put_u32(p + 52, (uint32_t)d->near_q16);
    qs_wire_put_u32(p + 56, (uint32_t)d->far_q16);
    return QS_OK;
}

qs_err qs_proto_put_present(qs_proto_writer *w, uint16_t frame_id, uint16_t n_msgs)
{
    if (n_msgs == 0u) return QS_ERANGE;
    uint8_t *p = rec_begin(w, QS_PROTO_PRESENT, 4u);
    if (!p) return room_err(w, 4u);
    qs_wire_put_u16(p, frame_id);
    qs_wire_put_u16(p + 2, n_msgs);
    return QS_OK;
}

qs_err qs_proto_put_frame(qs_proto_writer *w, uint16_t frame_id)
{
    uint8_t *p = rec_begin(w, QS_PROTO_FRAME, 2u);
    if (!p) return room_err(w, 2u);
    qs_wire_put_u16(p, frame_id);
    return QS_OK;
}

static qs_err put_u8_rec(qs_proto_writer *w, uint8_t type, uint8_t v)
{
    uint8_t *p = rec_begin(w, type, 1u);
    if (!p) return room_err(w, 1u);
    p[0] = v;
    return QS_OK;
}

qs_err qs_proto_put_stats(qs_proto_writer *w, uint8_t flags) { return put_u8_rec(w, QS_PROTO_STATS, flags); }
qs_err qs_proto_put_reset(qs_proto_writer *w, uint8_t what) { return put_u8_rec(w, QS_PROTO_RESET, what); }

/* ---- names --------------------------------------------------------------------------------- */

const char *qs_proto_type_name(uint8_t type)
{
    switch (type) {
    case QS_PROTO_VIEWPORT: return "VIEWPORT";
    case QS_PROTO_FORMAT: return "FORMAT";
    case QS_PROTO_CLEAR: return "CLEAR";
    case QS_PROTO_METHOD: return "METHOD";
    case QS_PROTO_LIGHT: return "LIGHT";
    case QS_PROTO_VIEW: return "VIEW";
    case QS_PROTO_MATERIAL: return "MATERIAL";
    case QS_PROTO_COLOR: return "COLOR";
    case QS_PROTO_TRI: return "TRI";
    case QS_PROTO_PTRI: return "PTRI";
    case QS_PROTO_MESH_BEGIN: return "MESH_BEGIN";
    case QS_PROTO_MESH_DATA: return "MESH_DATA";
    case QS_PROTO_MESH_COMMIT: return "MESH_COMMIT";
    case QS_PROTO_MESH_DRAW: return "MESH_DRAW";
    case QS_PROTO_PRESENT: return "PRESENT";
    case QS_PROTO_STATS: return "STATS";
    case QS_PROTO_RESET: return "RESET";
    case QS_PROTO_FRAME: return "FRAME";
    case QS_PROTO_ACK: return "ACK";
    case QS_PROTO_ERROR: return "ERROR";
    case QS_PROTO_STATS_REPLY: return "STATS_REPLY";
    case QS_PROTO_FLOOR: return "FLOOR";
    case QS_PROTO_AUTH_STATS: return "AUTH_STATS";
    default: return "?";
    }
}

const char *qs_proto_reason_name(uint8_t reason)
{
    static const char *const names[QS_PROTO_R_COUNT] = {
        "NONE", "VERSION", "CRC", "EMPTY", "TRUNCATED", "SEQ_GAP", "SEQ_DUP", "TYPE", "LENGTH", "NAN",
        "RANGE", "EXEC", "SLOT", "SLOT_STATE", "MESH_SIZE", "MESH_GAP", "MESH_INCOMPLETE",
        "MESH_CRC", "MESH_BLOB", "COMMIT_ORDER", "NO_PRESENT", "PRESENT_IO", "INTERNAL",
        "NO_FRAME", "FRAME_ID", "FRAME_COUNT", "AUTH_REQUIRED", "AUTH", "STALE", "FRESH_EXHAUSTED",
        "FRESH_STORE"};
    static const char *const transport[QS_ISOTP_R_COUNT] = {
        "isotp:NONE", "isotp:DLC", "isotp:PCI", "isotp:SF_DL", "isotp:FF_DL", "isotp:OVERFLOW",
        "isotp:CF_UNEXP", "isotp:CF_DL", "isotp:FC_UNEXP", "isotp:FC_DL", "isotp:WRONG_SN",
        "isotp:INTERRUPTED", "isotp:TIMEOUT_CR", "isotp:TIMEOUT_BS", "isotp:WFT_OVRN",
        "isotp:FC_OVFLW", "isotp:FC_FS", "isotp:TIMEOUT_AS", "isotp:SEND"};
    if (reason < QS_PROTO_R_COUNT) return names[reason];
    if (reason >= QS_PROTO_R_TRANSPORT && reason - QS_PROTO_R_TRANSPORT < QS_ISOTP_R_COUNT)
        return transport[reason - QS_PROTO_R_TRANSPORT];
    return "?";
}
