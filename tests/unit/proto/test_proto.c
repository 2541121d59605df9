/* SPDX-License-Identifier: MIT */
/* tests/unit/proto/test_proto.c - qshade/proto.h and the executor's dry run (qs_exec_check):
 * codecs (every record type, limits, the documented hex example), the node's all-or-nothing
 * messages (a bad record anywhere refuses the whole message: state, pixels and mesh slots
 * unchanged), sequence numbers, mesh upload/draw, present/stats/reset, a property test (random
 * command lists sent as messages through ISO-TP to a qs_node equal the same commands run
 * locally, pixel for pixel, with the same refusals) and end-to-end fault injection (drop,
 * duplicate, reorder, corrupt, delay) with a retransmitting client: every fault reported,
 * never a partial draw, the final image equal to the local one. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/mesh.h"
#include "qshade/proto.h"
#include "isotp_harness.h"
#include "mesh.h"
#include "script.h"

#define W 64
#define H 48
#define FB_BYTES (W * H * 3)

static uint32_t rng = 777u;
static uint32_t rnd(void)
{
    rng ^= rng << 13, rng ^= rng >> 17, rng ^= rng << 5;
    return rng;
}
static int32_t rnd_range(int32_t lo, int32_t hi) { return lo + (int32_t)(rnd() % (uint32_t)(hi - lo + 1)); }

/* ---- a node without transport ----------------------------------------------------------------- */

#define SLOT_BYTES 8192
typedef struct {
    qs_exec ex;
    uint8_t fb[FB_BYTES];
    uint32_t scratch[4096]; /* 16 KB, 4-byte aligned: 372 vertices */
    uint16_t zbuf[W * H];
    uint16_t slot_buf[2][SLOT_BYTES / 2]; /* 2-byte aligned */
    qs_proto_slot_mem mem[2];
    qs_proto_node node;
    int presents;
    qs_err present_result;
    uint64_t clock;
    qs_hal_time time;
} rig;

static qs_err present_cb(void *user, const qs_fb *fb)
{
    rig *r = (rig *)user;
    assert_ptr_equal(fb, &r->ex.fb);
    r->presents++;
    return r->present_result;
}

static uint64_t clock_cb(void *ctx)
{
    rig *r = (rig *)ctx;
    return r->clock += 7; /* every reading 7 us later */
}

static void exec_setup(qs_exec *ex, uint8_t *fb, uint32_t *scratch, size_t scratch_bytes, uint16_t *zbuf)
{
    assert_int_equal(qs_exec_init(ex, fb, FB_BYTES, 0, 0), QS_ENOSPC); /* 320x240 won't fit */
    /* the default viewport does not fit the small buffer: start with a 64x48 frame */
    static uint8_t big[320 * 240 * 3];
    assert_int_equal(qs_exec_init(ex, big, sizeof big, 0, 0), QS_OK);
    qs_cmd c;
    c.type = QS_CMD_VIEWPORT;
    c.u.viewport.w = W, c.u.viewport.h = H;
    assert_int_equal(qs_exec_apply(ex, &c), QS_OK);
    ex->buf = fb, ex->buf_bytes = FB_BYTES; /* re-point at the small buffer */
    assert_int_equal(qs_exec_apply(ex, &c), QS_OK);
    assert_ptr_equal(ex->fb.pixels, fb);
    assert_int_equal(qs_exec_set_scene_mem(ex, scratch, scratch_bytes, zbuf, W * H), QS_OK);
}

static void rig_init(rig *r, bool with_present)
{
    memset(r, 0, sizeof *r);
    exec_setup(&r->ex, r->fb, r->scratch, sizeof r->scratch, r->zbuf);
    for (int i = 0; i < 2; i++) r->mem[i].buf = (uint8_t *)r->slot_buf[i], r->mem[i].cap = SLOT_BYTES;
    r->time.ctx = r;
    r->time.now_us = clock_cb;
    qs_proto_node_cfg cfg = {&r->ex, r->mem, 2, with_present ? present_cb : 0, r, &r->time, NULL, 0};
    assert_int_equal(qs_proto_node_init(&r->node, &cfg), QS_OK);
    r->node.frame.open = true; /* as after FRAME 0: drawing allowed (test_frames: the rules) */
}

/* Take the node's pending reply and decode it into out[] (max n); returns the count. */
static int take_replies(qs_proto_node *n, qs_proto_reply *out, int max)
{
    uint8_t buf[QS_CFG_PROTO_REPLY_MAX];
    size_t len = qs_proto_node_take_reply(n, buf, sizeof buf);
    if (len == 0) return 0;
    qs_proto_reader rd;
    uint8_t why;
    assert_int_equal(qs_proto_reader_init(&rd, buf, len, &why), QS_OK);
    qs_proto_rec rec;
    bool got;
    int k = 0;
    while (qs_proto_read(&rd, &rec, &got) == QS_OK && got) {
        assert_true(k < max);
        assert_int_equal(qs_proto_decode_reply(&rec, &out[k]), QS_OK);
        k++;
    }
    return k;
}

/* Build a message of cmds (seq from first_seq) into buf; returns its length. */
static size_t build(uint8_t *buf, size_t cap, uint8_t first_seq, const qs_cmd *c, int n)
{
    qs_proto_writer w;
    assert_int_equal(qs_proto_writer_init(&w, buf, cap, first_seq), QS_OK);
    for (int i = 0; i < n; i++) assert_int_equal(qs_proto_put_cmd(&w, &c[i]), QS_OK);
    return qs_proto_writer_finish(&w);
}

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

/* ---- codecs --------------------------------------------------------------------------------- */

static void random_cmd(qs_cmd *c, bool valid_only);

static void assert_cmd_equal(const qs_cmd *a, const qs_cmd *b)
{
    assert_int_equal(a->type, b->type);
    switch (a->type) {
    case QS_CMD_VIEWPORT:
        assert_int_equal(a->u.viewport.w, b->u.viewport.w);
        assert_int_equal(a->u.viewport.h, b->u.viewport.h);
        break;
    case QS_CMD_FORMAT: assert_int_equal(a->u.format, b->u.format); break;
    case QS_CMD_METHOD: assert_int_equal(a->u.method, b->u.method); break;
    case QS_CMD_CLEAR:
    case QS_CMD_COLOR: assert_memory_equal(a->u.rgb, b->u.rgb, 3); break;
    case QS_CMD_LIGHT:
    case QS_CMD_VIEW: assert_memory_equal(a->u.dir, b->u.dir, sizeof a->u.dir); break;
    case QS_CMD_MATERIAL:
        assert_int_equal(a->u.material.ka, b->u.material.ka);
        assert_int_equal(a->u.material.kd, b->u.material.kd);
        assert_int_equal(a->u.material.ks, b->u.material.ks);
        assert_int_equal(a->u.material.n, b->u.material.n);
        break;
    case QS_CMD_TRI:
        for (int v = 0; v < 3; v++) {
            assert_int_equal(a->u.tri[v].p.x_q4, b->u.tri[v].p.x_q4);
            assert_int_equal(a->u.tri[v].p.y_q4, b->u.tri[v].p.y_q4);
            assert_memory_equal(a->u.tri[v].rgb, b->u.tri[v].rgb, 3);
        }
        break;
    case QS_CMD_PTRI:
        for (int v = 0; v < 3; v++) {
            assert_int_equal(a->u.ptri[v].p.x_q4, b->u.ptri[v].p.x_q4);
            assert_int_equal(a->u.ptri[v].p.y_q4, b->u.ptri[v].p.y_q4);
            assert_memory_equal(a->u.ptri[v].n, b->u.ptri[v].n, sizeof a->u.ptri[v].n);
        }
        break;
    default: break;
    }
}

static void test_codec_roundtrip(void **state)
{
    (void)state;
    uint8_t buf[600];
    for (int iter = 0; iter < 20000; iter++) {
        qs_cmd c;
        random_cmd(&c, true);
        if (c.type == QS_CMD_RESET) continue;
        qs_proto_writer w;
        assert_int_equal(qs_proto_writer_init(&w, buf, sizeof buf, (uint8_t)iter), QS_OK);
        assert_int_equal(qs_proto_put_cmd(&w, &c), QS_OK);
        size_t len = qs_proto_writer_finish(&w);
        assert_int_equal(len, 1 + qs_proto_cmd_bytes(&c) + 4);
        qs_proto_reader rd;
        assert_int_equal(qs_proto_reader_init(&rd, buf, len, 0), QS_OK);
        qs_proto_rec rec;
        bool got;
        assert_int_equal(qs_proto_read(&rd, &rec, &got), QS_OK);
        assert_true(got);
        assert_int_equal(rec.seq, (uint8_t)iter);
        qs_proto_req q;
        uint8_t why;
        assert_int_equal(qs_proto_decode_req(&rec, &q, &why), QS_OK);
        assert_cmd_equal(&c, &q.u.cmd);
        assert_int_equal(qs_proto_read(&rd, &rec, &got), QS_OK);
        assert_false(got);
    }
    /* limits of the wire fields */
    qs_cmd c = tri_cmd(0, 0, 1, 1, 2, 0, 1);
    c.u.tri[0].p.x_q4 = QS_COORD_MAX_Q4;
    c.u.tri[1].p.y_q4 = -QS_COORD_MAX_Q4;
    size_t len = build(buf, sizeof buf, 0, &c, 1);
    qs_proto_reader rd;
    qs_proto_rec rec;
    bool got;
    qs_proto_req q;
    uint8_t why;
    qs_proto_reader_init(&rd, buf, len, 0);
    qs_proto_read(&rd, &rec, &got);
    assert_int_equal(qs_proto_decode_req(&rec, &q, &why), QS_OK);
    assert_cmd_equal(&c, &q.u.cmd);
    c.u.tri[2].p.x_q4 = 8388608; /* beyond i24: the writer refuses, nothing written */
    qs_proto_writer w;
    qs_proto_writer_init(&w, buf, sizeof buf, 0);
    assert_int_equal(qs_proto_put_cmd(&w, &c), QS_ERANGE);
    assert_int_equal(w.len, 1);
    c.u.tri[2].p.x_q4 = QS_COORD_MAX_Q4 + 1; /* representable, refused by the decoder */
    assert_int_equal(qs_proto_put_cmd(&w, &c), QS_OK);
    qs_cmd m = {.type = QS_CMD_MATERIAL};
    m.u.material.n = 65536;
    assert_int_equal(qs_proto_put_cmd(&w, &m), QS_ERANGE);
    m.type = QS_CMD_MESH;
    assert_int_equal(qs_proto_put_cmd(&w, &m), QS_EINVAL);
    m.type = QS_CMD_COUNT;
    assert_int_equal(qs_proto_put_cmd(&w, &m), QS_EINVAL);
    len = qs_proto_writer_finish(&w);
    assert_int_equal(qs_proto_writer_finish(&w), 0); /* finished */
    assert_int_equal(qs_proto_put_present(&w, 0, 1), QS_ENOSPC);
    qs_proto_reader_init(&rd, buf, len, 0);
    qs_proto_read(&rd, &rec, &got);
    assert_int_equal(qs_proto_decode_req(&rec, &q, &why), QS_ERANGE);
    assert_int_equal(why, QS_PROTO_R_RANGE);
    /* ENOSPC keeps room for the CRC and writes nothing */
    assert_int_equal(qs_proto_writer_init(&w, buf, 4, 0), QS_ENOSPC);
    qs_proto_writer_init(&w, buf, 1 + 30 + 4, 0);
    c = tri_cmd(0, 0, 1, 1, 2, 0, 1);
    assert_int_equal(qs_proto_put_cmd(&w, &c), QS_OK);
    assert_int_equal(qs_proto_put_present(&w, 0, 1), QS_ENOSPC);
    assert_int_equal(w.len, 31);
    /* reader: version, CRC, truncation */
    len = build(buf, sizeof buf, 0, &c, 1);
    assert_int_equal(qs_proto_reader_init(&rd, buf, 4, &why), QS_EPROTO);
    assert_int_equal(why, QS_PROTO_R_VERSION);
    buf[5] ^= 1;
    assert_int_equal(qs_proto_reader_init(&rd, buf, len, &why), QS_EPROTO);
    assert_int_equal(why, QS_PROTO_R_CRC);
    buf[5] ^= 1;
    buf[0] = QS_PROTO_VERSION + 1;
    assert_int_equal(qs_proto_reader_init(&rd, buf, len, &why), QS_EPROTO);
    assert_int_equal(why, QS_PROTO_R_VERSION);
    /* a record cut by the end of the message (CRC recomputed so only the framing is wrong) */
    uint8_t t[16] = {QS_PROTO_VERSION, QS_PROTO_CLEAR, 0, 3, 1, 2};
    uint32_t crc = qs_crc32(t, 6);
    memcpy(t + 6, &crc, 4);
    assert_int_equal(qs_proto_reader_init(&rd, t, 10, 0), QS_OK);
    assert_int_equal(qs_proto_read(&rd, &rec, &got), QS_EPROTO);
    assert_false(got);
    /* lengths and reserved patterns */
    static const struct { uint8_t type, len; uint8_t p[16]; uint8_t reason; } bad[] = {
        {QS_PROTO_CLEAR, 2, {0}, QS_PROTO_R_LENGTH},
        {QS_PROTO_PRESENT, 1, {0}, QS_PROTO_R_LENGTH},
        {QS_PROTO_MESH_DATA, 5, {0}, QS_PROTO_R_LENGTH},
        {0x00, 0, {0}, QS_PROTO_R_TYPE},
        {0x7F, 0, {0}, QS_PROTO_R_TYPE},
        {QS_PROTO_ACK, 3, {0}, QS_PROTO_R_TYPE},
        {QS_PROTO_LIGHT, 12, {0, 0, 0, 0x80, 1}, QS_PROTO_R_NAN},
        {QS_PROTO_MATERIAL, 14, {0, 0, 1, 0, 0, 0, 0, 0x80}, QS_PROTO_R_NAN},
        {QS_PROTO_STATS, 1, {2}, QS_PROTO_R_RANGE},
        {QS_PROTO_RESET, 1, {8}, QS_PROTO_R_RANGE},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        qs_proto_rec r = {bad[i].type, 0, bad[i].len, bad[i].p};
        assert_int_not_equal(qs_proto_decode_req(&r, &q, &why), QS_OK);
        assert_int_equal(why, bad[i].reason);
    }
    uint8_t tri[27] = {0};
    tri[9 + 3] = 0x00, tri[9 + 4] = 0x00, tri[9 + 5] = 0x80; /* vertex 1 y = -2^23 */
    qs_proto_rec r = {QS_PROTO_TRI, 0, 27, tri};
    assert_int_equal(qs_proto_decode_req(&r, &q, &why), QS_ERANGE);
    assert_int_equal(why, QS_PROTO_R_NAN);
    uint8_t ptri[36] = {0};
    ptri[12 + 6 + 2] = 0x00, ptri[12 + 6 + 3] = 0x80; /* vertex 1 ny = INT16_MIN */
    r.type = QS_PROTO_PTRI, r.len = 36, r.p = ptri;
    assert_int_equal(qs_proto_decode_req(&r, &q, &why), QS_ERANGE);
    assert_int_equal(why, QS_PROTO_R_NAN);
    assert_string_equal(qs_proto_type_name(QS_PROTO_MESH_DRAW), "MESH_DRAW");
    assert_string_equal(qs_proto_reason_name(QS_PROTO_R_SEQ_GAP), "SEQ_GAP");
    assert_string_equal(qs_proto_reason_name(QS_PROTO_R_TRANSPORT + QS_ISOTP_R_WRONG_SN), "isotp:WRONG_SN");
    assert_string_equal(qs_proto_reason_name(0x3F), "?");
}

/* The example of docs/protocol.md, byte for byte. */
static void test_doc_example(void **state)
{
    (void)state;
    uint8_t buf[128];
    qs_cmd c[3];
    memset(c, 0, sizeof c);
    c[0].type = QS_CMD_VIEWPORT, c[0].u.viewport.w = 320, c[0].u.viewport.h = 240;
    c[1].type = QS_CMD_CLEAR;
    c[2] = tri_cmd(10, 10, 300, 40, 150, 230, 255);
    qs_proto_writer w;
    assert_int_equal(qs_proto_writer_init(&w, buf, sizeof buf, 0x10), QS_OK);
    assert_int_equal(qs_proto_put_frame(&w, 1), QS_OK);
    for (int i = 0; i < 3; i++) assert_int_equal(qs_proto_put_cmd(&w, &c[i]), QS_OK);
    assert_int_equal(qs_proto_put_present(&w, 1, 1), QS_OK);
    size_t len = qs_proto_writer_finish(&w);
    char hex[400] = "";
    for (size_t i = 0; i < len; i++) sprintf(hex + strlen(hex), "%02x%s", buf[i], i + 1 < len ? " " : "");
    assert_string_equal(hex, "02 23 10 02 01 00 01 11 04 40 01 f0 00 03 12 03 00 00 00 09 13 1b a0 00 00 a0 00 00 "
                             "ff ff 09 c0 12 00 80 02 00 ff 3b 09 60 09 00 60 0e 00 ff 77 09 "
                             "20 14 04 01 00 01 00 55 72 9f 15");
    rig *r = calloc(1, sizeof *r);
    rig_init(r, true);
    r->node.frame.open = false; /* a node just started: FRAME opens the frame */
    static uint8_t big[320 * 240 * 3];
    r->ex.buf = big, r->ex.buf_bytes = sizeof big;
    assert_int_equal(qs_proto_node_handle(&r->node, buf, len), QS_OK);
    qs_proto_reply rep[4];
    assert_int_equal(take_replies(&r->node, rep, 4), 1);
    assert_int_equal(rep[0].type, QS_PROTO_ACK);
    assert_int_equal(rep[0].u.ack.first_seq, 0x10);
    assert_int_equal(rep[0].u.ack.n_records, 5);
    assert_int_equal(r->presents, 1);
    /* the reply bytes of the doc */
    qs_proto_node_handle(&r->node, buf, len); /* again: a repeat, refused */
    uint8_t out[64];
    size_t n = qs_proto_node_take_reply(&r->node, out, sizeof out);
    hex[0] = 0;
    for (size_t i = 0; i < n; i++) sprintf(hex + strlen(hex), "%02x%s", out[i], i + 1 < n ? " " : "");
    assert_string_equal(hex, "02 81 01 07 10 00 00 23 04 06 15 e7 00 45 ce");
    assert_int_equal(r->presents, 1);
    free(r);
}

/* ---- the node: sequence, atomicity ------------------------------------------------------------- */

static void test_sequence_numbers(void **state)
{
    (void)state;
    rig *r = calloc(1, sizeof *r);
    rig_init(r, false);
    uint8_t buf[256];
    qs_proto_reply rep[8];
    qs_cmd c[2] = {tri_cmd(1, 1, 30, 2, 5, 30, 100), tri_cmd(40, 40, 60, 41, 50, 47, 200)};
    /* the first message sets the sequence: any seq */
    size_t len = build(buf, sizeof buf, 254, c, 2);
    assert_int_equal(qs_proto_node_handle(&r->node, buf, len), QS_OK);
    assert_int_equal(take_replies(&r->node, rep, 8), 1);
    assert_int_equal(rep[0].type, QS_PROTO_ACK);
    assert_int_equal(rep[0].u.ack.first_seq, 254);
    assert_int_equal(rep[0].u.ack.n_records, 2);
    assert_int_equal(r->node.next_seq, 0); /* wraps */
    /* a repeat (lost ack, resent): SEQ_DUP, not applied twice */
    uint32_t tris = r->ex.tris_drawn;
    assert_int_equal(qs_proto_node_handle(&r->node, buf, len), QS_EPROTO);
    assert_int_equal(take_replies(&r->node, rep, 8), 1);
    assert_int_equal(rep[0].type, QS_PROTO_ERROR);
    assert_int_equal(rep[0].u.error.reason, QS_PROTO_R_SEQ_DUP);
    assert_int_equal(rep[0].u.error.index, 0);
    assert_int_equal(rep[0].u.error.seq, 254);
    assert_int_equal(rep[0].u.error.next_seq, 0);
    assert_int_equal(r->ex.tris_drawn, tris);
    /* a gap (a message lost) */
    len = build(buf, sizeof buf, 3, c, 1);
    assert_int_equal(qs_proto_node_handle(&r->node, buf, len), QS_EPROTO);
    take_replies(&r->node, rep, 8);
    assert_int_equal(rep[0].u.error.reason, QS_PROTO_R_SEQ_GAP);
    /* a wrong seq in the middle of a message */
    qs_proto_writer w;
    qs_proto_writer_init(&w, buf, sizeof buf, 0);
    qs_proto_put_cmd(&w, &c[0]);
    w.seq = 5;
    qs_proto_put_cmd(&w, &c[1]);
    len = qs_proto_writer_finish(&w);
    assert_int_equal(qs_proto_node_handle(&r->node, buf, len), QS_EPROTO);
    take_replies(&r->node, rep, 8);
    assert_int_equal(rep[0].u.error.reason, QS_PROTO_R_SEQ_GAP);
    assert_int_equal(rep[0].u.error.index, 1);
    assert_int_equal(r->ex.tris_drawn, tris);
    /* in order: fine */
    len = build(buf, sizeof buf, 0, c, 2);
    assert_int_equal(qs_proto_node_handle(&r->node, buf, len), QS_OK);
    take_replies(&r->node, rep, 8);
    assert_int_equal(rep[0].type, QS_PROTO_ACK);
    /* a message starting with RESET resynchronises at any seq */
    qs_proto_writer_init(&w, buf, sizeof buf, 77);
    qs_proto_put_reset(&w, QS_PROTO_RESET_STATS);
    qs_proto_put_cmd(&w, &c[0]);
    len = qs_proto_writer_finish(&w);
    assert_int_equal(qs_proto_node_handle(&r->node, buf, len), QS_OK);
    take_replies(&r->node, rep, 8);
    assert_int_equal(rep[0].u.ack.first_seq, 77);
    assert_int_equal(r->node.next_seq, 79);
    /* reply records are numbered by the node */
    assert_int_equal(rep[0].seq, 5);
    free(r);
}

typedef struct {
    const char *what;
    qs_cmd pre[3]; /* records before the bad one (state-dependent cases) */
    int n_pre;
    uint8_t type, len;
    uint8_t p[64];
    bool use_cmd;
    qs_cmd cmd;
    qs_err err;
    uint8_t reason;
} bad_case;

/* A bad record after good ones and before good ones: the whole message is refused. */
static void test_atomic_messages(void **state)
{
    (void)state;
    rig *r = calloc(1, sizeof *r);
    rig *snap = calloc(1, sizeof *snap);
    rig_init(r, false);
    uint8_t buf[512];
    qs_proto_reply rep[8];
    /* a first message to draw something and sync */
    qs_cmd c0[2] = {{.type = QS_CMD_CLEAR, .u.rgb = {10, 20, 30}}, tri_cmd(0, 0, 63, 0, 0, 47, 90)};
    size_t len = build(buf, sizeof buf, 0, c0, 2);
    assert_int_equal(qs_proto_node_handle(&r->node, buf, len), QS_OK);
    take_replies(&r->node, rep, 8);

    static bad_case cases[40];
    int nc = 0;
    bad_case *b;
#define CMD_CASE(name, ERR, REASON)                                            \
    b = &cases[nc++], memset(b, 0, sizeof *b), b->what = name, b->use_cmd = true, \
    b->err = ERR, b->reason = REASON, b->cmd.type
#define RAW_CASE(name, TYPE, LEN, ERR, REASON)                                  \
    b = &cases[nc++], memset(b, 0, sizeof *b), b->what = name, b->type = TYPE,   \
    b->len = LEN, b->err = ERR, b->reason = REASON
    CMD_CASE("viewport too big for the buffer", QS_ENOSPC, QS_PROTO_R_EXEC) = QS_CMD_VIEWPORT;
    b->cmd.u.viewport.w = 400, b->cmd.u.viewport.h = 400;
    CMD_CASE("viewport 0", QS_ERANGE, QS_PROTO_R_EXEC) = QS_CMD_VIEWPORT;
    b->cmd.u.viewport.w = 0, b->cmd.u.viewport.h = 10;
    CMD_CASE("viewport 4000", QS_ERANGE, QS_PROTO_R_EXEC) = QS_CMD_VIEWPORT;
    b->cmd.u.viewport.w = 4000, b->cmd.u.viewport.h = 1;
    CMD_CASE("viewport fits gray8 only, after rgb888", QS_ENOSPC, QS_PROTO_R_EXEC) = QS_CMD_VIEWPORT;
    b->cmd.u.viewport.w = 128, b->cmd.u.viewport.h = 72;
    b->pre[0].type = QS_CMD_FORMAT, b->pre[0].u.format = QS_FMT_RGB888, b->n_pre = 1;
    CMD_CASE("format 9", QS_EINVAL, QS_PROTO_R_EXEC) = QS_CMD_FORMAT;
    b->cmd.u.format = (qs_format)9;
    CMD_CASE("method 200", QS_EINVAL, QS_PROTO_R_EXEC) = QS_CMD_METHOD;
    b->cmd.u.method = (qs_method)200;
    CMD_CASE("zero light", QS_EDEGEN, QS_PROTO_R_EXEC) = QS_CMD_LIGHT;
    CMD_CASE("light opposite to the view set before it", QS_EDEGEN, QS_PROTO_R_EXEC) = QS_CMD_LIGHT;
    b->cmd.u.dir[0] = -65536;
    b->pre[0].type = QS_CMD_VIEW, b->pre[0].u.dir[0] = 65536, b->n_pre = 1;
    CMD_CASE("material n = 0", QS_ERANGE, QS_PROTO_R_EXEC) = QS_CMD_MATERIAL;
    b->cmd.u.material.ka = 100;
    CMD_CASE("material n = 5000", QS_ERANGE, QS_PROTO_R_EXEC) = QS_CMD_MATERIAL;
    b->cmd.u.material.n = 5000;
    CMD_CASE("material ka = -1", QS_ERANGE, QS_PROTO_R_EXEC) = QS_CMD_MATERIAL;
    b->cmd.u.material.ka = -1, b->cmd.u.material.n = 3;
    CMD_CASE("material ks = 1 + 2^-16", QS_ERANGE, QS_PROTO_R_EXEC) = QS_CMD_MATERIAL;
    b->cmd.u.material.ks = 65537, b->cmd.u.material.n = 3;
    CMD_CASE("material ka = INT32_MIN", QS_ERANGE, QS_PROTO_R_NAN) = QS_CMD_MATERIAL;
    b->cmd.u.material.ka = INT32_MIN, b->cmd.u.material.n = 3;
    CMD_CASE("light INT32_MIN", QS_ERANGE, QS_PROTO_R_NAN) = QS_CMD_LIGHT;
    b->cmd.u.dir[1] = INT32_MIN;
    CMD_CASE("triangle beyond 32767 px", QS_ERANGE, QS_PROTO_R_RANGE) = QS_CMD_TRI;
    b->cmd.u.tri[1].p.x_q4 = QS_COORD_MAX_Q4 + 1;
    CMD_CASE("triangle at -2^23 (NaN)", QS_ERANGE, QS_PROTO_R_NAN) = QS_CMD_TRI;
    b->cmd.u.tri[2].p.y_q4 = -8388608;
    CMD_CASE("ptri normal INT16_MIN", QS_ERANGE, QS_PROTO_R_NAN) = QS_CMD_PTRI;
    b->cmd.u.ptri[0].n[2] = INT16_MIN;
    CMD_CASE("tri after method phong", QS_EINVAL, QS_PROTO_R_EXEC) = QS_CMD_TRI;
    b->cmd.u.tri[1].p.x_q4 = 320, b->cmd.u.tri[2].p.y_q4 = 320;
    b->pre[0].type = QS_CMD_METHOD, b->pre[0].u.method = QS_METHOD_PHONG, b->n_pre = 1;
    RAW_CASE("unknown type", 0x55, 0, QS_EINVAL, QS_PROTO_R_TYPE);
    RAW_CASE("reply type", QS_PROTO_ACK, 3, QS_EINVAL, QS_PROTO_R_TYPE);
    RAW_CASE("wrong length", QS_PROTO_VIEWPORT, 3, QS_EPROTO, QS_PROTO_R_LENGTH);
    RAW_CASE("present without callback", QS_PROTO_PRESENT, 4, QS_ENOTSUP, QS_PROTO_R_NO_PRESENT);
    b->p[2] = 1; /* frame 0, 1 message */
    RAW_CASE("mesh slot 7", QS_PROTO_MESH_COMMIT, 1, QS_ERANGE, QS_PROTO_R_SLOT);
    b->p[0] = 7;
    RAW_CASE("draw of an empty slot", QS_PROTO_MESH_DRAW, 63, QS_EPROTO, QS_PROTO_R_SLOT_STATE);
    RAW_CASE("data without begin", QS_PROTO_MESH_DATA, 9, QS_EPROTO, QS_PROTO_R_SLOT_STATE);
    RAW_CASE("begin beyond the slot", QS_PROTO_MESH_BEGIN, 9, QS_ENOSPC, QS_PROTO_R_MESH_SIZE);
    b->p[1] = 0x01, b->p[2] = 0x20; /* 8193 */
    RAW_CASE("stats flag 2", QS_PROTO_STATS, 1, QS_ERANGE, QS_PROTO_R_RANGE);
    b->p[0] = 2;

    qs_cmd good[3] = {tri_cmd(5, 5, 40, 8, 20, 40, 200), {.type = QS_CMD_COLOR, .u.rgb = {1, 2, 3}},
                      tri_cmd(30, 30, 60, 35, 40, 46, 33)};
    for (int i = 0; i < nc; i++) {
        b = &cases[i];
        for (int where = 0; where < 3; where++) { /* first, middle, last */
            memcpy(snap, r, sizeof *r);
            qs_proto_writer w;
            qs_proto_writer_init(&w, buf, sizeof buf, r->node.next_seq);
            int idx = 0;
            for (int k = 0; k < where; k++, idx++) qs_proto_put_cmd(&w, &good[k]);
            for (int k = 0; k < b->n_pre; k++, idx++) qs_proto_put_cmd(&w, &b->pre[k]);
            int bad_idx = idx;
            if (b->use_cmd) assert_int_equal(qs_proto_put_cmd(&w, &b->cmd), QS_OK);
            else assert_int_equal(qs_proto_put_raw(&w, b->type, b->p, b->len), QS_OK);
            for (int k = where; k < 3; k++) qs_proto_put_cmd(&w, &good[k]);
            len = qs_proto_writer_finish(&w);
            qs_err e = qs_proto_node_handle(&r->node, buf, len);
            if (e != b->err) fail_msg("%s at %d: %s, want %s", b->what, where, qs_err_name(e), qs_err_name(b->err));
            int n = take_replies(&r->node, rep, 8);
            assert_int_equal(n, 1);
            assert_int_equal(rep[0].type, QS_PROTO_ERROR);
            if (rep[0].u.error.reason != b->reason || rep[0].u.error.index != bad_idx)
                fail_msg("%s: reason %s index %u, want %s %d", b->what,
                         qs_proto_reason_name(rep[0].u.error.reason), rep[0].u.error.index,
                         qs_proto_reason_name(b->reason), bad_idx);
            assert_int_equal(rep[0].u.error.err, b->err);
            if (!b->use_cmd) assert_int_equal(rep[0].u.error.type, b->type);
            /* nothing changed: pixels, executor, slots, sequence; only the counter */
            assert_memory_equal(r->fb, snap->fb, FB_BYTES);
            assert_memory_equal(&r->ex, &snap->ex, sizeof r->ex);
            assert_memory_equal(r->node.slot, snap->node.slot, sizeof r->node.slot);
            assert_int_equal(r->node.next_seq, snap->node.next_seq);
            assert_int_equal(r->node.stats.msgs_bad, snap->node.stats.msgs_bad + 1);
        }
    }
    /* a bad message CRC / version / truncation: refused before any record */
    len = build(buf, sizeof buf, r->node.next_seq, good, 3);
    buf[len - 1] ^= 0x40;
    memcpy(snap, r, sizeof *r);
    assert_int_equal(qs_proto_node_handle(&r->node, buf, len), QS_EPROTO);
    take_replies(&r->node, rep, 8);
    assert_int_equal(rep[0].u.error.reason, QS_PROTO_R_CRC);
    assert_int_equal(rep[0].u.error.index, QS_PROTO_INDEX_NONE);
    assert_memory_equal(r->fb, snap->fb, FB_BYTES);
    uint8_t tr[16] = {QS_PROTO_VERSION, QS_PROTO_CLEAR, r->node.next_seq, 3, 1, 2};
    uint32_t crc = qs_crc32(tr, 6);
    memcpy(tr + 6, &crc, 4);
    assert_int_equal(qs_proto_node_handle(&r->node, tr, 10), QS_EPROTO);
    take_replies(&r->node, rep, 8);
    assert_int_equal(rep[0].u.error.reason, QS_PROTO_R_TRUNCATED);
    uint8_t empty[5] = {QS_PROTO_VERSION};
    crc = qs_crc32(empty, 1);
    memcpy(empty + 1, &crc, 4);
    assert_int_equal(qs_proto_node_handle(&r->node, empty, 5), QS_EPROTO);
    take_replies(&r->node, rep, 8);
    assert_int_equal(rep[0].u.error.reason, QS_PROTO_R_EMPTY);
    /* the good records alone are applied */
    len = build(buf, sizeof buf, r->node.next_seq, good, 3);
    assert_int_equal(qs_proto_node_handle(&r->node, buf, len), QS_OK);
    assert_memory_not_equal(r->fb, snap->fb, FB_BYTES);
    free(r);
    free(snap);
}

/* qs_exec_check against qs_exec_apply: same error, same state, no pixel written. */
static void test_exec_check_matches_apply(void **state)
{
    (void)state;
    static qs_exec a, b;
    static uint8_t fa[FB_BYTES], fb2[FB_BYTES], before[FB_BYTES];
    static uint32_t sa[64], sb[64];
    static uint16_t za[W * H], zb[W * H];
    exec_setup(&a, fa, sa, sizeof sa, za);
    exec_setup(&b, fb2, sb, sizeof sb, zb);
    for (int i = 0; i < 30000; i++) {
        qs_cmd c;
        random_cmd(&c, false);
        memcpy(before, fb2, FB_BYTES);
        qs_err ec = qs_exec_check(&b, &c);
        assert_memory_equal(before, fb2, FB_BYTES); /* the dry run wrote nothing */
        qs_err ea = qs_exec_apply(&a, &c);
        if (ea != ec) fail_msg("cmd %d type %d: apply %s check %s", i, c.type, qs_err_name(ea), qs_err_name(ec));
        /* same state (counters and pixels aside) */
        assert_int_equal(a.fb.width_px, b.fb.width_px);
        assert_int_equal(a.fb.height_px, b.fb.height_px);
        assert_int_equal(a.fb.format, b.fb.format);
        assert_int_equal(a.method, b.method);
        assert_memory_equal(a.light_dir, b.light_dir, sizeof a.light_dir);
        assert_memory_equal(a.view_dir, b.view_dir, sizeof a.view_dir);
        assert_memory_equal(&a.light, &b.light, sizeof a.light);
        assert_memory_equal(&a.mat, &b.mat, sizeof a.mat);
        if (ec == QS_OK) assert_int_equal(qs_exec_apply(&b, &c), QS_OK);
        assert_memory_equal(fa, fb2, FB_BYTES);
    }
}

/* ---- meshes ----------------------------------------------------------------------------------- */

static size_t upload_msgs(rig *r, uint8_t slot, const uint8_t *blob, size_t blen, size_t per_msg)
{
    uint8_t buf[2048];
    qs_proto_reply rep[8];
    size_t off = 0, msgs = 0;
    qs_proto_writer w;
    qs_proto_writer_init(&w, buf, sizeof buf, r->node.next_seq);
    assert_int_equal(qs_proto_put_mesh_begin(&w, slot, (uint32_t)blen, qs_crc32(blob, blen)), QS_OK);
    while (off < blen) {
        size_t in = 0;
        while (off < blen && in < per_msg) {
            size_t n = blen - off < QS_PROTO_DATA_MAX ? blen - off : QS_PROTO_DATA_MAX;
            if (qs_proto_put_mesh_data(&w, slot, (uint32_t)off, blob + off, n) == QS_ENOSPC) break;
            off += n, in++;
        }
        size_t len = qs_proto_writer_finish(&w);
        assert_int_equal(qs_proto_node_handle(&r->node, buf, len), QS_OK);
        assert_int_equal(take_replies(&r->node, rep, 8), 1);
        assert_int_equal(rep[0].type, QS_PROTO_ACK);
        msgs++;
        qs_proto_writer_init(&w, buf, sizeof buf, r->node.next_seq);
    }
    return msgs;
}

static size_t one_record(rig *r, uint8_t *buf, size_t cap, int kind, const void *arg)
{
    qs_proto_writer w;
    qs_proto_writer_init(&w, buf, cap, r->node.next_seq);
    if (kind == 0) qs_proto_put_mesh_commit(&w, *(const uint8_t *)arg);
    if (kind == 1) qs_proto_put_mesh_draw(&w, (const qs_proto_draw *)arg);
    return qs_proto_writer_finish(&w);
}

static qs_err send_one(rig *r, int kind, const void *arg, qs_proto_reply *rep)
{
    uint8_t buf[128];
    size_t len = one_record(r, buf, sizeof buf, kind, arg);
    qs_err e = qs_proto_node_handle(&r->node, buf, len);
    assert_int_equal(take_replies(&r->node, rep, 8), 1);
    return e;
}

static void draw_params(qs_proto_draw *d, uint8_t slot, qs_bangle_t spin)
{
    memset(d, 0, sizeof *d);
    d->slot = slot;
    d->cull = QS_CULL_BACK;
    d->flags = QS_EXEC_MESH_ZTEST | QS_EXEC_MESH_ZCLEAR;
    qs_xform_identity(&d->mv);
    qs_xform_rotate(&d->mv, 0, 0x0E38E38Eu); /* 20 deg about X */
    qs_xform_rotate(&d->mv, 1, spin);
    q16_16_t t[3] = {0, 0, -3 * 65536};
    qs_xform_translate(&d->mv, t);
    d->fovy = 0x2AAAAAABu; /* 60 deg */
    d->near_q16 = 1 << 15, d->far_q16 = 10 << 16;
}

static void test_mesh_upload_and_draw(void **state)
{
    (void)state;
    rig *r = calloc(1, sizeof *r);
    rig *snap = calloc(1, sizeof *snap);
    rig_init(r, false);
    qsim_mesh sm;
    assert_int_equal(qsim_mesh_sphere(10, 12, true, &sm), 0);
    uint8_t *blob;
    size_t blen;
    char err[128];
    assert_int_equal(qsim_mesh_encode_blob(&sm.m, &blob, &blen, err, sizeof err), 0);
    assert_true(blen <= SLOT_BYTES);
    qs_proto_reply rep[8];
    uint8_t buf[512];
    /* the local reference: the same executor setup drawing the same mesh */
    static qs_exec ref;
    static uint8_t rfb[FB_BYTES];
    static uint32_t rscratch[4096];
    static uint16_t rz[W * H];
    exec_setup(&ref, rfb, rscratch, sizeof rscratch, rz);

    /* upload in messages of 3 chunks, commit, draw */
    size_t msgs = upload_msgs(r, 1, blob, blen, 3);
    assert_true(msgs >= 2);
    assert_int_equal(r->node.slot[1].state, 1); /* loading */
    uint8_t slot = 1;
    assert_int_equal(send_one(r, 0, &slot, rep), QS_OK);
    assert_int_equal(r->node.slot[1].state, 2);
    qs_proto_draw d;
    for (int frame = 0; frame < 3; frame++) {
        draw_params(&d, 1, (qs_bangle_t)frame * 0x10000000u);
        assert_int_equal(send_one(r, 1, &d, rep), QS_OK);
        assert_int_equal(rep[0].type, QS_PROTO_ACK);
        qs_cmd c;
        c.type = QS_CMD_MESH;
        c.u.mesh.mesh = &sm.m;
        c.u.mesh.mv = d.mv;
        c.u.mesh.fovy = d.fovy, c.u.mesh.near_q16 = d.near_q16, c.u.mesh.far_q16 = d.far_q16;
        c.u.mesh.cull = d.cull, c.u.mesh.flags = d.flags;
        assert_int_equal(qs_exec_apply(&ref, &c), QS_OK);
        assert_memory_equal(r->fb, rfb, FB_BYTES);
        assert_int_equal(r->ex.tris_drawn, ref.tris_drawn);
    }
    assert_true(ref.tris_drawn > 100);

    /* failures: each refused whole */
#define REFUSED(CALL, ERR, REASON)                                                 \
    do {                                                                           \
        memcpy(snap, r, sizeof *r);                                                \
        assert_int_equal(CALL, ERR);                                               \
        assert_int_equal(rep[0].type, QS_PROTO_ERROR);                             \
        assert_int_equal(rep[0].u.error.reason, REASON);                           \
        assert_memory_equal(r->fb, snap->fb, FB_BYTES);                            \
        assert_memory_equal(r->node.slot, snap->node.slot, sizeof r->node.slot);   \
    } while (0)
    draw_params(&d, 0, 0);
    REFUSED(send_one(r, 1, &d, rep), QS_EPROTO, QS_PROTO_R_SLOT_STATE); /* slot 0 empty */
    slot = 0;
    REFUSED(send_one(r, 0, &slot, rep), QS_EPROTO, QS_PROTO_R_SLOT_STATE);
    draw_params(&d, 1, 0);
    d.mv.r[0][0] = QS_Q30_ONE + 4096; /* not a rotation: |row| > 1 */
    REFUSED(send_one(r, 1, &d, rep), QS_ERANGE, QS_PROTO_R_EXEC);
    draw_params(&d, 1, 0);
    d.mv.t[2] = INT32_MIN;
    REFUSED(send_one(r, 1, &d, rep), QS_ERANGE, QS_PROTO_R_NAN);
    draw_params(&d, 1, 0);
    d.near_q16 = 0;
    REFUSED(send_one(r, 1, &d, rep), QS_ERANGE, QS_PROTO_R_EXEC);
    draw_params(&d, 1, 0);
    d.flags = 4;
    REFUSED(send_one(r, 1, &d, rep), QS_ERANGE, QS_PROTO_R_RANGE);
    draw_params(&d, 1, 0);
    d.cull = 3;
    REFUSED(send_one(r, 1, &d, rep), QS_EINVAL, QS_PROTO_R_EXEC);
    draw_params(&d, 1, 0);
    d.mv.t[0] = 0x7FFFFFF0;
    REFUSED(send_one(r, 1, &d, rep), QS_ERANGE, QS_PROTO_R_EXEC); /* eye-space overflow */
    draw_params(&d, 1, 0);
    d.far_q16 = d.near_q16; /* far must lie beyond near */
    REFUSED(send_one(r, 1, &d, rep), QS_ERANGE, QS_PROTO_R_EXEC);
    /* deep scenes: vertices beyond 16 units (2^20 in Q16.16) once made scene.c's projection
     * shift by 64 or more (found by fuzz_proto, tests/fuzz/corpus_proto/regress_scene_far_shift);
     * div_w now handles it, so far planes up to 32767 units draw, and equal the local draw */
    static const struct { int32_t t_units, far_units; qs_bangle_t fovy; } deep[] = {
        {-14, 15, 0x2AAAAAABu}, {-20, 30, 0x2AAAAAABu},    /* 60 deg */
        {-900, 1000, 0x00400000u},                         /* 0.35 deg: about 9 px of sphere */
        {-3000, 32767, 0x00100000u}};                      /* 0.09 deg (focal 31290 px), far INT32_MAX */
    for (size_t k = 0; k < sizeof deep / sizeof *deep; k++) {
        draw_params(&d, 1, 0);
        d.far_q16 = deep[k].far_units == 32767 ? INT32_MAX : deep[k].far_units * 65536;
        d.mv.t[2] = deep[k].t_units * 65536;
        d.fovy = deep[k].fovy;
        uint32_t before = r->ex.tris_drawn;
        assert_int_equal(send_one(r, 1, &d, rep), QS_OK);
        qs_cmd c;
        c.type = QS_CMD_MESH;
        c.u.mesh.mesh = &sm.m;
        c.u.mesh.mv = d.mv;
        c.u.mesh.fovy = d.fovy, c.u.mesh.near_q16 = d.near_q16, c.u.mesh.far_q16 = d.far_q16;
        c.u.mesh.cull = d.cull, c.u.mesh.flags = d.flags;
        assert_int_equal(qs_exec_apply(&ref, &c), QS_OK);
        assert_memory_equal(r->fb, rfb, FB_BYTES);
        assert_true(r->ex.tris_drawn > before); /* something of the deep mesh was drawn */
    }
    /* beyond the far plane: culled whole, nothing drawn, still accepted */
    draw_params(&d, 1, 0);
    d.mv.t[2] = -200 * 65536, d.far_q16 = 100 * 65536;
    {
        uint32_t before = r->ex.tris_drawn;
        assert_int_equal(send_one(r, 1, &d, rep), QS_OK);
        assert_int_equal(r->ex.tris_drawn, before);
    }
    /* scratch too small / no z-buffer */
    r->ex.scratch_bytes = 64;
    draw_params(&d, 1, 0);
    REFUSED(send_one(r, 1, &d, rep), QS_ENOSPC, QS_PROTO_R_EXEC);
    r->ex.scratch_bytes = sizeof r->scratch;
    r->ex.zbuf_px = 100;
    REFUSED(send_one(r, 1, &d, rep), QS_ENOSPC, QS_PROTO_R_EXEC);
    d.flags = 0; /* no depth test: no z-buffer needed */
    assert_int_equal(send_one(r, 1, &d, rep), QS_OK);
    r->ex.zbuf_px = W * H;

    /* upload errors */
    qs_proto_writer w;
    size_t len;
#define MSG_BEGIN() qs_proto_writer_init(&w, buf, sizeof buf, r->node.next_seq)
#define MSG_SEND(ERR, REASON, INDEX)                                               \
    do {                                                                           \
        len = qs_proto_writer_finish(&w);                                          \
        memcpy(snap, r, sizeof *r);                                                \
        assert_int_equal(qs_proto_node_handle(&r->node, buf, len), ERR);           \
        assert_int_equal(take_replies(&r->node, rep, 8), 1);                       \
        if (ERR != QS_OK) {                                                        \
            assert_int_equal(rep[0].u.error.reason, REASON);                       \
            assert_int_equal(rep[0].u.error.index, INDEX);                         \
            assert_memory_equal(r->node.slot, snap->node.slot, sizeof r->node.slot); \
            assert_memory_equal(r->slot_buf, snap->slot_buf, sizeof r->slot_buf); \
        }                                                                          \
    } while (0)
    /* BEGIN + DATA + COMMIT in one message: COMMIT_ORDER (the commit must see the data) */
    MSG_BEGIN();
    qs_proto_put_mesh_begin(&w, 0, 24, 0);
    qs_proto_put_mesh_data(&w, 0, 0, blob, 24);
    qs_proto_put_mesh_commit(&w, 0);
    MSG_SEND(QS_EPROTO, QS_PROTO_R_COMMIT_ORDER, 2);
    MSG_BEGIN();
    qs_proto_put_mesh_begin(&w, 0, 19, 0);
    MSG_SEND(QS_ENOSPC, QS_PROTO_R_MESH_SIZE, 0);
    MSG_BEGIN();
    qs_proto_put_mesh_begin(&w, 2, 100, 0);
    MSG_SEND(QS_ERANGE, QS_PROTO_R_SLOT, 0);
    /* a gap, a chunk past the size, an overlap (allowed: retransmission) */
    uint8_t *bad = malloc(blen);
    memcpy(bad, blob, blen);
    MSG_BEGIN();
    qs_proto_put_mesh_begin(&w, 0, (uint32_t)blen, qs_crc32(blob, blen));
    qs_proto_put_mesh_data(&w, 0, 0, blob, 200);
    qs_proto_put_mesh_data(&w, 0, 201, blob + 201, 10);
    MSG_SEND(QS_ERANGE, QS_PROTO_R_MESH_GAP, 2);
    MSG_BEGIN();
    qs_proto_put_mesh_begin(&w, 0, 300, 0);
    qs_proto_put_mesh_data(&w, 0, 0, blob, 200);
    qs_proto_put_mesh_data(&w, 0, 150, blob + 150, 151);
    MSG_SEND(QS_ERANGE, QS_PROTO_R_MESH_GAP, 2);
    MSG_BEGIN();
    qs_proto_put_mesh_begin(&w, 0, (uint32_t)blen, qs_crc32(blob, blen) ^ 1u); /* wrong CRC */
    qs_proto_put_mesh_data(&w, 0, 0, blob, 200);
    qs_proto_put_mesh_data(&w, 0, 100, blob + 100, 200);
    MSG_SEND(QS_OK, 0, 0);
    MSG_BEGIN();
    qs_proto_put_mesh_commit(&w, 0);
    MSG_SEND(QS_EPROTO, QS_PROTO_R_MESH_INCOMPLETE, 0);
    for (size_t off = 300; off < blen; off += 250) {
        MSG_BEGIN();
        qs_proto_put_mesh_data(&w, 0, (uint32_t)off, blob + off, blen - off < 250 ? blen - off : 250);
        MSG_SEND(QS_OK, 0, 0);
    }
    MSG_BEGIN();
    qs_proto_put_mesh_commit(&w, 0);
    MSG_SEND(QS_EPROTO, QS_PROTO_R_MESH_CRC, 0);
    /* a blob whose transfer CRC is right but whose content is not a mesh */
    bad[8] ^= 1; /* n_vert changed: the blob's own CRC/size no longer match */
    MSG_BEGIN();
    qs_proto_put_mesh_begin(&w, 0, (uint32_t)blen, qs_crc32(bad, blen));
    MSG_SEND(QS_OK, 0, 0);
    for (size_t off = 0; off < blen; off += 250) {
        MSG_BEGIN();
        qs_proto_put_mesh_data(&w, 0, (uint32_t)off, bad + off, blen - off < 250 ? blen - off : 250);
        MSG_SEND(QS_OK, 0, 0);
    }
    MSG_BEGIN();
    qs_proto_put_mesh_commit(&w, 0);
    MSG_SEND(QS_EPROTO, QS_PROTO_R_MESH_BLOB, 0);
    assert_int_equal(rep[0].u.error.err, QS_EPROTO);
    /* commit, draw and re-begin in one message: the draw sees the mesh, then the slot loads */
    draw_params(&d, 1, 0);
    MSG_BEGIN();
    qs_proto_put_mesh_draw(&w, &d);
    qs_proto_put_mesh_begin(&w, 1, 100, 0);
    qs_proto_put_mesh_draw(&w, &d);
    MSG_SEND(QS_EPROTO, QS_PROTO_R_SLOT_STATE, 2);
    MSG_BEGIN();
    qs_proto_put_mesh_draw(&w, &d);
    qs_proto_put_mesh_begin(&w, 1, 100, 0);
    MSG_SEND(QS_OK, 0, 0);
    assert_int_equal(r->node.slot[1].state, 1);
    /* upload again, then RESET meshes empties every slot */
    upload_msgs(r, 1, blob, blen, 5);
    assert_int_equal(send_one(r, 0, &slot, rep), QS_EPROTO); /* slot 0: still loading the bad one */
    slot = 1;
    assert_int_equal(send_one(r, 0, &slot, rep), QS_OK);
    MSG_BEGIN();
    qs_proto_put_reset(&w, QS_PROTO_RESET_MESHES);
    qs_proto_put_mesh_draw(&w, &d);
    MSG_SEND(QS_EPROTO, QS_PROTO_R_SLOT_STATE, 1);
    free(bad);
    free(blob);
    qsim_mesh_free(&sm);
    free(r);
    free(snap);
}

/* Frames (docs/protocol.md, "Frames"): drawing needs an open frame, PRESENT shows it only when
 * it names the open frame and counts its messages; otherwise refused, nothing presented. */
typedef enum { F_FRAME = 1, F_DRAW = 2, F_PRESENT = 4, F_STATS = 8 } fmsg_part;
static qs_err frame_msg(rig *r, unsigned parts, uint16_t id, uint16_t n_msgs, uint8_t *reason)
{
    uint8_t buf[256];
    qs_proto_writer w;
    qs_cmd t = tri_cmd(3, 3, 50, 10, 10, 40, 70);
    assert_int_equal(qs_proto_writer_init(&w, buf, sizeof buf, r->node.next_seq), QS_OK);
    if (parts & F_FRAME) assert_int_equal(qs_proto_put_frame(&w, id), QS_OK);
    if (parts & F_DRAW) assert_int_equal(qs_proto_put_cmd(&w, &t), QS_OK);
    if (parts & F_STATS) assert_int_equal(qs_proto_put_stats(&w, 0), QS_OK);
    if (parts & F_PRESENT) assert_int_equal(qs_proto_put_present(&w, id, n_msgs), QS_OK);
    size_t len = qs_proto_writer_finish(&w);
    qs_err e = qs_proto_node_handle(&r->node, buf, len);
    qs_proto_reply rep[8];
    int n = take_replies(&r->node, rep, 8);
    assert_true(n >= 1);
    *reason = rep[n - 1].type == QS_PROTO_ERROR ? rep[n - 1].u.error.reason : 0;
    assert_int_equal(rep[n - 1].type, e == QS_OK ? QS_PROTO_ACK : QS_PROTO_ERROR);
    return e;
}

static void test_frames(void **state)
{
    (void)state;
    rig *r = calloc(1, sizeof *r);
    rig_init(r, true);
    r->node.frame.open = false; /* as started */
    uint8_t why;
    /* no frame open: drawing and PRESENT refused; uploads and STATS are not drawing */
    assert_int_equal(frame_msg(r, F_DRAW, 0, 0, &why), QS_EPROTO);
    assert_int_equal(why, QS_PROTO_R_NO_FRAME);
    assert_int_equal(frame_msg(r, F_PRESENT, 0, 1, &why), QS_EPROTO);
    assert_int_equal(why, QS_PROTO_R_NO_FRAME);
    assert_int_equal(frame_msg(r, F_STATS, 0, 0, &why), QS_OK);
    assert_int_equal(r->ex.tris_drawn, 0);
    /* a whole frame over three messages */
    assert_int_equal(frame_msg(r, F_FRAME, 5, 0, &why), QS_OK);
    assert_int_equal(frame_msg(r, F_DRAW, 5, 0, &why), QS_OK);
    assert_int_equal(frame_msg(r, F_DRAW | F_PRESENT, 5, 3, &why), QS_OK);
    assert_int_equal(r->presents, 1);
    assert_int_equal(r->ex.tris_drawn, 2);
    /* closed by PRESENT: the next drawing needs a new FRAME */
    assert_int_equal(frame_msg(r, F_DRAW, 5, 0, &why), QS_EPROTO);
    assert_int_equal(why, QS_PROTO_R_NO_FRAME);
    /* one message: FRAME .. PRESENT */
    assert_int_equal(frame_msg(r, F_FRAME | F_DRAW | F_PRESENT, 6, 1, &why), QS_OK);
    assert_int_equal(r->presents, 2);
    /* the frame's first message lost: the rest refused, nothing drawn, nothing presented */
    const uint32_t tris = r->ex.tris_drawn;
    assert_int_equal(frame_msg(r, F_DRAW, 7, 0, &why), QS_EPROTO);
    assert_int_equal(why, QS_PROTO_R_NO_FRAME);
    assert_int_equal(frame_msg(r, F_DRAW | F_PRESENT, 7, 3, &why), QS_EPROTO);
    assert_int_equal(why, QS_PROTO_R_NO_FRAME);
    assert_int_equal(r->ex.tris_drawn, tris);
    assert_int_equal(r->presents, 2);
    /* PRESENT of another frame, or with a count that misses a message */
    assert_int_equal(frame_msg(r, F_FRAME | F_DRAW, 8, 0, &why), QS_OK);
    assert_int_equal(frame_msg(r, F_PRESENT, 9, 2, &why), QS_EPROTO);
    assert_int_equal(why, QS_PROTO_R_FRAME_ID);
    assert_int_equal(frame_msg(r, F_PRESENT, 8, 3, &why), QS_EPROTO);
    assert_int_equal(why, QS_PROTO_R_FRAME_COUNT);
    assert_int_equal(frame_msg(r, F_PRESENT, 8, 1, &why), QS_EPROTO);
    assert_int_equal(why, QS_PROTO_R_FRAME_COUNT);
    assert_int_equal(r->presents, 2);
    assert_int_equal(frame_msg(r, F_PRESENT, 8, 2, &why), QS_OK); /* refusals are not counted */
    assert_int_equal(r->presents, 3);
    /* a new FRAME abandons the open one */
    assert_int_equal(frame_msg(r, F_FRAME, 10, 0, &why), QS_OK);
    assert_int_equal(frame_msg(r, F_FRAME, 11, 0, &why), QS_OK);
    assert_int_equal(frame_msg(r, F_PRESENT, 10, 3, &why), QS_EPROTO);
    assert_int_equal(why, QS_PROTO_R_FRAME_ID);
    assert_int_equal(frame_msg(r, F_DRAW | F_PRESENT, 11, 2, &why), QS_OK);
    assert_int_equal(r->presents, 4);
    /* the node restarts mid-frame: the frame's other messages are refused */
    assert_int_equal(frame_msg(r, F_FRAME | F_DRAW, 12, 0, &why), QS_OK);
    qs_proto_node_cfg cfg = r->node.cfg;
    assert_int_equal(qs_proto_node_init(&r->node, &cfg), QS_OK);
    assert_int_equal(frame_msg(r, F_DRAW, 12, 0, &why), QS_EPROTO);
    assert_int_equal(why, QS_PROTO_R_NO_FRAME);
    assert_int_equal(frame_msg(r, F_DRAW | F_PRESENT, 12, 3, &why), QS_EPROTO);
    assert_int_equal(r->presents, 4);
    free(r);
}

static void test_present_stats_reset(void **state)
{
    (void)state;
    rig *r = calloc(1, sizeof *r);
    rig_init(r, true);
    uint8_t buf[512];
    qs_proto_reply rep[32];
    qs_proto_writer w;
    qs_cmd t = tri_cmd(3, 3, 50, 10, 10, 40, 70);
    qs_proto_writer_init(&w, buf, sizeof buf, 0);
    qs_proto_put_cmd(&w, &t);
    qs_proto_put_present(&w, 0, 1); /* the rig's frame 0, this its first message */
    qs_proto_put_stats(&w, 0);
    size_t len = qs_proto_writer_finish(&w);
    assert_int_equal(qs_proto_node_handle(&r->node, buf, len), QS_OK);
    assert_int_equal(r->presents, 1);
    int n = take_replies(&r->node, rep, 16);
    assert_int_equal(n, 2);
    assert_int_equal(rep[0].type, QS_PROTO_STATS_REPLY);
    assert_int_equal(rep[0].u.stats.frames, 1);
    assert_int_equal(rep[0].u.stats.tris, 1);
    assert_int_equal(rep[0].u.stats.msgs_ok, 0); /* counted after the message */
    assert_int_equal(rep[1].type, QS_PROTO_ACK);
    /* render time from the clock shim (7 us per reading, 2 readings per message) */
    assert_int_equal(r->node.stats.render_us_last, 7);
    assert_int_equal(r->node.stats.msgs_ok, 1);
    /* a failing present: the message is applied, the ERROR names the present record */
    r->present_result = QS_EIO;
    qs_proto_writer_init(&w, buf, sizeof buf, r->node.next_seq);
    qs_proto_put_frame(&w, 7); /* PRESENT closed frame 0: a new one */
    qs_proto_put_present(&w, 7, 1);
    qs_proto_put_frame(&w, 8);
    qs_proto_put_cmd(&w, &t);
    len = qs_proto_writer_finish(&w);
    assert_int_equal(qs_proto_node_handle(&r->node, buf, len), QS_OK);
    n = take_replies(&r->node, rep, 16);
    assert_int_equal(n, 2);
    assert_int_equal(rep[0].type, QS_PROTO_ERROR);
    assert_int_equal(rep[0].u.error.reason, QS_PROTO_R_PRESENT_IO);
    assert_int_equal(rep[0].u.error.err, QS_EIO);
    assert_int_equal(rep[0].u.error.index, 1);
    assert_int_equal(rep[1].type, QS_PROTO_ACK);
    assert_int_equal(r->ex.tris_drawn, 2);
    /* STATS with clear, RESET exec: defaults back, buffer black */
    qs_proto_writer_init(&w, buf, sizeof buf, r->node.next_seq);
    qs_proto_put_stats(&w, QS_PROTO_STATS_CLEAR);
    qs_proto_put_stats(&w, 0);
    len = qs_proto_writer_finish(&w);
    assert_int_equal(qs_proto_node_handle(&r->node, buf, len), QS_OK);
    n = take_replies(&r->node, rep, 16);
    assert_int_equal(n, 3);
    assert_int_equal(rep[0].u.stats.tris, 2);
    assert_int_equal(rep[0].u.stats.msgs_ok, 2);
    assert_int_equal(rep[1].u.stats.tris, 0);
    assert_int_equal(rep[1].u.stats.msgs_ok, 0);
    /* RESET of the executor: the default 320x240 does not fit this small buffer: refused
     * (test_reset_exec has a buffer that fits) */
    qs_proto_writer_init(&w, buf, sizeof buf, r->node.next_seq);
    qs_proto_put_reset(&w, QS_PROTO_RESET_EXEC);
    len = qs_proto_writer_finish(&w);
    assert_int_equal(qs_proto_node_handle(&r->node, buf, len), QS_ENOSPC);
    take_replies(&r->node, rep, 16);
    assert_int_equal(rep[0].u.error.reason, QS_PROTO_R_EXEC);
    /* replies beyond the buffer are dropped and counted */
    for (int i = 0; i < 40; i++) qs_proto_node_transport_error(&r->node, QS_ISOTP_R_WRONG_SN);
    assert_true(r->node.stats.replies_dropped > 0);
    n = take_replies(&r->node, rep, 32);
    assert_true(n >= 10);
    assert_int_equal(rep[0].type, QS_PROTO_ERROR);
    assert_int_equal(rep[0].u.error.reason, QS_PROTO_R_TRANSPORT + QS_ISOTP_R_WRONG_SN);
    assert_int_equal(rep[0].u.error.index, QS_PROTO_INDEX_NONE);
    assert_int_equal(r->node.stats.transport_errors, 40);
    /* init errors */
    qs_proto_node nn;
    qs_proto_node_cfg cfg = {0, 0, 0, 0, 0, 0, NULL, 0};
    assert_int_equal(qs_proto_node_init(&nn, &cfg), QS_EINVAL);
    cfg.ex = &r->ex;
    cfg.n_slots = QS_CFG_PROTO_MAX_SLOTS + 1;
    assert_int_equal(qs_proto_node_init(&nn, &cfg), QS_EINVAL);
    qs_proto_slot_mem odd = {(uint8_t *)r->slot_buf + 1, 100};
    cfg.slots = &odd, cfg.n_slots = 1;
    assert_int_equal(qs_proto_node_init(&nn, &cfg), QS_EINVAL);
    free(r);
}

/* RESET of the executor needs a buffer for the default 320x240 frame. */
static void test_reset_exec(void **state)
{
    (void)state;
    static qs_exec ex;
    static uint8_t big[320 * 240 * 3];
    assert_int_equal(qs_exec_init(&ex, big, sizeof big, 0, 0), QS_OK);
    static qs_exec fresh;
    memcpy(&fresh, &ex, sizeof ex);
    qs_cmd c = tri_cmd(3, 3, 200, 10, 10, 200, 70);
    qs_exec_apply(&ex, &c);
    c.type = QS_CMD_VIEWPORT, c.u.viewport.w = 100, c.u.viewport.h = 50;
    qs_exec_apply(&ex, &c);
    c.type = QS_CMD_METHOD, c.u.method = QS_METHOD_FLAT;
    qs_exec_apply(&ex, &c);
    qs_proto_node node;
    qs_proto_node_cfg cfg = {&ex, 0, 0, 0, 0, 0, NULL, 0};
    qs_proto_node_init(&node, &cfg);
    uint8_t buf[64];
    qs_proto_writer w;
    qs_proto_writer_init(&w, buf, sizeof buf, 9);
    qs_proto_put_reset(&w, QS_PROTO_RESET_EXEC | QS_PROTO_RESET_STATS);
    size_t len = qs_proto_writer_finish(&w);
    assert_int_equal(qs_proto_node_handle(&node, buf, len), QS_OK);
    assert_int_equal(ex.fb.width_px, 320);
    assert_int_equal(ex.method, fresh.method);
    assert_memory_equal(&ex.mat, &fresh.mat, sizeof ex.mat);
    for (size_t i = 0; i < sizeof big; i++)
        if (big[i]) fail_msg("pixel byte %zu not cleared", i);
    assert_int_equal(ex.tris_drawn, 0);
}

/* ---- random commands ------------------------------------------------------------------------ */

static void random_cmd(qs_cmd *c, bool valid_only)
{
    memset(c, 0, sizeof *c);
    uint32_t k = rnd() % 200;
    bool bad = !valid_only && rnd() % 60 == 0;
    if (k < 1) {
        c->type = QS_CMD_RESET; /* refused (ENOSPC) with the small test buffers */
    } else if (k < 6) {
        c->type = QS_CMD_VIEWPORT;
        c->u.viewport.w = (uint16_t)rnd_range(1, 80), c->u.viewport.h = (uint16_t)rnd_range(1, 60);
        if (bad) c->u.viewport.w = (uint16_t)(rnd() % 2 ? 0 : 3000);
    } else if (k < 10) {
        c->type = QS_CMD_FORMAT;
        c->u.format = (qs_format)rnd_range(0, QS_FMT_COUNT - 1 + bad);
    } else if (k < 18) {
        c->type = rnd() % 2 ? QS_CMD_CLEAR : QS_CMD_COLOR;
        for (int i = 0; i < 3; i++) c->u.rgb[i] = (uint8_t)rnd();
    } else if (k < 28) {
        c->type = QS_CMD_METHOD;
        c->u.method = (qs_method)rnd_range(0, QS_METHOD_COUNT - 1 + bad);
    } else if (k < 40) {
        c->type = rnd() % 2 ? QS_CMD_LIGHT : QS_CMD_VIEW;
        for (int i = 0; i < 3; i++) c->u.dir[i] = bad ? 0 : rnd_range(-70000, 70000);
        if (!bad && !c->u.dir[0] && !c->u.dir[1] && !c->u.dir[2]) c->u.dir[2] = 1;
    } else if (k < 50) {
        c->type = QS_CMD_MATERIAL;
        c->u.material.ka = rnd_range(0, 65536), c->u.material.kd = rnd_range(0, 65536);
        c->u.material.ks = rnd_range(0, 65536), c->u.material.n = (uint32_t)rnd_range(1, 1000);
        if (bad) c->u.material.n = rnd() % 2 ? 0 : 5000;
    } else {
        bool lit = rnd() % 3 == 0;
        c->type = lit ? QS_CMD_PTRI : QS_CMD_TRI;
        int big = rnd() % 20 == 0;
        for (int v = 0; v < 3; v++) {
            qs_pt_q4 *p = lit ? &c->u.ptri[v].p : &c->u.tri[v].p;
            int32_t lim = big ? QS_COORD_MAX_Q4 : 90 * 16;
            p->x_q4 = rnd_range(big ? -lim : -10 * 16, lim);
            p->y_q4 = rnd_range(big ? -lim : -10 * 16, lim);
            if (bad && v == 1) p->x_q4 = QS_COORD_MAX_Q4 + 1 + (int32_t)(rnd() % 1000);
            for (int i = 0; i < 3; i++) {
                if (lit) c->u.ptri[v].n[i] = (int16_t)rnd_range(-20000, 20000);
                else c->u.tri[v].rgb[i] = (uint8_t)rnd();
            }
        }
    }
}

/* ---- a node on the simulated bus ------------------------------------------------------------- */

typedef struct {
    rig r;             /* exec + buffers (its proto node unused: qs_node has its own) */
    qs_node node;
    uint8_t rx[4096];
} can_rig;

static void ext_on_frame(void *u, const qs_can_frame *f, uint64_t now) { qs_node_on_frame((qs_node *)u, f, now); }
static void ext_poll(void *u, uint64_t now) { qs_node_poll((qs_node *)u, now); }
static uint64_t ext_deadline(void *u) { return qs_node_deadline((const qs_node *)u); }

static pair P;

/* client-side view of the replies that arrived */
typedef struct {
    int acks, errors, stale, bad_replies;
    uint8_t ack_first;
    uint16_t ack_n;
    qs_proto_reply last_error;
    bool have_ack, have_error;
} client_view;
static client_view CV;

static void client_event(pair *p, int end, qs_isotp_ev ev)
{
    if (end != 0 || !(ev.flags & QS_ISOTP_EV_RX_DONE)) return;
    qs_proto_reader rd;
    if (qs_proto_reader_init(&rd, p->l[0].rx_buf, ev.rx_len, 0) != QS_OK) {
        CV.bad_replies++;
        return;
    }
    qs_proto_rec rec;
    bool got;
    while (qs_proto_read(&rd, &rec, &got) == QS_OK && got) {
        qs_proto_reply rep;
        if (qs_proto_decode_reply(&rec, &rep) != QS_OK) {
            CV.bad_replies++;
            continue;
        }
        if (rep.type == QS_PROTO_ACK) {
            if (CV.acks && rep.u.ack.first_seq == CV.ack_first && rep.u.ack.n_records == CV.ack_n)
                CV.stale++; /* the same ACK again: a duplicated reply */
            CV.acks++;
            CV.have_ack = true;
            CV.ack_first = rep.u.ack.first_seq;
            CV.ack_n = rep.u.ack.n_records;
        } else if (rep.type == QS_PROTO_ERROR) {
            CV.errors++;
            CV.have_error = true;
            CV.last_error = rep;
        }
    }
}

static void can_rig_init(can_rig *cr, const qs_isotp_cfg *client, const qs_isotp_cfg *node_link)
{
    rig_init(&cr->r, false);
    static uint8_t crx[512];
    /* the harness: end 0 = client link, end 1 = the node (its link sends through bus 1) */
    assert_int_equal(pair_init(&P, client, node_link, crx, sizeof crx, cr->rx, sizeof cr->rx), 0);
    qs_node_cfg nc;
    memset(&nc, 0, sizeof nc);
    nc.proto.ex = &cr->r.ex;
    nc.proto.slots = cr->r.mem;
    nc.proto.n_slots = 2;
    nc.can = &P.can[1];
    nc.isotp = *node_link;
    nc.node_id = 5;
    nc.rx_buf = cr->rx;
    nc.rx_bytes = sizeof cr->rx;
    assert_int_equal(qs_node_init(&cr->node, &nc), QS_OK);
    cr->node.proto.frame.open = true; /* as after FRAME 0 */
    static ext_end x;
    x.on_frame = ext_on_frame, x.poll = ext_poll, x.deadline = ext_deadline, x.u = &cr->node;
    P.ext[1] = &x;
    P.on_event = client_event;
    memset(&CV, 0, sizeof CV);
}

/* Apply a message's commands locally all or nothing: snapshot, apply in order, restore on the
 * first failure (an independent model of the node's dry run). Returns the failing index or -1. */
static int local_message(qs_exec *ex, uint8_t *fb, const qs_cmd *c, int n, qs_err *err)
{
    static qs_exec save;
    static uint8_t save_fb[FB_BYTES];
    memcpy(&save, ex, sizeof save);
    memcpy(save_fb, fb, FB_BYTES);
    for (int i = 0; i < n; i++) {
        qs_err e = qs_exec_apply(ex, &c[i]);
        if (e != QS_OK) {
            memcpy(ex, &save, sizeof save);
            memcpy(fb, save_fb, FB_BYTES);
            *err = e;
            return i;
        }
    }
    return -1;
}

static void random_link_cfgs(qs_isotp_cfg *client, qs_isotp_cfg *node)
{
    qs_proto_isotp_cfg(client, 5, false);
    qs_proto_isotp_cfg(node, 5, true);
    static const uint8_t dls[] = {8, 12, 16, 20, 24, 32, 48, 64};
    static const uint8_t sts[] = {0, 0, 1, 0xF1, 0xF5};
    bool fd = rnd() % 2;
    client->fd = node->fd = fd;
    client->tx_dl = fd ? dls[rnd() % 8] : 8;
    node->tx_dl = fd ? dls[rnd() % 8] : 8;
    client->pad = node->pad = rnd() % 2;
    node->bs = (uint8_t)(rnd() % 3 == 0 ? rnd() % 8 : 0);
    node->stmin = sts[rnd() % 5];
    client->bs = (uint8_t)(rnd() % 4);
}

/* Send one message and run the bus until the client has an ACK or an ERROR (or a deadline). */
static void exchange(const uint8_t *msg, size_t len, uint64_t max_us)
{
    CV.have_ack = CV.have_error = false;
    assert_int_equal(qs_isotp_send(&P.l[0], msg, len), QS_OK);
    uint64_t end = P.now + max_us;
    for (long steps = 0; steps < 2000000 && !(CV.have_ack || CV.have_error) && P.now < end; steps++) {
        pair_step(&P);
        if (!pair_quiet(&P)) continue;
        uint64_t next = UINT64_MAX;
        for (int i = 0; i < 2; i++) {
            uint64_t d = deadline_end(&P, i);
            if (d < next) next = d;
            if (P.delayed_valid[i] && P.delayed_t[i] < next) next = P.delayed_t[i];
        }
        if (next == UINT64_MAX) next = end;
        P.now = next > P.now ? next : P.now + 1;
    }
}

/* Property: random command lists, batched into random messages, sent over ISO-TP (random
 * link parameters) to a qs_node, equal the same lists applied locally message by message, all
 * or nothing: the same pixels after every message, and ACK exactly where the local run
 * succeeded, ERROR with the same index and error where it refused. */
static void test_property_random_scripts(void **state)
{
    (void)state;
    can_rig *cr = calloc(1, sizeof *cr);
    static qs_exec ref;
    static uint8_t rfb[FB_BYTES];
    static uint32_t rs[64];
    static uint16_t rz[W * H];
    int msgs = 0, refused = 0, cmds = 0;
    for (int run = 0; run < 40; run++) {
        qs_isotp_cfg cc, nc;
        random_link_cfgs(&cc, &nc);
        can_rig_init(cr, &cc, &nc);
        exec_setup(&ref, rfb, rs, sizeof rs, rz);
        cr->r.ex.scratch = rs, cr->r.ex.scratch_bytes = sizeof rs; /* unused: no meshes here */
        uint8_t seq = (uint8_t)rnd();
        for (int m = 0; m < 25; m++) {
            qs_cmd c[40];
            int n = rnd() % 4 ? rnd_range(1, 12) : rnd_range(13, 40);
            for (int i = 0; i < n; i++) random_cmd(&c[i], false);
            uint8_t msg[2048];
            size_t len = build(msg, sizeof msg, seq, c, n);
            qs_err err = QS_OK;
            int bad = local_message(&ref, rfb, c, n, &err);
            exchange(msg, len, 10000000);
            assert_true(CV.have_ack || CV.have_error);
            if (bad < 0) {
                if (!CV.have_ack) fail_msg("run %d msg %d: node refused (%s at %u), local applied", run, m,
                                           qs_proto_reason_name(CV.last_error.u.error.reason),
                                           CV.last_error.u.error.index);
                assert_int_equal(CV.ack_first, seq);
                assert_int_equal(CV.ack_n, n);
                seq = (uint8_t)(seq + n);
            } else {
                refused++;
                assert_true(CV.have_error);
                assert_int_equal(CV.last_error.u.error.index, bad);
                /* the executor's own error; a wire-level refusal (RANGE, NAN) may name another
                 * error than the executor would (e.g. ERANGE before a tri's EINVAL) */
                if (CV.last_error.u.error.reason == QS_PROTO_R_EXEC)
                    assert_int_equal(CV.last_error.u.error.err, err);
            }
            assert_memory_equal(cr->r.fb, rfb, FB_BYTES);
            assert_int_equal(cr->r.ex.fb.width_px, ref.fb.width_px);
            assert_int_equal(cr->r.ex.fb.format, ref.fb.format);
            assert_int_equal(cr->r.ex.tris_drawn, ref.tris_drawn);
            msgs++;
            cmds += n;
        }
        assert_int_equal(P.st[0].ignored + P.st[0].rx_abort + P.st[0].tx_abort, 0);
        assert_int_equal(cr->node.proto.stats.transport_errors, 0);
        pair_free(&P);
    }
    print_message("property: %d messages (%d refused), %d commands\n", msgs, refused, cmds);
    free(cr);
}

/* The text scripts (sim/scenes, the fuzz corpus) parsed by sim/script.h and sent in random
 * batches equal the local run; scripts use a 320x240 viewport, so a bigger buffer here. */
static void test_scripts_sent_equal_local(void **state)
{
    (void)state;
    const char *dirs[] = {"sim/scenes", "tests/fuzz/corpus_script"};
    int files = 0;
    for (int d = 0; d < 2; d++) {
        DIR *dir = opendir(dirs[d]);
        if (!dir) {
            print_message("skipped %s: not found (run from the repository root)\n", dirs[d]);
            continue;
        }
        struct dirent *de;
        while ((de = readdir(dir))) {
            size_t nl = strlen(de->d_name);
            if (nl < 5 || strcmp(de->d_name + nl - 4, ".qss") != 0) continue;
            char path[512], err[256];
            snprintf(path, sizeof path, "%s/%s", dirs[d], de->d_name);
            qsim_script s;
            if (qsim_script_load(path, &s, err, sizeof err) != 0) continue; /* an error script */
            static uint8_t nfb[1024 * 768 * 3], rfb[1024 * 768 * 3];
            static qs_exec nex, rex;
            assert_int_equal(qs_exec_init(&nex, nfb, sizeof nfb, 0, 0), QS_OK);
            assert_int_equal(qs_exec_init(&rex, rfb, sizeof rfb, 0, 0), QS_OK);
            qs_proto_node node;
            qs_proto_node_cfg cfg = {&nex, 0, 0, 0, 0, 0, NULL, 0};
            qs_proto_node_init(&node, &cfg);
            node.frame.open = true; /* as after FRAME 0 */
            static qs_exec save;
            static uint8_t save_fb[sizeof rfb];
            uint8_t msg[4096];
            uint8_t seq = 0;
            for (size_t i = 0; i < s.n;) {
                size_t n = (size_t)rnd_range(1, 30);
                if (n > s.n - i) n = s.n - i;
                size_t len = build(msg, sizeof msg, seq, &s.cmds[i], (int)n);
                memcpy(&save, &rex, sizeof rex);
                memcpy(save_fb, rfb, sizeof rfb);
                bool ok = true;
                for (size_t k = 0; k < n && ok; k++) ok = qs_exec_apply(&rex, &s.cmds[i + k]) == QS_OK;
                if (!ok) memcpy(&rex, &save, sizeof rex), memcpy(rfb, save_fb, sizeof rfb);
                qs_err e = qs_proto_node_handle(&node, msg, len);
                assert_int_equal(e == QS_OK, ok);
                uint8_t out[QS_CFG_PROTO_REPLY_MAX];
                (void)qs_proto_node_take_reply(&node, out, sizeof out);
                if (ok) seq = (uint8_t)(seq + n);
                i += n;
            }
            assert_memory_equal(nfb, rfb, sizeof rfb);
            qsim_script_free(&s);
            files++;
        }
        closedir(dir);
    }
    print_message("scripts: %d files sent and compared\n", files);
}

/* ---- frame soak: random CAN faults at three rates, a client resending refused frames ------------
 * Frames of three messages each - [RESET (sequence only), FRAME k, CLEAR], [TRI, TRI],
 * [TRI, PRESENT k 3] - over ISO-TP with every CAN frame, both directions, dropped,
 * duplicated, held back (reordered) or bit-flipped with probability p. The client resends a
 * message without a reply or with a transport ERROR, and the whole frame on NO_FRAME,
 * FRAME_ID, FRAME_COUNT or SEQ_GAP; before a message the node's protocol state restarts with
 * probability 2p (a reboot mid-frame). Every frame the node presents must equal the local
 * rendering of that whole frame; every frame must converge. QS_SOAK_FRAMES sets the frames per
 * rate (default 150; the long run in the notes used 10000). */
static struct {
    double p;
    uint8_t shown[FB_BYTES];
    int presents;
    long faults;
} SK;

static qs_err soak_present(void *user, const qs_fb *fb)
{
    (void)user;
    memcpy(SK.shown, fb->pixels, FB_BYTES);
    SK.presents++;
    return QS_OK;
}

static fault_act soak_fault(pair *p, int dir, size_t k, qs_can_frame *f, uint64_t *delay)
{
    (void)p, (void)dir, (void)k, (void)delay;
    if ((double)(rnd() % 1000000u) >= SK.p * 1e6) return ACT_DELIVER;
    SK.faults++;
    switch (rnd() % 4) {
    case 0: return ACT_DROP;
    case 1: return ACT_DUP;
    case 2: return ACT_HOLD;
    default:
        if (f->len) f->data[rnd() % f->len] ^= (uint8_t)(1u << (rnd() % 8)); /* past CAN's CRC */
        return ACT_DELIVER;
    }
}

static void test_frame_soak(void **state)
{
    (void)state;
    const char *env = getenv("QS_SOAK_FRAMES");
    const int frames = env && atoi(env) > 0 ? atoi(env) : 150;
    can_rig *cr = calloc(1, sizeof *cr);
    static qs_exec ref;
    static uint8_t rfb[FB_BYTES];
    static uint32_t rs[64];
    static uint16_t rz[W * H];
    const double rates[3] = {0.001, 0.01, 0.05};
    for (int ri = 0; ri < 3; ri++) {
        qs_isotp_cfg cc, nc;
        qs_proto_isotp_cfg(&cc, 5, false);
        qs_proto_isotp_cfg(&nc, 5, true);
        cc.n_bs_us = cc.n_cr_us = nc.n_bs_us = nc.n_cr_us = 5000;
        can_rig_init(cr, &cc, &nc);
        cr->node.proto.cfg.present = soak_present; /* the rig's node has none */
        cr->node.proto.frame.open = false;        /* as started */
        memset(&SK, 0, sizeof SK);
        SK.p = rates[ri];
        P.fault = soak_fault;
        exec_setup(&ref, rfb, rs, sizeof rs, rz);
        long presented = 0, frame_resends = 0, msg_resends = 0, refused0 = 0, restarts = 0, terr = 0;
        uint8_t seq = 0;
        for (int k = 0; k < frames; k++) {
            const uint16_t id = (uint16_t)(k + 1);
            qs_cmd c[5];
            memset(c, 0, sizeof c);
            c[0].type = QS_CMD_CLEAR, c[0].u.rgb[0] = (uint8_t)k, c[0].u.rgb[1] = (uint8_t)(k * 7), c[0].u.rgb[2] = 40;
            for (int i = 1; i < 5; i++) {
                int x = (int)(rnd() % W), y = (int)(rnd() % H);
                c[i] = tri_cmd(x, y, (x + 30) % W, y, x, (y + 25) % H, (uint8_t)(k + i));
            }
            /* the local rendering of the whole frame */
            qs_err err;
            assert_int_equal(local_message(&ref, rfb, c, 5, &err), -1);
            int attempts = 0;
            bool done = false;
            while (!done) {
                /* the frame from its first message; the RESET resynchronises the sequence */
                static uint8_t m[3][256];
                size_t len[3];
                uint8_t first[3], nrec[3];
                for (int j = 0; j < 3; j++) {
                    qs_proto_writer w;
                    first[j] = seq;
                    assert_int_equal(qs_proto_writer_init(&w, m[j], sizeof m[j], seq), QS_OK);
                    if (j == 0) {
                        assert_int_equal(qs_proto_put_reset(&w, 0), QS_OK);
                        assert_int_equal(qs_proto_put_frame(&w, id), QS_OK);
                        assert_int_equal(qs_proto_put_cmd(&w, &c[0]), QS_OK);
                    } else {
                        assert_int_equal(qs_proto_put_cmd(&w, &c[2 * j - 1]), QS_OK);
                        assert_int_equal(qs_proto_put_cmd(&w, &c[2 * j]), QS_OK);
                        if (j == 2) assert_int_equal(qs_proto_put_present(&w, id, 3), QS_OK);
                    }
                    nrec[j] = (uint8_t)w.n_records;
                    seq = (uint8_t)(seq + w.n_records);
                    len[j] = qs_proto_writer_finish(&w);
                }
                bool restart = false;
                for (int j = 0; j < 3 && !restart;) {
                    assert_true(attempts++ < 400); /* converges */
                    if ((double)(rnd() % 1000000u) < SK.p * 2e6) { /* the node restarts: its state is lost */
                        qs_proto_node_cfg pc = cr->node.proto.cfg;
                        refused0 += (long)cr->node.proto.stats.msgs_bad; /* the counters restart too */
                        terr += (long)cr->node.proto.stats.transport_errors;
                        assert_int_equal(qs_proto_node_init(&cr->node.proto, &pc), QS_OK);
                        restarts++;
                    }
                    const int shown0 = SK.presents;
                    exchange(m[j], len[j], 40000);
                    bool acked = CV.have_ack && CV.ack_first == first[j] && CV.ack_n == nrec[j];
                    if (CV.have_error && CV.last_error.u.error.reason == QS_PROTO_R_SEQ_DUP &&
                        CV.last_error.u.error.next_seq == (uint8_t)(first[j] + nrec[j]))
                        acked = true; /* applied, its ACK lost */
                    if (!acked && CV.have_error) {
                        const uint8_t why = CV.last_error.u.error.reason;
                        if (why == QS_PROTO_R_NO_FRAME || why == QS_PROTO_R_FRAME_ID || why == QS_PROTO_R_FRAME_COUNT ||
                            why == QS_PROTO_R_SEQ_GAP)
                            restart = true;
                    }
                    /* let the bus settle before the next attempt */
                    uint64_t settle = P.now + 20000;
                    while (P.now < settle) {
                        pair_step(&P);
                        if (pair_quiet(&P)) P.now += 500;
                    }
                    if (!qs_isotp_tx_idle(&P.l[0])) qs_isotp_reset(&P.l[0]);
                    if (SK.presents != shown0) { /* whatever was presented is this whole frame */
                        assert_memory_equal(SK.shown, rfb, FB_BYTES);
                        presented++;
                    }
                    if (acked) {
                        if (j == 2) done = true;
                        j++;
                    } else if (!restart) {
                        msg_resends++;
                    }
                }
                if (restart && !done) frame_resends++;
            }
            assert_memory_equal(SK.shown, rfb, FB_BYTES);
        }
        refused0 += (long)cr->node.proto.stats.msgs_bad;
        terr += (long)cr->node.proto.stats.transport_errors;
        print_message("soak p=%.3f: %d frames, %ld presented (every one whole), %ld frames resent, %ld messages resent, "
                      "%ld node restarts, %ld CAN faults, %ld messages refused by the node, %ld transport errors\n",
                      SK.p, frames, presented, frame_resends, msg_resends, restarts, SK.faults, refused0, terr);
        assert_true(presented >= frames); /* each frame at least once (a repeat presents again) */
        if (ri == 2) assert_true(SK.faults > frames && restarts > 0 && frame_resends > 0); /* the faults did happen */
        pair_free(&P);
    }
    free(cr);
}

/* ---- end-to-end fault injection with a retransmitting client ---------------------------------- */

typedef struct {
    int kind;              /* 0 drop, 1 duplicate, 2 hold (reorder), 3 corrupt a byte, 4 truncate,
                              5 delay beyond the timeouts */
    int dir;
    size_t at;             /* frame index (per direction) to hit */
    bool armed, fired;
    int faults;
    int noticed_before;    /* error signals counted when the fault fired */
} e2e_fault;
static e2e_fault EF;

static int error_signals(const can_rig *cr)
{
    return P.st[0].ignored + P.st[0].rx_abort + P.st[0].tx_abort + CV.errors + CV.bad_replies +
           (int)cr->node.proto.stats.transport_errors + (int)cr->node.proto.stats.msgs_bad +
           CV.stale;
}
static can_rig *E2E_RIG;
static int TIMEOUTS;

static fault_act e2e_inject(pair *p, int dir, size_t k, qs_can_frame *f, uint64_t *delay)
{
    if (!EF.armed || dir != EF.dir || k != EF.at) return ACT_DELIVER;
    EF.armed = false;
    EF.fired = true;
    EF.faults++;
    EF.noticed_before = error_signals(E2E_RIG) + TIMEOUTS;
    switch (EF.kind) {
    case 0: return ACT_DROP;
    case 1: return ACT_DUP;
    case 2: return ACT_HOLD;
    case 3:
    case 4: {
        /* the bytes that carry PCI or data (no pad or fill byte), and of a FC only the first:
         * its BS and STmin only change the pace */
        const qs_isotp *rx = dir == 0 ? &E2E_RIG->node.link : &p->l[0];
        unsigned pci = f->data[0] >> 4, used = f->len;
        if (pci == 0) used = f->len <= 8 ? 1u + (f->data[0] & 15u) : 2u + f->data[1];
        if (pci == 2 && rx->rx_state == 1) {
            uint32_t rem = rx->rx_len - rx->rx_pos, room = rx->rx_dl - 1u;
            used = 1u + (rem < room ? rem : room);
        }
        if (pci == 3) used = 1;
        if (used > f->len) used = f->len;
        if (used == 0) used = 1;
        if (EF.kind == 3) f->data[rnd() % used] ^= (uint8_t)(1u << (rnd() % 8));
        else f->len = (uint8_t)(used - 1u); /* cut into the used bytes */
        return ACT_DELIVER;
    }
    default: *delay = 50000; return ACT_DELAY;
    }
}

static void test_fault_injection_end_to_end(void **state)
{
    (void)state;
    can_rig *cr = calloc(1, sizeof *cr);
    E2E_RIG = cr;
    static qs_exec ref;
    static uint8_t rfb[FB_BYTES];
    static uint32_t rs[64];
    static uint16_t rz[W * H];
    static uint8_t refs[61][FB_BYTES]; /* the local image after k messages */
    int total_faults = 0, attempts_total = 0, unnoticed = 0;
    for (int run = 0; run < 24; run++) {
        qs_isotp_cfg cc, nc;
        random_link_cfgs(&cc, &nc);
        cc.n_bs_us = cc.n_cr_us = nc.n_bs_us = nc.n_cr_us = 5000;
        nc.bs = run % 3 ? 0 : 3;
        nc.stmin = 0;
        can_rig_init(cr, &cc, &nc);
        exec_setup(&ref, rfb, rs, sizeof rs, rz);
        P.fault = e2e_inject;
        memset(&EF, 0, sizeof EF);
        TIMEOUTS = 0;
        /* 60 messages of valid commands; local images after each */
        enum { NM = 60 };
        static uint8_t msgs[NM][1024];
        size_t lens[NM];
        int nrec[NM];
        uint8_t first[NM];
        uint8_t seq = (uint8_t)rnd();
        memcpy(refs[0], rfb, FB_BYTES);
        for (int m = 0; m < NM; m++) {
            qs_cmd c[24];
            int n = rnd_range(1, 24);
            for (int i = 0; i < n; i++) {
                do random_cmd(&c[i], true);
                while (c[i].type == QS_CMD_RESET || c[i].type == QS_CMD_VIEWPORT ||
                       c[i].type == QS_CMD_FORMAT);
            }
            qs_err err;
            if (local_message(&ref, rfb, c, n, &err) >= 0) { /* e.g. phong + tri: use a clear */
                n = 1;
                c[0].type = QS_CMD_CLEAR;
                c[0].u.rgb[0] = (uint8_t)m;
                assert_int_equal(local_message(&ref, rfb, c, n, &err), -1);
            }
            memcpy(refs[m + 1], rfb, FB_BYTES);
            lens[m] = build(msgs[m], sizeof msgs[m], seq, c, n);
            nrec[m] = n;
            first[m] = seq;
            seq = (uint8_t)(seq + n);
        }
        int m = 0, attempts = 0;
        while (m < NM) {
            assert_true(attempts++ < 20 * NM);
            /* arm a fault in about half the attempts, only when the last one was noticed */
            if (!EF.fired && rnd() % 2) {
                EF.kind = (int)(rnd() % 6);
                EF.dir = rnd() % 4 == 0; /* mostly client -> node */
                EF.at = P.count[EF.dir] + rnd() % 6;
                EF.armed = true;
            }
            exchange(msgs[m], lens[m], 40000);
            /* never a partial draw: the node's image is the local one after msgs_ok messages */
            uint32_t ok = cr->node.proto.stats.msgs_ok;
            assert_true(ok <= (uint32_t)m + 1);
            assert_memory_equal(cr->r.fb, refs[ok], FB_BYTES);
            bool done = false;
            if (CV.have_ack && CV.ack_first == first[m] && CV.ack_n == nrec[m]) done = true;
            else if (CV.have_ack) CV.stale++; /* an ACK of an earlier attempt's repeat */
            if (CV.have_error && CV.last_error.u.error.reason == QS_PROTO_R_SEQ_DUP &&
                CV.last_error.u.error.seq == first[m] &&
                CV.last_error.u.error.next_seq == (uint8_t)(first[m] + nrec[m]))
                done = true; /* already applied: the ack was lost */
            if (!CV.have_ack && !CV.have_error) TIMEOUTS++;
            /* let the bus settle (late frames, pending errors) before the next attempt */
            uint64_t settle = P.now + 20000;
            while (P.now < settle) {
                pair_step(&P);
                if (pair_quiet(&P)) P.now += 500;
            }
            if (!qs_isotp_tx_idle(&P.l[0])) qs_isotp_reset(&P.l[0]);
            if (EF.fired) {
                int now_signals = error_signals(cr) + TIMEOUTS;
                if (now_signals > EF.noticed_before) EF.fired = false; /* noticed */
                else if (done) {
                    /* a fault nothing noticed: allowed only if the message arrived intact */
                    unnoticed++;
                    EF.fired = false;
                }
            }
            if (done) m++;
        }
        assert_memory_equal(cr->r.fb, refs[NM], FB_BYTES);
        assert_int_equal(cr->node.proto.stats.msgs_ok, NM);
        total_faults += EF.faults;
        attempts_total += attempts;
        pair_free(&P);
    }
    print_message("end-to-end: %d faults in %d attempts, %d unnoticed (harmless)\n", total_faults,
                  attempts_total, unnoticed);
    assert_true(total_faults > 200);
    assert_true(unnoticed * 10 <= total_faults); /* only held frames nothing overtook, late FCs */
    free(cr);
}


/* ---- bus efficiency: every frame of the real encoder, ISO-TP and node, worst-case stuffing --- */

/* Worst-case bits of one frame with an 11-bit ID. Classic: 8n + 47 + floor((34 + 8n - 1) / 4)
 * (SOF to CRC stuffed, 3-bit IFS included). CAN FD: arbitration phase SOF..BRS (17 bits, 4
 * stuff bits) and CRC delimiter, ACK, EOF, IFS (13 bits) at the nominal rate; data phase ESI,
 * DLC, data with their dynamic stuff bits, stuff count (4), CRC 17 (n <= 16) or 21, and the
 * fixed stuff bits (6 or 7) at the data rate. Returns nominal and data-phase bits. */
static void frame_bits(const qs_can_frame *f, uint32_t *nom, uint32_t *dat)
{
    uint32_t n = f->len;
    if (!(f->flags & QS_CAN_FLAG_FD)) {
        *nom = 8 * n + 47 + (34 + 8 * n - 1) / 4;
        *dat = 0;
        return;
    }
    uint32_t crc = n <= 16 ? 17 : 21, fsb = n <= 16 ? 6 : 7;
    *nom = 17 + 4 + 13;
    *dat = 5 + 8 * n + (21 + 8 * n) / 4 - 4 + 4 + crc + fsb;
}

typedef struct { uint64_t frames, nom, dat; } bus_bits;

static void count_bits(const bus *b, bus_bits *acc)
{
    for (size_t i = 0; i < b->sent && i < BUS_LOG; i++) {
        uint32_t nb, db;
        frame_bits(&b->log[i], &nb, &db);
        acc->frames++, acc->nom += nb, acc->dat += db;
    }
}

/* One configuration: `msgs` messages (triangles, or mesh chunks if blob) through a qs_node;
 * returns the bus time in us at the given rates and prints a table row. */
static double measure(const char *name, bool fd, uint32_t nom_bps, uint32_t dat_bps, int kind,
                      double *payload_bytes, double *units)
{
    can_rig *cr = calloc(1, sizeof *cr);
    qs_isotp_cfg cc, nc;
    qs_proto_isotp_cfg(&cc, 5, false);
    qs_proto_isotp_cfg(&nc, 5, true);
    cc.fd = nc.fd = fd;
    cc.tx_dl = nc.tx_dl = fd ? 64 : 8;
    can_rig_init(cr, &cc, &nc);
    cr->r.mem[0].cap = SLOT_BYTES; /* (blob chunks go to slot 0) */
    static uint8_t msg[4095];
    bus_bits acc = {0, 0, 0};
    uint8_t seq = 0;
    *payload_bytes = *units = 0;
    uint32_t off = 0;
    for (int m = 0; m < (kind == 2 ? 2 : 4); m++) { /* full messages only */
        qs_proto_writer w;
        qs_proto_writer_init(&w, msg, sizeof msg, seq);
        if (kind == 2 && m == 0) qs_proto_put_mesh_begin(&w, 0, SLOT_BYTES, 0);
        for (;;) {
            qs_err e;
            if (kind == 2) {
                static uint8_t chunk[QS_PROTO_DATA_MAX];
                e = off + QS_PROTO_DATA_MAX > SLOT_BYTES ? QS_ENOSPC
                                                          : qs_proto_put_mesh_data(&w, 0, off, chunk, QS_PROTO_DATA_MAX);
                if (e == QS_OK) off += QS_PROTO_DATA_MAX, *payload_bytes += QS_PROTO_DATA_MAX;
            } else {
                qs_cmd c = kind == 1 ? tri_cmd(1, 1, 5, 1, 1, 5, 7) : tri_cmd(1, 1, 5, 1, 1, 5, 7);
                if (kind == 1) { /* lit triangles */
                    qs_cmd p;
                    memset(&p, 0, sizeof p);
                    p.type = QS_CMD_PTRI;
                    for (int v = 0; v < 3; v++) p.u.ptri[v].p = c.u.tri[v].p, p.u.ptri[v].n[2] = 16384;
                    c = p;
                }
                e = qs_proto_put_cmd(&w, &c);
                if (e == QS_OK) *payload_bytes += kind == 1 ? 36 : 27, *units += 1;
            }
            if (e != QS_OK) break;
        }
        size_t len = qs_proto_writer_finish(&w);
        P.b[0].sent = P.b[1].sent = 0; /* count this exchange only */
        exchange(msg, len, 100000000);
        assert_true(CV.have_ack && !CV.have_error);
        pair_run(&P, 100000); /* the ack's last frames */
        assert_true(P.b[0].sent <= BUS_LOG && P.b[1].sent <= BUS_LOG);
        count_bits(&P.b[0], &acc);
        count_bits(&P.b[1], &acc);
        seq = (uint8_t)(seq + w.n_records);
    }
    if (kind == 2) *units = *payload_bytes;
    double us = (double)acc.nom * 1e6 / nom_bps + (double)acc.dat * 1e6 / (dat_bps ? dat_bps : 1);
    /* the raw bus limit: back-to-back frames of 8 (64) data bytes, no transport or protocol */
    qs_can_frame raw = {0x605, fd ? 64 : 8, fd ? QS_CAN_FLAG_FD | QS_CAN_FLAG_BRS : 0, {0}};
    uint32_t rn, rd;
    frame_bits(&raw, &rn, &rd);
    double raw_us = rn * 1e6 / nom_bps + rd * 1e6 / (dat_bps ? dat_bps : 1);
    double raw_Bps = raw.len / raw_us * 1e6, Bps = *payload_bytes / us * 1e6;
    double bits = (double)acc.nom + (double)acc.dat;
    print_message("%-34s %7.0f %s  %6.0f B/s  %.4f B/bit  raw %6.0f B/s (%.4f B/bit)  %4.1f%% of raw  "
                  "[%llu frames, %.0f payload bytes]\n",
                  name, *units / us * 1e6, kind == 2 ? "B/s  " : "tri/s", Bps, *payload_bytes / bits, raw_Bps,
                  raw.len / (double)(rn + rd), 100.0 * Bps / raw_Bps, (unsigned long long)acc.frames,
                  *payload_bytes);
    pair_free(&P);
    free(cr);
    return us;
}

static void test_bus_efficiency(void **state)
{
    (void)state;
    double pb, u;
    print_message("throughput with 4095-byte messages, BS 0, STmin 0, acks and FCs counted, worst-case stuffing\n");
    measure("tri, classic 500 kbit/s", false, 500000, 0, 0, &pb, &u);
    measure("tri, classic 1 Mbit/s", false, 1000000, 0, 0, &pb, &u);
    measure("tri, FD 500k/2M, 64-byte frames", true, 500000, 2000000, 0, &pb, &u);
    measure("ptri, classic 500 kbit/s", false, 500000, 0, 1, &pb, &u);
    measure("ptri, classic 1 Mbit/s", false, 1000000, 0, 1, &pb, &u);
    measure("ptri, FD 500k/2M, 64-byte frames", true, 500000, 2000000, 1, &pb, &u);
    measure("mesh upload, classic 500 kbit/s", false, 500000, 0, 2, &pb, &u);
    measure("mesh upload, classic 1 Mbit/s", false, 1000000, 0, 2, &pb, &u);
    measure("mesh upload, FD 500k/2M", true, 500000, 2000000, 2, &pb, &u);
    /* the frame formula against the standard's worst case: 8 bytes classic = 135 bits */
    qs_can_frame f = {1, 8, 0, {0}};
    uint32_t nb, db;
    frame_bits(&f, &nb, &db);
    assert_int_equal(nb, 135);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_codec_roundtrip),
        cmocka_unit_test(test_doc_example),
        cmocka_unit_test(test_sequence_numbers),
        cmocka_unit_test(test_atomic_messages),
        cmocka_unit_test(test_exec_check_matches_apply),
        cmocka_unit_test(test_mesh_upload_and_draw),
        cmocka_unit_test(test_frames),
        cmocka_unit_test(test_present_stats_reset),
        cmocka_unit_test(test_reset_exec),
        cmocka_unit_test(test_property_random_scripts),
        cmocka_unit_test(test_scripts_sent_equal_local),
        cmocka_unit_test(test_fault_injection_end_to_end),
        cmocka_unit_test(test_frame_soak),
        cmocka_unit_test(test_bus_efficiency),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
