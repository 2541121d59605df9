/* SPDX-License-Identifier: MIT */
/* firmware/proto node: qs_node on CAN frames (ISO-TP) and qs_proto_node messages, replies. */
/* Build: cc ... -Ifirmware/include -Ifirmware/config -Itests/unit (test_rng.h) ... -lcmocka */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <string.h>

#include "qshade/proto.h"
#include "test_rng.h"
#include "proto/doc_example.h"

#define FB (320 * 240 * 3)
#define RMAX sizeof(((qs_proto_node *)0)->reply) /* the node's reply buffer, 192 bytes */
#define SLOT_BYTES 256u

static qs_exec ex;
static uint8_t fb[FB];
static uint16_t slot_buf[2][SLOT_BYTES / 2];
static qs_proto_slot_mem mem[2];
static qs_proto_node pn;
static uint8_t reply_seq; /* the seq the node's next reply record must carry */

/* bitwise CRC-32 (IEEE, reflected), independent of qs_crc32 */
static uint32_t crc32_ref(const uint8_t *p, size_t n)
{
    uint32_t c = 0xFFFFFFFFu;
    while (n--) {
        c ^= *p++;
        for (int k = 0; k < 8; k++) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return ~c;
}
static size_t seal(uint8_t *m, size_t n) /* append the CRC (LE) */
{
    uint32_t c = crc32_ref(m, n);
    for (int i = 0; i < 4; i++) m[n + (size_t)i] = (uint8_t)(c >> (8 * i));
    return n + 4;
}

static void exec_start(void)
{
    assert_int_equal(qs_exec_init(&ex, fb, sizeof fb, 0, 0), QS_OK);
    for (int i = 0; i < 2; i++) mem[i].buf = (uint8_t *)slot_buf[i], mem[i].cap = SLOT_BYTES;
}
/* a node without present callback and clock (test_proto.c covers PRESENT, STATS, RESET) */
static void rig(void)
{
    exec_start();
    reply_seq = 0;
    qs_proto_node_cfg c = {&ex, mem, 2, NULL, NULL, NULL, NULL, 0};
    assert_int_equal(qs_proto_node_init(&pn, &c), QS_OK);
    pn.frame.open = true; /* as after a FRAME record: drawing allowed (test_frames: the rules) */
}

/* ---- message building and replies ------------------------------------------------------------ */

static uint8_t msg[1024];
static qs_proto_writer w;
static void begin(uint8_t seq) { assert_int_equal(qs_proto_writer_init(&w, msg, sizeof msg, seq), QS_OK); }
static void raw(uint8_t type, const uint8_t *p, size_t n) { assert_int_equal(qs_proto_put_raw(&w, type, p, n), QS_OK); }
static void put(qs_cmd c) { assert_int_equal(qs_proto_put_cmd(&w, &c), QS_OK); }
static qs_err handle(void) { return qs_proto_node_handle(&pn, msg, qs_proto_writer_finish(&w)); }

static qs_cmd tri(int x0, int y0, int x1, int y1, int x2, int y2, uint8_t g)
{
    qs_cmd c;
    memset(&c, 0, sizeof c);
    c.type = QS_CMD_TRI;
    const int xy[6] = {x0, y0, x1, y1, x2, y2};
    for (int v = 0; v < 3; v++) {
        c.u.tri[v].p.x_q4 = xy[2 * v] * 16, c.u.tri[v].p.y_q4 = xy[2 * v + 1] * 16;
        c.u.tri[v].rgb[0] = 200, c.u.tri[v].rgb[1] = (uint8_t)(g + 20 * v), c.u.tri[v].rgb[2] = 9;
    }
    return c;
}

/* Take the pending reply (CRC checked independently) and decode it; returns the count. */
static int take(qs_proto_reply *out, int max)
{
    uint8_t b[RMAX];
    size_t n = qs_proto_node_take_reply(&pn, b, sizeof b);
    if (n == 0) return 0;
    assert_true(n >= 9 && b[0] == QS_PROTO_VERSION);
    uint32_t c = crc32_ref(b, n - 4);
    assert_memory_equal(b + n - 4, ((uint8_t[4]){(uint8_t)c, (uint8_t)(c >> 8), (uint8_t)(c >> 16), (uint8_t)(c >> 24)}), 4);
    qs_proto_reader rd;
    assert_int_equal(qs_proto_reader_init(&rd, b, n, NULL), QS_OK);
    qs_proto_rec rec;
    bool got;
    int k = 0;
    while (qs_proto_read(&rd, &rec, &got) == QS_OK && got) {
        assert_true(k < max);
        assert_int_equal(qs_proto_decode_reply(&rec, &out[k]), QS_OK);
        assert_int_equal(out[k++].seq, reply_seq++); /* one counter over every reply */
    }
    return k;
}
static void expect_ack(uint8_t first, uint16_t n)
{
    qs_proto_reply r[8];
    assert_int_equal(take(r, 8), 1);
    assert_int_equal(r[0].type, QS_PROTO_ACK);
    assert_true(r[0].u.ack.first_seq == first && r[0].u.ack.n_records == n);
}
static void expect_error(uint8_t seq, uint16_t index, uint8_t type, qs_err e, uint8_t reason)
{
    qs_proto_reply r[8];
    assert_int_equal(take(r, 8), 1);
    assert_int_equal(r[0].type, QS_PROTO_ERROR);
    assert_int_equal(r[0].u.error.reason, reason);
    assert_int_equal(r[0].u.error.err, e);
    assert_true(r[0].u.error.index == index && r[0].u.error.type == type && r[0].u.error.seq == seq);
    assert_int_equal(r[0].u.error.next_seq, pn.next_seq);
}

/* ---- qs_node on CAN frames ------------------------------------------------------------------ */

static struct { qs_can_frame f[64]; int n; } bus;
static qs_err cap_send(void *ctx, const qs_can_frame *f)
{
    (void)ctx;
    if (bus.n >= 64) return QS_ENOSPC;
    bus.f[bus.n++] = *f;
    return QS_OK;
}
static const qs_hal_can can = {&bus, cap_send, NULL};
static qs_node node;
static uint8_t rxbuf[4095];

static int presents;
static qs_err count_present(void *user, const qs_fb *f)
{
    (void)user, (void)f;
    presents++;
    return QS_OK;
}
static void node_start(bool fd)
{
    exec_start();
    qs_node_cfg c;
    memset(&c, 0, sizeof c);
    c.proto.ex = &ex, c.proto.slots = mem, c.proto.n_slots = 2;
    c.proto.present = count_present;
    presents = 0;
    qs_isotp_cfg_default(&c.isotp, 0, 0);
    c.isotp.fd = fd, c.isotp.tx_dl = fd ? 64 : 8;
    c.can = &can, c.node_id = 5, c.rx_buf = rxbuf, c.rx_bytes = sizeof rxbuf;
    assert_int_equal(qs_node_init(&node, &c), QS_OK);
    bus.n = 0;
}
static void feed(uint32_t id, const uint8_t *d, uint8_t len, uint8_t flags)
{
    qs_can_frame f;
    memset(&f, 0, sizeof f);
    f.id = id, f.len = len, f.flags = flags;
    memcpy(f.data, d, len);
    qs_node_on_frame(&node, &f, 1000);
}
static void assert_frame(int i, uint32_t id, const uint8_t *d, uint8_t len)
{
    assert_true(i < bus.n && bus.f[i].id == id && bus.f[i].len == len);
    assert_memory_equal(bus.f[i].data, d, len);
}
/* a request on classic CAN: FF (the node's FC checked) + CFs, or one SF */
static void send_frames(const uint8_t *m, size_t len)
{
    uint8_t d[8] = {(uint8_t)(0x10 | (len >> 8)), (uint8_t)len};
    memcpy(d + 2, m, 6);
    int at = bus.n;
    feed(0x605, d, 8, 0);
    assert_frame(at, 0x685, (const uint8_t[]){0x30, 0, 0}, 3);
    uint8_t sn = 1;
    for (size_t pos = 6; pos < len; pos += 7, sn = (uint8_t)((sn + 1) & 15)) {
        size_t n = len - pos < 7 ? len - pos : 7;
        d[0] = (uint8_t)(0x20 | sn);
        memcpy(d + 1, m + pos, n);
        feed(0x605, d, (uint8_t)(n + 1), 0);
    }
}
/* the node's reply starting at bus.f[i]: a classic FF answered by our FC, then CFs */
static size_t reply_frames(int i, uint8_t *out)
{
    assert_true(i < bus.n && bus.f[i].id == 0x685 && (bus.f[i].data[0] >> 4) == 1 && bus.f[i].len == 8);
    size_t len = (size_t)(bus.f[i].data[0] & 15) << 8 | bus.f[i].data[1], got = 6;
    memcpy(out, bus.f[i].data + 2, 6);
    assert_int_equal(bus.n, i + 1); /* nothing more before our FC */
    feed(0x605, (const uint8_t[]){0x30, 0, 0}, 3, 0);
    for (uint8_t sn = 1; got < len; sn = (uint8_t)((sn + 1) & 15)) {
        assert_true(++i < bus.n);
        size_t n = len - got < 7 ? len - got : 7;
        assert_int_equal(bus.f[i].data[0], 0x20 | sn);
        assert_int_equal(bus.f[i].len, n + 1);
        memcpy(out + got, bus.f[i].data + 1, n), got += n;
    }
    assert_int_equal(bus.n, i + 1);
    return len;
}

/* docs/protocol.md section 3, frame for frame: the request, the node's FC, ACK, then a repeat
 * refused with the documented ERROR bytes */
static const uint8_t doc_msg[60] = {
    0x02, 0x23, 0x10, 0x02, 0x01, 0x00, 0x01, 0x11, 0x04, 0x40, 0x01, 0xf0, 0x00, 0x03, 0x12, 0x03,
    0x00, 0x00, 0x00, 0x09, 0x13, 0x1b, 0xa0, 0x00, 0x00, 0xa0, 0x00, 0x00, 0xff, 0xff, 0x09, 0xc0,
    0x12, 0x00, 0x80, 0x02, 0x00, 0xff, 0x3b, 0x09, 0x60, 0x09, 0x00, 0x60, 0x0e, 0x00, 0xff, 0x77,
    0x09, 0x20, 0x14, 0x04, 0x01, 0x00, 0x01, 0x00, 0x55, 0x72, 0x9f, 0x15};

static void test_doc_frames_classic(void **state)
{
    (void)state;
    node_start(false);
    feed(0x605, doc_frames[0], 8, 0);
    assert_int_equal(bus.n, 1);
    assert_frame(0, 0x685, (const uint8_t[]){0x30, 0x00, 0x00}, 3);
    for (int i = 1; i < 8; i++) feed(0x605, doc_frames[i], doc_frame_len[i], 0);
    assert_int_equal(ex.tris_drawn, 0); /* not before the last frame */
    feed(0x605, doc_frames[8], doc_frame_len[8], 0);
    assert_int_equal(ex.tris_drawn, 1);
    assert_int_equal(presents, 1);
    const uint8_t *px = fb + (100 * 320 + 150) * 3; /* inside: R 255, G between, B 9 */
    assert_true(px[0] == 255 && px[1] >= 59 && px[2] == 9 && fb[(5 * 320 + 5) * 3] == 0);
    uint8_t rep[64];
    static const uint8_t want[11] = {0x02, 0x80, 0x00, 0x03, 0x10, 0x05, 0x00, 0x54, 0x22, 0xa7, 0x67};
    assert_int_equal(qs_node_deadline(&node), 1000 + 1000000); /* N_Bs for our FC */
    assert_int_equal(reply_frames(1, rep), 11);
    assert_memory_equal(rep, want, 11);
    assert_int_equal(qs_node_deadline(&node), UINT64_MAX);
    /* the same message again: a repeat */
    for (int i = 0; i < 9; i++) feed(0x605, doc_frames[i], doc_frame_len[i], 0);
    assert_int_equal(ex.tris_drawn, 1);
    assert_int_equal(presents, 1);
    static const uint8_t err[15] = {0x02, 0x81, 0x01, 0x07, 0x10, 0x00, 0x00, 0x23, 0x04, 0x06, 0x15, 0xe7, 0x00, 0x45, 0xce};
    assert_int_equal(reply_frames(bus.n - 1, rep), 15);
    assert_memory_equal(rep, err, 15);
    assert_int_equal(node.proto.stats.msgs_ok, 1);
    assert_int_equal(node.proto.stats.msgs_bad, 1);
}

/* CAN FD: the request in one escaped SF, the ACK in one SF padded to 16 bytes */
static void test_doc_frames_fd(void **state)
{
    (void)state;
    node_start(true);
    uint8_t d[64], want[16] = {0x00, 0x0B, 0x02, 0x80, 0x00, 0x03, 0x10, 0x05, 0x00};
    memset(d, 0xCC, sizeof d);
    d[0] = 0, d[1] = 60;
    memcpy(d + 2, doc_msg, 60);
    feed(0x605, d, 64, QS_CAN_FLAG_FD);
    assert_true(ex.tris_drawn == 1 && bus.n == 1);
    seal(want + 2, 7);
    want[13] = want[14] = want[15] = 0xCC;
    assert_frame(0, 0x685, want, 16);
    assert_true(bus.f[0].flags & QS_CAN_FLAG_FD);
}

/* transport failures become ERROR replies (index 0xFFFF, reason 0x40 + ISO-TP reason); other
 * IDs are not the node's; a message cut by a failure is not applied */
static void test_transport_errors(void **state)
{
    (void)state;
    node_start(false);
    uint8_t rep[64];
    feed(0x606, doc_msg, 8, 0); /* node 6's request ID */
    feed(0x705, doc_msg, 8, 0);
    assert_int_equal(bus.n, 0);
    const uint8_t cf[8] = {0x21, 1, 2, 3, 4, 5, 6, 7}, pci4[3] = {0x40, 0, 0};
    const uint8_t ff[8] = {0x10, 0x30, 0x01, 0x01, 0x10, 0x04, 0x40, 0x01}, cf2[8] = {0x22, 0, 0, 0, 0, 0, 0, 0};
    struct { const uint8_t *d; uint8_t len; uint8_t reason; } c[] = {
        {cf, 8, QS_ISOTP_R_CF_UNEXP}, {pci4, 3, QS_ISOTP_R_PCI}, {cf2, 8, QS_ISOTP_R_WRONG_SN}};
    for (int k = 0; k < 3; k++) {
        if (k == 2) feed(0x605, ff, 8, 0), bus.n = 0; /* a reception, its FC dropped */
        feed(0x605, c[k].d, c[k].len, 0);
        assert_int_equal(reply_frames(0, rep), 15);
        const uint8_t e[7] = {0x00, 0xFF, 0xFF, 0x00, QS_EPROTO, (uint8_t)(0x40 + c[k].reason), 0x00};
        assert_int_equal(rep[1], QS_PROTO_ERROR);
        assert_memory_equal(rep + 4, e, 7);
        bus.n = 0;
    }
    /* no CF within N_Cr: the deadline says when, poll reports it */
    feed(0x605, ff, 8, 0);
    bus.n = 0;
    assert_int_equal(qs_node_deadline(&node), 1000 + 1000000);
    qs_node_poll(&node, 1000 + 999999);
    assert_int_equal(bus.n, 0);
    qs_node_poll(&node, 1000 + 1000000);
    assert_int_equal(reply_frames(0, rep), 15);
    assert_true(rep[9] == 0x40 + QS_ISOTP_R_TIMEOUT_CR && node.proto.stats.transport_errors == 4);
    assert_int_equal(ex.tris_drawn, 0);
    bus.n = 0; /* the link works on: the whole message now */
    send_frames(doc_msg, 60);
    assert_true(ex.tris_drawn == 1 && reply_frames(1, rep) == 11 && rep[1] == QS_PROTO_ACK);
}

/* ---- qs_proto_node: messages ------------------------------------------------------------------ */

static void test_init_errors(void **state)
{
    (void)state;
    exec_start();
    const qs_proto_slot_mem null_slot = {NULL, 4};
    qs_proto_node_cfg c = {&ex, NULL, 1, NULL, NULL, NULL, NULL, 0};
    assert_int_equal(qs_proto_node_init(NULL, &c), QS_EINVAL);
    assert_int_equal(qs_proto_node_init(&pn, NULL), QS_EINVAL);
    assert_int_equal(qs_proto_node_init(&pn, &c), QS_EINVAL); /* 1 slot, no slot table */
    c.slots = &null_slot;
    assert_int_equal(qs_proto_node_init(&pn, &c), QS_EINVAL);
    c.n_slots = (uint8_t)(sizeof pn.slot / sizeof pn.slot[0] + 1), c.slots = mem;
    assert_int_equal(qs_proto_node_init(&pn, &c), QS_EINVAL);
    qs_isotp_cfg ic;
    assert_int_equal(qs_proto_isotp_cfg(&ic, 5, true), QS_OK);
    assert_true(ic.tx_id == 0x685 && ic.rx_id == 0x605 && ic.tx_dl == 8);
    assert_int_equal(qs_proto_isotp_cfg(&ic, 127, false), QS_OK);
    assert_true(ic.tx_id == 0x67F && ic.rx_id == 0x6FF);
    assert_int_equal(qs_proto_isotp_cfg(&ic, 0, true), QS_ERANGE);
    assert_int_equal(qs_proto_isotp_cfg(&ic, 128, true), QS_ERANGE);
    qs_node_cfg nc;
    memset(&nc, 0, sizeof nc);
    nc.proto.ex = &ex, nc.can = &can, nc.rx_buf = rxbuf, nc.rx_bytes = sizeof rxbuf;
    qs_isotp_cfg_default(&nc.isotp, 0, 0);
    assert_int_equal(qs_node_init(&node, &nc), QS_ERANGE); /* node 0 */
    nc.node_id = 128;
    assert_int_equal(qs_node_init(&node, &nc), QS_ERANGE);
    nc.node_id = 1;
    assert_int_equal(qs_node_init(&node, &nc), QS_OK);
    assert_true(node.link.cfg.tx_id == 0x681 && node.link.cfg.rx_id == 0x601);
}

/* a message of every executor record: ACK, and the state and pixels of the same commands
 * applied to a local executor */
static void test_message_applied(void **state)
{
    (void)state;
    rig();
    static qs_exec loc;
    static uint8_t lfb[FB];
    assert_int_equal(qs_exec_init(&loc, lfb, sizeof lfb, 0, 0), QS_OK);
    qs_cmd c[12];
    memset(c, 0, sizeof c);
    c[0].type = QS_CMD_VIEWPORT, c[0].u.viewport.w = 64, c[0].u.viewport.h = 48;
    c[1].type = QS_CMD_FORMAT, c[1].u.format = QS_FMT_RGB565_BE;
    c[2].type = QS_CMD_CLEAR, c[2].u.rgb[0] = 40, c[2].u.rgb[2] = 90;
    c[3].type = QS_CMD_COLOR, c[3].u.rgb[0] = 250, c[3].u.rgb[1] = 120, c[3].u.rgb[2] = 30;
    c[4].type = QS_CMD_MATERIAL, c[4].u.material.ka = 9000, c[4].u.material.kd = 50000;
    c[4].u.material.ks = 40000, c[4].u.material.n = 64;
    c[5].type = QS_CMD_LIGHT, c[5].u.dir[0] = -30000, c[5].u.dir[1] = 20000, c[5].u.dir[2] = 65536;
    c[6].type = QS_CMD_VIEW, c[6].u.dir[2] = 1;
    c[7] = tri(1, 1, 60, 5, 20, 40, 10);
    c[8].type = QS_CMD_METHOD, c[8].u.method = QS_METHOD_PHONG;
    c[9].type = QS_CMD_PTRI;
    for (int v = 0; v < 3; v++) {
        c[9].u.ptri[v].p.x_q4 = rr(-100, 64 * 16 + 100), c[9].u.ptri[v].p.y_q4 = rr(-100, 48 * 16 + 100);
        for (int k = 0; k < 3; k++) c[9].u.ptri[v].n[k] = (int16_t)rr(k == 2 ? 4000 : -9000, 9000);
    }
    c[10].type = QS_CMD_METHOD, c[10].u.method = QS_METHOD_GOURAUD;
    c[11] = tri(63, 47, 0, 30, 50, 0, 100);
    begin(200);
    for (int i = 0; i < 12; i++) put(c[i]), assert_int_equal(qs_exec_apply(&loc, &c[i]), QS_OK);
    assert_int_equal(handle(), QS_OK);
    expect_ack(200, 12);
    assert_int_equal(pn.next_seq, 212);
    assert_int_equal(ex.tris_drawn, 3);
    assert_int_equal(pn.stats.msgs_ok, 1);
    assert_memory_equal(fb, lfb, sizeof fb);
    assert_int_equal(ex.fb.format, QS_FMT_RGB565_BE);
    assert_int_equal(ex.method, QS_METHOD_GOURAUD);
    assert_memory_equal(&ex.light, &loc.light, sizeof ex.light);
    assert_memory_equal(ex.mat.rgb, loc.mat.rgb, 3);
    assert_true(ex.mat.ka == 9000 && ex.mat.kd == 50000 && ex.mat.ks == 40000 && ex.mat.n == 64);
}

/* A bad record after a good TRI (and optionally one more good record) and before a good
 * CLEAR: the whole message refused with one ERROR naming it; executor, pixels, slots,
 * next_seq unchanged. */
typedef struct {
    uint8_t pre_type, pre_len, pre[12];
    uint8_t type, len, p[64];
    qs_err err;
    uint8_t reason;
} bad_rec;

static const bad_rec bads[] = {
    {0, 0, {0}, 0x30, 0, {0}, QS_EINVAL, QS_PROTO_R_TYPE},
    {0, 0, {0}, QS_PROTO_ACK, 3, {0}, QS_EINVAL, QS_PROTO_R_TYPE},
    {0, 0, {0}, QS_PROTO_CLEAR, 2, {0}, QS_EPROTO, QS_PROTO_R_LENGTH},
    {0, 0, {0}, QS_PROTO_PRESENT, 1, {0}, QS_EPROTO, QS_PROTO_R_LENGTH},
    {0, 0, {0}, QS_PROTO_LIGHT, 12, {1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x80}, QS_ERANGE, QS_PROTO_R_NAN},
    {0, 0, {0}, QS_PROTO_TRI, 27, {0, 0, 0x80}, QS_ERANGE, QS_PROTO_R_NAN},
    {0, 0, {0}, QS_PROTO_TRI, 27, {0xF1, 0xFF, 0x07}, QS_ERANGE, QS_PROTO_R_RANGE}, /* 32767 px + 1/16 */
    {0, 0, {0}, QS_PROTO_STATS, 1, {2}, QS_ERANGE, QS_PROTO_R_RANGE},
    {0, 0, {0}, QS_PROTO_RESET, 1, {8}, QS_ERANGE, QS_PROTO_R_RANGE},
    {0, 0, {0}, QS_PROTO_MATERIAL, 14, {0}, QS_ERANGE, QS_PROTO_R_EXEC}, /* n = 0 */
    {0, 0, {0}, QS_PROTO_MATERIAL, 14, {1, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1}, QS_ERANGE, QS_PROTO_R_EXEC},
    {0, 0, {0}, QS_PROTO_METHOD, 1, {QS_METHOD_COUNT}, QS_EINVAL, QS_PROTO_R_EXEC},
    {0, 0, {0}, QS_PROTO_FORMAT, 1, {QS_FMT_COUNT}, QS_EINVAL, QS_PROTO_R_EXEC},
    {0, 0, {0}, QS_PROTO_VIEWPORT, 4, {0x01, 0x08, 10, 0}, QS_ERANGE, QS_PROTO_R_EXEC}, /* 2049 */
    {0, 0, {0}, QS_PROTO_VIEWPORT, 4, {0, 8, 0, 8}, QS_ENOSPC, QS_PROTO_R_EXEC},
    {0, 0, {0}, QS_PROTO_LIGHT, 12, {0, 0, 0, 0, 0, 0, 0, 0, 0xFF, 0xFF, 0xFF, 0xFF}, QS_EDEGEN, QS_PROTO_R_EXEC},
    {0, 0, {0}, QS_PROTO_VIEW, 12, {0}, QS_EDEGEN, QS_PROTO_R_EXEC},
    {0, 0, {0}, QS_PROTO_PRESENT, 4, {0, 0, 1, 0}, QS_ENOTSUP, QS_PROTO_R_NO_PRESENT},
    {0, 0, {0}, QS_PROTO_MESH_DATA, 6, {0, 0, 0, 0, 0, 7}, QS_EPROTO, QS_PROTO_R_SLOT_STATE},
    {0, 0, {0}, QS_PROTO_MESH_COMMIT, 1, {2}, QS_ERANGE, QS_PROTO_R_SLOT},
    {0, 0, {0}, QS_PROTO_MESH_BEGIN, 9, {0, 19}, QS_ENOSPC, QS_PROTO_R_MESH_SIZE},
    {0, 0, {0}, QS_PROTO_MESH_BEGIN, 9, {1, (SLOT_BYTES + 1) & 255, (SLOT_BYTES + 1) >> 8}, QS_ENOSPC, QS_PROTO_R_MESH_SIZE},
    {0, 0, {0}, QS_PROTO_MESH_DRAW, 63, {1}, QS_EPROTO, QS_PROTO_R_SLOT_STATE},
    /* state-dependent: the record before changes what the bad one meets */
    {QS_PROTO_METHOD, 1, {QS_METHOD_PHONG}, QS_PROTO_TRI, 27, {0}, QS_EINVAL, QS_PROTO_R_EXEC},
    {QS_PROTO_LIGHT, 12, {0, 0, 0, 0, 1}, QS_PROTO_VIEW, 12, {0, 0, 0, 0, 0xFF, 0xFF, 0xFF, 0xFF}, QS_EDEGEN, QS_PROTO_R_EXEC},
    {QS_PROTO_MESH_BEGIN, 9, {0, 62}, QS_PROTO_MESH_COMMIT, 1, {0}, QS_EPROTO, QS_PROTO_R_COMMIT_ORDER},
    {QS_PROTO_MESH_BEGIN, 9, {0, 62}, QS_PROTO_MESH_DATA, 6, {0, 1, 0, 0, 0, 7}, QS_ERANGE, QS_PROTO_R_MESH_GAP},
};

static void test_refused_messages(void **state)
{
    (void)state;
    rig();
    static qs_exec ex0;
    static uint8_t fb0[FB];
    static qs_proto_slot sl0[sizeof pn.slot / sizeof pn.slot[0]];
    const qs_cmd t = tri(0, 0, 300, 10, 10, 200, 50), clr = {QS_CMD_CLEAR, {.rgb = {1, 2, 3}}};
    begin(9), put(t);
    assert_int_equal(handle(), QS_OK); /* sync at 9, pixels not black */
    expect_ack(9, 1);
    for (size_t i = 0; i < sizeof bads / sizeof bads[0]; i++) {
        const bad_rec *b = &bads[i];
        memcpy(&ex0, &ex, sizeof ex), memcpy(fb0, fb, sizeof fb), memcpy(sl0, pn.slot, sizeof sl0);
        uint32_t bad0 = pn.stats.msgs_bad;
        begin(10), put(t);
        if (b->pre_type) raw(b->pre_type, b->pre, b->pre_len);
        raw(b->type, b->p, b->len), put(clr);
        assert_int_equal(handle(), b->err);
        uint16_t at = b->pre_type ? 2 : 1;
        expect_error((uint8_t)(10 + at), at, b->type, b->err, b->reason);
        assert_int_equal(pn.next_seq, 10);
        assert_int_equal(pn.stats.msgs_bad, bad0 + 1);
        assert_memory_equal(&ex0, &ex, sizeof ex);
        assert_memory_equal(fb0, fb, sizeof fb);
        assert_memory_equal(sl0, pn.slot, sizeof sl0);
    }
    /* the message frame: too short, another version, a changed byte; a cut record */
    begin(10), put(t), put(clr);
    size_t n = qs_proto_writer_finish(&w);
    assert_int_equal(qs_proto_node_handle(&pn, msg, 4), QS_EPROTO);
    expect_error(0, QS_PROTO_INDEX_NONE, 0, QS_EPROTO, QS_PROTO_R_VERSION);
    assert_int_equal(qs_proto_node_handle(&pn, NULL, 0), QS_EPROTO);
    expect_error(0, QS_PROTO_INDEX_NONE, 0, QS_EPROTO, QS_PROTO_R_VERSION);
    msg[0] = QS_PROTO_VERSION + 1, seal(msg, n - 4);
    assert_int_equal(qs_proto_node_handle(&pn, msg, n), QS_EPROTO);
    expect_error(0, QS_PROTO_INDEX_NONE, 0, QS_EPROTO, QS_PROTO_R_VERSION);
    msg[0] = QS_PROTO_VERSION, seal(msg, n - 4), msg[9] ^= 4;
    assert_int_equal(qs_proto_node_handle(&pn, msg, n), QS_EPROTO);
    expect_error(0, QS_PROTO_INDEX_NONE, 0, QS_EPROTO, QS_PROTO_R_CRC);
    msg[9] ^= 4;
    assert_int_equal(qs_proto_node_handle(&pn, msg, seal(msg, n - 6)), QS_EPROTO); /* CLEAR cut */
    expect_error(0, 1, 0, QS_EPROTO, QS_PROTO_R_TRUNCATED);
    assert_memory_equal(fb0, fb, sizeof fb);
    assert_int_equal(pn.stats.msgs_bad, sizeof bads / sizeof bads[0] + 5);
    begin(10), put(t), put(clr); /* intact: applied */
    assert_int_equal(handle(), QS_OK);
    expect_ack(10, 2);
    assert_int_equal(qs_fb_get_rgb888(&ex.fb, 319, 239, fb0), QS_OK);
    assert_true(fb0[0] == 1 && fb0[1] == 2 && fb0[2] == 3);
}

/* A message without a record is refused with ERROR.index QS_PROTO_INDEX_NONE (no record is
 * to blame; docs/protocol.md: "0xFFFF: none"), as for VERSION and CRC. */
static void test_empty_message_index(void **state)
{
    (void)state;
    rig();
    uint8_t m[5] = {QS_PROTO_VERSION};
    assert_int_equal(qs_proto_node_handle(&pn, m, seal(m, 1)), QS_EPROTO);
    expect_error(0, QS_PROTO_INDEX_NONE, 0, QS_EPROTO, QS_PROTO_R_EMPTY);
}

/* docs/protocol.md 2: the first message sets the sequence, then 1..127 ahead is SEQ_GAP,
 * 128..255 ahead (behind) SEQ_DUP; a refused message keeps next_seq; RESET first resyncs */
static void test_sequence(void **state)
{
    (void)state;
    rig();
    qs_proto_reply r[4];
    const qs_cmd t = tri(0, 0, 30, 2, 4, 30, 10), clr = {QS_CMD_CLEAR, {.rgb = {0, 0, 0}}};
    begin(50), put(t), raw(0x30, NULL, 0);
    assert_int_equal(handle(), QS_EINVAL); /* refused: still unsynchronised */
    assert_int_equal(take(r, 4), 1);
    begin(251), put(t), put(clr), put(clr), put(clr), put(t);
    assert_int_equal(handle(), QS_OK);
    expect_ack(251, 5);
    assert_int_equal(pn.next_seq, 0); /* wrapped */
    const uint8_t off[] = {1, 2, 127, 128, 129, 200, 255};
    for (size_t i = 0; i < sizeof off; i++) {
        begin(off[i]), put(t);
        assert_int_equal(handle(), QS_EPROTO);
        expect_error(off[i], 0, QS_PROTO_TRI, QS_EPROTO, off[i] < 128 ? QS_PROTO_R_SEQ_GAP : QS_PROTO_R_SEQ_DUP);
        assert_int_equal(pn.next_seq, 0);
    }
    begin(0), put(t), put(clr);
    w.seq = 3, put(t); /* a record lost inside the message */
    assert_int_equal(handle(), QS_EPROTO);
    expect_error(3, 2, QS_PROTO_TRI, QS_EPROTO, QS_PROTO_R_SEQ_GAP);
    assert_int_equal(ex.tris_drawn, 2);
    begin(0x80); /* 128 ahead: a repeat, unless it starts with RESET (0: nothing reset) */
    assert_int_equal(qs_proto_put_reset(&w, 0), QS_OK);
    put(t);
    assert_int_equal(handle(), QS_OK);
    expect_ack(0x80, 2);
    assert_int_equal(pn.next_seq, 0x82);
    assert_int_equal(ex.tris_drawn, 3);
    begin(7), put(clr); /* RESET not first: no resync */
    assert_int_equal(qs_proto_put_reset(&w, 0), QS_OK);
    assert_int_equal(handle(), QS_EPROTO);
    expect_error(7, 0, QS_PROTO_CLEAR, QS_EPROTO, QS_PROTO_R_SEQ_DUP);
    begin(0x82), put(clr);
    assert_int_equal(handle(), QS_OK);
    expect_ack(0x82, 1);
}

/* replies pile up in the reply buffer until taken; what does not fit is dropped and counted */
static void test_reply_buffer(void **state)
{
    (void)state;
    rig();
    const qs_cmd clr = {QS_CMD_CLEAR, {.rgb = {5, 5, 5}}};
    const size_t fit = (RMAX - 5) / 6; /* ACK records of 6 bytes after the version byte */
    for (size_t i = 0; i <= fit; i++) {
        begin((uint8_t)i), put(clr);
        assert_int_equal(handle(), QS_OK);
        assert_int_equal(pn.stats.replies_dropped, i < fit ? 0 : 1);
    }
    assert_int_equal(pn.next_seq, fit + 1); /* the last message was applied all the same */
    uint8_t out[RMAX];
    const size_t len = 1 + 6 * fit + 4;
    assert_int_equal(qs_proto_node_take_reply(&pn, out, len - 1), 0); /* too small: kept */
    assert_int_equal(qs_proto_node_take_reply(&pn, NULL, sizeof out), 0);
    static qs_proto_reply r[64];
    assert_int_equal(take(r, 64), fit);
    for (size_t i = 0; i < fit; i++) assert_true(r[i].type == QS_PROTO_ACK && r[i].u.ack.first_seq == i);
    assert_int_equal(qs_proto_node_take_reply(&pn, out, sizeof out), 0); /* nothing pending */
    /* STATS replies of 39 bytes: ks fit (4 of 192 bytes), one more is dropped, the ACK fits */
    const size_t ks = (RMAX - 5) / 39;
    assert_true(1 + 39 * ks + 6 + 4 <= RMAX);
    begin((uint8_t)(fit + 1));
    for (size_t i = 0; i <= ks; i++) assert_int_equal(qs_proto_put_stats(&w, 0), QS_OK);
    assert_int_equal(handle(), QS_OK);
    assert_int_equal(take(r, 64), ks + 1);
    for (size_t i = 0; i < ks; i++) assert_true(r[i].type == QS_PROTO_STATS_REPLY && r[i].u.stats.replies_dropped == 1);
    assert_int_equal(r[ks].type, QS_PROTO_ACK);
    assert_int_equal(pn.stats.replies_dropped, 2);
    qs_proto_node_transport_error(&pn, QS_ISOTP_R_TIMEOUT_CR);
    expect_error(0, QS_PROTO_INDEX_NONE, 0, QS_EPROTO, 0x40 + QS_ISOTP_R_TIMEOUT_CR);
    assert_int_equal(pn.stats.transport_errors, 1);
    /* transport errors (and STATS replies) never take the room of a message's last record:
     * with the buffer full of them, an applied message still gets its ACK, a refused one its
     * ERROR */
    for (int pass = 0; pass < 2; pass++) {
        const uint32_t dropped0 = pn.stats.replies_dropped;
        begin(pn.next_seq); /* a STATS reply and an ACK first: 45 bytes, so ERRORs leave < 10 */
        assert_int_equal(qs_proto_put_stats(&w, 0), QS_OK);
        assert_int_equal(handle(), QS_OK);
        for (int i = 0; i < 40; i++) qs_proto_node_transport_error(&pn, QS_ISOTP_R_TIMEOUT_CR);
        assert_true(pn.stats.replies_dropped > dropped0); /* the buffer did fill up */
        begin(pn.next_seq), put(clr);
        if (pass) w.seq = (uint8_t)(pn.next_seq + 5), put(clr); /* a gap: refused */
        assert_int_equal(handle(), pass ? QS_EPROTO : QS_OK);
        const size_t got = take(r, 64);
        assert_true(got >= 2);
        assert_int_equal(r[got - 1].type, pass ? QS_PROTO_ERROR : QS_PROTO_ACK);
        if (pass) assert_int_equal(r[got - 1].u.error.reason, QS_PROTO_R_SEQ_GAP);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init_errors),
        cmocka_unit_test(test_doc_frames_classic),
        cmocka_unit_test(test_doc_frames_fd),
        cmocka_unit_test(test_transport_errors),
        cmocka_unit_test(test_message_applied),
        cmocka_unit_test(test_refused_messages),
        cmocka_unit_test(test_empty_message_index),
        cmocka_unit_test(test_sequence),
        cmocka_unit_test(test_reply_buffer),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
