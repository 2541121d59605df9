/* SPDX-License-Identifier: MIT */
/* The protocol node (see qshade/proto.h): a message is checked whole on a copy of the state
 * (executor and mesh-slot metadata), then applied; replies collect in the node's buffer. */
#include "qshade/config.h"
#include "qshade/mesh.h"
#include "qshade/crc.h"
#include "qshade/proto.h"
#include "proto_wire.h"

enum { SLOT_EMPTY = 0, SLOT_LOADING = 1, SLOT_READY = 2 };

#define ACK_BYTES 3u
#define ERROR_BYTES 7u
#define STATS_BYTES 36u
#define FLOOR_BYTES 8u
#define AUTH_STATS_BYTES 28u

#if QS_CFG_PROTO_AUTH
#define AUTHED(n) ((n)->cfg.auth != 0)
#define TAG_BYTES(n) ((n)->cfg.auth ? (size_t)(n)->auth.cfg.tag_len : 0u)
#else
#define AUTHED(n) false
#define TAG_BYTES(n) 0u
#endif

static qs_err set_reason(uint8_t *reason, qs_proto_reason r, qs_err e)
{
    *reason = (uint8_t)r;
    return e;
}

/* ---- replies -------------------------------------------------------------------------------- */

/* Room kept free for the record that ends a message's reply (its ACK, or the ERROR refusing
 * it): the largest of them. STATS replies, PRESENT and transport errors never take it, so an
 * applied message always gets its ACK and a refused one its ERROR, whatever came before them
 * in the same reply buffer (unless earlier messages' ends, not yet sent, fill it). */
#define FINAL_RESERVE (QS_PROTO_REC_HDR + ERROR_BYTES)

/* Room for a reply record of len payload bytes, or NULL (counted as dropped); final: the
 * record ending a message's reply, which may use FINAL_RESERVE. */
static uint8_t *reply_rec(qs_proto_node *n, uint8_t type, size_t len, bool final)
{
    if (n->reply_len < n->reply_hdr) {
        n->reply[0] = AUTHED(n) ? QS_AUTH_VERSION_BYTE : QS_PROTO_VERSION; /* fresh_lo: at sealing */
        n->reply_len = n->reply_hdr;
    }
    const size_t keep = final ? 0u : FINAL_RESERVE;
    const size_t trailer = QS_PROTO_CRC_BYTES + TAG_BYTES(n);
    if (QS_CFG_PROTO_REPLY_MAX - n->reply_len < QS_PROTO_REC_HDR + len + trailer + keep) {
        n->stats.replies_dropped++;
        return 0;
    }
    uint8_t *h = n->reply + n->reply_len;
    h[0] = type;
    h[1] = n->reply_seq++;
    h[2] = (uint8_t)len;
    n->reply_len += QS_PROTO_REC_HDR + len;
    return h + QS_PROTO_REC_HDR;
}

static void reply_error(qs_proto_node *n, uint8_t seq, uint32_t index, uint8_t type, qs_err e,
                        uint8_t reason, bool final)
{
    uint8_t *p = reply_rec(n, QS_PROTO_ERROR, ERROR_BYTES, final);
    if (!p) return;
    p[0] = seq;
    qs_wire_put_u16(p + 1, (uint16_t)(index < QS_PROTO_INDEX_NONE ? index : QS_PROTO_INDEX_NONE - 1u));
    if (index == QS_PROTO_INDEX_NONE) qs_wire_put_u16(p + 1, QS_PROTO_INDEX_NONE);
    p[3] = type;
    p[4] = (uint8_t)e;
    p[5] = reason;
    p[6] = n->next_seq;
}

static void reply_stats(qs_proto_node *n)
{
    uint8_t *p = reply_rec(n, QS_PROTO_STATS_REPLY, STATS_BYTES, false);
    if (!p) return;
    const qs_proto_stats *s = &n->stats;
    const uint32_t v[9] = {s->frames, n->cfg.ex->tris_drawn, s->msgs_ok, s->msgs_bad,
                           s->transport_errors, s->replies_dropped, s->render_us_last,
                           s->render_us_max, s->render_us_total};
    for (int i = 0; i < 9; i++) qs_wire_put_u32(p + 4 * i, v[i]);
#if QS_CFG_PROTO_AUTH
    if (!AUTHED(n)) return;
    p = reply_rec(n, QS_PROTO_AUTH_STATS, AUTH_STATS_BYTES, false);
    if (!p) return;
    const qs_auth_rx *a = &n->auth;
    const uint32_t w[7] = {a->accepted, a->malformed, a->crc, a->bad_tag, a->stale, a->exhausted,
                           a->store_failed};
    for (int i = 0; i < 7; i++) qs_wire_put_u32(p + 4 * i, w[i]);
#endif
}

static void auth_stats_zero(qs_proto_node *n);

static void stats_zero(qs_proto_node *n)
{
    qs_proto_stats *s = &n->stats;
    s->frames = s->tris = s->msgs_ok = s->msgs_bad = s->transport_errors = 0u;
    s->replies_dropped = s->render_us_last = s->render_us_max = s->render_us_total = 0u;
    n->cfg.ex->tris_drawn = 0u;
    auth_stats_zero(n);
}

/* ---- authenticated mode: reply binding, refusals --------------------------------------------- */

#if QS_CFG_PROTO_AUTH
static void auth_stats_zero(qs_proto_node *n)
{
    qs_auth_rx *a = &n->auth; /* the counters only: the floor never goes back */
    a->accepted = a->malformed = a->crc = a->bad_tag = a->stale = a->exhausted = a->store_failed = 0u;
}

/* Bind the pending reply to (dir, fresh); records pending under another binding are dropped
 * (counted): a reply can only be verified against the one message it is bound to. */
static void reply_bind(qs_proto_node *n, uint8_t dir, uint64_t fresh)
{
    if (n->reply_len > n->reply_hdr && (n->reply_dir != dir || n->reply_fresh != fresh)) {
        n->stats.replies_dropped++;
        n->reply_len = 0u;
    }
    n->reply_dir = dir;
    n->reply_fresh = fresh;
}

/* The protocol reason of qs_auth_open's refusal r (its err e) into *reason; returns the err
 * the ERROR carries. */
static qs_err refusal_reason(qs_auth_reason r, qs_err e, const uint8_t *msg, size_t len, uint8_t *reason)
{
    switch (r) {
    case QS_AUTH_R_MALFORMED:
        if (len >= 1u && msg[0] == QS_PROTO_VERSION) return set_reason(reason, QS_PROTO_R_AUTH_REQUIRED, QS_EPROTO);
        return set_reason(reason, QS_PROTO_R_VERSION, QS_EPROTO);
    case QS_AUTH_R_CRC: return set_reason(reason, QS_PROTO_R_CRC, QS_EPROTO);
    case QS_AUTH_R_STALE: return set_reason(reason, QS_PROTO_R_STALE, QS_EAUTH);
    case QS_AUTH_R_EXHAUSTED: return set_reason(reason, QS_PROTO_R_FRESH_EXHAUSTED, QS_ERANGE);
    case QS_AUTH_R_STORE: return set_reason(reason, QS_PROTO_R_FRESH_STORE, e); /* the callback's */
    default: return set_reason(reason, QS_PROTO_R_AUTH, QS_EAUTH);
    }
}

/* A message qs_auth_open refused: the refusal (FLOOR, then the ERROR) sealed to its tag, unless
 * an accepted message's reply is pending: that one goes first and this is only counted. Work:
 * O(1) here; the seal, when the reply is taken, is one per reply sent, not per refusal. */
static void refuse(qs_proto_node *n, const uint8_t *msg, size_t len, qs_err e, qs_auth_reason r)
{
    n->stats.msgs_bad++;
    if (n->reply_len > n->reply_hdr && n->reply_dir == QS_AUTH_REPLY) return;
    reply_bind(n, QS_AUTH_REFUSAL, qs_auth_refusal_fresh(msg, len, n->auth.cfg.tag_len));
    uint8_t *p = reply_rec(n, QS_PROTO_FLOOR, FLOOR_BYTES, false);
    if (p) {
        uint64_t floor = qs_auth_floor(&n->auth);
        qs_wire_put_u32(p, (uint32_t)floor);
        qs_wire_put_u32(p + 4, (uint32_t)(floor >> 32));
    }
    uint8_t why = QS_PROTO_R_NONE;
    qs_err err = refusal_reason(r, e, msg, len, &why);
    reply_error(n, 0u, QS_PROTO_INDEX_NONE, 0u, err, why, true);
}
#else
static void auth_stats_zero(qs_proto_node *n) { (void)n; }
#endif

size_t qs_proto_node_take_reply(qs_proto_node *n, uint8_t *out, size_t cap)
{
    if (!n || !out || n->reply_len <= n->reply_hdr) return 0u;
    size_t len = n->reply_len;
    if (cap < len + QS_PROTO_CRC_BYTES + TAG_BYTES(n)) return 0u;
#if QS_CFG_PROTO_AUTH
    if (AUTHED(n)) {
        /* cannot fail: the config was checked at init, the binding is below the limit (an
         * accepted freshness, or a refusal's 63-bit one) and cap was checked above */
        if (qs_auth_seal(&n->auth.cfg, (qs_auth_dir)n->reply_dir, n->reply_fresh, out, cap,
                         n->reply + QS_AUTH_HDR_BYTES, len - QS_AUTH_HDR_BYTES, &len) != QS_OK)
            return 0u;
        n->reply_len = 0u;
        return len;
    }
#endif
    qs_wire_copy(out, n->reply, len);
    qs_wire_put_u32(out + len, qs_crc32(out, len));
    n->reply_len = 0u;
    return len + QS_PROTO_CRC_BYTES;
}

void qs_proto_node_transport_error(qs_proto_node *n, qs_isotp_reason r)
{
    if (!n) return;
    n->stats.transport_errors++;
    if (AUTHED(n)) return; /* a reply is bound to a message: a transport failure has none */
    reply_error(n, 0u, QS_PROTO_INDEX_NONE, 0u, QS_EPROTO, (uint8_t)(QS_PROTO_R_TRANSPORT + (unsigned)r), false);
}

/* ---- init ----------------------------------------------------------------------------------- */

static void slot_copy(qs_proto_slot *d, const qs_proto_slot *s)
{
    d->buf = s->buf;
    d->cap = s->cap, d->size = s->size, d->crc = s->crc, d->received = s->received;
    d->state = s->state;
    d->touched = s->touched;
    d->mesh.pos = s->mesh.pos, d->mesh.nrm = s->mesh.nrm, d->mesh.rgb = s->mesh.rgb;
    d->mesh.idx = s->mesh.idx;
    d->mesh.n_vert = s->mesh.n_vert, d->mesh.n_tri = s->mesh.n_tri, d->mesh.scale = s->mesh.scale;
    d->mesh.flags = s->mesh.flags;
}

static void slot_empty(qs_proto_slot *s)
{
    s->state = SLOT_EMPTY;
    s->size = s->crc = s->received = 0u;
    s->touched = false;
    s->mesh.pos = 0, s->mesh.nrm = 0, s->mesh.rgb = 0, s->mesh.idx = 0;
    s->mesh.n_vert = s->mesh.n_tri = 0u;
    s->mesh.scale = 0;
    s->mesh.flags = 0u;
}

qs_err qs_proto_node_init(qs_proto_node *n, const qs_proto_node_cfg *cfg)
{
    if (!n || !cfg || !cfg->ex || cfg->n_slots > QS_CFG_PROTO_MAX_SLOTS || (cfg->n_slots && !cfg->slots))
        return QS_EINVAL;
    for (unsigned i = 0; i < cfg->n_slots; i++)
        if (!cfg->slots[i].buf || ((uintptr_t)cfg->slots[i].buf & 1u)) return QS_EINVAL;
    n->cfg.ex = cfg->ex;
    n->cfg.slots = cfg->slots;
    n->cfg.n_slots = cfg->n_slots;
    n->cfg.present = cfg->present;
    n->cfg.present_user = cfg->present_user;
    n->cfg.time = cfg->time;
    n->cfg.auth = 0;
    n->cfg.auth_floor = 0u;
    n->reply_hdr = 1u;
    if (cfg->auth) {
#if QS_CFG_PROTO_AUTH
        qs_err e = qs_auth_rx_init(&n->auth, cfg->auth, cfg->auth_floor);
        if (e != QS_OK) return e;
        /* a refusal always fits: header, FLOOR, ERROR, tag, CRC */
        if (QS_CFG_PROTO_REPLY_MAX < QS_AUTH_HDR_BYTES + 2u * QS_PROTO_REC_HDR + FLOOR_BYTES + ERROR_BYTES +
                                         cfg->auth->tag_len + QS_PROTO_CRC_BYTES)
            return QS_ENOSPC;
        n->cfg.auth = cfg->auth;
        n->cfg.auth_floor = cfg->auth_floor;
        n->reply_hdr = QS_AUTH_HDR_BYTES;
        n->reply_dir = QS_AUTH_REPLY;
        n->reply_fresh = 0u;
#else
        return QS_ENOTSUP;
#endif
    }
    for (unsigned i = 0; i < QS_CFG_PROTO_MAX_SLOTS; i++) {
        n->slot[i].buf = i < cfg->n_slots ? cfg->slots[i].buf : 0;
        n->slot[i].cap = i < cfg->n_slots ? cfg->slots[i].cap : 0u;
        slot_empty(&n->slot[i]);
    }
    n->next_seq = n->reply_seq = 0u;
    n->synced = false;
    n->reply_len = 0u;
    n->frame.open = n->staged_frame.open = false;
    n->frame.id = n->staged_frame.id = 0u;
    n->frame.msgs = n->staged_frame.msgs = 0u;
    qs_proto_stats *s = &n->stats;
    s->frames = s->tris = s->msgs_ok = s->msgs_bad = s->transport_errors = 0u;
    s->replies_dropped = s->render_us_last = s->render_us_max = s->render_us_total = 0u;
    return QS_OK;
}

/* ---- one record: check (apply = false, on the staged copies) or apply ------------------------ */

typedef struct {
    qs_exec *ex;
    qs_proto_slot *slot;
    qs_proto_frame *fr;
    bool apply;
} pass;

static qs_err exec_step(const pass *ps, const qs_cmd *c, uint8_t *reason)
{
    qs_err e = ps->apply ? qs_exec_apply(ps->ex, c) : qs_exec_check(ps->ex, c);
    return e == QS_OK ? QS_OK : set_reason(reason, QS_PROTO_R_EXEC, e);
}

static qs_err mesh_step(qs_proto_node *n, const pass *ps, const qs_proto_req *q, uint8_t *reason)
{
    uint8_t slot_no = q->type == QS_PROTO_MESH_BEGIN  ? q->u.begin.slot
                      : q->type == QS_PROTO_MESH_DATA ? q->u.data.slot
                      : q->type == QS_PROTO_MESH_COMMIT ? q->u.slot
                                                        : q->u.draw.slot;
    if (slot_no >= n->cfg.n_slots) return set_reason(reason, QS_PROTO_R_SLOT, QS_ERANGE);
    qs_proto_slot *s = &ps->slot[slot_no];
    switch (q->type) {
    case QS_PROTO_MESH_BEGIN:
        if (q->u.begin.size < QS_MESH_BLOB_HEADER_BYTES + 4u || q->u.begin.size > s->cap)
            return set_reason(reason, QS_PROTO_R_MESH_SIZE, QS_ENOSPC);
        slot_empty(s);
        s->state = SLOT_LOADING;
        s->size = q->u.begin.size;
        s->crc = q->u.begin.crc;
        s->touched = true;
        return QS_OK;
    case QS_PROTO_MESH_DATA: {
        if (s->state != SLOT_LOADING) return set_reason(reason, QS_PROTO_R_SLOT_STATE, QS_EPROTO);
        uint32_t off = q->u.data.offset, cnt = q->u.data.n;
        if (off > s->received || cnt > s->size || off > s->size - cnt)
            return set_reason(reason, QS_PROTO_R_MESH_GAP, QS_ERANGE);
        if (ps->apply) qs_wire_copy(s->buf + off, q->u.data.data, cnt); /* <= 250 bytes */
        if (off + cnt > s->received) s->received = off + cnt;
        s->touched = true;
        return QS_OK;
    }
    case QS_PROTO_MESH_COMMIT: {
        if (s->state != SLOT_LOADING) return set_reason(reason, QS_PROTO_R_SLOT_STATE, QS_EPROTO);
        if (s->touched) return set_reason(reason, QS_PROTO_R_COMMIT_ORDER, QS_EPROTO);
        if (s->received != s->size) return set_reason(reason, QS_PROTO_R_MESH_INCOMPLETE, QS_EPROTO);
        /* the check pass reads the data as the apply pass will find it (untouched here) */
        if (!ps->apply && qs_crc32(s->buf, s->size) != s->crc)
            return set_reason(reason, QS_PROTO_R_MESH_CRC, QS_EPROTO);
        qs_mesh m;
        qs_err e = qs_mesh_from_blob(&m, s->buf, s->size); /* O(size) */
        if (e != QS_OK) return set_reason(reason, QS_PROTO_R_MESH_BLOB, e);
        s->mesh.pos = m.pos, s->mesh.nrm = m.nrm, s->mesh.rgb = m.rgb, s->mesh.idx = m.idx;
        s->mesh.n_vert = m.n_vert, s->mesh.n_tri = m.n_tri, s->mesh.scale = m.scale;
        s->mesh.flags = m.flags; /* the blob's claim, as qs_mesh_from_blob gives it */
        s->state = SLOT_READY;
        return QS_OK;
    }
    default: { /* QS_PROTO_MESH_DRAW */
        if (s->state != SLOT_READY) return set_reason(reason, QS_PROTO_R_SLOT_STATE, QS_EPROTO);
        qs_cmd c;
        c.type = QS_CMD_MESH;
        c.u.mesh.mesh = &s->mesh;
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) c.u.mesh.mv.r[i][j] = q->u.draw.mv.r[i][j];
            c.u.mesh.mv.t[i] = q->u.draw.mv.t[i];
        }
        c.u.mesh.fovy = q->u.draw.fovy;
        c.u.mesh.near_q16 = q->u.draw.near_q16;
        c.u.mesh.far_q16 = q->u.draw.far_q16;
        c.u.mesh.cull = q->u.draw.cull;
        c.u.mesh.flags = q->u.draw.flags;
        return exec_step(ps, &c, reason);
    }
    }
}

static qs_err step(qs_proto_node *n, const pass *ps, const qs_proto_rec *rec, uint32_t index,
                   uint8_t *reason)
{
    qs_proto_req q;
    qs_err e = qs_proto_decode_req(rec, &q, reason);
    if (e != QS_OK) return e;
    /* drawing only inside a frame: a message of a frame whose FRAME this node never saw
     * (lost, or sent before a restart) is refused, so nothing partial is ever presented */
    const bool draws = q.type == QS_PROTO_PRESENT || q.type == QS_PROTO_MESH_DRAW ||
                       (q.type >= QS_PROTO_VIEWPORT && q.type <= QS_PROTO_PTRI);
    if (draws && !ps->fr->open) return set_reason(reason, QS_PROTO_R_NO_FRAME, QS_EPROTO);
    switch (q.type) {
    case QS_PROTO_FRAME:
        ps->fr->open = true, ps->fr->id = q.u.frame.id, ps->fr->msgs = 0u;
        return QS_OK;
    case QS_PROTO_MESH_BEGIN:
    case QS_PROTO_MESH_DATA:
    case QS_PROTO_MESH_COMMIT:
    case QS_PROTO_MESH_DRAW: return mesh_step(n, ps, &q, reason);
    case QS_PROTO_PRESENT:
        if (!n->cfg.present) return set_reason(reason, QS_PROTO_R_NO_PRESENT, QS_ENOTSUP);
        if (q.u.frame.id != ps->fr->id) return set_reason(reason, QS_PROTO_R_FRAME_ID, QS_EPROTO);
        if ((uint32_t)ps->fr->msgs + 1u != q.u.frame.n_msgs) /* this message counts too */
            return set_reason(reason, QS_PROTO_R_FRAME_COUNT, QS_EPROTO);
        ps->fr->open = false;
        if (ps->apply) {
            /* an I/O failure cannot be checked beforehand: reported, the message goes on */
            qs_err pe = n->cfg.present(n->cfg.present_user, &ps->ex->fb);
            if (pe == QS_OK) n->stats.frames++;
            else reply_error(n, rec->seq, index, rec->type, pe, QS_PROTO_R_PRESENT_IO, false);
        }
        return QS_OK;
    case QS_PROTO_STATS:
        if (ps->apply) {
            reply_stats(n);
            if (q.u.flags & QS_PROTO_STATS_CLEAR) stats_zero(n);
        }
        return QS_OK;
    case QS_PROTO_RESET:
        if (q.u.flags & QS_PROTO_RESET_EXEC) {
            qs_cmd c;
            c.type = QS_CMD_RESET;
            e = exec_step(ps, &c, reason);
            if (e != QS_OK) return e;
        }
        if (q.u.flags & QS_PROTO_RESET_MESHES)
            for (unsigned i = 0; i < n->cfg.n_slots; i++) slot_empty(&ps->slot[i]);
        if ((q.u.flags & QS_PROTO_RESET_STATS) && ps->apply) stats_zero(n);
        return QS_OK;
    default: return exec_step(ps, &q.u.cmd, reason); /* VIEWPORT .. PTRI */
    }
}

/* ---- messages -------------------------------------------------------------------------------- */

static uint64_t now_us(const qs_proto_node *n)
{
    const qs_hal_time *t = n->cfg.time;
    return t && t->now_us ? t->now_us(t->ctx) : 0u;
}

static QS_NO_LIBC_IDIOMS void exec_copy(qs_exec *d, const qs_exec *s)
{
    qs_wire_copy(d, s, sizeof *d); /* byte copy: a struct assignment may call memcpy */
}

/* One pass over every record. Returns QS_OK, or the error with *bad = record index. */
static qs_err run(qs_proto_node *n, const pass *ps, const qs_proto_reader *start, uint8_t base,
                  uint32_t *count, uint32_t *bad, uint8_t *bad_seq, uint8_t *bad_type,
                  uint8_t *reason)
{
    qs_proto_reader rd;
    qs_proto_rec rec;
    bool got;
    uint32_t i = 0;
    rd.msg = start->msg, rd.len = start->len, rd.pos = start->pos; /* checked by the caller */
    for (unsigned k = 0; k < n->cfg.n_slots; k++) ps->slot[k].touched = false;
    for (;; i++) {
        *bad = i;
        *bad_seq = 0u;
        *bad_type = 0u;
        if (qs_proto_read(&rd, &rec, &got) != QS_OK)
            return set_reason(reason, QS_PROTO_R_TRUNCATED, QS_EPROTO);
        if (!got) break;
        *bad_seq = rec.seq;
        *bad_type = rec.type;
        uint8_t want = (uint8_t)(base + i);
        if (rec.seq != want) {
            uint8_t ahead = (uint8_t)(rec.seq - want);
            return set_reason(reason, ahead < 128u ? QS_PROTO_R_SEQ_GAP : QS_PROTO_R_SEQ_DUP, QS_EPROTO);
        }
        qs_err e = step(n, ps, &rec, i, reason);
        if (e != QS_OK) return e;
    }
    *count = i;
    if (i == 0u) { /* no record to blame */
        *bad = QS_PROTO_INDEX_NONE;
        return set_reason(reason, QS_PROTO_R_EMPTY, QS_EPROTO);
    }
    return QS_OK;
}

qs_err qs_proto_node_handle(qs_proto_node *n, const uint8_t *msg, size_t len)
{
    if (!n || (!msg && len)) return QS_EINVAL;
    uint64_t t0 = now_us(n);
    qs_proto_reader rd;
#if QS_CFG_PROTO_AUTH
    if (AUTHED(n)) {
        const uint8_t *recs;
        size_t rec_len;
        uint64_t fresh;
        qs_auth_reason ar;
        qs_err ae = qs_auth_open(&n->auth, QS_AUTH_REQUEST, msg, len, &recs, &rec_len, &fresh, &ar);
        if (ae != QS_OK) {
            refuse(n, msg, len, ae, ar);
            return ae;
        }
        reply_bind(n, QS_AUTH_REPLY, fresh);
        rd.msg = msg, rd.pos = QS_AUTH_HDR_BYTES, rd.len = QS_AUTH_HDR_BYTES + rec_len;
    } else
#endif
    {
        uint8_t why;
        if (qs_proto_reader_init(&rd, msg, len, &why) != QS_OK) {
            n->stats.msgs_bad++;
            reply_error(n, 0u, QS_PROTO_INDEX_NONE, 0u, QS_EPROTO, why, true);
            return QS_EPROTO;
        }
    }
    /* the sequence base: next_seq, or the first record's seq before sync and for a RESET */
    uint8_t base = n->next_seq;
    bool has_rec = rd.len >= rd.pos + QS_PROTO_REC_HDR;
    if (has_rec && (!n->synced || msg[rd.pos] == QS_PROTO_RESET)) base = msg[rd.pos + 1u];

    pass check, apply;
    check.ex = &n->staged;
    check.slot = n->staged_slot;
    check.fr = &n->staged_frame;
    check.apply = false;
    apply.ex = n->cfg.ex;
    apply.slot = n->slot;
    apply.fr = &n->frame;
    apply.apply = true;
    exec_copy(&n->staged, n->cfg.ex);
    n->staged_frame.open = n->frame.open, n->staged_frame.id = n->frame.id, n->staged_frame.msgs = n->frame.msgs;
    for (unsigned k = 0; k < n->cfg.n_slots; k++) slot_copy(&n->staged_slot[k], &n->slot[k]);

    uint32_t count = 0, bad = 0;
    uint8_t bad_seq = 0, bad_type = 0, reason = QS_PROTO_R_NONE;
    qs_err e = run(n, &check, &rd, base, &count, &bad, &bad_seq, &bad_type, &reason);
    if (e != QS_OK) {
        n->stats.msgs_bad++;
        reply_error(n, bad_seq, bad, bad_type, e, reason, true);
        return e;
    }
    e = run(n, &apply, &rd, base, &count, &bad, &bad_seq, &bad_type, &reason);
    if (e != QS_OK) { /* cannot happen: every record passed the same checks on the same state */
        reply_error(n, bad_seq, bad, bad_type, e, QS_PROTO_R_INTERNAL, false);
        n->frame.open = false; /* should it: the frame's PRESENT is refused, nothing partial shown */
    }
    n->next_seq = (uint8_t)(base + count);
    n->synced = true;
    n->stats.msgs_ok++;
    if (n->frame.open && n->frame.msgs < UINT16_MAX) n->frame.msgs++; /* this message is the frame's */
    uint8_t *p = reply_rec(n, QS_PROTO_ACK, ACK_BYTES, true);
    if (p) {
        p[0] = base;
        qs_wire_put_u16(p + 1, (uint16_t)(count < 0xFFFFu ? count : 0xFFFFu));
    }
    uint64_t t1 = now_us(n);
    uint64_t dt = t1 > t0 ? t1 - t0 : 0u;
    uint32_t us = dt > UINT32_MAX ? UINT32_MAX : (uint32_t)dt;
    n->stats.render_us_last = us;
    if (us > n->stats.render_us_max) n->stats.render_us_max = us;
    n->stats.render_us_total += us;
    return QS_OK;
}
