/* SPDX-License-Identifier: MIT */
/* tests/unit/proto/test_node_auth.c - the protocol node in authenticated mode (qshade/proto.h
 * with qs_proto_node_cfg.auth, docs/protocol-auth.md) against an attacker: forged, tampered,
 * truncated, replayed (at once, after a restart, after the low 32 bits wrapped), plain, and
 * other nodes' messages are refused whole (state, pixels, frame and sequence unchanged, nothing
 * presented) with their reason counted, and answered with a refusal only the refused message's
 * sender can verify; the authorised sender resynchronises from it; a flood of forgeries costs
 * a bounded number of AES blocks each and never displaces the authorised sender's replies. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/auth.h"
#include "qshade/crc.h"
#include "qshade/proto.h"

#include "test_aes_count.h" /* g_aes_blocks: AES blocks spent (link-time wrap) */

#define W 48
#define H 32
#define FB_BYTES (W * H * 3)
#define NODE_ID 5
#define TAG 8

static uint32_t rng = 4242u;
static uint32_t rnd(void)
{
    rng ^= rng << 13, rng ^= rng >> 17, rng ^= rng << 5;
    return rng;
}

static qs_cmac_key g_key, g_other_key;

/* non-volatile memory stand-in */
typedef struct {
    uint64_t value;
    unsigned calls;
    qs_err fail;
} nv_mem;

static qs_err nv_store(void *user, uint64_t v)
{
    nv_mem *m = (nv_mem *)user;
    m->calls++;
    if (m->fail != QS_OK) return m->fail;
    m->value = v;
    return QS_OK;
}

/* ---- a node with a frame buffer -------------------------------------------------------------- */

typedef struct {
    qs_exec ex;
    uint8_t fb[FB_BYTES];
    uint8_t shown[FB_BYTES];
    uint32_t scratch[1024];
    qs_proto_node node;
    qs_auth_cfg acfg;
    nv_mem nv;
    int presents;
} rig;

static qs_err present_cb(void *user, const qs_fb *fb)
{
    rig *r = (rig *)user;
    memcpy(r->shown, fb->pixels, FB_BYTES);
    r->presents++;
    return QS_OK;
}

static void exec_setup(qs_exec *ex, uint8_t *fb)
{
    static uint8_t big[320 * 240 * 3];
    assert_int_equal(qs_exec_init(ex, big, sizeof big, 0, 0), QS_OK);
    qs_cmd c;
    memset(&c, 0, sizeof c);
    c.type = QS_CMD_VIEWPORT;
    c.u.viewport.w = W, c.u.viewport.h = H;
    assert_int_equal(qs_exec_apply(ex, &c), QS_OK);
    ex->buf = fb, ex->buf_bytes = FB_BYTES;
    assert_int_equal(qs_exec_apply(ex, &c), QS_OK);
}

static qs_auth_cfg auth_cfg(const qs_cmac_key *k, uint8_t node, uint8_t tag, nv_mem *nv)
{
    qs_auth_cfg c;
    memset(&c, 0, sizeof c);
    c.key = k, c.node_id = node, c.tag_len = tag, c.reserve = 16, c.store = nv_store, c.user = nv;
    return c;
}

/* (Re)start the node from floor (a power cut keeps only nv). */
static void node_start(rig *r, uint64_t floor)
{
    qs_proto_node_cfg cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.ex = &r->ex, cfg.present = present_cb, cfg.present_user = r;
    cfg.auth = &r->acfg, cfg.auth_floor = floor;
    assert_int_equal(qs_proto_node_init(&r->node, &cfg), QS_OK);
}

static void rig_init(rig *r, uint8_t tag)
{
    memset(r, 0, sizeof *r);
    exec_setup(&r->ex, r->fb);
    r->acfg = auth_cfg(&g_key, NODE_ID, tag, &r->nv);
    node_start(r, 0);
}

/* ---- the authorised sender --------------------------------------------------------------------- */

typedef struct {
    qs_auth_cfg cfg;
    uint64_t fresh; /* the last freshness used */
    uint8_t seq;
    uint8_t last[512]; /* the last message sent and its freshness */
    size_t last_len;
    uint64_t last_fresh;
} sender;

static sender sender_of(const rig *r)
{
    sender s;
    memset(&s, 0, sizeof s);
    s.cfg = r->acfg;
    s.cfg.store = NULL, s.cfg.user = NULL; /* a sender stores nothing */
    return s;
}

static qs_cmd tri_cmd(int x0, int y0, int x1, int y1, int x2, int y2, uint8_t v)
{
    qs_cmd c;
    memset(&c, 0, sizeof c);
    c.type = QS_CMD_TRI;
    const int xy[6] = {x0, y0, x1, y1, x2, y2};
    for (int i = 0; i < 3; i++) {
        c.u.tri[i].p.x_q4 = xy[2 * i] * 16, c.u.tri[i].p.y_q4 = xy[2 * i + 1] * 16;
        c.u.tri[i].rgb[0] = v, c.u.tri[i].rgb[1] = (uint8_t)(v * 3 + 40 * i), c.u.tri[i].rgb[2] = (uint8_t)(255 - v);
    }
    return c;
}

/* The message parts of a frame-style test message. */
enum { P_RESET = 1, P_FRAME = 2, P_DRAW = 4, P_PRESENT = 8, P_STATS = 16, P_CLEAR_STATS = 32 };

/* Build the plain records of a message (seq from s->seq) into rec; returns their length. */
static size_t records(sender *s, unsigned parts, uint16_t id, uint16_t n_msgs, uint8_t v, uint8_t *rec, size_t cap)
{
    uint8_t plain[512];
    qs_proto_writer w;
    assert_int_equal(qs_proto_writer_init(&w, plain, sizeof plain, s->seq), QS_OK);
    if (parts & P_RESET) assert_int_equal(qs_proto_put_reset(&w, 0), QS_OK);
    if (parts & P_FRAME) assert_int_equal(qs_proto_put_frame(&w, id), QS_OK);
    if (parts & P_DRAW) {
        qs_cmd c = tri_cmd(2, 2, 40, 6, 8, 28, v);
        assert_int_equal(qs_proto_put_cmd(&w, &c), QS_OK);
    }
    if (parts & (P_STATS | P_CLEAR_STATS))
        assert_int_equal(qs_proto_put_stats(&w, (parts & P_CLEAR_STATS) ? QS_PROTO_STATS_CLEAR : 0), QS_OK);
    if (parts & P_PRESENT) assert_int_equal(qs_proto_put_present(&w, id, n_msgs), QS_OK);
    s->seq = w.seq;
    size_t n = qs_proto_writer_finish(&w) - 5u; /* records only: no version byte, no CRC */
    assert_true(n <= cap);
    memcpy(rec, plain + 1, n);
    return n;
}

/* Seal records with the next freshness; remembered as the sender's last message. */
static size_t seal_next(sender *s, const uint8_t *rec, size_t rec_len, uint8_t *out, size_t cap)
{
    size_t n;
    s->fresh++;
    assert_int_equal(qs_auth_seal(&s->cfg, QS_AUTH_REQUEST, s->fresh, out, cap, rec, rec_len, &n), QS_OK);
    memcpy(s->last, out, n);
    s->last_len = n;
    s->last_fresh = s->fresh;
    return n;
}

static size_t frame_msg(sender *s, unsigned parts, uint16_t id, uint16_t n_msgs, uint8_t v, uint8_t *out, size_t cap)
{
    uint8_t rec[256];
    size_t rl = records(s, parts, id, n_msgs, v, rec, sizeof rec);
    return seal_next(s, rec, rl, out, cap);
}

static void fix_crc(uint8_t *m, size_t n)
{
    uint32_t c = qs_crc32(m, n - 4);
    for (int i = 0; i < 4; i++) m[n - 4 + i] = (uint8_t)(c >> (8 * i));
}

/* What a client makes of the node's pending reply. */
typedef struct {
    int kind; /* 0 none, 1 reply to the sender's last message, 2 refusal of it, -1 unverifiable */
    int n;
    qs_proto_reply rep[8];
    bool has_floor;
    uint64_t floor;
    const qs_proto_reply *error, *ack;
} client_view;

static client_view take(rig *r, const sender *s)
{
    client_view v;
    memset(&v, 0, sizeof v);
    uint8_t buf[QS_CFG_PROTO_REPLY_MAX];
    size_t len = qs_proto_node_take_reply(&r->node, buf, sizeof buf);
    if (len == 0) return v;
    const uint8_t *rec;
    size_t rl;
    qs_auth_reason why;
    if (qs_auth_check_reply(&s->cfg, s->last_fresh, buf, len, &rec, &rl, &why) == QS_OK)
        v.kind = 1;
    else if (s->last_len && qs_auth_check_refusal(&s->cfg, s->last, s->last_len, buf, len, &rec, &rl, &why) == QS_OK)
        v.kind = 2;
    else {
        v.kind = -1;
        return v;
    }
    qs_proto_reader rd;
    assert_int_equal(qs_proto_reader_records(&rd, rec, rl), QS_OK);
    qs_proto_rec pr;
    bool got;
    while (qs_proto_read(&rd, &pr, &got) == QS_OK && got) {
        assert_true(v.n < 8);
        assert_int_equal(qs_proto_decode_reply(&pr, &v.rep[v.n]), QS_OK);
        const qs_proto_reply *y = &v.rep[v.n++];
        if (y->type == QS_PROTO_FLOOR) v.has_floor = true, v.floor = y->u.floor;
        if (y->type == QS_PROTO_ERROR) v.error = y;
        if (y->type == QS_PROTO_ACK) v.ack = y;
    }
    return v;
}

/* Send a message from the sender; expect it applied (an ACK bound to it). */
static void send_ok(rig *r, sender *s, const uint8_t *m, size_t n)
{
    assert_int_equal(qs_proto_node_handle(&r->node, m, n), QS_OK);
    client_view v = take(r, s);
    assert_int_equal(v.kind, 1);
    assert_non_null(v.ack);
    assert_null(v.error);
}

/* The node's state a refused message must not change. */
typedef struct {
    qs_exec ex;
    uint8_t fb[FB_BYTES];
    qs_proto_frame frame;
    uint8_t next_seq;
    bool synced;
    uint64_t floor, persisted;
    int presents;
    uint32_t msgs_ok, msgs_bad;
} snapshot;

static void snap(const rig *r, snapshot *s)
{
    memcpy(&s->ex, &r->ex, sizeof s->ex);
    memcpy(s->fb, r->fb, FB_BYTES);
    s->frame = r->node.frame;
    s->next_seq = r->node.next_seq;
    s->synced = r->node.synced;
    s->floor = qs_auth_floor(&r->node.auth);
    s->persisted = r->node.auth.persisted;
    s->presents = r->presents;
    s->msgs_ok = r->node.stats.msgs_ok;
    s->msgs_bad = r->node.stats.msgs_bad;
}

static void assert_unchanged(const rig *r, const snapshot *s)
{
    assert_memory_equal(&s->ex, &r->ex, sizeof s->ex);
    assert_memory_equal(s->fb, r->fb, FB_BYTES);
    assert_int_equal(s->frame.open, r->node.frame.open);
    assert_int_equal(s->frame.id, r->node.frame.id);
    assert_int_equal(s->frame.msgs, r->node.frame.msgs);
    assert_int_equal(s->next_seq, r->node.next_seq);
    assert_int_equal(s->synced, r->node.synced);
    assert_true(s->floor == qs_auth_floor(&r->node.auth));
    assert_true(s->persisted == r->node.auth.persisted);
    assert_int_equal(s->presents, r->presents);
    assert_int_equal(s->msgs_ok, r->node.stats.msgs_ok);
    assert_int_equal(s->msgs_bad + 1u, r->node.stats.msgs_bad);
}

/* Hand the node msg, expect refusal `reason` with nothing changed; the refusal is verified as a
 * client holding the node's key and id (verifier) that sent msg would, and carries the floor. */
static void refused(rig *r, const uint8_t *msg, size_t n, const qs_auth_cfg *verifier, uint8_t reason)
{
    snapshot before;
    snap(r, &before);
    assert_int_not_equal(qs_proto_node_handle(&r->node, msg, n), QS_OK);
    assert_unchanged(r, &before);
    sender as;
    memset(&as, 0, sizeof as);
    as.cfg = *verifier;
    memcpy(as.last, msg, n);
    as.last_len = n;
    as.last_fresh = UINT64_MAX; /* no reply can be bound to it */
    client_view v = take(r, &as);
    if (reason == QS_PROTO_R_CRC || reason == QS_PROTO_R_VERSION) {
        /* noise may hit the tag too: the sender cannot always verify; if it can, it says CRC */
        if (v.kind == 2) assert_int_equal(v.error->u.error.reason, reason);
        return;
    }
    if (v.kind != 2) fail_msg("reason %s (%u bytes): the refusal is %s", qs_proto_reason_name(reason), (unsigned)n,
                              v.kind == 0 ? "missing" : "not verifiable by the sender");
    assert_non_null(v.error);
    assert_int_equal(v.error->u.error.reason, reason);
    assert_int_equal(v.error->u.error.index, QS_PROTO_INDEX_NONE);
    assert_true(v.has_floor);
    assert_true(v.floor == qs_auth_floor(&r->node.auth));
}


/* The authenticated messages m[0..count-1] (T = TAG) as plain messages of the same records
 * through a plain node from the same start: its presented frame into shown. The mode changes
 * the envelope, not what is drawn, so the two nodes must present the same pixels. */
static void plain_replay(uint8_t m[][256], const size_t *n, int count, uint8_t *shown)
{
    static rig p;
    memset(&p, 0, sizeof p);
    exec_setup(&p.ex, p.fb);
    qs_proto_node_cfg pc;
    memset(&pc, 0, sizeof pc);
    pc.ex = &p.ex, pc.present = present_cb, pc.present_user = &p;
    assert_int_equal(qs_proto_node_init(&p.node, &pc), QS_OK);
    for (int i = 0; i < count; i++) {
        uint8_t plain[256];
        size_t rl = n[i] - QS_AUTH_MSG_MIN(TAG);
        plain[0] = QS_PROTO_VERSION;
        memcpy(plain + 1, m[i] + QS_AUTH_HDR_BYTES, rl);
        fix_crc(plain, rl + 5);
        assert_int_equal(qs_proto_node_handle(&p.node, plain, rl + 5), QS_OK);
    }
    assert_int_equal(p.presents, 1);
    memcpy(shown, p.shown, FB_BYTES);
}

/* ---- tests ------------------------------------------------------------------------------------- */

/* A frame inside authenticated mode draws the same pixels as a plain node given the same
 * records: the mode changes the envelope, not what is drawn. */
static void test_frame_same_as_plain(void **state)
{
    (void)state;
    static rig r;
    rig_init(&r, TAG);
    sender s = sender_of(&r);
    uint8_t m[3][256];
    size_t n[3];
    n[0] = frame_msg(&s, P_RESET | P_FRAME | P_DRAW, 7, 0, 10, m[0], sizeof m[0]);
    send_ok(&r, &s, m[0], n[0]);
    n[1] = frame_msg(&s, P_DRAW, 7, 0, 90, m[1], sizeof m[1]);
    send_ok(&r, &s, m[1], n[1]);
    n[2] = frame_msg(&s, P_DRAW | P_PRESENT, 7, 3, 200, m[2], sizeof m[2]);
    send_ok(&r, &s, m[2], n[2]);
    assert_int_equal(r.presents, 1);
    assert_true(qs_auth_floor(&r.node.auth) == 3);
    assert_int_equal(r.node.auth.accepted, 3);
    /* the plain node, the same records */
    static uint8_t plain_shown[FB_BYTES];
    plain_replay(m, n, 3, plain_shown);
    assert_memory_equal(plain_shown, r.shown, FB_BYTES);
    /* a plain node refuses an authenticated message: unknown version */
    static rig p;
    memset(&p, 0, sizeof p);
    exec_setup(&p.ex, p.fb);
    qs_proto_node_cfg pc;
    memset(&pc, 0, sizeof pc);
    pc.ex = &p.ex;
    assert_int_equal(qs_proto_node_init(&p.node, &pc), QS_OK);
    uint8_t extra[256];
    size_t en = frame_msg(&s, P_FRAME, 8, 0, 0, extra, sizeof extra);
    assert_int_equal(qs_proto_node_handle(&p.node, extra, en), QS_EPROTO);
    uint8_t reply[QS_CFG_PROTO_REPLY_MAX];
    size_t rl = qs_proto_node_take_reply(&p.node, reply, sizeof reply);
    qs_proto_reader rd;
    qs_proto_rec rec;
    bool got;
    qs_proto_reply y;
    assert_int_equal(qs_proto_reader_init(&rd, reply, rl, NULL), QS_OK);
    assert_int_equal(qs_proto_read(&rd, &rec, &got), QS_OK);
    assert_true(got);
    assert_int_equal(qs_proto_decode_reply(&rec, &y), QS_OK);
    assert_int_equal(y.u.error.reason, QS_PROTO_R_VERSION);
}

/* Every kind of bad message: refused whole, its reason counted, the refusal verifiable only by
 * the sender of the refused message. */
static void test_attacks_refused(void **state)
{
    (void)state;
    static rig r;
    const uint8_t tags[] = {4, 8, 16};
    for (unsigned ti = 0; ti < sizeof tags; ti++) {
        rig_init(&r, tags[ti]);
        sender s = sender_of(&r);
        uint8_t m[256], a[256];
        size_t n = frame_msg(&s, P_RESET | P_FRAME | P_DRAW, 1, 0, 50, m, sizeof m);
        send_ok(&r, &s, m, n);
        const qs_auth_cfg *me = &s.cfg;
        /* 1. replayed at once */
        refused(&r, m, n, me, QS_PROTO_R_STALE);
        /* 2. a plain message with the same records */
        uint8_t plain[256];
        size_t rl = n - QS_AUTH_MSG_MIN(tags[ti]);
        plain[0] = QS_PROTO_VERSION;
        memcpy(plain + 1, m + QS_AUTH_HDR_BYTES, rl);
        fix_crc(plain, rl + 5);
        refused(&r, plain, rl + 5, me, QS_PROTO_R_AUTH_REQUIRED);
        /* the next genuine message, then tampered copies of it */
        n = frame_msg(&s, P_DRAW, 1, 0, 60, m, sizeof m);
        for (size_t bit = 8; bit < (n - 4) * 8; bit += 7) { /* every byte after the version, fixed CRC */
            memcpy(a, m, n);
            a[bit / 8] ^= (uint8_t)(1u << (bit % 8));
            fix_crc(a, n);
            refused(&r, a, n, me, QS_PROTO_R_AUTH);
        }
        /* 3. a bit flipped by noise (CRC not fixed) */
        memcpy(a, m, n);
        a[n / 2] ^= 4;
        refused(&r, a, n, me, QS_PROTO_R_CRC);
        /* 4. the tag truncated by 1 .. tag_len bytes (CRC recomputed) */
        for (size_t cut = 1; cut <= tags[ti]; cut++) {
            memcpy(a, m, n - 4 - cut);
            fix_crc(a, n - cut);
            refused(&r, a, n - cut, me, n - cut >= QS_AUTH_MSG_MIN(tags[ti]) ? QS_PROTO_R_AUTH : QS_PROTO_R_VERSION);
        }
        /* 5. sealed for another node, with another key, with another tag length, as a reply */
        qs_auth_cfg other = s.cfg;
        other.node_id = NODE_ID + 1;
        size_t an;
        assert_int_equal(qs_auth_seal(&other, QS_AUTH_REQUEST, s.fresh + 1, a, sizeof a, m + 5,
                                      n - QS_AUTH_MSG_MIN(tags[ti]), &an), QS_OK);
        refused(&r, a, an, me, QS_PROTO_R_AUTH); /* verifiable with the node's key and id */
        other = s.cfg, other.key = &g_other_key;
        assert_int_equal(qs_auth_seal(&other, QS_AUTH_REQUEST, s.fresh + 1, a, sizeof a, m + 5,
                                      n - QS_AUTH_MSG_MIN(tags[ti]), &an), QS_OK);
        refused(&r, a, an, me, QS_PROTO_R_AUTH); /* verifiable with the node's key and id */
        assert_int_equal(qs_auth_seal(&s.cfg, QS_AUTH_REPLY, s.fresh + 1, a, sizeof a, m + 5,
                                      n - QS_AUTH_MSG_MIN(tags[ti]), &an), QS_OK);
        refused(&r, a, an, me, QS_PROTO_R_AUTH);
        /* 6. junk: too short, empty */
        refused(&r, a, 3, me, QS_PROTO_R_VERSION);
        refused(&r, a, 0, me, QS_PROTO_R_VERSION);
        /* the genuine message still passes after all that: nothing was consumed */
        send_ok(&r, &s, m, n);
        refused(&r, m, n, me, QS_PROTO_R_STALE);
        const qs_auth_rx *ar = &r.node.auth;
        assert_int_equal(ar->accepted, 2);
        assert_int_equal(ar->stale, 2);
        assert_true(ar->bad_tag >= 3 + (n - 5) / 7);
        printf("tag %u: %u forged, %u stale, %u malformed, %u noise: all refused whole\n", tags[ti], ar->bad_tag,
               ar->stale, ar->malformed, ar->crc);
    }
}

/* A recorded refusal (or reply) cannot answer a later message: each is bound to one message. */
static void test_refusal_bound_to_message(void **state)
{
    (void)state;
    static rig r;
    rig_init(&r, TAG);
    sender s = sender_of(&r);
    uint8_t m[256];
    size_t n = frame_msg(&s, P_RESET | P_FRAME, 1, 0, 0, m, sizeof m);
    send_ok(&r, &s, m, n);
    /* an attacker replays m and records the node's refusal */
    assert_int_not_equal(qs_proto_node_handle(&r.node, m, n), QS_OK);
    uint8_t rec_ref[QS_CFG_PROTO_REPLY_MAX];
    size_t rn = qs_proto_node_take_reply(&r.node, rec_ref, sizeof rec_ref);
    assert_true(rn > 0);
    /* the sender's next message: the recorded refusal does not verify for it, nor as a reply */
    n = frame_msg(&s, P_DRAW, 1, 0, 3, m, sizeof m);
    const uint8_t *rec;
    size_t rl;
    assert_int_equal(qs_auth_check_refusal(&s.cfg, m, n, rec_ref, rn, &rec, &rl, NULL), QS_EAUTH);
    assert_int_equal(qs_auth_check_reply(&s.cfg, s.last_fresh, rec_ref, rn, &rec, &rl, NULL), QS_EAUTH);
    /* and the reply to it does not verify for the message after */
    send_ok(&r, &s, m, n);
    assert_int_equal(qs_proto_node_handle(&r.node, m, n), QS_EAUTH); /* replay: STALE */
    (void)take(&r, &s);
}

/* After a restart of the node (from what it stored) every recorded message is STALE; the sender,
 * behind the floor, learns it from the refusal and continues above it. Nothing replayed after the
 * restart is applied, whatever the reserve. */
static void test_restart_resync(void **state)
{
    (void)state;
    static rig r;
    rig_init(&r, TAG);
    sender s = sender_of(&r);
    static uint8_t m[40][256];
    size_t n[40];
    n[0] = frame_msg(&s, P_RESET | P_FRAME, 1, 0, 0, m[0], sizeof m[0]);
    send_ok(&r, &s, m[0], n[0]);
    for (int i = 1; i < 40; i++) {
        n[i] = frame_msg(&s, P_DRAW | (i == 39 ? P_PRESENT : 0), 1, 40, (uint8_t)i, m[i], sizeof m[i]);
        send_ok(&r, &s, m[i], n[i]);
    }
    assert_int_equal(r.presents, 1);
    const uint64_t stored = r.nv.value;
    assert_true(stored >= 40 && stored <= 40 + 16);
    /* power cut */
    node_start(&r, stored);
    for (int i = 0; i < 40; i++) refused(&r, m[i], n[i], &s.cfg, QS_PROTO_R_STALE);
    assert_int_equal(r.presents, 1);
    /* the sender continues with its counter (41): behind the stored floor unless the reserve was
     * all used; then with the floor from the refusal */
    s.seq = 0;
    uint8_t x[256];
    size_t xn = frame_msg(&s, P_RESET | P_FRAME, 2, 0, 0, x, sizeof x);
    qs_err e = qs_proto_node_handle(&r.node, x, xn);
    client_view v = take(&r, &s);
    if (e != QS_OK) {
        assert_int_equal(v.kind, 2);
        assert_int_equal(v.error->u.error.reason, QS_PROTO_R_STALE);
        assert_true(v.has_floor && v.floor == stored);
        s.fresh = v.floor; /* resynchronise: the next value is floor + 1 */
        s.seq = 0;
        xn = frame_msg(&s, P_RESET | P_FRAME, 2, 0, 0, x, sizeof x);
        send_ok(&r, &s, x, xn);
    } else {
        assert_int_equal(v.kind, 1);
    }
    assert_true(qs_auth_floor(&r.node.auth) > 40);
    /* a forged refusal can only lower what the sender believes: it never moves the node's floor */
    uint64_t floor_now = qs_auth_floor(&r.node.auth);
    for (int i = 0; i < 40; i++) assert_int_not_equal(qs_proto_node_handle(&r.node, m[i], n[i]), QS_OK);
    assert_true(qs_auth_floor(&r.node.auth) == floor_now);
    (void)take(&r, &s);
}

/* Across the wrap of the low 32 bits of the freshness, and after it: replays stay refused. */
static void test_wrap(void **state)
{
    (void)state;
    static rig r;
    rig_init(&r, TAG);
    node_start(&r, UINT64_C(0xFFFFFFF0));
    sender s = sender_of(&r);
    s.fresh = UINT64_C(0xFFFFFFF0);
    static uint8_t m[32][256];
    size_t n[32];
    n[0] = frame_msg(&s, P_RESET | P_FRAME, 9, 0, 0, m[0], sizeof m[0]);
    send_ok(&r, &s, m[0], n[0]);
    for (int i = 1; i < 32; i++) {
        n[i] = frame_msg(&s, P_DRAW, 9, 0, (uint8_t)i, m[i], sizeof m[i]);
        send_ok(&r, &s, m[i], n[i]);
    }
    assert_true(qs_auth_floor(&r.node.auth) == UINT64_C(0x100000010)); /* past 2^32 */
    for (int i = 0; i < 32; i++) refused(&r, m[i], n[i], &s.cfg, QS_PROTO_R_STALE);
    node_start(&r, r.nv.value);
    for (int i = 0; i < 32; i++) refused(&r, m[i], n[i], &s.cfg, QS_PROTO_R_STALE);
}

/* An accepted message's reply is never displaced by refusals that arrive before it is sent; a
 * pending refusal is replaced by a newer one or by an accepted message's reply. */
static void test_reply_priority(void **state)
{
    (void)state;
    static rig r;
    rig_init(&r, TAG);
    sender s = sender_of(&r);
    uint8_t m[256], f[256];
    size_t n = frame_msg(&s, P_RESET | P_FRAME, 1, 0, 0, m, sizeof m);
    assert_int_equal(qs_proto_node_handle(&r.node, m, n), QS_OK);
    for (int i = 0; i < 20; i++) {
        memcpy(f, m, n);
        f[n - 5] ^= (uint8_t)(i + 1); /* a forged tag */
        fix_crc(f, n);
        assert_int_equal(qs_proto_node_handle(&r.node, f, n), QS_EAUTH);
    }
    client_view v = take(&r, &s);
    assert_int_equal(v.kind, 1);
    assert_non_null(v.ack);
    assert_int_equal(take(&r, &s).kind, 0); /* the refusals were counted, not queued */
    assert_int_equal(r.node.auth.bad_tag, 20);
    assert_int_equal(r.node.stats.msgs_bad, 20);
    /* a refusal pending, then the sender's message: the reply goes to the sender */
    memcpy(f, m, n);
    assert_int_equal(qs_proto_node_handle(&r.node, f, n), QS_EAUTH); /* replay: a refusal pending */
    n = frame_msg(&s, P_DRAW, 1, 0, 5, m, sizeof m);
    assert_int_equal(qs_proto_node_handle(&r.node, m, n), QS_OK);
    v = take(&r, &s);
    assert_int_equal(v.kind, 1);
    assert_non_null(v.ack);
    assert_null(v.error); /* the refusal's records were dropped, not mixed in */
    assert_true(r.node.stats.replies_dropped >= 1);
    /* transport failures are counted only: no reply can be bound to them */
    uint32_t te = r.node.stats.transport_errors;
    qs_proto_node_transport_error(&r.node, QS_ISOTP_R_WRONG_SN);
    assert_int_equal(r.node.stats.transport_errors, te + 1);
    assert_int_equal(take(&r, &s).kind, 0);
}

/* STATS adds the receiver's counters (AUTH_STATS); clearing them keeps the floor. */
static void test_stats(void **state)
{
    (void)state;
    static rig r;
    rig_init(&r, TAG);
    sender s = sender_of(&r);
    uint8_t m[256], f[256];
    size_t n = frame_msg(&s, P_RESET | P_FRAME, 1, 0, 0, m, sizeof m);
    send_ok(&r, &s, m, n);
    memcpy(f, m, n);
    (void)qs_proto_node_handle(&r.node, f, n); /* stale */
    (void)take(&r, &s);
    f[7] ^= 1;
    fix_crc(f, n);
    (void)qs_proto_node_handle(&r.node, f, n); /* forged */
    (void)take(&r, &s);
    n = frame_msg(&s, P_CLEAR_STATS, 0, 0, 0, m, sizeof m);
    assert_int_equal(qs_proto_node_handle(&r.node, m, n), QS_OK);
    client_view v = take(&r, &s);
    assert_int_equal(v.kind, 1);
    assert_int_equal(v.n, 3);
    assert_int_equal(v.rep[0].type, QS_PROTO_STATS_REPLY);
    assert_int_equal(v.rep[1].type, QS_PROTO_AUTH_STATS);
    assert_int_equal(v.rep[1].u.auth.accepted, 2);
    assert_int_equal(v.rep[1].u.auth.stale, 1);
    assert_int_equal(v.rep[1].u.auth.forged, 1);
    assert_int_equal(v.rep[0].u.stats.msgs_bad, 2);
    assert_int_equal(v.rep[2].type, QS_PROTO_ACK);
    assert_int_equal(r.node.auth.accepted, 0);
    assert_true(qs_auth_floor(&r.node.auth) == 2);
}

/* The store fails: the message is refused (FRESH_STORE), nothing applied; it passes once the
 * store works. EXHAUSTED at the freshness limit. */
static void test_store_and_limit(void **state)
{
    (void)state;
    static rig r;
    rig_init(&r, TAG);
    sender s = sender_of(&r);
    uint8_t m[256];
    size_t n = frame_msg(&s, P_RESET | P_FRAME, 1, 0, 0, m, sizeof m);
    r.nv.fail = QS_EIO;
    refused(&r, m, n, &s.cfg, QS_PROTO_R_FRESH_STORE);
    r.nv.fail = QS_OK;
    send_ok(&r, &s, m, n);
    /* at the limit: every message is refused, whatever it carries */
    node_start(&r, QS_AUTH_FRESH_LIMIT - 1u);
    s.fresh = QS_AUTH_FRESH_LIMIT - 3u;
    n = frame_msg(&s, P_FRAME, 1, 0, 0, m, sizeof m);
    refused(&r, m, n, &s.cfg, QS_PROTO_R_FRESH_EXHAUSTED);
}

static void test_init_errors(void **state)
{
    (void)state;
    static rig r;
    rig_init(&r, TAG);
    qs_proto_node_cfg cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.ex = &r.ex;
    qs_auth_cfg a = r.acfg;
    cfg.auth = &a;
    a.tag_len = 3;
    assert_int_equal(qs_proto_node_init(&r.node, &cfg), QS_EINVAL);
    a.tag_len = 17;
    assert_int_equal(qs_proto_node_init(&r.node, &cfg), QS_EINVAL);
    a.tag_len = 8, a.store = NULL;
    assert_int_equal(qs_proto_node_init(&r.node, &cfg), QS_EINVAL);
    a.store = nv_store, a.key = NULL;
    assert_int_equal(qs_proto_node_init(&r.node, &cfg), QS_EINVAL);
    a.key = &g_key;
    assert_int_equal(qs_proto_node_init(&r.node, &cfg), QS_OK);
    assert_int_equal(r.node.reply_hdr, QS_AUTH_HDR_BYTES);
}

/* A flood: between the authorised sender's frames, many messages of every attack kind. The node
 * presents exactly the sender's frames, whole; every one of the sender's messages gets its own
 * verifiable reply; each forged message costs at most two tag computations (AES blocks counted). */
static void test_flood(void **state)
{
    (void)state;
    static rig r;
    rig_init(&r, TAG);
    sender s = sender_of(&r);
    static uint8_t rec_log[64][256];
    static size_t rec_n[64];
    int logged = 0;
    unsigned long attack_blocks = 0, attacks = 0, max_blocks = 0;
    const char *env = getenv("QS_SOAK_FRAMES");
    const int frames = env && atoi(env) > 0 ? atoi(env) : 200;
    static uint8_t want[FB_BYTES];
    for (int k = 0; k < frames; k++) {
        const uint16_t id = (uint16_t)(k + 1);
        uint8_t m[3][256];
        size_t n[3];
        n[0] = frame_msg(&s, P_RESET | P_FRAME | P_DRAW, id, 0, (uint8_t)k, m[0], sizeof m[0]);
        n[1] = frame_msg(&s, P_DRAW, id, 0, (uint8_t)(k * 3), m[1], sizeof m[1]);
        uint64_t f1 = s.last_fresh;
        n[2] = frame_msg(&s, P_DRAW | P_PRESENT, id, 3, (uint8_t)(k * 7), m[2], sizeof m[2]);
        uint64_t fresh[3] = {f1 - 1, f1, s.last_fresh};
        for (int j = 0; j < 3; j++) {
            /* the attacker first */
            int burst = (int)(rnd() % 20);
            for (int b = 0; b < burst; b++) {
                uint8_t a[300];
                size_t an;
                int kind = (int)(rnd() % 5);
                if (kind == 0 && logged) { /* replay a recorded message */
                    int i = (int)(rnd() % (unsigned)(logged < 64 ? logged : 64));
                    memcpy(a, rec_log[i], rec_n[i]);
                    an = rec_n[i];
                } else if (kind == 1) { /* random bytes with a valid CRC and the version byte */
                    an = 17 + rnd() % 200;
                    for (size_t i = 0; i < an; i++) a[i] = (uint8_t)rnd();
                    a[0] = QS_AUTH_VERSION_BYTE;
                    fix_crc(a, an);
                } else if (kind == 2) { /* the sender's current message with a flipped tag bit */
                    memcpy(a, m[j], n[j]);
                    an = n[j];
                    a[an - 5 - rnd() % TAG] ^= (uint8_t)(1u << (rnd() % 8));
                    fix_crc(a, an);
                } else if (kind == 3) { /* the current message truncated */
                    an = n[j] - 1 - rnd() % TAG;
                    memcpy(a, m[j], an - 4);
                    fix_crc(a, an);
                } else { /* plain */
                    an = n[j] - TAG - 4;
                    a[0] = QS_PROTO_VERSION;
                    memcpy(a + 1, m[j] + 5, an - 5);
                    fix_crc(a, an);
                }
                unsigned long b0 = g_aes_blocks;
                assert_int_not_equal(qs_proto_node_handle(&r.node, a, an), QS_OK);
                unsigned long used = g_aes_blocks - b0;
                attack_blocks += used, attacks++;
                if (used > max_blocks) max_blocks = used;
                assert_true(used <= 2 * ((an + 6 - TAG + 15) / 16));
                if (rnd() % 3 == 0) (void)take(&r, &s); /* sometimes the refusal goes out */
            }
            /* then the sender: its message is applied and its reply is its own */
            (void)take(&r, &s); /* the link sends what is pending before the next message */
            s.last_fresh = fresh[j];
            memcpy(s.last, m[j], n[j]);
            s.last_len = n[j];
            send_ok(&r, &s, m[j], n[j]);
            if (logged < 64) memcpy(rec_log[logged], m[j], n[j]), rec_n[logged] = n[j], logged++;
            else {
                int i = (int)(rnd() % 64);
                memcpy(rec_log[i], m[j], n[j]), rec_n[i] = n[j];
            }
        }
        assert_int_equal(r.presents, k + 1);
        /* the frame presented is what the three messages draw on a plain node */
        plain_replay(m, n, 3, want);
        assert_memory_equal(r.shown, want, FB_BYTES);
    }
    const qs_auth_rx *a = &r.node.auth;
    printf("flood: %d frames presented (all the sender's, whole) among %lu attacks: %u forged, %u stale, %u "
           "malformed; AES blocks per attack: mean %.2f, max %lu\n",
           frames, attacks, a->bad_tag, a->stale, a->malformed, (double)attack_blocks / (double)attacks, max_blocks);
    assert_int_equal(a->accepted, 3u * (unsigned)frames);
    assert_int_equal(a->bad_tag + a->stale + a->malformed + a->crc, attacks);
}

int main(void)
{
    static const uint8_t k1[16] = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                                   0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};
    static const uint8_t k2[16] = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                                   0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3d};
    if (qs_cmac_key_init(&g_key, k1) != QS_OK || qs_cmac_key_init(&g_other_key, k2) != QS_OK) return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_frame_same_as_plain), cmocka_unit_test(test_attacks_refused),
        cmocka_unit_test(test_refusal_bound_to_message), cmocka_unit_test(test_restart_resync),
        cmocka_unit_test(test_wrap), cmocka_unit_test(test_reply_priority), cmocka_unit_test(test_stats),
        cmocka_unit_test(test_store_and_limit), cmocka_unit_test(test_init_errors), cmocka_unit_test(test_flood),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
