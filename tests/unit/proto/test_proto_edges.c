/* SPDX-License-Identifier: MIT */
/* tests/unit/proto/test_proto_edges.c - the CAN side at the edges of its contracts, black box:
 * qs_isotp_init's every configuration check, send/on_frame/poll with NULLs and frames that are
 * not this link's, a single frame larger than the receive buffer, a sender blocked by a full
 * CAN queue (deadline 0 until it gets room); qs_proto_isotp_cfg / qs_node_* arguments and the
 * node's deadline with a reply waiting; qs_proto_node_handle / take_reply / transport_error
 * arguments, MESH_DATA past the announced size and a repeated range, the render time without a
 * clock and beyond 2^32 us, the ACK count and the frame's message count saturating. The
 * protocol's behaviour end to end is in test_proto.c and test_node.c. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdlib.h>
#include <string.h>

#include "qshade/proto.h"

/* ---- a CAN queue that can be full ------------------------------------------------------------- */
typedef struct {
    qs_can_frame q[64];
    int n;
    bool full;
} canq;

static qs_err can_send(void *ctx, const qs_can_frame *f)
{
    canq *c = ctx;
    if (c->full || c->n == 64) return QS_ENOSPC;
    c->q[c->n++] = *f;
    return QS_OK;
}

static qs_can_frame frame_of(uint32_t id, uint8_t flags, uint8_t len, const uint8_t *d)
{
    qs_can_frame f;
    memset(&f, 0, sizeof f);
    f.id = id, f.flags = flags, f.len = len;
    if (len) memcpy(f.data, d, len <= 64 ? len : 64);
    return f;
}

static void test_isotp_config(void **state)
{
    (void)state;
    canq c = {.n = 0};
    qs_hal_can can = {&c, can_send, NULL}, nosend = {&c, NULL, NULL};
    uint8_t rx[64];
    qs_isotp l;
    qs_isotp_cfg good, k;
    qs_isotp_cfg_default(&good, 0x700, 0x701);
    assert_int_equal(qs_isotp_init(&l, &good, &can, rx, sizeof rx), QS_OK);
    assert_int_equal(qs_isotp_init(NULL, &good, &can, rx, sizeof rx), QS_EINVAL);
    assert_int_equal(qs_isotp_init(&l, NULL, &can, rx, sizeof rx), QS_EINVAL);
    assert_int_equal(qs_isotp_init(&l, &good, NULL, rx, sizeof rx), QS_EINVAL);
    assert_int_equal(qs_isotp_init(&l, &good, &nosend, rx, sizeof rx), QS_EINVAL);
    assert_int_equal(qs_isotp_init(&l, &good, &can, NULL, sizeof rx), QS_EINVAL);
    assert_int_equal(qs_isotp_init(&l, &good, &can, rx, 0), QS_EINVAL);
    /* IDs: 11 bits unless ext_id; different */
    k = good, k.rx_id = 0x800;
    assert_int_equal(qs_isotp_init(&l, &k, &can, rx, sizeof rx), QS_ERANGE);
    k.ext_id = true;
    assert_int_equal(qs_isotp_init(&l, &k, &can, rx, sizeof rx), QS_OK);
    k.tx_id = 0x20000000u;
    assert_int_equal(qs_isotp_init(&l, &k, &can, rx, sizeof rx), QS_ERANGE);
    k = good, k.rx_id = k.tx_id;
    assert_int_equal(qs_isotp_init(&l, &k, &can, rx, sizeof rx), QS_EINVAL);
    /* TX_DL: 8 for classic; 8..64 and a CAN FD length for FD */
    const struct { bool fd; uint8_t dl; qs_err want; } dl[] = {
        {false, 8, QS_OK},     {false, 12, QS_EINVAL}, {false, 7, QS_EINVAL}, {true, 7, QS_EINVAL},
        {true, 8, QS_OK},      {true, 10, QS_EINVAL},  {true, 12, QS_OK},     {true, 64, QS_OK},
        {true, 65, QS_EINVAL}, {true, 72, QS_EINVAL},  {true, 255, QS_EINVAL},
    };
    for (size_t i = 0; i < sizeof dl / sizeof *dl; i++) {
        k = good, k.fd = dl[i].fd, k.tx_dl = dl[i].dl;
        assert_int_equal(qs_isotp_init(&l, &k, &can, rx, sizeof rx), dl[i].want);
    }
    /* STmin codes: 0x00-0x7F, 0xF1-0xF9 */
    for (int s = 0; s < 256; s++) {
        k = good, k.stmin = (uint8_t)s;
        bool ok = s <= 0x7F || (s >= 0xF1 && s <= 0xF9);
        assert_int_equal(qs_isotp_init(&l, &k, &can, rx, sizeof rx), ok ? QS_OK : QS_EINVAL);
    }
    /* a burst of at least one frame, every timeout nonzero */
    k = good, k.tx_burst = 0;
    assert_int_equal(qs_isotp_init(&l, &k, &can, rx, sizeof rx), QS_EINVAL);
    k = good, k.n_as_us = 0;
    assert_int_equal(qs_isotp_init(&l, &k, &can, rx, sizeof rx), QS_EINVAL);
    k = good, k.n_bs_us = 0;
    assert_int_equal(qs_isotp_init(&l, &k, &can, rx, sizeof rx), QS_EINVAL);
    k = good, k.n_cr_us = 0;
    assert_int_equal(qs_isotp_init(&l, &k, &can, rx, sizeof rx), QS_EINVAL);
}

static void test_isotp_calls(void **state)
{
    (void)state;
    canq c = {.n = 0};
    qs_hal_can can = {&c, can_send, NULL};
    uint8_t rx[4];
    qs_isotp l;
    qs_isotp_cfg cfg;
    qs_isotp_cfg_default(&cfg, 0x700, 0x701);
    assert_int_equal(qs_isotp_init(&l, &cfg, &can, rx, sizeof rx), QS_OK);
    const uint8_t data[20] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20};
    assert_int_equal(qs_isotp_send(NULL, data, 1), QS_EINVAL);
    assert_int_equal(qs_isotp_send(&l, NULL, 1), QS_EINVAL);
    assert_int_equal(qs_isotp_send(&l, data, 0), QS_ERANGE);
    qs_isotp_ev ev = qs_isotp_poll(NULL, 0);
    assert_int_equal(ev.flags, 0);
    /* frames that are not this link's: nothing at all (not even "ignored") */
    const uint8_t sf[8] = {0x03, 9, 9, 9};
    qs_can_frame f = frame_of(0x701, 0, 4, sf);
    ev = qs_isotp_on_frame(NULL, &f, 0);
    assert_int_equal(ev.flags, 0);
    ev = qs_isotp_on_frame(&l, NULL, 0);
    assert_int_equal(ev.flags, 0);
    f = frame_of(0x702, 0, 4, sf);
    assert_int_equal(qs_isotp_on_frame(&l, &f, 0).flags, 0);
    f = frame_of(0x701, QS_CAN_FLAG_EXT, 4, sf);
    assert_int_equal(qs_isotp_on_frame(&l, &f, 0).flags, 0);
    f = frame_of(0x701, QS_CAN_FLAG_ERR, 4, sf);
    assert_int_equal(qs_isotp_on_frame(&l, &f, 0).flags, 0);
    /* bad lengths: 0, a classic frame of 9, an FD frame of a length CAN FD does not have */
    const uint8_t lens[3] = {0, 9, 65};
    const uint8_t fl[3] = {0, 0, QS_CAN_FLAG_FD};
    uint8_t sf64[64] = {0x03, 9, 9, 9};
    for (int i = 0; i < 3; i++) {
        f = frame_of(0x701, fl[i], lens[i], sf64);
        ev = qs_isotp_on_frame(&l, &f, 0);
        assert_int_equal(ev.flags, QS_ISOTP_EV_IGNORED);
        assert_int_equal(ev.ignored, QS_ISOTP_R_DLC);
    }
    /* a single frame of 3 bytes fits the 4-byte buffer, one of 5 does not */
    f = frame_of(0x701, 0, 4, sf);
    ev = qs_isotp_on_frame(&l, &f, 0);
    assert_int_equal(ev.flags, QS_ISOTP_EV_RX_DONE);
    assert_int_equal(ev.rx_len, 3);
    const uint8_t sf5[8] = {0x05, 1, 2, 3, 4, 5};
    f = frame_of(0x701, 0, 6, sf5);
    ev = qs_isotp_on_frame(&l, &f, 0);
    assert_int_equal(ev.flags, QS_ISOTP_EV_IGNORED);
    assert_int_equal(ev.ignored, QS_ISOTP_R_OVERFLOW);
    assert_false(qs_isotp_rx_busy(&l));

    /* a sender blocked by a full queue: deadline 0 (poll now) until the queue takes the CF */
    assert_int_equal(qs_isotp_send(&l, data, sizeof data), QS_OK);
    assert_int_equal(qs_isotp_send(&l, data, sizeof data), QS_EPROTO); /* one at a time */
    ev = qs_isotp_poll(&l, 100);
    assert_int_equal(c.n, 1); /* FF */
    assert_int_equal(c.q[0].data[0], 0x10);
    assert_int_equal(c.q[0].data[1], sizeof data);
    const uint8_t fc[3] = {0x30, 0, 0}; /* CTS, no further FC, no gap */
    c.full = true;
    f = frame_of(0x701, 0, 3, fc);
    ev = qs_isotp_on_frame(&l, &f, 200);
    ev = qs_isotp_poll(&l, 200);
    assert_int_equal(c.n, 1);
    assert_false(qs_isotp_tx_idle(&l));
    assert_int_equal(qs_isotp_deadline(&l), 0);
    c.full = false;
    ev = qs_isotp_poll(&l, 300);
    assert_true(ev.flags & QS_ISOTP_EV_TX_DONE);
    assert_int_equal(c.n, 3); /* FF (6 bytes), CF (7), CF (7) */
    assert_int_equal(c.q[1].data[0], 0x21);
    assert_int_equal(c.q[2].data[0], 0x22);
    assert_true(qs_isotp_tx_idle(&l));
    assert_int_equal(qs_isotp_deadline(&l), UINT64_MAX);
}

/* ---- the node ---------------------------------------------------------------------------------- */
#define FB (320 * 240 * 3)
static uint8_t fbuf[FB];
static uint16_t slot_buf[128]; /* 2-byte aligned */

static qs_exec ex;
static qs_proto_slot_mem mem[1];

static void exec_start(void)
{
    assert_int_equal(qs_exec_init(&ex, fbuf, sizeof fbuf, 0, 0), QS_OK);
    mem[0].buf = (uint8_t *)slot_buf, mem[0].cap = sizeof slot_buf;
}

static void test_node_arguments(void **state)
{
    (void)state;
    exec_start();
    qs_isotp_cfg ic;
    assert_int_equal(qs_proto_isotp_cfg(NULL, 1, true), QS_EINVAL);
    assert_int_equal(qs_proto_isotp_cfg(&ic, 0, true), QS_ERANGE);
    assert_int_equal(qs_proto_isotp_cfg(&ic, QS_PROTO_NODE_MAX + 1, true), QS_ERANGE);
    assert_int_equal(qs_proto_isotp_cfg(&ic, QS_PROTO_NODE_MAX, false), QS_OK);
    assert_int_equal(ic.tx_id, QS_PROTO_ID_REQ(QS_PROTO_NODE_MAX));
    canq c = {.n = 0};
    qs_hal_can can = {&c, can_send, NULL};
    static uint8_t rx[256];
    qs_node_cfg cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.proto = (qs_proto_node_cfg){&ex, mem, 1, NULL, NULL, NULL, NULL, 0};
    cfg.can = &can;
    assert_int_equal(qs_proto_isotp_cfg(&cfg.isotp, 5, true), QS_OK);
    cfg.node_id = 5, cfg.rx_buf = rx, cfg.rx_bytes = sizeof rx;
    static qs_node n;
    assert_int_equal(qs_node_init(NULL, &cfg), QS_EINVAL);
    assert_int_equal(qs_node_init(&n, NULL), QS_EINVAL);
    qs_node_cfg k = cfg;
    k.node_id = 0;
    assert_int_equal(qs_node_init(&n, &k), QS_ERANGE);
    k = cfg, k.proto.ex = NULL; /* the protocol node's own check */
    assert_int_equal(qs_node_init(&n, &k), QS_EINVAL);
    k = cfg, k.can = NULL; /* the link's */
    assert_int_equal(qs_node_init(&n, &k), QS_EINVAL);
    assert_int_equal(qs_node_init(&n, &cfg), QS_OK);
    /* NULLs do nothing */
    qs_can_frame f = frame_of(QS_PROTO_ID_REQ(5), 0, 1, (const uint8_t[]){0});
    qs_node_on_frame(NULL, &f, 0);
    qs_node_on_frame(&n, NULL, 0);
    qs_node_poll(NULL, 0);
    assert_int_equal(qs_node_deadline(NULL), UINT64_MAX);
    assert_int_equal(c.n, 0);
    /* a reply waiting with the link idle: poll now; polling sends it */
    assert_int_equal(qs_node_deadline(&n), UINT64_MAX);
    uint8_t m[64];
    qs_proto_writer w;
    assert_int_equal(qs_proto_writer_init(&w, m, sizeof m, 0), QS_OK);
    assert_int_equal(qs_proto_put_stats(&w, 0), QS_OK);
    assert_int_equal(qs_proto_node_handle(&n.proto, m, qs_proto_writer_finish(&w)), QS_OK);
    assert_int_equal(qs_node_deadline(&n), 0);
    qs_node_poll(&n, 10);
    assert_true(c.n >= 1);
    assert_int_equal(c.q[0].id, QS_PROTO_ID_RESP(5));
    assert_int_equal(n.proto.reply_len, 0);
}

/* ---- qs_proto_node ------------------------------------------------------------------------------ */
static uint64_t clock_us;
static uint64_t jump_clock(void *ctx)
{
    (void)ctx;
    uint64_t t = clock_us;
    clock_us += (uint64_t)1 << 33; /* each reading 2^33 us later */
    return t;
}

static size_t one_rec_msg(uint8_t *m, size_t cap, uint8_t seq, uint8_t type, const uint8_t *p, size_t n)
{
    qs_proto_writer w;
    assert_int_equal(qs_proto_writer_init(&w, m, cap, seq), QS_OK);
    assert_int_equal(qs_proto_put_raw(&w, type, p, n), QS_OK);
    return qs_proto_writer_finish(&w);
}

static uint8_t last_reason(qs_proto_node *pn)
{
    uint8_t b[QS_CFG_PROTO_REPLY_MAX];
    size_t n = qs_proto_node_take_reply(pn, b, sizeof b);
    assert_true(n > 0);
    qs_proto_reader rd;
    assert_int_equal(qs_proto_reader_init(&rd, b, n, NULL), QS_OK);
    qs_proto_rec rec;
    bool got;
    uint8_t why = 0xFF;
    while (qs_proto_read(&rd, &rec, &got) == QS_OK && got) {
        qs_proto_reply r;
        assert_int_equal(qs_proto_decode_reply(&rec, &r), QS_OK);
        why = r.type == QS_PROTO_ERROR ? r.u.error.reason : QS_PROTO_R_NONE;
    }
    return why;
}

static void test_node_handle_edges(void **state)
{
    (void)state;
    exec_start();
    static qs_proto_node pn;
    qs_hal_time t = {NULL, NULL, NULL}; /* a clock without now_us: render time 0 */
    qs_proto_node_cfg c = {&ex, mem, 1, NULL, NULL, &t, NULL, 0};
    assert_int_equal(qs_proto_node_init(&pn, &c), QS_OK);
    uint8_t m[300];
    assert_int_equal(qs_proto_node_handle(NULL, m, 9), QS_EINVAL);
    assert_int_equal(qs_proto_node_handle(&pn, NULL, 9), QS_EINVAL);
    assert_int_equal(qs_proto_node_handle(&pn, NULL, 0), QS_EPROTO); /* empty: refused, replied */
    assert_int_equal(last_reason(&pn), QS_PROTO_R_VERSION);
    qs_proto_node_transport_error(NULL, QS_ISOTP_R_WRONG_SN);
    uint8_t out[QS_CFG_PROTO_REPLY_MAX];
    assert_int_equal(qs_proto_node_take_reply(NULL, out, sizeof out), 0);
    assert_int_equal(qs_proto_node_take_reply(&pn, out, sizeof out), 0); /* nothing pending */
    /* a reply that does not fit stays */
    size_t len = one_rec_msg(m, sizeof m, 0, QS_PROTO_FRAME, (const uint8_t[]){1, 0}, 2);
    assert_int_equal(qs_proto_node_handle(&pn, m, len), QS_OK);
    assert_int_equal(pn.stats.render_us_last, 0);
    assert_int_equal(qs_proto_node_take_reply(&pn, NULL, sizeof out), 0);
    assert_int_equal(qs_proto_node_take_reply(&pn, out, 1 + 3 + 3 + 4 - 1), 0);
    assert_int_equal(qs_proto_node_take_reply(&pn, out, 1 + 3 + 3 + 4), 1 + 3 + 3 + 4);

    /* MESH_DATA: past the announced size though not past the bytes received: a gap error;
     * a range sent again: accepted, the count received unchanged */
    uint8_t begin[9] = {0, 24, 0, 0, 0, 0, 0, 0, 0};
    len = one_rec_msg(m, sizeof m, 1, QS_PROTO_MESH_BEGIN, begin, 9);
    assert_int_equal(qs_proto_node_handle(&pn, m, len), QS_OK);
    (void)last_reason(&pn);
    uint8_t data[5 + 20] = {0, 0, 0, 0, 0};
    len = one_rec_msg(m, sizeof m, 2, QS_PROTO_MESH_DATA, data, 5 + 20);
    assert_int_equal(qs_proto_node_handle(&pn, m, len), QS_OK);
    (void)last_reason(&pn);
    assert_int_equal(pn.slot[0].received, 20);
    data[1] = 10; /* offset 10, 20 bytes: 30 > 24 */
    len = one_rec_msg(m, sizeof m, 3, QS_PROTO_MESH_DATA, data, 5 + 20);
    assert_int_equal(qs_proto_node_handle(&pn, m, len), QS_ERANGE);
    assert_int_equal(last_reason(&pn), QS_PROTO_R_MESH_GAP);
    data[1] = 4; /* offset 4, 10 bytes: already received */
    len = one_rec_msg(m, sizeof m, 3, QS_PROTO_MESH_DATA, data, 5 + 10);
    assert_int_equal(qs_proto_node_handle(&pn, m, len), QS_OK);
    (void)last_reason(&pn);
    assert_int_equal(pn.slot[0].received, 20);

    /* a clock that jumps 2^33 us between the two readings: the render time saturates */
    clock_us = 0;
    t.now_us = jump_clock;
    len = one_rec_msg(m, sizeof m, 4, QS_PROTO_STATS, (const uint8_t[]){0}, 1);
    assert_int_equal(qs_proto_node_handle(&pn, m, len), QS_OK);
    assert_int_equal(pn.stats.render_us_last, UINT32_MAX);
    assert_int_equal(pn.stats.render_us_max, UINT32_MAX);
    (void)last_reason(&pn);
}

static qs_err present_ok(void *user, const qs_fb *fb)
{
    (void)user, (void)fb;
    return QS_OK;
}

/* more than 65535 records in one message: the ACK says 65535; more than 65535 messages in a
 * frame: the count saturates (such a frame cannot be presented) */
static void test_node_saturation(void **state)
{
    (void)state;
    exec_start();
    static qs_proto_node pn;
    qs_proto_node_cfg c = {&ex, NULL, 0, present_ok, NULL, NULL, NULL, 0};
    assert_int_equal(qs_proto_node_init(&pn, &c), QS_OK);
    const size_t n_rec = 65537, cap = 1 + n_rec * 5 + 4;
    uint8_t *m = malloc(cap);
    assert_non_null(m);
    qs_proto_writer w;
    assert_int_equal(qs_proto_writer_init(&w, m, cap, 0), QS_OK);
    for (size_t i = 0; i < n_rec; i++) assert_int_equal(qs_proto_put_frame(&w, (uint16_t)i), QS_OK);
    size_t len = qs_proto_writer_finish(&w);
    assert_int_equal(len, cap);
    assert_int_equal(qs_proto_node_handle(&pn, m, len), QS_OK);
    uint8_t b[QS_CFG_PROTO_REPLY_MAX];
    size_t n = qs_proto_node_take_reply(&pn, b, sizeof b);
    qs_proto_reader rd;
    assert_int_equal(qs_proto_reader_init(&rd, b, n, NULL), QS_OK);
    qs_proto_rec rec;
    bool got;
    assert_int_equal(qs_proto_read(&rd, &rec, &got), QS_OK);
    qs_proto_reply r;
    assert_int_equal(qs_proto_decode_reply(&rec, &r), QS_OK);
    assert_int_equal(r.type, QS_PROTO_ACK);
    assert_int_equal(r.u.ack.n_records, 0xFFFF);
    free(m);
    assert_true(pn.frame.open);
    assert_int_equal(pn.frame.id, (uint16_t)(n_rec - 1));
    assert_int_equal(pn.frame.msgs, 1);
    /* 65535 more messages of the frame (METHOD: a drawing record), each acknowledged */
    uint8_t mm[16];
    uint8_t seq = (uint8_t)n_rec;
    for (uint32_t k = 0; k < 65536; k++) {
        len = one_rec_msg(mm, sizeof mm, seq++, QS_PROTO_METHOD, (const uint8_t[]){QS_METHOD_GOURAUD}, 1);
        assert_int_equal(qs_proto_node_handle(&pn, mm, len), QS_OK);
        pn.reply_len = 0; /* the ACKs are not read here */
    }
    assert_int_equal(pn.frame.msgs, UINT16_MAX);
    /* PRESENT would have to count 65537 messages: refused */
    len = one_rec_msg(mm, sizeof mm, seq, QS_PROTO_PRESENT, (const uint8_t[]){(uint8_t)(n_rec - 1), 0, 0xFF, 0xFF}, 4);
    assert_int_equal(qs_proto_node_handle(&pn, mm, len), QS_EPROTO);
    assert_int_equal(last_reason(&pn), QS_PROTO_R_FRAME_COUNT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_isotp_config),      cmocka_unit_test(test_isotp_calls),
        cmocka_unit_test(test_node_arguments),    cmocka_unit_test(test_node_handle_edges),
        cmocka_unit_test(test_node_saturation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
