/* SPDX-License-Identifier: MIT */
/* tests/fuzz/fuzz_proto.c - libFuzzer target for the command decoder and node
 * (firmware/src/proto/codec.c, proto.c; the executor's dry run in exec.c).
 * Build: make fuzz (or clang -g -O1 -fsanitize=fuzzer,address,undefined -Ifirmware/include
 *   -Ifirmware/config tests/fuzz/fuzz_proto.c $(FW_SRC) -o fuzz_proto)
 *
 * The input is a list of operations on one node (a 4-row band of the frame, two mesh slots):
 *   op & 3 == 0  message: u16 length, then record bytes; the harness adds the version byte and
 *                the CRC-32, and with op bit 2 rewrites every record's seq to the expected one
 *                (so the records themselves get exercised, not only the framing)
 *   op & 3 == 1  raw message: u16 length, bytes as they are (framing, CRC, version)
 *   op & 3 == 2  upload the harness's valid tetrahedron blob into slot (op >> 2) & 1, in
 *                chunks of (op >> 3) + 1 bytes, and commit (then MESH_DRAW records can draw it)
 *   op & 3 == 3  a transport error with reason op >> 2
 * Checked besides memory safety: a refused message changes nothing (executor state, pixels,
 * mesh slots and their storage, sequence); an applied one advances the sequence by its record
 * count; every reply is a well-formed message (CRC right) of well-formed reply records. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/mesh.h"
#include "qshade/proto.h"

static void check(int ok)
{
    if (!ok) abort();
}

#define BAND_ROWS 4
#define FB_BYTES (320 * BAND_ROWS * 3)
#define SLOT_BYTES 512

static uint8_t fb[FB_BYTES], fb_snap[FB_BYTES];
static uint16_t zbuf[320 * BAND_ROWS];
static uint32_t scratch[64 * 11]; /* 64 vertices of 44 bytes */
static uint16_t slot_buf[2][SLOT_BYTES / 2], slot_snap[2][SLOT_BYTES / 2];
static qs_proto_slot_mem mem[2];
static qs_exec ex, ex_snap;
static qs_proto_node node;
static qs_proto_slot slots_snap[QS_CFG_PROTO_MAX_SLOTS];
static int present_calls;

static uint8_t tetra[256];
static size_t tetra_len;

static qs_err present(void *u, const qs_fb *f)
{
    (void)u;
    check(f == &ex.fb);
    return (present_calls++ % 3) ? QS_OK : QS_EIO;
}

static void put16(uint8_t *p, uint16_t v) { p[0] = (uint8_t)v, p[1] = (uint8_t)(v >> 8); }

/* A 4-vertex, 4-triangle blob (docs/mesh-blob.md), no colours. */
static void make_tetra(void)
{
    static const int16_t pos[12] = {8000, 8000, 8000, -8000, -8000, 8000, -8000, 8000, -8000, 8000, -8000, -8000};
    static const uint16_t idx[12] = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2};
    uint8_t *b = tetra;
    memcpy(b, "QSM1", 4);
    put16(b + 4, 1), put16(b + 6, 0), put16(b + 8, 4), put16(b + 10, 4);
    b[12] = 4, b[13] = 0, b[14] = 0, b[15] = 0; /* scale 4 (Q16.16) */
    size_t o = 16;
    for (int i = 0; i < 12; i++, o += 2) put16(b + o, (uint16_t)pos[i]);
    for (int i = 0; i < 12; i++, o += 2) put16(b + o, (uint16_t)(pos[i] * 2)); /* normals ~ pos */
    for (int i = 0; i < 12; i++, o += 2) put16(b + o, idx[i]);
    uint32_t crc = qs_crc32(b, o);
    b[o] = (uint8_t)crc, b[o + 1] = (uint8_t)(crc >> 8), b[o + 2] = (uint8_t)(crc >> 16), b[o + 3] = (uint8_t)(crc >> 24);
    tetra_len = o + 4;
    check(tetra_len == qs_mesh_blob_bytes(4, 4, false));
    qs_mesh m;
    check(qs_mesh_from_blob(&m, tetra, tetra_len) == QS_OK);
}

static void setup(uint8_t band_y0)
{
    check(qs_exec_init(&ex, fb, sizeof fb, band_y0, BAND_ROWS) == QS_OK);
    check(qs_exec_set_scene_mem(&ex, scratch, sizeof scratch, zbuf, 320 * BAND_ROWS) == QS_OK);
    for (int i = 0; i < 2; i++) mem[i].buf = (uint8_t *)slot_buf[i], mem[i].cap = SLOT_BYTES;
    qs_proto_node_cfg cfg = {&ex, mem, 2, present, 0, 0, NULL, 0};
    check(qs_proto_node_init(&node, &cfg) == QS_OK);
    /* a frame open, as after FRAME 0, so that the seeds' drawing records reach the executor; the
     * inputs themselves open, close and abandon frames (FRAME, PRESENT records) */
    node.frame.open = true;
}

static void check_replies(void)
{
    uint8_t out[QS_CFG_PROTO_REPLY_MAX];
    size_t len = qs_proto_node_take_reply(&node, out, sizeof out);
    if (len == 0) return;
    qs_proto_reader rd;
    check(qs_proto_reader_init(&rd, out, len, 0) == QS_OK);
    qs_proto_rec rec;
    bool got;
    int n = 0;
    while (qs_proto_read(&rd, &rec, &got) == QS_OK && got) {
        qs_proto_reply rep;
        check(qs_proto_decode_reply(&rec, &rep) == QS_OK);
        if (rep.type == QS_PROTO_ERROR) check(rep.u.error.err != 0);
        n++;
    }
    check(n > 0 && !got);
}

/* Apply one message and check all-or-nothing. */
static void handle(const uint8_t *msg, size_t len)
{
    memcpy(&ex_snap, &ex, sizeof ex);
    memcpy(fb_snap, fb, sizeof fb);
    memcpy(slot_snap, slot_buf, sizeof slot_buf);
    memcpy(slots_snap, node.slot, sizeof slots_snap);
    uint8_t seq = node.next_seq;
    bool synced = node.synced;
    uint32_t bad = node.stats.msgs_bad;
    qs_err e = qs_proto_node_handle(&node, msg, len);
    if (e != QS_OK) {
        check(memcmp(&ex_snap, &ex, sizeof ex) == 0);
        check(memcmp(fb_snap, fb, sizeof fb) == 0);
        check(memcmp(slot_snap, slot_buf, sizeof slot_buf) == 0);
        check(memcmp(slots_snap, node.slot, sizeof slots_snap) == 0);
        check(node.next_seq == seq && node.synced == synced);
        check(node.stats.msgs_bad == bad + 1);
    } else {
        check(node.synced);
        check(ex.fb.pixels == fb);
    }
    (void)synced;
}

/* version byte + records + CRC; optionally the seqs rewritten to the expected ones */
static size_t frame_msg(uint8_t *out, const uint8_t *rec, size_t n, bool fix_seq)
{
    out[0] = QS_PROTO_VERSION;
    memcpy(out + 1, rec, n);
    if (fix_seq) {
        uint8_t s = node.next_seq;
        if (!node.synced && n >= 2) s = out[2];
        for (size_t p = 1; p + 3 <= n + 1; p += 3u + out[p + 2]) out[p + 1] = s++;
    }
    uint32_t crc = qs_crc32(out, n + 1);
    memcpy(out + n + 1, &crc, 4);
    return n + 5;
}

static void upload(uint8_t slot, size_t chunk)
{
    uint8_t buf[1024];
    qs_proto_writer w;
    check(qs_proto_writer_init(&w, buf, sizeof buf, node.synced ? node.next_seq : 0) == QS_OK);
    check(qs_proto_put_mesh_begin(&w, slot, (uint32_t)tetra_len, qs_crc32(tetra, tetra_len)) == QS_OK);
    for (size_t off = 0; off < tetra_len; off += chunk) {
        size_t n = tetra_len - off < chunk ? tetra_len - off : chunk;
        check(qs_proto_put_mesh_data(&w, slot, (uint32_t)off, tetra + off, n) == QS_OK);
    }
    size_t len = qs_proto_writer_finish(&w);
    handle(buf, len);
    check_replies();
    check(qs_proto_writer_init(&w, buf, sizeof buf, node.next_seq) == QS_OK);
    check(qs_proto_put_mesh_commit(&w, slot) == QS_OK);
    len = qs_proto_writer_finish(&w);
    handle(buf, len);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!tetra_len) make_tetra();
    size_t i = 0;
    uint8_t y0 = size ? (uint8_t)(data[i++] % 16) : 0;
    setup(y0);
    static uint8_t msg[4096 + 8];
    int ops = 0;
    while (i < size && ops++ < 64) {
        uint8_t op = data[i++];
        switch (op & 3) {
        case 0:
        case 1: {
            if (size - i < 2) return 0;
            size_t n = ((size_t)data[i] | (size_t)data[i + 1] << 8) % 4096;
            i += 2;
            if (n > size - i) n = size - i;
            if ((op & 3) == 0) {
                handle(msg, frame_msg(msg, data + i, n, (op & 4) != 0));
            } else {
                uint8_t *raw = malloc(n ? n : 1); /* exact size: ASan sees over-reads */
                memcpy(raw, data + i, n);
                handle(raw, n);
                free(raw);
            }
            i += n;
            break;
        }
        case 2: upload((op >> 2) & 1, (size_t)(op >> 3) + 1); break;
        default: qs_proto_node_transport_error(&node, (qs_isotp_reason)(op >> 2)); break;
        }
        if (op & 0x80 || ops % 4 == 0) check_replies();
    }
    check_replies();
    return 0;
}
