/* SPDX-License-Identifier: MIT */
/* tests/fuzz/gen_seeds.c - writes the seed inputs of fuzz_node, fuzz_node_auth, fuzz_bands and
 * fuzz_blob in their input formats (see each target's header comment), with the project's own
 * encoders: protocol messages from qs_proto_writer, mesh blobs as qshade-mesh wrote them.
 *   gen_seeds node DIR | node_auth DIR | bands DIR | blob DIR BLOB.qsm...
 * Run by tests/fuzz/gen_seeds.sh (`make fuzz-seeds`), which builds it against build/libqshade.a.
 * Every input is checked to be what its target expects (messages decode, blobs load). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/mesh.h"
#include "qshade/proto.h"

static void die(const char *what)
{
    fprintf(stderr, "gen_seeds: %s\n", what);
    exit(1);
}
static void ok(qs_err e, const char *what)
{
    if (e != QS_OK) die(what);
}

/* ---- a growing input ------------------------------------------------------------------------- */
static uint8_t in[1 << 16];
static size_t in_n;
static void b1(uint32_t v)
{
    if (in_n >= sizeof in) die("input too long");
    in[in_n++] = (uint8_t)v;
}
static void b2(uint32_t v) { b1(v), b1(v >> 8); }
static void b3(uint32_t v) { b2(v), b1(v >> 16); }
static void b4(uint32_t v) { b2(v), b2(v >> 16); }
static void bytes(const uint8_t *p, size_t n)
{
    for (size_t i = 0; i < n; i++) b1(p[i]);
}
static void save(const char *dir, const char *name)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    if (!f || fwrite(in, 1, in_n, f) != in_n || fclose(f) != 0) die(path);
    printf("gen_seeds: %s (%zu bytes)\n", path, in_n);
    in_n = 0;
}

/* ---- fuzz_node ---------------------------------------------------------------------------------- */
static uint8_t wbuf[4096];
static qs_proto_writer w;
static void msg_begin(void) { ok(qs_proto_writer_init(&w, wbuf, sizeof wbuf, 0), "writer"); }
/* MSG op: the records of the message (the harness adds version and CRC, seqs fixed) */
static void msg_end(void)
{
    size_t len = qs_proto_writer_finish(&w);
    if (len < QS_PROTO_MSG_MIN) die("message");
    qs_proto_reader r;
    ok(qs_proto_reader_init(&r, wbuf, len, NULL), "message frame");
    const size_t n = len - 1 - QS_PROTO_CRC_BYTES;
    b1(1 | 8);
    b2((uint32_t)n);
    bytes(wbuf + 1, n);
}
/* RAW op: a frame to the node's request ID */
static void raw(const uint8_t *d, unsigned len, bool fd)
{
    b1(0), b1(fd ? 4 : 0), b1(len);
    bytes(d, len);
}

static void node_cfg(uint8_t c0, uint8_t c1, uint8_t bs, uint8_t stmin, uint8_t tmo, uint8_t wft,
                     uint8_t burst, uint8_t cbs, uint8_t cstmin, uint8_t y0)
{
    const uint8_t c[10] = {c0, c1, bs, stmin, tmo, wft, burst, cbs, cstmin, y0};
    bytes(c, sizeof c);
}

static qs_cmd tri(int x0, int y0, int x1, int y1, int x2, int y2)
{
    qs_cmd c;
    memset(&c, 0, sizeof c);
    c.type = QS_CMD_TRI;
    const int xy[6] = {x0, y0, x1, y1, x2, y2};
    for (int v = 0; v < 3; v++) {
        c.u.tri[v].p.x_q4 = xy[2 * v] * 16, c.u.tri[v].p.y_q4 = xy[2 * v + 1] * 16;
        c.u.tri[v].rgb[0] = (uint8_t)(80 * v), c.u.tri[v].rgb[1] = 200, c.u.tri[v].rgb[2] = (uint8_t)(255 - 80 * v);
    }
    return c;
}
static qs_cmd ptri(int x0, int y0, int x1, int y1, int x2, int y2)
{
    qs_cmd c;
    memset(&c, 0, sizeof c);
    c.type = QS_CMD_PTRI;
    const int xy[6] = {x0, y0, x1, y1, x2, y2};
    static const q1_14_t n[3][3] = {{-8000, -8000, 12000}, {8000, -4000, 12000}, {0, 9000, 13000}};
    for (int v = 0; v < 3; v++) {
        c.u.ptri[v].p.x_q4 = xy[2 * v] * 16, c.u.ptri[v].p.y_q4 = xy[2 * v + 1] * 16;
        for (int k = 0; k < 3; k++) c.u.ptri[v].n[k] = n[v][k];
    }
    return c;
}
static void put(qs_cmd c) { ok(qs_proto_put_cmd(&w, &c), "put cmd"); }

/* A 4-vertex, 4-triangle blob (docs/mesh-blob.md) for the upload seeds; fits a 512-byte slot. */
static size_t tetra(uint8_t *b)
{
    static const int16_t pos[12] = {8000, 8000, 8000, -8000, -8000, 8000, -8000, 8000, -8000, 8000, -8000, -8000};
    static const uint16_t idx[12] = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2};
    size_t o = 0;
    memcpy(b, "QSM1", 4), o = 4;
    const uint16_t h[4] = {1, 0, 4, 4};
    for (int i = 0; i < 4; i++, o += 2) b[o] = (uint8_t)h[i], b[o + 1] = (uint8_t)(h[i] >> 8);
    b[o++] = 4, b[o++] = 0, b[o++] = 0, b[o++] = 0; /* scale 4 (Q16.16) */
    for (int i = 0; i < 12; i++, o += 2) b[o] = (uint8_t)pos[i], b[o + 1] = (uint8_t)((uint16_t)pos[i] >> 8);
    for (int i = 0; i < 12; i++, o += 2) {
        const int16_t n = (int16_t)(pos[i] > 0 ? 9459 : -9459); /* 1/sqrt(3) in Q1.14 */
        b[o] = (uint8_t)n, b[o + 1] = (uint8_t)((uint16_t)n >> 8);
    }
    for (int i = 0; i < 12; i++, o += 2) b[o] = (uint8_t)idx[i], b[o + 1] = (uint8_t)(idx[i] >> 8);
    const uint32_t crc = qs_crc32(b, o);
    for (int i = 0; i < 4; i++) b[o++] = (uint8_t)(crc >> (8 * i));
    static qs_mesh m;
    ok(qs_mesh_from_blob(&m, b, o), "tetra blob");
    return o;
}

static void mesh_draw_rec(uint8_t slot)
{
    qs_proto_draw d;
    memset(&d, 0, sizeof d);
    d.slot = slot, d.cull = QS_CULL_BACK, d.flags = QS_EXEC_MESH_ZTEST | QS_EXEC_MESH_ZCLEAR;
    for (int i = 0; i < 3; i++) d.mv.r[i][i] = 1 << 30;
    d.mv.t[2] = -4 * 65536;
    d.fovy = 0x20000000u;
    d.near_q16 = 1 << 14, d.far_q16 = 100 << 16;
    ok(qs_proto_put_mesh_draw(&w, &d), "mesh draw");
}

static void gen_node(const char *dir)
{
    /* classic CAN, defaults: a frame of two triangles, presented; then STATS */
    node_cfg(0, 0, 0, 0, 0, 8, 15, 0, 0, 5);
    msg_begin();
    ok(qs_proto_put_reset(&w, QS_PROTO_RESET_EXEC), "reset");
    ok(qs_proto_put_frame(&w, 1), "frame");
    qs_cmd c;
    memset(&c, 0, sizeof c);
    c.type = QS_CMD_CLEAR, c.u.rgb[0] = 10, c.u.rgb[1] = 20, c.u.rgb[2] = 30;
    put(c);
    put(tri(4, 2, 300, 10, 150, 200));
    put(ptri(10, 5, 200, 30, 60, 230));
    msg_end();
    msg_begin();
    ok(qs_proto_put_present(&w, 1, 2), "present");
    msg_end();
    msg_begin();
    ok(qs_proto_put_stats(&w, QS_PROTO_STATS_CLEAR), "stats");
    msg_end();
    save(dir, "01_frame_classic");

    /* CAN FD, TX_DL 64 with BRS, node BS 2 STmin 300 us, client BS 1: a mesh upload, its
     * draw and PRESENT (every 3rd present fails) */
    node_cfg(1 | 2 | 8 | (7 << 4), 7 << 4, 2, 0xF3, 0, 8, 3, 1, 0xF1, 30); /* band 120..123: the mesh */
    static uint8_t blob[256];
    const size_t blen = tetra(blob);
    msg_begin();
    ok(qs_proto_put_reset(&w, QS_PROTO_RESET_EXEC | QS_PROTO_RESET_MESHES), "reset");
    ok(qs_proto_put_frame(&w, 7), "frame");
    ok(qs_proto_put_mesh_begin(&w, 1, (uint32_t)blen, qs_crc32(blob, blen)), "begin");
    for (size_t off = 0; off < blen; off += 100)
        ok(qs_proto_put_mesh_data(&w, 1, (uint32_t)off, blob + off, blen - off < 100 ? blen - off : 100), "data");
    msg_end();
    msg_begin();
    ok(qs_proto_put_mesh_commit(&w, 1), "commit");
    mesh_draw_rec(1);
    msg_end();
    msg_begin();
    ok(qs_proto_put_present(&w, 7, 3), "present");
    msg_end();
    save(dir, "02_mesh_fd");

    /* classic, padded, a 64-byte receive buffer: a message too long for it (FC OVFLW), a
     * single-frame message by hand, an unexpected CF, a full bus, FC WAIT and reserved FCs */
    node_cfg(4, 1 << 2, 1, 5, 0, 2, 1, 2, 1, 0);
    msg_begin();
    ok(qs_proto_put_frame(&w, 2), "frame");
    for (int k = 0; k < 4; k++) put(tri(k, 0, 100 + k, 50, 30, 120));
    msg_end();
    msg_begin();
    ok(qs_proto_put_stats(&w, 0), "stats");
    /* no message fits a classic SF (9 bytes at least): its first 7 bytes, the CRC cut */
    if (qs_proto_writer_finish(&w) < 8) die("stats message");
    uint8_t sf[8] = {7};
    memcpy(sf + 1, wbuf, 7);
    raw(sf, 8, false);
    raw((const uint8_t[]){0x21, 1, 2, 3}, 4, false);
    b1(5), b1(3);            /* BUS: 3 refusals */
    b1(3);                   /* POLL */
    b1(4), b1(1), b1(0), b1(0); /* FC WAIT */
    b1(4), b1(0x37), b1(0), b1(0); /* FC reserved status */
    b1(2), b1(200);          /* TIME +1.44 s */
    b1(3);
    b1(7);                   /* RUN */
    save(dir, "03_transport_errors");

    /* short timeouts (1 ms), the client not taking replies: the node's reply waits for a FC
     * that never comes (N_Bs), then the client takes them again */
    node_cfg(0, 0, 0, 0, 2 | (2 << 2) | (2 << 4), 0, 15, 0, 0, 0);
    b1(6 | 8);               /* CTRL: stop listening */
    msg_begin();
    ok(qs_proto_put_frame(&w, 3), "frame");
    put(tri(0, 0, 50, 0, 0, 50));
    ok(qs_proto_put_stats(&w, 0), "stats");
    msg_end();
    b1(2), b1(130);          /* TIME +40 ms */
    b1(3);
    b1(6 | 8);               /* CTRL: listen */
    msg_begin();
    ok(qs_proto_put_present(&w, 3, 2), "present");
    msg_end();
    save(dir, "04_timeouts");

    /* CAN FD with TX_DL 16: single frames with the long SF escape, a seq gap and a repeat */
    node_cfg(1 | (2 << 4), 3 | (2 << 4), 0, 0, 0, 8, 15, 0, 0, 10);
    msg_begin();
    ok(qs_proto_put_reset(&w, 0), "reset");
    msg_end();
    msg_begin();
    ok(qs_proto_put_frame(&w, 9), "frame");
    msg_end();
    b1(1), b2(6);            /* sealed as given: FRAME with seq 0x40 (a gap) */
    bytes((const uint8_t[]){QS_PROTO_FRAME, 0x40, 2, 9, 0, 0}, 6);
    b1(1 | 16), b2(5);       /* raw: too short to be a message */
    bytes((const uint8_t[]){QS_PROTO_VERSION, 0, 0, 0, 0}, 5);
    save(dir, "05_fd_seq");
}

/* ---- fuzz_bands --------------------------------------------------------------------------------- */
static void bands_head(unsigned mode, unsigned fmt, unsigned method_ix, unsigned width, unsigned height)
{
    b2(mode | fmt << 3);
    b1(method_ix);
    b1(width - 1), b1(height - 1);
    b2((uint16_t)-1), b2((uint16_t)-1), b2(2); /* light */
    b2(0), b2(0), b2(1);                       /* view */
    b1(200), b1(120), b1(60);                  /* colour */
    b3(13107), b3(52428), b3(32768);           /* ka kd ks */
    b2(31);                                    /* n = 32 */
}
static void bands_opts(unsigned spec, unsigned lut_n, const uint8_t *band_h, unsigned n_bands)
{
    b1(spec), b2(lut_n - 2);
    b1(0), b2(0), b4(0), b1(0), b3(0); /* method options: defaults */
    b1(n_bands - 1);
    for (unsigned i = 0; i < n_bands; i++) b1(band_h[i] - 1);
}
static void bands_tri(int x0, int y0, int x1, int y1, int x2, int y2, uint32_t depth)
{
    b1(1); /* near the frame */
    const int xy[6] = {x0, y0, x1, y1, x2, y2};
    static const int16_t n[3][3] = {{-8000, -8000, 12000}, {8000, -4000, 12000}, {0, 9000, 13000}};
    for (int v = 0; v < 3; v++) {
        b2((uint32_t)xy[2 * v]), b2((uint32_t)xy[2 * v + 1]);
        b3(depth + 1000u * (unsigned)v);
        for (int c = 0; c < 3; c++) b3((uint32_t)(60 + 80 * v + 30 * c) << 16), b2((uint16_t)n[v][c]);
    }
}
/* the harness places a coordinate in [-2 size, 3 size) px: q4 = X % (80 size) - 32 size */
static int bx(int size, double px) { return (int)(px * 16) + 32 * size; }

static void gen_bands(const char *dir)
{
    /* auto (method index 14 of the full list) in 3-row bands, 4 triangles, RGB888 */
    static const uint8_t b3r[1] = {3}, bmix[4] = {1, 7, 2, 16}, b1r[1] = {1};
    const int W1 = 96, H1 = 80;
    bands_head(0, 0, 14, W1, H1);
    bands_opts(0xFF, 2, b3r, 1);
    b1(3); /* 4 triangles */
    bands_tri(bx(W1, 3), bx(H1, 2), bx(W1, 90), bx(H1, 10), bx(W1, 40), bx(H1, 75), 5000);
    bands_tri(bx(W1, 90), bx(H1, 10), bx(W1, 95), bx(H1, 70), bx(W1, 40), bx(H1, 75), 6000);
    bands_tri(bx(W1, 10.5), bx(H1, 60.25), bx(W1, 30.75), bx(H1, 20.5), bx(W1, 50.125), bx(H1, 79.5), 7000);
    bands_tri(bx(W1, -20), bx(H1, -5), bx(W1, 120), bx(H1, 40), bx(W1, 48), bx(H1, 100), 8000);
    b1(0), b2(0);
    save(dir, "01_auto_tris");

    /* phong-fd in a batch, RGB565 with dither, z-buffer, mixed band heights */
    bands_head(2 | 4 | 32, 1, 15, 64, 48);
    bands_opts(0xFF, 2, bmix, 4);
    b1(1);
    bands_tri(bx(64, 2), bx(48, 2), bx(64, 60), bx(48, 8), bx(64, 20), bx(48, 45), 9000);
    bands_tri(bx(64, 60), bx(48, 40), bx(64, 5), bx(48, 30), bx(64, 40), bx(48, 1), 12000);
    b1(0x11), b2(0);
    save(dir, "02_phong_fd_batch_zbuf");

    /* gouraud-highlight with a cosk specular approximation, GRAY8, 1-row bands */
    bands_head(0, 3, 7, 40, 30);
    bands_opts(3, 2, b1r, 1);
    b1(0);
    bands_tri(bx(40, 1), bx(30, 1), bx(40, 39), bx(30, 5), bx(40, 12), bx(30, 29), 100);
    b1(0), b2(0);
    save(dir, "03_highlight_cosk");

    /* a mesh: 6 vertices, 4 triangles through the scene pipeline (quadratic), z-buffer */
    bands_head(1 | 4, 0, 13, 80, 60);
    bands_opts(0xFF, 2, bmix, 4);
    b1(0x01); /* rgb on, cull back */
    b1(3), b1(3); /* 6 vertices, 4 triangles */
    static const int16_t p[6][3] = {{-8000, -8000, 0}, {8000, -8000, 0}, {0, 9000, 0},
                                    {-6000, 2000, 4000}, {6000, 3000, -4000}, {0, -2000, 6000}};
    for (int v = 0; v < 6; v++)
        for (int k = 0; k < 3; k++) {
            b2((uint16_t)p[v][k]);
            b2((uint16_t)(k == 2 ? 16384 : p[v][k] / 2));
            b1((uint32_t)(40 * v + 50 * k));
        }
    static const uint8_t idx[12] = {0, 1, 2, 3, 4, 5, 0, 2, 3, 1, 5, 4};
    bytes(idx, sizeof idx);
    b2(15);                                   /* scale 16/65536 units per step */
    b4(0x01000000u), b4(0x02000000u), b4(0);  /* rotations */
    b2(0), b2(0), b3(2u << 16);               /* t = (0, 0, -(2 + 1) units) */
    b4(0x20000000u - 0x08000000u);            /* fovy 45 degrees */
    b3(1u << 14), b4(100u << 16);             /* near, far - near */
    b1(0), b2(0);
    save(dir, "04_mesh_quadratic");
}

/* ---- fuzz_node_auth ------------------------------------------------------------------------------- */
/* configuration: tag length, cfg[1] (reserve, floor class, store failing), node id, P, band */
static void auth_cfg(unsigned tag, uint8_t c1, uint8_t node, uint32_t p, uint8_t y0)
{
    b1(tag - 4u), b1(c1), b1(node - 1u), b4(p), b1(y0);
}
enum { A_SEALED = 0, A_RAW = 1, A_REPLAY = 2, A_TAKE = 3, A_CTRL = 4, A_UPLOAD = 5, A_PLAIN = 6, A_OTHER = 7 };
/* the records of the message being written, behind op (SEALED, PLAIN, OTHER) */
static void auth_rec(uint8_t op)
{
    const size_t len = qs_proto_writer_finish(&w);
    if (len < QS_PROTO_MSG_MIN) die("message");
    qs_proto_reader r;
    ok(qs_proto_reader_init(&r, wbuf, len, NULL), "message frame");
    const size_t n = len - QS_PROTO_MSG_MIN;
    b1(op), b2((uint32_t)n);
    bytes(wbuf + 1, n);
}
/* SEALED at floor + 1 + d, seqs expected */
static void auth_fresh(uint8_t d)
{
    auth_rec(A_SEALED | 64);
    b1(d);
}
static void auth_take(void) { b1(A_TAKE); }

static void gen_node_auth(const char *dir)
{
    qs_cmd c;
    memset(&c, 0, sizeof c);
    /* tag 8, reserve 16, a new key: a frame of three messages, presented; replays, a plain copy,
     * other nodes' and reflected messages; STATS with the receiver's counters, cleared */
    auth_cfg(8, 2, 5, 0, 5);
    msg_begin();
    ok(qs_proto_put_reset(&w, QS_PROTO_RESET_EXEC), "reset");
    ok(qs_proto_put_frame(&w, 1), "frame");
    c.type = QS_CMD_CLEAR, c.u.rgb[0] = 10, c.u.rgb[1] = 20, c.u.rgb[2] = 30;
    put(c);
    put(tri(10, 2, 300, 10, 40, 200));
    auth_fresh(0);
    auth_take();
    msg_begin();
    put(ptri(0, 0, 319, 5, 100, 239));
    auth_fresh(0);
    b1(A_REPLAY);                 /* at once: STALE */
    auth_take();
    msg_begin();
    ok(qs_proto_put_present(&w, 1, 3), "present");
    auth_fresh(3);
    b1(A_REPLAY | 1 << 3);        /* an older one, while the reply waits: only counted */
    auth_take();
    msg_begin();
    ok(qs_proto_put_frame(&w, 2), "frame");
    auth_rec(A_PLAIN);
    auth_take();
    msg_begin();
    ok(qs_proto_put_frame(&w, 2), "frame");
    auth_rec(A_OTHER | 0 << 3);   /* another node id */
    msg_begin();
    ok(qs_proto_put_frame(&w, 2), "frame");
    auth_rec(A_OTHER | 1 << 3);   /* sealed as a reply */
    auth_take();
    msg_begin();
    ok(qs_proto_put_stats(&w, QS_PROTO_STATS_CLEAR), "stats");
    auth_fresh(0);
    auth_take();
    save(dir, "01_frame_attacks");

    /* tag 8, reserve 1: a mesh upload, drawn in a frame; a restart, replays, a sender behind
     * the floor, then fresh again */
    auth_cfg(8, 1 | 1 << 2, 9, 1000, 30);
    b1(A_UPLOAD | 0 << 3 | 3 << 4); /* slot 0, chunks of 4 */
    auth_take();
    msg_begin();
    ok(qs_proto_put_frame(&w, 7), "frame");
    mesh_draw_rec(0);
    ok(qs_proto_put_present(&w, 7, 1), "present");
    auth_fresh(0);
    auth_take();
    b1(A_CTRL | 16);              /* power cut */
    for (unsigned i = 0; i < 4; i++) b1(A_REPLAY | i << 3), auth_take();
    msg_begin();
    ok(qs_proto_put_reset(&w, 0), "reset");
    auth_rec(A_SEALED | 4 << 3 | 64);
    b1(1);                        /* floor - 1: STALE, the refusal's FLOOR tells where to go on */
    auth_take();
    msg_begin();
    ok(qs_proto_put_reset(&w, 0), "reset");
    auth_fresh(0);
    auth_take();
    save(dir, "02_mesh_restart");

    /* tag 8, reserve 16, the floor 2^32 - 256 + 200: across the wrap of the low 32 bits,
     * replays after it, a restart, replays again */
    auth_cfg(8, 2 | 2 << 2, 17, 200, 0);
    for (int i = 0; i < 4; i++) {
        msg_begin();
        ok(qs_proto_put_reset(&w, 0), "reset");
        auth_fresh(40);
        auth_take();
    }
    for (unsigned i = 0; i < 4; i++) b1(A_REPLAY | i << 3), auth_take();
    b1(A_CTRL | 16);
    for (unsigned i = 0; i < 4; i++) b1(A_REPLAY | i << 3), auth_take();
    save(dir, "03_wrap");

    /* tag 8, reserve 1024, 2^64 - 2^32 - 256 + 10: fresh messages up to the limit, then
     * EXHAUSTED; the far end of the window, beyond it */
    auth_cfg(8, 3 | 3 << 2, 127, 10, 0);
    for (int i = 0; i < 3; i++) {
        msg_begin();
        ok(qs_proto_put_reset(&w, 0), "reset");
        auth_fresh(40);
        auth_take();
    }
    msg_begin();
    ok(qs_proto_put_reset(&w, 0), "reset");
    auth_rec(A_SEALED | 7 << 3 | 64);
    b4(0xFFFFFFFEu), b4(0xFFFFFFFEu); /* 2^64 - 2^32 - 2: the last value below the limit */
    auth_take();
    b1(A_REPLAY), auth_take(); /* EXHAUSTED: nothing is acceptable any more */
    save(dir, "04_limit");

    /* tag 4, reserve 0, the store failing at first: STORE refusals, the store back, the same
     * message accepted; tampered copies (CRC right and wrong), the window's edges, a short
     * take buffer, transport errors (counted, never answered) */
    auth_cfg(4, 0 | 1 << 2 | 32, 1, 5, 59);
    msg_begin();
    ok(qs_proto_put_reset(&w, 0), "reset");
    ok(qs_proto_put_frame(&w, 3), "frame");
    auth_fresh(0);
    auth_take();
    b1(A_CTRL | 8);               /* the store works again */
    b1(A_REPLAY), auth_take();
    for (unsigned k = 0; k < 4; k++) {
        msg_begin();
        c.type = QS_CMD_COLOR, c.u.rgb[0] = (uint8_t)k, c.u.rgb[1] = 2, c.u.rgb[2] = 3;
        put(c);
        auth_rec(A_SEALED | 64 | 128);
        b1(0), b2(3 + 2 * k), b1(k & 1 ? 0x41 : 0x40); /* a changed byte: CRC right, wrong */
        b1(A_TAKE | 8), b1(10);  /* into 10 bytes first: kept */
    }
    msg_begin();
    ok(qs_proto_put_reset(&w, 0), "reset");
    auth_rec(A_SEALED | 5 << 3 | 64);  /* floor + 2^32: still in the window */
    auth_take();
    msg_begin();
    ok(qs_proto_put_reset(&w, 0), "reset");
    auth_rec(A_SEALED | 6 << 3 | 64);  /* floor + 2^32 + 1: beyond it */
    b1(0);
    auth_take();
    b1(A_CTRL | 32), b1(3);
    b1(A_CTRL | 32), b1(QS_ISOTP_R_WRONG_SN);
    auth_take();
    save(dir, "05_store_tamper_tag4");

    /* tag 16, the floor P << 32: random raw bytes, another key and tag length, refusals bound
     * to the same tag bytes collecting in one reply */
    auth_cfg(16, 2 | 4 << 2, 64, 3, 12);
    b1(A_RAW), b2(29);
    for (int i = 0; i < 29; i++) b1((uint32_t)(i * 37 + 1));
    msg_begin();
    ok(qs_proto_put_reset(&w, 0), "reset");
    auth_rec(A_OTHER | 3 << 3);   /* another tag length */
    msg_begin();
    ok(qs_proto_put_reset(&w, 0), "reset");
    auth_rec(A_OTHER | 4 << 3);   /* another key */
    auth_take();
    msg_begin();
    ok(qs_proto_put_reset(&w, 0), "reset");
    auth_fresh(9);
    auth_take();
    for (int i = 0; i < 6; i++) b1(A_REPLAY); /* STALE six times, one binding */
    auth_take();
    save(dir, "06_tag16_bound");
}

/* ---- fuzz_blob ------------------------------------------------------------------------------------ */
static void gen_blob(const char *dir, int argc, char **argv)
{
    static const uint8_t methods[] = {QS_METHOD_GOURAUD_INCR, QS_METHOD_PHONG, QS_METHOD_AUTO, QS_METHOD_FLAT};
    for (int i = 0; i < argc; i++) {
        FILE *f = fopen(argv[i], "rb");
        static uint8_t blob[1 << 16];
        size_t n = f ? fread(blob, 1, sizeof blob, f) : 0;
        if (!f || n == 0 || n == sizeof blob) die(argv[i]);
        fclose(f);
        static qs_mesh m;
        ok(qs_mesh_from_blob(&m, blob, n), "blob does not load");
        b1(0x10 | (i & 1) << 2);         /* z-buffer; cull back or none */
        b1(methods[i % 4]);
        b1(14 + 2 * (unsigned)i), b1(15); /* 16 rows through the mesh's middle */
        b1((unsigned)i % 4);             /* format */
        b4(0x10000000u * (unsigned)i), b4(0x0A000000u), b4(0);
        b3(4u << 8);                     /* 4 units away */
        b4(0x20000000u);                 /* fovy 45 degrees */
        bytes(blob, n);
        const char *base = strrchr(argv[i], '/');
        char name[128];
        snprintf(name, sizeof name, "%02d_%s", i + 1, base ? base + 1 : argv[i]);
        save(dir, name);
    }
}

int main(int argc, char **argv)
{
    if (argc >= 3 && !strcmp(argv[1], "node")) gen_node(argv[2]);
    else if (argc >= 3 && !strcmp(argv[1], "node_auth")) gen_node_auth(argv[2]);
    else if (argc >= 3 && !strcmp(argv[1], "bands")) gen_bands(argv[2]);
    else if (argc >= 4 && !strcmp(argv[1], "blob")) gen_blob(argv[2], argc - 3, argv + 3);
    else die("usage: gen_seeds node DIR | node_auth DIR | bands DIR | blob DIR BLOB.qsm...");
    return 0;
}
