/* SPDX-License-Identifier: MIT */
/* tests/unit/proto/test_node_auth_bus.c - the authenticated node (qs_node with
 * qs_proto_node_cfg.auth, docs/protocol-auth.md) on a simulated CAN bus shared by its
 * authorised client and an attacker without the key, at the level of CAN frames.
 *
 * Rig: end 0 of the isotp_harness pair is the client's ISO-TP link, end 1 a qs_node (node 5,
 * tag 8, reserve 16, a RAM store). The attacker puts whole ISO-TP messages on the node's
 * request ID (0x605) at random moments, with its own qs_isotp link (classic CAN or CAN FD,
 * random TX_DL, so single- and multi-frame): forged (random tag, valid CRC), replays of what it
 * captured on the bus (a passive ISO-TP receiver on each ID), the client's message with a
 * flipped tag bit, a cut tag, one flipped bit (the CRC left wrong), plain version-2 messages,
 * messages sealed with the key for node 6, short junk, and captured replies sent back as
 * requests. Its frames interleave with the client's, so either side's multi-frame message can
 * be broken on the way (the ISO-TP receiver drops it). Phases, on a classic and a CAN FD link:
 * attacks at random moments; a flood (bursts of back-to-back messages before each of the
 * client's and a high rate while it waits); restarts of the node from its stored floor, each
 * followed by the attacker replaying everything it recorded.
 *
 * The client sends frames (RESET + FRAME + CLEAR, TRI TRI, TRI TRI PRESENT), each transmission
 * sealed with a new freshness value, checks replies against every copy of the current message
 * it sent (qs_auth_check_reply, qs_auth_check_refusal) and ignores the rest, continues above
 * the FLOOR of a verified refusal, resends on a timeout and restarts the frame when the node
 * says it lost it (NO_FRAME and the like). Checked:
 *   - every message the node handles is classified by its bytes: one of the client's
 *     transmissions or not. Only the client's are accepted (auth.accepted grows only then); a
 *     refused client message is STALE; everything else is refused with exactly one of
 *     bad_tag, stale, malformed, crc counted and changes nothing (executor, pixels, frame,
 *     next_seq, sync, floor, presents); each attack kind that arrives whole is refused for its
 *     own reason (forged, tag flip, other node, reflected reply: AUTH; plain, junk: MALFORMED;
 *     noise: CRC; a cut tag: AUTH or MALFORMED by its length);
 *   - the node's AES work per call: exactly one MAC for an accepted message, at most two for a
 *     refused one (none for CRC and MALFORMED), plus exactly one seal per reply it starts;
 *   - every reply on the bus verifies for some message the node handled (a refusal of a short
 *     message against its all-zero binding), and is at most QS_CFG_PROTO_REPLY_MAX bytes;
 *   - every frame presented is the client's current frame, equal to the local rendering, each
 *     exactly once, in order; the client completes every frame within MAX_SENDS transmissions;
 *   - no transmission of the client is accepted twice, and each accepted one carries a higher
 *     freshness than the one before, across restarts too; after a restart every replayed
 *     recording is refused (the client's as STALE), and the floor stays the stored value;
 *   - every attack kind reached the node whole at least once (the test did attack).
 * QS_SOAK_FRAMES: frames per phase and link (default 150: about a second under ASan). */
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
#include "isotp_harness.h"

#include "test_aes_count.h" /* g_aes_blocks: AES blocks spent (link-time wrap) */

#define W 64
#define H 48
#define FB_BYTES (W * H * 3)
#define NODE_ID 5
#define OTHER_NODE 6
#define TAG 8
#define RESERVE 16
#define MSG_MIN QS_AUTH_MSG_MIN(TAG)
#define REQ_ID QS_PROTO_ID_REQ(NODE_ID)
#define RESP_ID QS_PROTO_ID_RESP(NODE_ID)
#define REPLY_TMO_US 30000u /* the client's wait for a verified reply before it resends */
#define MAX_SENDS 300       /* transmissions per frame at most (the client must converge) */
#define SENT_BYTES 96       /* the client's largest message (84 bytes) fits */
#define REC_MAX 2048        /* messages the attacker records (longer ones than REC_BYTES skipped) */
#define REC_BYTES 300
#define HANDLED_RING 256    /* messages the node handled, for the reply oracle */

static uint32_t rng = 0x5eed1234u;
static uint32_t rnd(void)
{
    rng ^= rng << 13, rng ^= rng >> 17, rng ^= rng << 5;
    return rng;
}
static bool chance(double p) { return (double)(rnd() % 1000000u) < p * 1e6; }

static qs_cmac_key g_key;

static size_t mac_blocks(size_t len) /* AES blocks of one tag computation over a len-byte message */
{
    return len >= MSG_MIN ? (len + 6u - TAG + 15u) / 16u : 0u;
}

static void fix_crc(uint8_t *m, size_t n)
{
    uint32_t c = qs_crc32(m, n - 4);
    for (int i = 0; i < 4; i++) m[n - 4 + i] = (uint8_t)(c >> (8 * i));
}

static bool crc_ok(const uint8_t *m, size_t n)
{
    if (n < 5) return false;
    uint32_t c = qs_crc32(m, n - 4);
    for (int i = 0; i < 4; i++)
        if (m[n - 4 + i] != (uint8_t)(c >> (8 * i))) return false;
    return true;
}

static uint32_t get_u32(const uint8_t *p) { return p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24; }

/* ---- the node ------------------------------------------------------------------------------- */

static pair P;

static struct {
    qs_exec ex;
    uint8_t fb[FB_BYTES];
    qs_node node;
    qs_node_cfg cfg;
    qs_auth_cfg acfg;
    uint64_t nv;          /* the RAM store: the value last written */
    unsigned nv_writes;
    uint8_t rx[4096];
    qs_hal_can can;
} N;

static qs_err nv_store(void *user, uint64_t v)
{
    (void)user;
    N.nv = v;
    N.nv_writes++;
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

/* ---- the client ------------------------------------------------------------------------------ */

typedef struct {
    uint64_t f;
    uint16_t len;
    bool accepted; /* by the node (at most once) */
    uint8_t b[SENT_BYTES];
} sent_msg;

static sent_msg *SENT; /* every transmission of the client, freshness increasing (grows) */
static int n_sent, sent_cap;

static struct {
    qs_auth_cfg cfg;
    uint64_t fresh;   /* the last freshness value used */
    int cur_first;    /* SENT[cur_first ..] are the copies of the message being sent */
    /* the outcome of the current wait: the first reply that verified for a copy */
    bool got, refusal, has_ack, has_error;
    uint8_t ack_first;
    uint16_t ack_n;
    qs_proto_reply error;
    long verified, unverified, resyncs, timeouts;
} C;

/* The index of the client's transmission with exactly these bytes, or -1. */
static int find_sent(const uint8_t *m, size_t len)
{
    if (len < MSG_MIN || len > SENT_BYTES || m[0] != QS_AUTH_VERSION_BYTE) return -1;
    const uint32_t lo = get_u32(m + 1);
    int a = 0, b = n_sent - 1;
    while (a <= b) { /* SENT[].f increases and stays below 2^32 here */
        int mid = (a + b) / 2;
        if ((uint32_t)SENT[mid].f == lo) {
            return SENT[mid].len == len && memcmp(SENT[mid].b, m, len) == 0 ? mid : -1;
        }
        if ((uint32_t)SENT[mid].f < lo) a = mid + 1;
        else b = mid - 1;
    }
    return -1;
}

/* ---- the messages the node handled (the reply oracle) -------------------------------------- */

static struct {
    bool accepted;
    uint64_t f;             /* accepted: its freshness */
    uint8_t tag[MSG_MIN];   /* refused: a stand-in with its tag field (zero if it has none) */
} HANDLED[HANDLED_RING];
static long n_handled;

/* A reply on the bus must verify for one of the messages the node handled lately: the reply to
 * an accepted one (its freshness) or the refusal of a refused one (bound to its tag field; the
 * stand-in carries the same bytes there, and zeros for a message too short to have one, whose
 * binding is 0). */
static void oracle_check(const uint8_t *msg, size_t len)
{
    const uint8_t *rec;
    size_t rl;
    const long lo = n_handled > HANDLED_RING ? n_handled - HANDLED_RING : 0;
    for (long i = n_handled - 1; i >= lo; i--) {
        const int k = (int)(i % HANDLED_RING);
        if (HANDLED[k].accepted) {
            if (qs_auth_check_reply(&C.cfg, HANDLED[k].f, msg, len, &rec, &rl, NULL) == QS_OK) return;
        } else if (qs_auth_check_refusal(&C.cfg, HANDLED[k].tag, MSG_MIN, msg, len, &rec, &rl, NULL) == QS_OK) {
            return;
        }
    }
    fail_msg("a %u-byte reply on the bus verifies for none of the last %d messages the node handled", (unsigned)len,
             HANDLED_RING);
}

static void client_event(pair *p, int end, qs_isotp_ev ev)
{
    if (end != 0 || !(ev.flags & QS_ISOTP_EV_RX_DONE)) return;
    const uint8_t *msg = p->l[0].rx_buf;
    const size_t len = ev.rx_len;
    assert_true(len <= QS_CFG_PROTO_REPLY_MAX);
    const uint8_t *rec = NULL;
    size_t rl = 0;
    int kind = 0;
    for (int i = C.cur_first; i < n_sent && !kind; i++) {
        if (qs_auth_check_reply(&C.cfg, SENT[i].f, msg, len, &rec, &rl, NULL) == QS_OK) kind = 1;
        else if (qs_auth_check_refusal(&C.cfg, SENT[i].b, SENT[i].len, msg, len, &rec, &rl, NULL) == QS_OK) kind = 2;
    }
    if (!kind) { /* an answer to someone else's message (or to an older copy): ignored */
        C.unverified++;
        oracle_check(msg, len);
        return;
    }
    C.verified++;
    qs_proto_reader rd;
    assert_int_equal(qs_proto_reader_records(&rd, rec, rl), QS_OK);
    qs_proto_rec pr;
    bool got;
    bool ack = false, err = false, fl = false;
    uint8_t af = 0;
    uint16_t an = 0;
    qs_proto_reply e;
    uint64_t floor = 0;
    memset(&e, 0, sizeof e);
    int n = 0;
    while (qs_proto_read(&rd, &pr, &got) == QS_OK && got) {
        qs_proto_reply y;
        assert_int_equal(qs_proto_decode_reply(&pr, &y), QS_OK); /* a verified reply is well-formed */
        n++;
        if (y.type == QS_PROTO_ACK) ack = true, af = y.u.ack.first_seq, an = y.u.ack.n_records;
        if (y.type == QS_PROTO_ERROR) err = true, e = y;
        if (y.type == QS_PROTO_FLOOR) fl = true, floor = y.u.floor;
    }
    assert_false(got); /* no record cut off */
    assert_true(n > 0);
    if (kind == 2) { /* a refusal carries the floor and the reason */
        assert_true(fl && err);
        if (floor > C.fresh) C.fresh = floor; /* continue above it (never go back) */
        C.resyncs++;
    }
    if (C.got) return; /* the first verified answer decides this wait */
    C.got = true;
    C.refusal = kind == 2;
    C.has_ack = ack, C.ack_first = af, C.ack_n = an;
    C.has_error = err, C.error = e;
}

/* ---- the attacker ------------------------------------------------------------------------------ */

enum {
    K_FORGED, K_REPLAY, K_TAGFLIP, K_TAGCUT, K_PLAIN, K_OTHER, K_NOISE, K_JUNK, K_REFLECT, K_COUNT
};
static const char *const KIND_NAME[K_COUNT] = {"forged", "replay", "tag-flip", "tag-cut", "plain",
                                               "node-6", "noise", "junk", "reflected"};

typedef struct {
    uint16_t len;
    uint8_t b[REC_BYTES];
} rec_msg;

static struct {
    qs_isotp link;        /* its sender (the node's FCs are fed to it) */
    uint8_t link_rx[8];
    qs_hal_can can;       /* into the client's direction of the bus: the node's request ID */
    qs_isotp snif[2];     /* passive receivers on the request and the response ID */
    uint8_t snif_rx[2][4096];
    qs_hal_can sink;
    uint8_t msg[512];     /* the message being sent (stays until its link is idle) */
    rec_msg own[8];       /* its last injections, to recognise them (ring) */
    int own_kind[8];
    int n_own;
    rec_msg *rec;         /* REC_MAX captured requests */
    int n_rec;
    int latest;           /* the last captured request with the auth version and a good CRC */
    rec_msg replies[64];  /* captured replies (ring) */
    int n_replies;
    long injected[K_COUNT], reached[K_COUNT];
    long garbled;         /* messages the node handled that are neither side's whole message */
} A;

static qs_err sink_send(void *ctx, const qs_can_frame *f)
{
    (void)ctx, (void)f;
    return QS_OK;
}

static int find_own(const uint8_t *m, size_t len)
{
    for (int i = 0; i < 8 && i < A.n_own; i++) {
        const int k = (A.n_own - 1 - i) % 8;
        if (A.own[k].len == len && memcmp(A.own[k].b, m, len) == 0) return k;
    }
    return -1;
}

static void record_request(const uint8_t *m, size_t len)
{
    if (len == 0 || len > REC_BYTES || find_own(m, len) >= 0) return; /* its own: not worth keeping */
    int k = A.n_rec < REC_MAX ? A.n_rec++ : (int)(rnd() % REC_MAX);
    A.rec[k].len = (uint16_t)len;
    memcpy(A.rec[k].b, m, len);
    if (m[0] == QS_AUTH_VERSION_BYTE && len >= MSG_MIN && crc_ok(m, len)) A.latest = k;
}

/* The bus tap: everything on either ID passes the attacker's receivers; the node's FCs also go
 * to its sender (it waits for one after a FF). Nothing is changed on the way. */
static fault_act tap(pair *p, int dir, size_t k, qs_can_frame *f, uint64_t *delay)
{
    (void)p, (void)k, (void)delay;
    qs_isotp_ev ev = qs_isotp_on_frame(&A.snif[dir], f, P.now);
    if (ev.flags & QS_ISOTP_EV_RX_DONE) {
        if (dir == 0) record_request(A.snif[0].rx_buf, ev.rx_len);
        else if (ev.rx_len <= REC_BYTES) {
            rec_msg *r = &A.replies[A.n_replies++ % 64];
            r->len = (uint16_t)ev.rx_len;
            memcpy(r->b, A.snif[1].rx_buf, ev.rx_len);
        }
    }
    if (dir == 1 && f->len && (f->data[0] >> 4) == 3) (void)qs_isotp_on_frame(&A.link, f, P.now);
    return ACT_DELIVER;
}

static void attacker_link(bool fd)
{
    static const uint8_t dls[] = {8, 12, 16, 20, 24, 32, 48, 64};
    qs_isotp_cfg c;
    qs_isotp_cfg_default(&c, REQ_ID, RESP_ID);
    c.fd = fd;
    c.brs = fd && rnd() % 2;
    c.tx_dl = fd ? dls[rnd() % 8] : 8;
    c.pad = rnd() % 2;
    c.n_bs_us = c.n_as_us = c.n_cr_us = 5000;
    assert_int_equal(qs_isotp_init(&A.link, &c, &A.can, A.link_rx, sizeof A.link_rx), QS_OK);
}

/* Build one attack of the given kind into A.msg; returns its length (0: nothing to build it
 * from yet). */
static size_t attack(int kind)
{
    uint8_t *m = A.msg;
    const rec_msg *src = A.latest >= 0 ? &A.rec[A.latest] : NULL;
    size_t n = 0;
    switch (kind) {
    case K_FORGED: { /* random records, tag and freshness (half the time the next plausible one) */
        const size_t rl = rnd() % 4 ? rnd() % 60 : rnd() % 240;
        n = rl + MSG_MIN;
        for (size_t i = 0; i < n; i++) m[i] = (uint8_t)rnd();
        m[0] = QS_AUTH_VERSION_BYTE;
        if (src && rnd() % 2) {
            const uint32_t lo = get_u32(src->b + 1) + 1u + rnd() % 3u;
            for (int i = 0; i < 4; i++) m[1 + i] = (uint8_t)(lo >> (8 * i));
        }
        fix_crc(m, n);
        break;
    }
    case K_REPLAY: /* the latest capture (just accepted, most likely) or any */
        if (!A.n_rec) return 0;
        {
            const rec_msg *r = src && rnd() % 2 ? src : &A.rec[rnd() % (unsigned)A.n_rec];
            memcpy(m, r->b, r->len);
            n = r->len;
        }
        break;
    case K_TAGFLIP:
        if (!src) return 0;
        memcpy(m, src->b, src->len);
        n = src->len;
        m[n - 4 - 1 - rnd() % TAG] ^= (uint8_t)(1u << (rnd() % 8));
        fix_crc(m, n);
        break;
    case K_TAGCUT: {
        if (!src) return 0;
        const size_t cut = 1 + rnd() % TAG;
        n = src->len - cut;
        memcpy(m, src->b, n - 4);
        fix_crc(m, n);
        break;
    }
    case K_PLAIN: /* the records as a plain message */
        if (!src) return 0;
        n = src->len - MSG_MIN + QS_PROTO_MSG_MIN;
        m[0] = QS_PROTO_VERSION;
        memcpy(m + 1, src->b + QS_AUTH_HDR_BYTES, n - QS_PROTO_MSG_MIN);
        fix_crc(m, n);
        break;
    case K_OTHER: { /* node 6's genuine message, fresh there, sent to node 5 */
        if (!src) return 0;
        qs_auth_cfg o = C.cfg;
        o.node_id = OTHER_NODE;
        const uint64_t f = (uint64_t)get_u32(src->b + 1) + 1u;
        assert_int_equal(qs_auth_seal(&o, QS_AUTH_REQUEST, f, m, sizeof A.msg, src->b + QS_AUTH_HDR_BYTES,
                                      src->len - MSG_MIN, &n),
                         QS_OK);
        break;
    }
    case K_NOISE: /* one bit flipped, the CRC left as it was */
        if (!src) return 0;
        memcpy(m, src->b, src->len);
        n = src->len;
        {
            const size_t bit = rnd() % (8u * n);
            m[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        }
        break;
    case K_JUNK:
        n = 1 + rnd() % 7;
        for (size_t i = 0; i < n; i++) m[i] = (uint8_t)rnd();
        break;
    default: /* K_REFLECT: a captured reply sent back as a request */
        if (!A.n_replies) return 0;
        {
            const rec_msg *r = &A.replies[rnd() % (unsigned)(A.n_replies < 64 ? A.n_replies : 64)];
            memcpy(m, r->b, r->len);
            n = r->len;
        }
        break;
    }
    return n;
}

/* Start an attack message of a random kind (or the given one) when its link is idle. */
static bool inject(int kind)
{
    if (!qs_isotp_tx_idle(&A.link)) return false;
    if (kind < 0) kind = (int)(rnd() % K_COUNT);
    size_t n = attack(kind);
    if (!n) n = attack(kind = K_FORGED);
    attacker_link(rnd() % 2 != 0); /* classic or CAN FD frames, whatever the client uses */
    const int k = A.n_own++ % 8;
    A.own[k].len = (uint16_t)n;
    memcpy(A.own[k].b, A.msg, n);
    A.own_kind[k] = kind;
    A.injected[kind]++;
    assert_int_equal(qs_isotp_send(&A.link, A.msg, n), QS_OK);
    return true;
}

/* Send a given message (a recording) as the attacker. */
static void inject_bytes(const uint8_t *m, size_t n)
{
    assert_true(qs_isotp_tx_idle(&A.link));
    memcpy(A.msg, m, n);
    attacker_link(rnd() % 2 != 0);
    const int k = A.n_own++ % 8;
    A.own[k].len = (uint16_t)n;
    memcpy(A.own[k].b, m, n);
    A.own_kind[k] = K_REPLAY;
    A.injected[K_REPLAY]++;
    assert_int_equal(qs_isotp_send(&A.link, A.msg, n), QS_OK);
}

/* ---- the node's calls, each checked --------------------------------------------------------- */

static struct {
    unsigned long seal_blocks; /* AES blocks of the replies started in this call */
    long replies;
    long calls;
    uint64_t accepted, refused, client_refused; /* messages, over every restart */
    uint64_t last_f;           /* the freshness of the last accepted one */
    unsigned long attack_blocks, attack_max;
    long attacks;              /* messages not the client's that reached the protocol layer */
    bool replaying;            /* the restart replay: nothing may be accepted */
    int presents_now;          /* presents of the frame being sent */
    int frame_id;              /* the client's current frame */
    int last_presented;
    uint8_t want[FB_BYTES];    /* its local rendering */
} NC;

static uint32_t refusals(const qs_auth_rx *a) { return a->malformed + a->crc + a->bad_tag + a->stale; }

static qs_err node_can_send(void *ctx, const qs_can_frame *f)
{
    (void)ctx;
    const unsigned pci = f->len ? f->data[0] >> 4 : 15u;
    if (f->id == RESP_ID && pci <= 1) { /* a reply starts: its length, its seal */
        size_t len;
        if (pci == 0) len = f->len <= 8 ? (f->data[0] & 15u) : f->data[1];
        else {
            len = (size_t)(f->data[0] & 15u) << 8 | f->data[1];
            if (len == 0) len = get_u32(f->data + 2); /* not expected: replies are short */
        }
        assert_true(len >= MSG_MIN && len <= QS_CFG_PROTO_REPLY_MAX);
        NC.seal_blocks += mac_blocks(len);
        NC.replies++;
    }
    return bus_send(&P.b[1], f);
}

static qs_err present_cb(void *user, const qs_fb *fb)
{
    (void)user;
    const int id = N.node.proto.frame.id;
    if (id != NC.frame_id) fail_msg("frame %d presented while the client sends frame %d", id, NC.frame_id);
    assert_true(id > NC.last_presented); /* never twice, never out of order */
    NC.last_presented = id;
    assert_memory_equal(fb->pixels, NC.want, FB_BYTES);
    NC.presents_now++;
    return QS_OK;
}

/* The node's state a refused message must leave as it was. */
static struct {
    qs_exec ex;
    uint8_t fb[FB_BYTES];
    qs_proto_frame frame;
    uint8_t next_seq;
    bool synced;
    uint64_t floor, persisted;
    int presents;
} SNAP;

static void node_call(const qs_can_frame *f)
{
    qs_node *n = &N.node;
    const qs_auth_rx *a = &n->proto.auth;
    const uint32_t acc0 = a->accepted, ref0 = refusals(a), ex0 = a->exhausted + a->store_failed;
    const uint32_t bad0 = a->bad_tag, stale0 = a->stale, mal0 = a->malformed, crc0 = a->crc;
    const qs_proto_stats *st = &n->proto.stats;
    const uint32_t ok0 = st->msgs_ok, msgs0 = st->msgs_ok + st->msgs_bad;
    const unsigned pci = f && f->len ? f->data[0] >> 4 : 15u;
    /* a message can complete only with a SF or the last CF */
    const bool may_complete = f && f->id == REQ_ID && !(f->flags & (QS_CAN_FLAG_EXT | QS_CAN_FLAG_ERR)) &&
                              (pci == 0 || (pci == 2 && qs_isotp_rx_busy(&n->link) && n->link.rx_len - n->link.rx_pos <= 63u));
    if (may_complete) {
        memcpy(&SNAP.ex, &N.ex, sizeof SNAP.ex);
        memcpy(SNAP.fb, N.fb, FB_BYTES);
        SNAP.frame = n->proto.frame;
        SNAP.next_seq = n->proto.next_seq;
        SNAP.synced = n->proto.synced;
        SNAP.floor = qs_auth_floor(a);
        SNAP.persisted = a->persisted;
        SNAP.presents = NC.presents_now;
    }
    NC.seal_blocks = 0;
    const unsigned long b0 = g_aes_blocks;
    if (f) qs_node_on_frame(n, f, P.now);
    else qs_node_poll(n, P.now);
    NC.calls++;
    const unsigned long used = g_aes_blocks - b0;
    assert_true(used >= NC.seal_blocks);
    const unsigned long open_blocks = used - NC.seal_blocks; /* the seals are exact: the rest is opening */
    assert_int_equal(a->exhausted + a->store_failed, ex0);
    /* a message reached the protocol layer: counted once in msgs_ok or msgs_bad, whatever
     * happened to it, and once by the receiver (accepted or one refusal reason) */
    const uint32_t msgs = st->msgs_ok + st->msgs_bad - msgs0;
    assert_true(msgs <= 1);
    assert_int_equal((a->accepted - acc0) + (refusals(a) - ref0), msgs);
    if (msgs == 0) {
        assert_int_equal(open_blocks, 0); /* no message: no AES work but the seals */
        return;
    }
    if (!may_complete) fail_msg("a message completed on a frame that cannot complete one (pci %u)", pci);
    const size_t len = pci == 0 ? (f->len <= 8 ? (f->data[0] & 15u) : f->data[1]) : n->link.rx_len;
    const uint8_t *msg = n->link.rx_buf;
    const int si = find_sent(msg, len), own = find_own(msg, len);
    const size_t mb = mac_blocks(len);
    {
        const int h = (int)(n_handled++ % HANDLED_RING);
        HANDLED[h].accepted = a->accepted != acc0;
        HANDLED[h].f = si >= 0 ? SENT[si].f : 0;
        memset(HANDLED[h].tag, 0, MSG_MIN);
        if (len >= MSG_MIN) memcpy(HANDLED[h].tag + MSG_MIN - 4 - TAG, msg + len - 4 - TAG, TAG);
    }
    if (own >= 0) A.reached[A.own_kind[own]]++;
    if (a->accepted != acc0) {
        if (si < 0) fail_msg("the node accepted a %u-byte message the client never sent", (unsigned)len);
        if (NC.replaying) fail_msg("a recording replayed after a restart was accepted");
        assert_int_equal(open_blocks, mb); /* one tag computation */
        /* at most once, and each newer than the one before: also across restarts */
        if (SENT[si].accepted) fail_msg("the client's message of freshness %llu accepted twice",
                                        (unsigned long long)SENT[si].f);
        if (NC.accepted && SENT[si].f <= NC.last_f)
            fail_msg("freshness %llu accepted after %llu", (unsigned long long)SENT[si].f,
                     (unsigned long long)NC.last_f);
        SENT[si].accepted = true;
        NC.last_f = SENT[si].f;
        NC.accepted++;
        return;
    }
    /* refused: nothing changed, its reason counted, bounded work */
    NC.refused++;
    assert_int_equal(st->msgs_ok, ok0);
    assert_memory_equal(&SNAP.ex, &N.ex, sizeof SNAP.ex);
    assert_memory_equal(SNAP.fb, N.fb, FB_BYTES);
    assert_int_equal(SNAP.frame.open, n->proto.frame.open);
    assert_int_equal(SNAP.frame.id, n->proto.frame.id);
    assert_int_equal(SNAP.frame.msgs, n->proto.frame.msgs);
    assert_int_equal(SNAP.next_seq, n->proto.next_seq);
    assert_int_equal(SNAP.synced, n->proto.synced);
    assert_true(SNAP.floor == qs_auth_floor(a) && SNAP.persisted == a->persisted);
    assert_int_equal(SNAP.presents, NC.presents_now);
    assert_true(open_blocks <= 2 * mb);
    if (a->crc != crc0 || a->malformed != mal0) assert_int_equal(open_blocks, 0);
    if (si >= 0) { /* the client's own bytes, replayed or late: only ever stale */
        assert_int_equal(a->stale, stale0 + 1);
        NC.client_refused++;
    } else {
        NC.attacks++;
        NC.attack_blocks += open_blocks;
        if (open_blocks > NC.attack_max) NC.attack_max = open_blocks;
        if (own < 0) A.garbled++;
    }
    if (own < 0) return;
    /* an attack that arrived whole: refused for its own reason */
    switch (A.own_kind[own]) {
    case K_FORGED:
    case K_TAGFLIP:
    case K_OTHER:
    case K_REFLECT: assert_int_equal(a->bad_tag, bad0 + 1); break;
    case K_TAGCUT:
        if (len >= MSG_MIN) assert_int_equal(a->bad_tag, bad0 + 1);
        else assert_int_equal(a->malformed, mal0 + 1);
        break;
    case K_PLAIN:
    case K_JUNK: assert_int_equal(a->malformed, mal0 + 1); break;
    case K_NOISE: assert_int_equal(a->crc, crc0 + 1); break;
    default: break; /* a replay of a recording: whatever it was (the client's are STALE above) */
    }
}

static void ext_on_frame(void *u, const qs_can_frame *f, uint64_t now)
{
    (void)u, (void)now;
    node_call(f);
}
static void ext_poll(void *u, uint64_t now)
{
    (void)u, (void)now;
    node_call(NULL);
}
static uint64_t ext_deadline(void *u) { return qs_node_deadline((const qs_node *)u); }

/* (Re)start the node from the stored floor: a power cut keeps only the store (and the panel's
 * executor, which each frame's CLEAR repaints whole). */
static uint64_t TOT_ACCEPTED, TOT_REFUSED; /* the node's own counters, summed over its restarts */
static bool N_STARTED;

static void node_start(uint64_t floor)
{
    if (N_STARTED) {
        TOT_ACCEPTED += N.node.proto.auth.accepted;
        TOT_REFUSED += refusals(&N.node.proto.auth);
    }
    N_STARTED = true;
    N.cfg.proto.auth_floor = floor;
    assert_int_equal(qs_node_init(&N.node, &N.cfg), QS_OK);
}

/* ---- the bus ------------------------------------------------------------------------------------ */

/* One step: maybe an attack starts, every frame on the bus is delivered, every end polled; time
 * jumps to the next deadline (at most `limit`) when the bus is quiet. */
static void tick(double p_attack, uint64_t limit)
{
    if (chance(p_attack)) (void)inject(-1);
    pair_step(&P);
    (void)qs_isotp_poll(&A.link, P.now);
    for (int i = 0; i < 2; i++) (void)qs_isotp_poll(&A.snif[i], P.now);
    if (!pair_quiet(&P)) return;
    uint64_t next = limit;
    for (int i = 0; i < 2; i++) {
        uint64_t d = deadline_end(&P, i);
        if (d < next) next = d;
    }
    uint64_t d = qs_isotp_deadline(&A.link);
    if (d < next) next = d;
    P.now = next > P.now ? next : P.now + 1;
}

/* Run until the bus is quiet and the attacker's message is out. */
static void settle(void)
{
    for (long i = 0; i < 200000; i++) {
        if (pair_quiet(&P) && qs_isotp_tx_idle(&A.link) && deadline_end(&P, 0) == UINT64_MAX &&
            deadline_end(&P, 1) == UINT64_MAX &&
            !qs_isotp_rx_busy(&N.node.link))
            return;
        tick(0, P.now + 100000);
    }
    fail_msg("the bus did not settle");
}

/* One transmission of the records (a new freshness value), then wait for a verified answer
 * or the timeout. */
static void transmit(const uint8_t *rec, size_t rl, double p_attack)
{
    if (n_sent == sent_cap) {
        sent_cap = sent_cap ? 2 * sent_cap : 4096;
        SENT = realloc(SENT, (size_t)sent_cap * sizeof *SENT);
        assert_non_null(SENT);
    }
    sent_msg *s = &SENT[n_sent];
    size_t n;
    C.fresh++;
    assert_int_equal(qs_auth_seal(&C.cfg, QS_AUTH_REQUEST, C.fresh, s->b, sizeof s->b, rec, rl, &n), QS_OK);
    s->f = C.fresh;
    s->len = (uint16_t)n;
    s->accepted = false;
    n_sent++;
    if (!qs_isotp_tx_idle(&P.l[0])) qs_isotp_reset(&P.l[0]);
    assert_int_equal(qs_isotp_send(&P.l[0], s->b, n), QS_OK);
    C.got = false;
    const uint64_t end = P.now + REPLY_TMO_US;
    while (!C.got && P.now < end) tick(p_attack, end);
    if (!C.got) C.timeouts++;
}

/* ---- the run ----------------------------------------------------------------------------------- */

static qs_cmd tri_cmd(int x0, int y0, int x1, int y1, int x2, int y2, uint8_t r)
{
    qs_cmd c;
    memset(&c, 0, sizeof c);
    c.type = QS_CMD_TRI;
    int xy[6] = {x0, y0, x1, y1, x2, y2};
    for (int v = 0; v < 3; v++) {
        c.u.tri[v].p.x_q4 = xy[2 * v] * 16;
        c.u.tri[v].p.y_q4 = xy[2 * v + 1] * 16;
        c.u.tri[v].rgb[0] = r, c.u.tri[v].rgb[1] = (uint8_t)(r + 60 * v), c.u.tri[v].rgb[2] = 9;
    }
    return c;
}

enum { PH_RANDOM, PH_FLOOD, PH_RESTART, PH_COUNT };
static const char *const PHASE_NAME[PH_COUNT] = {"random", "flood", "restart"};

typedef struct {
    long frames, sends, max_sends, frame_restarts, node_restarts, replayed;
} phase_stats;

/* The records of a frame's message j (seq from *seq). */
static size_t frame_records(uint8_t *out, uint8_t *seq, int j, uint16_t id, const qs_cmd *c, uint8_t *first,
                            uint8_t *nrec)
{
    uint8_t buf[256];
    qs_proto_writer w;
    *first = *seq;
    assert_int_equal(qs_proto_writer_init(&w, buf, sizeof buf, *seq), QS_OK);
    if (j == 0) {
        assert_int_equal(qs_proto_put_reset(&w, 0), QS_OK); /* the sequence only */
        assert_int_equal(qs_proto_put_frame(&w, id), QS_OK);
        assert_int_equal(qs_proto_put_cmd(&w, &c[0]), QS_OK);
    } else {
        assert_int_equal(qs_proto_put_cmd(&w, &c[2 * j - 1]), QS_OK);
        assert_int_equal(qs_proto_put_cmd(&w, &c[2 * j]), QS_OK);
        if (j == 2) assert_int_equal(qs_proto_put_present(&w, id, 3), QS_OK);
    }
    *nrec = (uint8_t)w.n_records;
    *seq = w.seq;
    const size_t n = qs_proto_writer_finish(&w) - QS_PROTO_MSG_MIN; /* the records alone */
    memcpy(out, buf + 1, n);
    return n;
}

/* Restart the node from its store with the bus quiet, then replay every recording: all of
 * them refused, nothing changed (node_call checks each; here the totals). */
static void restart_and_replay(phase_stats *ps)
{
    settle();
    const uint64_t floor_before = qs_auth_floor(&N.node.proto.auth);
    assert_true(N.nv >= floor_before); /* the store covers every accepted message */
    const uint64_t stored = N.nv;
    node_start(stored);
    ps->node_restarts++;
    const uint64_t acc0 = NC.accepted, ref0 = NC.refused, cref0 = NC.client_refused;
    const int pres0 = NC.presents_now;
    NC.replaying = true;
    const int n = A.n_rec;
    for (int i = 0; i < n; i++) {
        inject_bytes(A.rec[i].b, A.rec[i].len);
        settle();
    }
    NC.replaying = false;
    assert_true(NC.accepted == acc0);
    assert_int_equal(NC.presents_now, pres0);
    assert_true(NC.refused - ref0 == (uint64_t)n); /* each arrives whole on the quiet bus */
    assert_true(NC.client_refused - cref0 > 0);     /* the client's among them, all STALE */
    assert_true(qs_auth_floor(&N.node.proto.auth) == stored);
    ps->replayed += n;
}

static void run_link(bool fd, int frames)
{
    /* the rig */
    memset(&A.own, 0, sizeof A.own);
    A.n_own = A.n_rec = A.n_replies = 0;
    A.garbled = 0;
    A.latest = -1;
    memset(A.injected, 0, sizeof A.injected);
    memset(A.reached, 0, sizeof A.reached);
    n_sent = 0;
    n_handled = 0;
    TOT_ACCEPTED = TOT_REFUSED = 0;
    N_STARTED = false;
    memset(&NC, 0, sizeof NC);
    {
        qs_cmac_key *k = &g_key;
        memset(&C, 0, sizeof C);
        C.cfg.key = k, C.cfg.node_id = NODE_ID, C.cfg.tag_len = TAG, C.cfg.reserve = RESERVE;
    }
    memset(&N.ex, 0, sizeof N.ex);
    exec_setup(&N.ex, N.fb);
    N.nv = 0, N.nv_writes = 0;
    N.acfg = C.cfg;
    N.acfg.store = nv_store, N.acfg.user = NULL;

    qs_isotp_cfg cc, nc;
    qs_proto_isotp_cfg(&cc, NODE_ID, false);
    qs_proto_isotp_cfg(&nc, NODE_ID, true);
    cc.n_bs_us = cc.n_cr_us = nc.n_bs_us = nc.n_cr_us = 5000;
    cc.fd = nc.fd = fd;
    cc.tx_dl = nc.tx_dl = fd ? 64 : 8;
    static uint8_t crx[512];
    assert_int_equal(pair_init(&P, &cc, &nc, crx, sizeof crx, N.rx, sizeof N.rx), 0);
    N.can.ctx = NULL, N.can.send = node_can_send, N.can.recv = NULL;
    memset(&N.cfg, 0, sizeof N.cfg);
    N.cfg.proto.ex = &N.ex;
    N.cfg.proto.present = present_cb;
    N.cfg.proto.auth = &N.acfg;
    N.cfg.can = &N.can;
    N.cfg.isotp = nc;
    N.cfg.node_id = NODE_ID;
    N.cfg.rx_buf = N.rx;
    N.cfg.rx_bytes = sizeof N.rx;
    node_start(0);
    static ext_end x;
    x.on_frame = ext_on_frame, x.poll = ext_poll, x.deadline = ext_deadline, x.u = &N.node;
    P.ext[1] = &x;
    P.on_event = client_event;
    P.fault = tap;
    A.can.ctx = &P.b[0], A.can.send = bus_send, A.can.recv = NULL;
    A.sink.ctx = NULL, A.sink.send = sink_send, A.sink.recv = NULL;
    for (int i = 0; i < 2; i++) {
        qs_isotp_cfg s;
        qs_isotp_cfg_default(&s, 0x7F0u + (uint32_t)i, i ? RESP_ID : REQ_ID);
        s.n_cr_us = 5000;
        assert_int_equal(qs_isotp_init(&A.snif[i], &s, &A.sink, A.snif_rx[i], sizeof A.snif_rx[i]), QS_OK);
    }
    attacker_link(fd);

    static qs_exec ref;
    static uint8_t rfb[FB_BYTES];
    exec_setup(&ref, rfb);
    uint8_t seq = 0;
    int id = 0;
    phase_stats ps[PH_COUNT];
    memset(ps, 0, sizeof ps);
    for (int ph = 0; ph < PH_COUNT; ph++) {
        const double p_wait = ph == PH_FLOOD ? 0.5 : 0.1; /* per step while the client waits */
        const int stride = frames / 4 > 0 ? frames / 4 : 1;
        for (int k = 0; k < frames; k++) {
            id++;
            qs_cmd c[5];
            memset(c, 0, sizeof c);
            c[0].type = QS_CMD_CLEAR, c[0].u.rgb[0] = (uint8_t)id, c[0].u.rgb[1] = (uint8_t)(id * 7), c[0].u.rgb[2] = 40;
            for (int i = 1; i < 5; i++) {
                int x0 = (int)(rnd() % W), y0 = (int)(rnd() % H);
                c[i] = tri_cmd(x0, y0, (x0 + 30) % W, y0, x0, (y0 + 25) % H, (uint8_t)(id + i));
            }
            for (int i = 0; i < 5; i++) assert_int_equal(qs_exec_apply(&ref, &c[i]), QS_OK);
            memcpy(NC.want, rfb, FB_BYTES);
            NC.frame_id = id;
            NC.presents_now = 0;
            const int restart_at = ph == PH_RESTART && k % stride == 0 ? (int)(rnd() % 3) : -1;
            long sends = 0;
            bool done = false;
            while (!done) {
                uint8_t rec[3][128];
                size_t rl[3];
                uint8_t first[3], nrec[3];
                for (int j = 0; j < 3; j++) rl[j] = frame_records(rec[j], &seq, j, (uint16_t)id, c, &first[j], &nrec[j]);
                bool again = false;
                for (int j = 0; j < 3 && !again;) {
                    if (j == restart_at && ps[ph].node_restarts < (k / stride) + 1) restart_and_replay(&ps[ph]);
                    if (ph == PH_FLOOD) { /* a burst of back-to-back attacks first */
                        const int burst = 5 + (int)(rnd() % 30);
                        for (int b = 0; b < burst; b++) {
                            settle();
                            (void)inject(-1);
                        }
                    }
                    C.cur_first = n_sent;
                    bool acked = false;
                    do { /* resend until a verified answer says what happened */
                        if (++sends > MAX_SENDS) fail_msg("%s link, %s phase: frame %d not done after %d sends",
                                                          fd ? "CAN FD" : "classic", PHASE_NAME[ph], id, MAX_SENDS);
                        transmit(rec[j], rl[j], p_wait);
                        if (!C.got || C.refusal) continue; /* timeout, or STALE/AUTH: resynchronised */
                        if (C.has_ack) {
                            if (C.ack_first != first[j] || C.ack_n != nrec[j])
                                fail_msg("an ACK of seq %u + %u for the message of seq %u + %u", C.ack_first, C.ack_n,
                                         first[j], nrec[j]);
                            acked = true;
                        }
                        else if (C.has_error && C.error.u.error.reason == QS_PROTO_R_SEQ_DUP &&
                                 C.error.u.error.next_seq == (uint8_t)(first[j] + nrec[j]))
                            acked = true; /* an earlier copy was applied, its reply not seen */
                        else if (C.has_error) {
                            const uint8_t why = C.error.u.error.reason;
                            if (why != QS_PROTO_R_NO_FRAME && why != QS_PROTO_R_FRAME_ID &&
                                why != QS_PROTO_R_FRAME_COUNT && why != QS_PROTO_R_SEQ_GAP)
                                fail_msg("unexpected refusal of the client's message: %s", qs_proto_reason_name(why));
                            again = true; /* the node lost the frame (a restart): from its start */
                        } else {
                            fail_msg("a verified reply without ACK or ERROR");
                        }
                    } while (!acked && !again);
                    if (acked) {
                        if (j == 2) done = true;
                        j++;
                    }
                }
                if (again) ps[ph].frame_restarts++;
            }
            assert_int_equal(NC.presents_now, 1); /* exactly once, equal to the local rendering */
            ps[ph].frames++;
            ps[ph].sends += sends;
            if (sends > ps[ph].max_sends) ps[ph].max_sends = sends;
        }
    }
    settle();
    /* every message accounted for: the node's own counters against the per-call classification */
    assert_true(TOT_ACCEPTED + N.node.proto.auth.accepted == NC.accepted);
    assert_true(TOT_REFUSED + refusals(&N.node.proto.auth) == NC.refused);
    assert_true(NC.accepted >= (uint64_t)(3 * PH_COUNT * frames)); /* every message of every frame */
    for (int k = 0; k < K_COUNT; k++)
        if (A.reached[k] == 0) fail_msg("no %s attack reached the node whole", KIND_NAME[k]);
    assert_true(ps[PH_RESTART].node_restarts >= 1 && ps[PH_RESTART].replayed > 0);
    char kinds[256];
    size_t kl = 0;
    for (int k = 0; k < K_COUNT; k++)
        kl += (size_t)snprintf(kinds + kl, sizeof kinds - kl, "%s%s %ld/%ld", k ? " " : "", KIND_NAME[k], A.reached[k],
                               A.injected[k]);
    print_message("auth bus %s: %d frames (random/flood/restart phases), each presented once; client sends "
                  "%ld/%ld/%ld (max %ld/%ld/%ld per frame), %ld frame restarts, %ld timeouts, %ld verified replies, "
                  "%ld ignored, %ld floor resyncs; node accepted %llu (all the client's), refused %llu (%llu client "
                  "copies, all STALE; %ld attacks, %ld garbled by interleaving); %ld node restarts, %ld recordings "
                  "replayed after them; attacks whole/injected: %s; AES blocks per refused attack mean %.2f max %lu; "
                  "%u store writes\n",
                  fd ? "CAN FD" : "classic", PH_COUNT * frames, ps[0].sends, ps[1].sends, ps[2].sends, ps[0].max_sends,
                  ps[1].max_sends, ps[2].max_sends, ps[0].frame_restarts + ps[1].frame_restarts + ps[2].frame_restarts,
                  C.timeouts, C.verified, C.unverified, C.resyncs, (unsigned long long)NC.accepted,
                  (unsigned long long)NC.refused, (unsigned long long)NC.client_refused, NC.attacks, A.garbled,
                  ps[PH_RESTART].node_restarts, ps[PH_RESTART].replayed, kinds,
                  NC.attacks ? (double)NC.attack_blocks / (double)NC.attacks : 0.0, NC.attack_max, N.nv_writes);
    pair_free(&P);
}

static int soak_frames(void)
{
    const char *env = getenv("QS_SOAK_FRAMES");
    return env && atoi(env) > 0 ? atoi(env) : 150;
}

static void test_bus_classic(void **state)
{
    (void)state;
    run_link(false, soak_frames());
}

static void test_bus_fd(void **state)
{
    (void)state;
    run_link(true, soak_frames());
}

int main(void)
{
    static const uint8_t k1[16] = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                                   0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};
    if (qs_cmac_key_init(&g_key, k1) != QS_OK) return 1;
    A.rec = calloc(REC_MAX, sizeof *A.rec);
    if (!A.rec) return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bus_classic),
        cmocka_unit_test(test_bus_fd),
    };
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    free(A.rec);
    free(SENT);
    return rc;
}
