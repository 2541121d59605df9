/* SPDX-License-Identifier: MIT */
/* tests/unit/proto/test_codec.c - the protocol byte codecs (firmware/src/proto/codec.c) record
 * by record: every request type written by its writer and decoded field for field, every
 * payload length but the right one refused, every reserved pattern and range limit of each
 * field, the reply records, the writer's argument checks and its room accounting (nothing
 * written on error), the reader's framing, and every type and reason name. Random round trips
 * and the node's use of the codecs are in test_proto.c. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <string.h>

#include "qshade/crc.h"
#include "qshade/proto.h"

/* ---- helpers --------------------------------------------------------------------------------- */
static void put32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v, p[1] = (uint8_t)(v >> 8), p[2] = (uint8_t)(v >> 16), p[3] = (uint8_t)(v >> 24);
}

/* the only record of a finished message in buf */
static qs_proto_rec only_record(const uint8_t *buf, size_t len)
{
    qs_proto_reader rd;
    uint8_t why = 0xEE;
    assert_int_equal(qs_proto_reader_init(&rd, buf, len, &why), QS_OK);
    assert_int_equal(why, QS_PROTO_R_NONE);
    qs_proto_rec rec;
    bool got = false;
    assert_int_equal(qs_proto_read(&rd, &rec, &got), QS_OK);
    assert_true(got);
    qs_proto_rec end;
    assert_int_equal(qs_proto_read(&rd, &end, &got), QS_OK);
    assert_false(got);
    return rec;
}

/* decode rec and expect err with reason why; also with a NULL reason */
static void expect_req(const qs_proto_rec *rec, qs_err err, uint8_t why)
{
    qs_proto_req q;
    uint8_t r = 0xEE;
    assert_int_equal(qs_proto_decode_req(rec, &q, &r), err);
    assert_int_equal(r, why);
    assert_int_equal(qs_proto_decode_req(rec, &q, NULL), err);
}

static qs_proto_req decode_ok(const qs_proto_rec *rec)
{
    qs_proto_req q;
    memset(&q, 0xCD, sizeof q);
    uint8_t r = 0xEE;
    assert_int_equal(qs_proto_decode_req(rec, &q, &r), QS_OK);
    assert_int_equal(r, QS_PROTO_R_NONE);
    assert_int_equal(q.type, rec->type);
    assert_int_equal(q.seq, rec->seq);
    return q;
}

/* ---- every request type: writer -> reader -> decoder, field for field ------------------------- */
static void test_every_request_type(void **state)
{
    (void)state;
    uint8_t buf[400];
    qs_proto_writer w;
    qs_proto_rec rec;
    qs_proto_req q;
    qs_cmd c;
#define ONE(expr)                                                           \
    do {                                                                    \
        assert_int_equal(qs_proto_writer_init(&w, buf, sizeof buf, 200), QS_OK); \
        assert_int_equal((expr), QS_OK);                                    \
        rec = only_record(buf, qs_proto_writer_finish(&w));                 \
        assert_int_equal(rec.seq, 200);                                     \
        q = decode_ok(&rec);                                                \
    } while (0)
    memset(&c, 0, sizeof c);
    c.type = QS_CMD_VIEWPORT, c.u.viewport.w = 0x1234, c.u.viewport.h = 2048;
    ONE(qs_proto_put_cmd(&w, &c));
    assert_int_equal(rec.type, QS_PROTO_VIEWPORT);
    assert_int_equal(rec.len, 4);
    assert_int_equal(q.u.cmd.type, QS_CMD_VIEWPORT);
    assert_int_equal(q.u.cmd.u.viewport.w, 0x1234);
    assert_int_equal(q.u.cmd.u.viewport.h, 2048);

    c.type = QS_CMD_FORMAT, c.u.format = (qs_format)255;
    ONE(qs_proto_put_cmd(&w, &c));
    assert_int_equal(rec.type, QS_PROTO_FORMAT);
    assert_int_equal(q.u.cmd.type, QS_CMD_FORMAT);
    assert_int_equal(q.u.cmd.u.format, 255); /* the enum is the node's to check */

    for (int k = 0; k < 2; k++) {
        c.type = k ? QS_CMD_COLOR : QS_CMD_CLEAR, c.u.rgb[0] = 1, c.u.rgb[1] = 128, c.u.rgb[2] = 255;
        ONE(qs_proto_put_cmd(&w, &c));
        assert_int_equal(rec.type, k ? QS_PROTO_COLOR : QS_PROTO_CLEAR);
        assert_int_equal(q.u.cmd.type, c.type);
        assert_memory_equal(q.u.cmd.u.rgb, c.u.rgb, 3);
    }

    c.type = QS_CMD_METHOD, c.u.method = (qs_method)7;
    ONE(qs_proto_put_cmd(&w, &c));
    assert_int_equal(rec.type, QS_PROTO_METHOD);
    assert_int_equal(q.u.cmd.u.method, 7);

    for (int k = 0; k < 2; k++) {
        c.type = k ? QS_CMD_VIEW : QS_CMD_LIGHT;
        c.u.dir[0] = INT32_MIN + 1, c.u.dir[1] = -1, c.u.dir[2] = INT32_MAX;
        ONE(qs_proto_put_cmd(&w, &c));
        assert_int_equal(rec.type, k ? QS_PROTO_VIEW : QS_PROTO_LIGHT);
        assert_int_equal(rec.len, 12);
        assert_int_equal(q.u.cmd.type, c.type);
        assert_memory_equal(q.u.cmd.u.dir, c.u.dir, sizeof c.u.dir);
    }

    c.type = QS_CMD_MATERIAL;
    c.u.material.ka = 65536, c.u.material.kd = -7, c.u.material.ks = INT32_MAX, c.u.material.n = 65535;
    ONE(qs_proto_put_cmd(&w, &c));
    assert_int_equal(rec.type, QS_PROTO_MATERIAL);
    assert_int_equal(q.u.cmd.u.material.ka, 65536);
    assert_int_equal(q.u.cmd.u.material.kd, -7);
    assert_int_equal(q.u.cmd.u.material.ks, INT32_MAX);
    assert_int_equal(q.u.cmd.u.material.n, 65535);

    memset(&c, 0, sizeof c);
    c.type = QS_CMD_TRI;
    for (int v = 0; v < 3; v++) {
        c.u.tri[v].p.x_q4 = v == 0 ? QS_COORD_MAX_Q4 : v == 1 ? -QS_COORD_MAX_Q4 : 17;
        c.u.tri[v].p.y_q4 = v == 0 ? -QS_COORD_MAX_Q4 : v == 1 ? QS_COORD_MAX_Q4 : -17;
        for (int k = 0; k < 3; k++) c.u.tri[v].rgb[k] = (uint8_t)(v * 100 + k);
    }
    ONE(qs_proto_put_cmd(&w, &c));
    assert_int_equal(rec.len, 27);
    for (int v = 0; v < 3; v++) {
        assert_int_equal(q.u.cmd.u.tri[v].p.x_q4, c.u.tri[v].p.x_q4);
        assert_int_equal(q.u.cmd.u.tri[v].p.y_q4, c.u.tri[v].p.y_q4);
        assert_memory_equal(q.u.cmd.u.tri[v].rgb, c.u.tri[v].rgb, 3);
    }

    memset(&c, 0, sizeof c);
    c.type = QS_CMD_PTRI;
    for (int v = 0; v < 3; v++) {
        c.u.ptri[v].p.x_q4 = 5 - v * 1000, c.u.ptri[v].p.y_q4 = v * 333;
        c.u.ptri[v].n[0] = INT16_MIN + 1, c.u.ptri[v].n[1] = (int16_t)(v - 1), c.u.ptri[v].n[2] = INT16_MAX;
    }
    ONE(qs_proto_put_cmd(&w, &c));
    assert_int_equal(rec.type, QS_PROTO_PTRI);
    assert_int_equal(rec.len, 36);
    assert_int_equal(q.u.cmd.type, QS_CMD_PTRI);
    for (int v = 0; v < 3; v++) {
        assert_int_equal(q.u.cmd.u.ptri[v].p.x_q4, c.u.ptri[v].p.x_q4);
        assert_int_equal(q.u.cmd.u.ptri[v].p.y_q4, c.u.ptri[v].p.y_q4);
        assert_memory_equal(q.u.cmd.u.ptri[v].n, c.u.ptri[v].n, sizeof c.u.ptri[v].n);
    }

    c.type = QS_CMD_RESET; /* as RESET with the executor bit */
    ONE(qs_proto_put_cmd(&w, &c));
    assert_int_equal(rec.type, QS_PROTO_RESET);
    assert_int_equal(q.u.flags, QS_PROTO_RESET_EXEC);
    ONE(qs_proto_put_reset(&w, QS_PROTO_RESET_EXEC | QS_PROTO_RESET_MESHES | QS_PROTO_RESET_STATS));
    assert_int_equal(q.u.flags, 7);

    ONE(qs_proto_put_mesh_begin(&w, 3, 0xA1B2C3D4u, 0x01020304u));
    assert_int_equal(rec.type, QS_PROTO_MESH_BEGIN);
    assert_int_equal(q.u.begin.slot, 3);
    assert_int_equal(q.u.begin.size, 0xA1B2C3D4u);
    assert_int_equal(q.u.begin.crc, 0x01020304u);

    uint8_t blob[QS_PROTO_DATA_MAX];
    for (size_t i = 0; i < sizeof blob; i++) blob[i] = (uint8_t)(i * 7 + 1);
    ONE(qs_proto_put_mesh_data(&w, 9, 0xFFFFFFF0u, blob, sizeof blob));
    assert_int_equal(rec.type, QS_PROTO_MESH_DATA);
    assert_int_equal(rec.len, QS_PROTO_REC_MAX);
    assert_int_equal(q.u.data.slot, 9);
    assert_int_equal(q.u.data.offset, 0xFFFFFFF0u);
    assert_int_equal(q.u.data.n, QS_PROTO_DATA_MAX);
    assert_memory_equal(q.u.data.data, blob, sizeof blob);
    ONE(qs_proto_put_mesh_data(&w, 0, 0, blob, 1));
    assert_int_equal(q.u.data.n, 1);
    assert_ptr_equal(q.u.data.data, rec.p + 5);

    ONE(qs_proto_put_mesh_commit(&w, 255));
    assert_int_equal(rec.type, QS_PROTO_MESH_COMMIT);
    assert_int_equal(q.u.slot, 255);

    qs_proto_draw d;
    memset(&d, 0, sizeof d);
    d.slot = 1, d.cull = 2, d.flags = QS_EXEC_MESH_FLAGS;
    for (int i = 0; i < 9; i++) d.mv.r[i / 3][i % 3] = (i - 4) * 0x1000001;
    for (int i = 0; i < 3; i++) d.mv.t[i] = INT32_MAX - i;
    d.fovy = 0x80000000u, d.near_q16 = 1, d.far_q16 = INT32_MAX;
    ONE(qs_proto_put_mesh_draw(&w, &d));
    assert_int_equal(rec.type, QS_PROTO_MESH_DRAW);
    assert_int_equal(rec.len, 63);
    assert_int_equal(q.u.draw.slot, 1);
    assert_int_equal(q.u.draw.cull, 2);
    assert_int_equal(q.u.draw.flags, QS_EXEC_MESH_FLAGS);
    assert_memory_equal(&q.u.draw.mv, &d.mv, sizeof d.mv);
    assert_int_equal(q.u.draw.fovy, d.fovy);
    assert_int_equal(q.u.draw.near_q16, 1);
    assert_int_equal(q.u.draw.far_q16, INT32_MAX);

    ONE(qs_proto_put_present(&w, 0xBEEF, 65535));
    assert_int_equal(rec.type, QS_PROTO_PRESENT);
    assert_int_equal(q.u.frame.id, 0xBEEF);
    assert_int_equal(q.u.frame.n_msgs, 65535);
    ONE(qs_proto_put_frame(&w, 0x0102));
    assert_int_equal(rec.type, QS_PROTO_FRAME);
    assert_int_equal(q.u.frame.id, 0x0102);
    assert_int_equal(q.u.frame.n_msgs, 0);
    ONE(qs_proto_put_stats(&w, QS_PROTO_STATS_CLEAR));
    assert_int_equal(rec.type, QS_PROTO_STATS);
    assert_int_equal(q.u.flags, QS_PROTO_STATS_CLEAR);
    ONE(qs_proto_put_stats(&w, 0));
    assert_int_equal(q.u.flags, 0);
#undef ONE
}

/* ---- every length but the right one is refused (reason LENGTH, before any field is read) ---- */
static void test_request_lengths(void **state)
{
    (void)state;
    static const struct { uint8_t type; int len; } types[] = {
        {QS_PROTO_VIEWPORT, 4},    {QS_PROTO_FORMAT, 1},      {QS_PROTO_CLEAR, 3},
        {QS_PROTO_METHOD, 1},      {QS_PROTO_LIGHT, 12},      {QS_PROTO_VIEW, 12},
        {QS_PROTO_MATERIAL, 14},   {QS_PROTO_COLOR, 3},       {QS_PROTO_TRI, 27},
        {QS_PROTO_PTRI, 36},       {QS_PROTO_MESH_BEGIN, 9},  {QS_PROTO_MESH_DATA, -1},
        {QS_PROTO_MESH_COMMIT, 1}, {QS_PROTO_MESH_DRAW, 63},  {QS_PROTO_PRESENT, 4},
        {QS_PROTO_STATS, 1},       {QS_PROTO_RESET, 1},       {QS_PROTO_FRAME, 2},
    };
    uint8_t zero[255];
    memset(zero, 0, sizeof zero);
    zero[2] = 1; /* PRESENT's n_msgs 1 */
    for (size_t i = 0; i < sizeof types / sizeof *types; i++)
        for (int len = 0; len <= 255; len++) {
            qs_proto_rec r = {types[i].type, 9, (uint8_t)len, zero};
            bool right = types[i].len < 0 ? len >= 6 : len == types[i].len;
            if (right) {
                qs_proto_req q = decode_ok(&r);
                (void)q;
            } else {
                expect_req(&r, QS_EPROTO, QS_PROTO_R_LENGTH);
            }
        }
    /* types that are not requests: unknown, and the replies */
    for (int t = 0; t < 256; t++) {
        bool req = false;
        for (size_t i = 0; i < sizeof types / sizeof *types; i++) req |= types[i].type == t;
        if (req) continue;
        qs_proto_rec r = {(uint8_t)t, 0, 0, zero};
        expect_req(&r, QS_EINVAL, QS_PROTO_R_TYPE);
    }
    /* NULLs: the record, the output, a payload pointer missing for a nonempty payload */
    qs_proto_rec r = {QS_PROTO_FORMAT, 0, 1, zero};
    qs_proto_req q;
    uint8_t why = 0xEE;
    assert_int_equal(qs_proto_decode_req(NULL, &q, &why), QS_EINVAL);
    assert_int_equal(why, QS_PROTO_R_NONE);
    assert_int_equal(qs_proto_decode_req(&r, NULL, &why), QS_EINVAL);
    r.p = NULL;
    assert_int_equal(qs_proto_decode_req(&r, &q, &why), QS_EINVAL);
    assert_int_equal(qs_proto_decode_req(&r, &q, NULL), QS_EINVAL);
    r.type = QS_PROTO_FRAME, r.len = 0; /* no payload, no pointer needed: its length is wrong */
    expect_req(&r, QS_EPROTO, QS_PROTO_R_LENGTH);
}

/* ---- reserved patterns and ranges, field by field -------------------------------------------- */
static void test_request_fields(void **state)
{
    (void)state;
    uint8_t p[64];
    qs_proto_rec r = {0, 0, 0, p};
    /* LIGHT / VIEW: INT32_MIN in any component */
    for (int t = 0; t < 2; t++)
        for (int k = 0; k < 3; k++) {
            memset(p, 0, sizeof p);
            put32(p + 4 * k, 0x80000000u);
            r.type = t ? QS_PROTO_VIEW : QS_PROTO_LIGHT, r.len = 12;
            expect_req(&r, QS_ERANGE, QS_PROTO_R_NAN);
            put32(p + 4 * k, 0x80000001u); /* one above: a value */
            qs_proto_req q = decode_ok(&r);
            assert_int_equal(q.u.cmd.u.dir[k], INT32_MIN + 1);
        }
    /* MATERIAL: ka, kd, ks */
    for (int k = 0; k < 3; k++) {
        memset(p, 0, sizeof p);
        put32(p + 4 * k, 0x80000000u);
        r.type = QS_PROTO_MATERIAL, r.len = 14;
        expect_req(&r, QS_ERANGE, QS_PROTO_R_NAN);
    }
    /* TRI / PTRI: each coordinate of each vertex: -2^23 (NAN), beyond +-32767 px (RANGE) */
    for (int lit = 0; lit < 2; lit++)
        for (int v = 0; v < 3; v++)
            for (int k = 0; k < 2; k++) {
                const int32_t vals[] = {-8388608, QS_COORD_MAX_Q4 + 1, -QS_COORD_MAX_Q4 - 1, 8388607};
                const uint8_t why[] = {QS_PROTO_R_NAN, QS_PROTO_R_RANGE, QS_PROTO_R_RANGE, QS_PROTO_R_RANGE};
                for (int i = 0; i < 4; i++) {
                    memset(p, 0, sizeof p);
                    uint8_t *c = p + v * (lit ? 12 : 9) + 3 * k;
                    uint32_t u = (uint32_t)vals[i];
                    c[0] = (uint8_t)u, c[1] = (uint8_t)(u >> 8), c[2] = (uint8_t)(u >> 16);
                    r.type = lit ? QS_PROTO_PTRI : QS_PROTO_TRI, r.len = lit ? 36 : 27;
                    expect_req(&r, QS_ERANGE, why[i]);
                }
            }
    /* PTRI: INT16_MIN in each normal component */
    for (int v = 0; v < 3; v++)
        for (int k = 0; k < 3; k++) {
            memset(p, 0, sizeof p);
            p[v * 12 + 6 + 2 * k + 1] = 0x80;
            r.type = QS_PROTO_PTRI, r.len = 36;
            expect_req(&r, QS_ERANGE, QS_PROTO_R_NAN);
        }
    /* MESH_DRAW: unknown flag bits; INT32_MIN in r[0..8], t[0..2], near, far (not fovy) */
    for (int bit = 2; bit < 8; bit++) {
        memset(p, 0, sizeof p);
        p[2] = (uint8_t)(1u << bit);
        r.type = QS_PROTO_MESH_DRAW, r.len = 63;
        expect_req(&r, QS_ERANGE, QS_PROTO_R_RANGE);
    }
    for (int f = 0; f < 15; f++) {
        memset(p, 0, sizeof p);
        put32(p + 3 + 4 * f, 0x80000000u);
        r.type = QS_PROTO_MESH_DRAW, r.len = 63;
        if (f == 12) { /* fovy: any u32 */
            qs_proto_req q = decode_ok(&r);
            assert_int_equal(q.u.draw.fovy, 0x80000000u);
        } else {
            expect_req(&r, QS_ERANGE, QS_PROTO_R_NAN);
        }
    }
    /* PRESENT counts itself: n_msgs 0 is out of range */
    memset(p, 0, sizeof p);
    r.type = QS_PROTO_PRESENT, r.len = 4;
    expect_req(&r, QS_ERANGE, QS_PROTO_R_RANGE);
    /* STATS: bits above CLEAR; RESET: bits above the three */
    for (int b = 1; b < 8; b++) {
        p[0] = (uint8_t)(1u << b);
        r.type = QS_PROTO_STATS, r.len = 1;
        expect_req(&r, QS_ERANGE, QS_PROTO_R_RANGE);
        r.type = QS_PROTO_RESET;
        if (b < 3) {
            qs_proto_req q = decode_ok(&r);
            assert_int_equal(q.u.flags, 1u << b);
        } else {
            expect_req(&r, QS_ERANGE, QS_PROTO_R_RANGE);
        }
    }
}

/* ---- replies ----------------------------------------------------------------------------------- */
static void test_replies(void **state)
{
    (void)state;
    uint8_t p[64];
    for (int i = 0; i < 64; i++) p[i] = (uint8_t)(i + 1);
    qs_proto_reply y;
    qs_proto_rec r = {QS_PROTO_ACK, 42, 3, p};
    assert_int_equal(qs_proto_decode_reply(&r, &y), QS_OK);
    assert_int_equal(y.type, QS_PROTO_ACK);
    assert_int_equal(y.seq, 42);
    assert_int_equal(y.u.ack.first_seq, 1);
    assert_int_equal(y.u.ack.n_records, 2 | 3 << 8);
    r.type = QS_PROTO_ERROR, r.len = 7;
    assert_int_equal(qs_proto_decode_reply(&r, &y), QS_OK);
    assert_int_equal(y.u.error.seq, 1);
    assert_int_equal(y.u.error.index, 2 | 3 << 8);
    assert_int_equal(y.u.error.type, 4);
    assert_int_equal(y.u.error.err, 5);
    assert_int_equal(y.u.error.reason, 6);
    assert_int_equal(y.u.error.next_seq, 7);
    r.type = QS_PROTO_STATS_REPLY, r.len = 36;
    for (int i = 0; i < 9; i++) put32(p + 4 * i, 0x01010101u * (uint32_t)(i + 1));
    assert_int_equal(qs_proto_decode_reply(&r, &y), QS_OK);
    const uint32_t got[9] = {y.u.stats.frames, y.u.stats.tris, y.u.stats.msgs_ok, y.u.stats.msgs_bad,
                             y.u.stats.transport_errors, y.u.stats.replies_dropped,
                             y.u.stats.render_us_last, y.u.stats.render_us_max, y.u.stats.render_us_total};
    for (int i = 0; i < 9; i++) assert_int_equal(got[i], 0x01010101u * (uint32_t)(i + 1));
    r.type = QS_PROTO_FLOOR, r.len = 8;
    put32(p, 0x89ABCDEFu), put32(p + 4, 0x01234567u);
    assert_int_equal(qs_proto_decode_reply(&r, &y), QS_OK);
    assert_true(y.u.floor == UINT64_C(0x0123456789ABCDEF));
    r.type = QS_PROTO_AUTH_STATS, r.len = 28;
    for (int i = 0; i < 7; i++) put32(p + 4 * i, 0x11u * (uint32_t)(i + 1));
    assert_int_equal(qs_proto_decode_reply(&r, &y), QS_OK);
    const uint32_t ag[7] = {y.u.auth.accepted, y.u.auth.malformed, y.u.auth.crc, y.u.auth.forged,
                            y.u.auth.stale, y.u.auth.exhausted, y.u.auth.store_failed};
    for (int i = 0; i < 7; i++) assert_int_equal(ag[i], 0x11u * (uint32_t)(i + 1));
    /* every other length of each reply */
    const struct { uint8_t type, len; } rt[] = {{QS_PROTO_ACK, 3}, {QS_PROTO_ERROR, 7}, {QS_PROTO_STATS_REPLY, 36},
                                                {QS_PROTO_FLOOR, 8}, {QS_PROTO_AUTH_STATS, 28}};
    for (size_t i = 0; i < 5; i++)
        for (int len = 0; len < 64; len++) {
            qs_proto_rec b = {rt[i].type, 0, (uint8_t)len, p};
            assert_int_equal(qs_proto_decode_reply(&b, &y), len == rt[i].len ? QS_OK : QS_EPROTO);
        }
    /* a request type or an unknown type is not a reply */
    for (int t = 0; t < 256; t++) {
        if (t == QS_PROTO_ACK || t == QS_PROTO_ERROR || t == QS_PROTO_STATS_REPLY || t == QS_PROTO_FLOOR ||
            t == QS_PROTO_AUTH_STATS)
            continue;
        qs_proto_rec b = {(uint8_t)t, 0, 3, p};
        assert_int_equal(qs_proto_decode_reply(&b, &y), QS_EINVAL);
    }
    assert_int_equal(qs_proto_decode_reply(NULL, &y), QS_EINVAL);
    assert_int_equal(qs_proto_decode_reply(&r, NULL), QS_EINVAL);
    r.p = NULL;
    assert_int_equal(qs_proto_decode_reply(&r, &y), QS_EINVAL);
    r.type = QS_PROTO_ACK, r.len = 0;
    assert_int_equal(qs_proto_decode_reply(&r, &y), QS_EPROTO);
}

/* ---- the reader's framing ----------------------------------------------------------------------- */
static size_t frame(uint8_t *m, const uint8_t *body, size_t n)
{
    m[0] = QS_PROTO_VERSION;
    if (n) memcpy(m + 1, body, n);
    put32(m + 1 + n, qs_crc32(m, 1 + n));
    return 1 + n + 4;
}

static void test_reader(void **state)
{
    (void)state;
    uint8_t m[64];
    qs_proto_reader rd;
    qs_proto_rec rec;
    bool got = true;
    uint8_t why = 0xEE;
    size_t len = frame(m, (const uint8_t[]){QS_PROTO_FORMAT, 5, 1, 2}, 4);
    assert_int_equal(qs_proto_reader_init(NULL, m, len, &why), QS_EINVAL);
    assert_int_equal(why, QS_PROTO_R_NONE);
    assert_int_equal(qs_proto_reader_init(&rd, NULL, len, &why), QS_EINVAL);
    assert_int_equal(qs_proto_reader_init(&rd, NULL, 0, &why), QS_EPROTO); /* empty: too short */
    assert_int_equal(why, QS_PROTO_R_VERSION);
    /* errors without a reason pointer */
    assert_int_equal(qs_proto_reader_init(&rd, m, 4, NULL), QS_EPROTO);
    m[3] ^= 0x10;
    assert_int_equal(qs_proto_reader_init(&rd, m, len, NULL), QS_EPROTO);
    assert_int_equal(qs_proto_reader_init(&rd, m, len, &why), QS_EPROTO);
    assert_int_equal(why, QS_PROTO_R_CRC);
    m[3] ^= 0x10;
    assert_int_equal(qs_proto_reader_init(&rd, m, len, NULL), QS_OK);
    assert_int_equal(qs_proto_read(NULL, &rec, &got), QS_EINVAL);
    assert_int_equal(qs_proto_read(&rd, NULL, &got), QS_EINVAL);
    assert_int_equal(qs_proto_read(&rd, &rec, NULL), QS_EINVAL);
    assert_int_equal(qs_proto_read(&rd, &rec, &got), QS_OK);
    assert_true(got);
    assert_int_equal(rec.type, QS_PROTO_FORMAT);
    assert_int_equal(rec.seq, 5);
    assert_int_equal(rec.len, 1);
    assert_ptr_equal(rec.p, m + 4);
    /* version + CRC only: no record (the node calls that EMPTY) */
    len = frame(m, NULL, 0);
    assert_int_equal(qs_proto_reader_init(&rd, m, len, &why), QS_OK);
    assert_int_equal(qs_proto_read(&rd, &rec, &got), QS_OK);
    assert_false(got);
    /* a header cut after 1 and after 2 bytes; a payload cut by one byte; a zero-length record */
    for (size_t n = 1; n <= 2; n++) {
        len = frame(m, (const uint8_t[]){QS_PROTO_STATS, 0}, n);
        assert_int_equal(qs_proto_reader_init(&rd, m, len, &why), QS_OK);
        got = true;
        assert_int_equal(qs_proto_read(&rd, &rec, &got), QS_EPROTO);
        assert_false(got);
    }
    len = frame(m, (const uint8_t[]){QS_PROTO_FRAME, 0, 0, QS_PROTO_CLEAR, 1, 3, 9, 9}, 8);
    assert_int_equal(qs_proto_reader_init(&rd, m, len, &why), QS_OK);
    assert_int_equal(qs_proto_read(&rd, &rec, &got), QS_OK);
    assert_true(got);
    assert_int_equal(rec.len, 0);
    assert_int_equal(qs_proto_read(&rd, &rec, &got), QS_EPROTO);
    assert_false(got);
}

/* ---- the writer: arguments, room, nothing written on error ------------------------------------- */
static void test_writer(void **state)
{
    (void)state;
    uint8_t buf[300], zeros[300];
    memset(zeros, 0, sizeof zeros);
    qs_proto_writer w;
    assert_int_equal(qs_proto_writer_init(NULL, buf, sizeof buf, 0), QS_EINVAL);
    assert_int_equal(qs_proto_writer_init(&w, NULL, sizeof buf, 0), QS_EINVAL);
    assert_int_equal(qs_proto_writer_init(&w, buf, 4, 0), QS_ENOSPC);
    assert_int_equal(qs_proto_writer_finish(NULL), 0);
    /* NULL writer: every put says QS_EINVAL */
    qs_cmd c;
    memset(&c, 0, sizeof c);
    c.type = QS_CMD_CLEAR;
    qs_proto_draw d;
    memset(&d, 0, sizeof d);
    assert_int_equal(qs_proto_put_raw(NULL, 1, zeros, 1), QS_EINVAL);
    assert_int_equal(qs_proto_put_cmd(NULL, &c), QS_EINVAL);
    assert_int_equal(qs_proto_put_mesh_begin(NULL, 0, 1, 2), QS_EINVAL);
    assert_int_equal(qs_proto_put_mesh_data(NULL, 0, 0, zeros, 1), QS_EINVAL);
    assert_int_equal(qs_proto_put_mesh_commit(NULL, 0), QS_EINVAL);
    assert_int_equal(qs_proto_put_mesh_draw(NULL, &d), QS_EINVAL);
    assert_int_equal(qs_proto_put_present(NULL, 0, 1), QS_EINVAL);
    assert_int_equal(qs_proto_put_frame(NULL, 0), QS_EINVAL);
    assert_int_equal(qs_proto_put_stats(NULL, 0), QS_EINVAL);
    assert_int_equal(qs_proto_put_reset(NULL, 0), QS_EINVAL);
    /* bad arguments with a good writer: nothing written */
    assert_int_equal(qs_proto_writer_init(&w, buf, sizeof buf, 0), QS_OK);
    assert_int_equal(qs_proto_put_raw(&w, 1, NULL, 1), QS_EINVAL);
    assert_int_equal(qs_proto_put_raw(&w, 1, zeros, QS_PROTO_REC_MAX + 1), QS_ERANGE);
    assert_int_equal(qs_proto_put_cmd(&w, NULL), QS_EINVAL);
    assert_int_equal(qs_proto_put_mesh_data(&w, 0, 0, NULL, 1), QS_EINVAL);
    assert_int_equal(qs_proto_put_mesh_data(&w, 0, 0, zeros, 0), QS_ERANGE);
    assert_int_equal(qs_proto_put_mesh_data(&w, 0, 0, zeros, QS_PROTO_DATA_MAX + 1), QS_ERANGE);
    assert_int_equal(qs_proto_put_mesh_draw(&w, NULL), QS_EINVAL);
    assert_int_equal(qs_proto_put_present(&w, 0, 0), QS_ERANGE);
    c.type = QS_CMD_FORMAT, c.u.format = (qs_format)256;
    assert_int_equal(qs_proto_put_cmd(&w, &c), QS_ERANGE);
    c.type = QS_CMD_METHOD, c.u.method = (qs_method)256;
    assert_int_equal(qs_proto_put_cmd(&w, &c), QS_ERANGE);
    for (int lit = 0; lit < 2; lit++)
        for (int v = 0; v < 3; v++)
            for (int k = 0; k < 4; k++) {
                memset(&c, 0, sizeof c);
                c.type = lit ? QS_CMD_PTRI : QS_CMD_TRI;
                qs_pt_q4 *pt = lit ? &c.u.ptri[v].p : &c.u.tri[v].p;
                int32_t bad = k & 2 ? 8388608 : -8388609;
                if (k & 1) pt->y_q4 = bad; else pt->x_q4 = bad;
                assert_int_equal(qs_proto_put_cmd(&w, &c), QS_ERANGE);
            }
    c.type = QS_CMD_MESH;
    assert_int_equal(qs_proto_put_cmd(&w, &c), QS_EINVAL);
    c.type = (qs_cmd_type)QS_CMD_COUNT;
    assert_int_equal(qs_proto_put_cmd(&w, &c), QS_EINVAL);
    assert_int_equal(w.len, 1);
    assert_int_equal(w.n_records, 0);
    assert_int_equal(w.seq, 0);
    /* the wire size of each command; 0 for what put_cmd cannot encode */
    assert_int_equal(qs_proto_cmd_bytes(NULL), 0);
    c.type = QS_CMD_MESH;
    assert_int_equal(qs_proto_cmd_bytes(&c), 0);
    c.type = (qs_cmd_type)QS_CMD_COUNT;
    assert_int_equal(qs_proto_cmd_bytes(&c), 0);
    const size_t want[QS_CMD_COUNT] = {4, 1, 3, 1, 12, 12, 14, 3, 27, 36, 0, 1};
    for (int t = 0; t < QS_CMD_COUNT; t++) {
        memset(&c, 0, sizeof c);
        c.type = (qs_cmd_type)t;
        assert_int_equal(qs_proto_cmd_bytes(&c), want[t] ? QS_PROTO_REC_HDR + want[t] : 0);
        if (!want[t]) continue;
        assert_int_equal(qs_proto_writer_init(&w, buf, sizeof buf, 0), QS_OK);
        assert_int_equal(qs_proto_put_cmd(&w, &c), QS_OK);
        assert_int_equal(w.len, 1 + QS_PROTO_REC_HDR + want[t]);
    }
    /* a zero-length raw record with no payload pointer */
    assert_int_equal(qs_proto_writer_init(&w, buf, sizeof buf, 255), QS_OK);
    assert_int_equal(qs_proto_put_raw(&w, 0x55, NULL, 0), QS_OK);
    assert_int_equal(qs_proto_put_raw(&w, 0x56, zeros, QS_PROTO_REC_MAX), QS_OK);
    assert_int_equal(w.seq, 1); /* 255, then 0: wraps */
    assert_int_equal(buf[1 + 1], 255);
    assert_int_equal(buf[1 + 3 + 1], 0);

    /* room: each put into a writer with exactly one byte too few refuses with QS_ENOSPC and
     * writes nothing; with the byte it fits and leaves room for the CRC */
    const size_t sizes[] = {9, 1, 1, 63, 4, 2, 1, 1, 3, 250 + 5};
    for (int kind = 0; kind < 10; kind++)
        for (int room = 0; room < 2; room++) {
            size_t cap = 1 + QS_PROTO_REC_HDR + sizes[kind] + QS_PROTO_CRC_BYTES - (room ? 0 : 1);
            memset(buf, 0xAB, sizeof buf);
            assert_int_equal(qs_proto_writer_init(&w, buf, cap, 7), QS_OK);
            qs_err e;
            memset(&c, 0, sizeof c);
            c.type = QS_CMD_CLEAR;
            switch (kind) {
            case 0: e = qs_proto_put_mesh_begin(&w, 1, 2, 3); break;
            case 1: e = qs_proto_put_mesh_commit(&w, 1); break;
            case 2: e = qs_proto_put_stats(&w, 0); break;
            case 3: e = qs_proto_put_mesh_draw(&w, &d); break;
            case 4: e = qs_proto_put_present(&w, 1, 1); break;
            case 5: e = qs_proto_put_frame(&w, 1); break;
            case 6: e = qs_proto_put_reset(&w, 1); break;
            case 7: e = qs_proto_put_raw(&w, 0x40, zeros, 1); break;
            case 8: e = qs_proto_put_cmd(&w, &c); break;
            default: e = qs_proto_put_mesh_data(&w, 0, 0, zeros, 250); break;
            }
            assert_int_equal(e, room ? QS_OK : QS_ENOSPC);
            assert_int_equal(w.len, room ? 1 + QS_PROTO_REC_HDR + sizes[kind] : 1);
            assert_int_equal(w.seq, room ? 8 : 7);
            assert_int_equal(w.n_records, room ? 1u : 0u);
            if (!room) assert_int_equal(buf[1], 0xAB); /* not a byte */
            size_t n = qs_proto_writer_finish(&w);
            assert_int_equal(n, room ? cap : 5);
        }
    /* a finished writer takes nothing (QS_ENOSPC: it has no room) and finishes once */
    assert_int_equal(qs_proto_writer_init(&w, buf, sizeof buf, 0), QS_OK);
    assert_int_equal(qs_proto_writer_finish(&w), 5);
    assert_int_equal(qs_proto_writer_finish(&w), 0);
    assert_int_equal(qs_proto_put_mesh_begin(&w, 0, 1, 2), QS_ENOSPC);
    assert_int_equal(qs_proto_put_mesh_commit(&w, 0), QS_ENOSPC);
    assert_int_equal(qs_proto_put_frame(&w, 0), QS_ENOSPC);
    assert_int_equal(qs_proto_put_stats(&w, 0), QS_ENOSPC);
    assert_int_equal(qs_proto_put_raw(&w, 1, zeros, 1), QS_ENOSPC);
    assert_int_equal(qs_proto_put_mesh_data(&w, 0, 0, zeros, 1), QS_ENOSPC);
    assert_int_equal(qs_proto_put_mesh_draw(&w, &d), QS_ENOSPC);
    c.type = QS_CMD_CLEAR;
    assert_int_equal(qs_proto_put_cmd(&w, &c), QS_ENOSPC);
}

/* ---- names ---------------------------------------------------------------------------------------- */
static void test_names(void **state)
{
    (void)state;
    static const struct { uint8_t type; const char *name; } types[] = {
        {QS_PROTO_VIEWPORT, "VIEWPORT"},       {QS_PROTO_FORMAT, "FORMAT"},
        {QS_PROTO_CLEAR, "CLEAR"},             {QS_PROTO_METHOD, "METHOD"},
        {QS_PROTO_LIGHT, "LIGHT"},             {QS_PROTO_VIEW, "VIEW"},
        {QS_PROTO_MATERIAL, "MATERIAL"},       {QS_PROTO_COLOR, "COLOR"},
        {QS_PROTO_TRI, "TRI"},                 {QS_PROTO_PTRI, "PTRI"},
        {QS_PROTO_MESH_BEGIN, "MESH_BEGIN"},   {QS_PROTO_MESH_DATA, "MESH_DATA"},
        {QS_PROTO_MESH_COMMIT, "MESH_COMMIT"}, {QS_PROTO_MESH_DRAW, "MESH_DRAW"},
        {QS_PROTO_PRESENT, "PRESENT"},         {QS_PROTO_STATS, "STATS"},
        {QS_PROTO_RESET, "RESET"},             {QS_PROTO_FRAME, "FRAME"},
        {QS_PROTO_ACK, "ACK"},                 {QS_PROTO_ERROR, "ERROR"},
        {QS_PROTO_STATS_REPLY, "STATS_REPLY"}, {QS_PROTO_FLOOR, "FLOOR"},
        {QS_PROTO_AUTH_STATS, "AUTH_STATS"},
    };
    int named = 0;
    for (int t = 0; t < 256; t++) {
        const char *want = "?";
        for (size_t i = 0; i < sizeof types / sizeof *types; i++)
            if (types[i].type == t) want = types[i].name;
        assert_string_equal(qs_proto_type_name((uint8_t)t), want);
        named += strcmp(want, "?") != 0;
    }
    assert_int_equal(named, 23);
    /* reasons: every protocol reason and every transport reason has its own name */
    static const char *const reasons[QS_PROTO_R_COUNT] = {
        "NONE", "VERSION", "CRC", "EMPTY", "TRUNCATED", "SEQ_GAP", "SEQ_DUP", "TYPE", "LENGTH", "NAN",
        "RANGE", "EXEC", "SLOT", "SLOT_STATE", "MESH_SIZE", "MESH_GAP", "MESH_INCOMPLETE",
        "MESH_CRC", "MESH_BLOB", "COMMIT_ORDER", "NO_PRESENT", "PRESENT_IO", "INTERNAL",
        "NO_FRAME", "FRAME_ID", "FRAME_COUNT", "AUTH_REQUIRED", "AUTH", "STALE", "FRESH_EXHAUSTED",
        "FRESH_STORE"};
    for (int r = 0; r < QS_PROTO_R_COUNT; r++) assert_string_equal(qs_proto_reason_name((uint8_t)r), reasons[r]);
    assert_string_equal(qs_proto_reason_name(QS_PROTO_R_TRANSPORT + QS_ISOTP_R_NONE), "isotp:NONE");
    assert_string_equal(qs_proto_reason_name(QS_PROTO_R_TRANSPORT + QS_ISOTP_R_OVERFLOW), "isotp:OVERFLOW");
    assert_string_equal(qs_proto_reason_name(QS_PROTO_R_TRANSPORT + QS_ISOTP_R_SEND), "isotp:SEND");
    for (int r = 0; r < QS_ISOTP_R_COUNT; r++) {
        const char *n = qs_proto_reason_name((uint8_t)(QS_PROTO_R_TRANSPORT + r));
        assert_memory_equal(n, "isotp:", 6);
        for (int s = 0; s < r; s++) assert_string_not_equal(n, qs_proto_reason_name((uint8_t)(QS_PROTO_R_TRANSPORT + s)));
    }
    for (int r = QS_PROTO_R_COUNT; r < QS_PROTO_R_TRANSPORT; r++) assert_string_equal(qs_proto_reason_name((uint8_t)r), "?");
    for (int r = QS_PROTO_R_TRANSPORT + QS_ISOTP_R_COUNT; r < 256; r++)
        assert_string_equal(qs_proto_reason_name((uint8_t)r), "?");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_request_type), cmocka_unit_test(test_request_lengths),
        cmocka_unit_test(test_request_fields),     cmocka_unit_test(test_replies),
        cmocka_unit_test(test_reader),             cmocka_unit_test(test_writer),
        cmocka_unit_test(test_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
