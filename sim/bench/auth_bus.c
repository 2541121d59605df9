/* SPDX-License-Identifier: MIT */
/* sim/bench/auth_bus.c - what authenticated messages (docs/protocol-auth.md) add on the bus:
 * bytes, frames and bus time of each message kind of section 9 plain and sealed with T = 4, 8
 * and 16, on classic CAN at 500 kbit/s and on CAN FD at 500 kbit/s / 2 Mbit/s (BRS), and the
 * rate at which the bus can carry forged messages (section 10's flood figures).
 *   auth_bus            (make bench-auth-bus) prints the markdown tables
 * Nothing here is counted by hand: the records come from the library's writer
 * (qs_proto_put_*), the authenticated messages from qs_auth_seal, and every frame from two
 * real qs_isotp links (qs_proto_isotp_cfg's defaults: no padding, BS 0, STmin 0; CAN FD: TX_DL
 * 64, BRS) on a lossless in-memory bus; the receiver's FC is on the bus as it sends it.
 * Frame lengths are worst-case stuffed, 11-bit IDs, as tests/unit/proto/test_proto.c's
 * frame_bits (docs/protocol.md section 4):
 *   classic: 8n + 47 + floor((34 + 8n - 1) / 4) bits
 *   CAN FD:  34 bits at the nominal rate, 5 + 8n + floor((21 + 8n) / 4) - 4 + 4 + CRC + FSB at
 *            the data rate (CRC 17, FSB 6 for n <= 16; 21, 7 above); a frame without BRS
 *            would run its data phase at the nominal rate (none is sent here).
 * Bounds: messages up to MSG_MAX bytes, frames per transfer up to LOG_MAX (checked). */
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/auth.h"
#include "qshade/isotp.h"
#include "qshade/proto.h"

#define NODE 5
#define NOM_BPS 500000.0   /* classic, and CAN FD's arbitration phase */
#define DAT_BPS 2000000.0  /* CAN FD data phase (BRS) */
#define MSG_MAX 512        /* the largest message here: 320 bytes (the flood scan) */
#define LOG_MAX 128        /* frames of one transfer: 41 at most here (classic) */
#define FLOOD_MAX 320      /* forged message lengths scanned for the flood's worst case */

static const unsigned tags[3] = {4, 8, 16};

/* ---- the in-memory bus: two links, each one's frames delivered to the other in order ----- */

typedef struct {
    qs_can_frame q[LOG_MAX];
    size_t head, tail;
} queue;

typedef struct {
    unsigned frames;   /* every frame on the bus, FCs included */
    unsigned data;     /* SF, FF, CF: the message's own frames (FCs excluded) */
    unsigned first_len; /* length of the first frame (a CAN FD SF's padded length) */
    double nom_bits;   /* bits at the nominal rate, worst-case stuffing */
    double dat_bits;   /* bits at the data rate (CAN FD with BRS), worst-case stuffing */
    double nom_min, dat_min; /* the same without dynamic stuff bits: the shortest the frames
                                can be, as for an attacker who picks its bytes (a flood) */
} tally;

static queue g_q[2];
static tally *g_tally;

/* Bits of frame f at the nominal and the data rate; stuffed: worst-case dynamic stuff bits
 * (the formula above), else none (the fixed stuff bits of a CAN FD CRC always count). */
static void frame_bits(const qs_can_frame *f, bool stuffed, double *nom, double *dat)
{
    unsigned n = f->len;
    if (!(f->flags & QS_CAN_FLAG_FD)) {
        *nom = 8.0 * n + 47 + (stuffed ? (34 + 8 * n - 1) / 4 : 0);
        *dat = 0;
        return;
    }
    unsigned crc = n <= 16 ? 17 : 21, fsb = n <= 16 ? 6 : 7;
    double d = 5 + 8 * n + (stuffed ? (21 + 8 * n) / 4 - 4 : 0) + 4 + crc + fsb;
    *nom = 17 + (stuffed ? 4 : 0) + 13;
    if (f->flags & QS_CAN_FLAG_BRS) *dat = d;
    else *nom += d, *dat = 0;
}

static qs_err bus_send(void *ctx, const qs_can_frame *f)
{
    queue *q = (queue *)ctx;
    if (q->tail - q->head >= LOG_MAX) return QS_ENOSPC;
    q->q[q->tail++ % LOG_MAX] = *f;
    double nb, db, nm, dm;
    frame_bits(f, true, &nb, &db);
    frame_bits(f, false, &nm, &dm);
    g_tally->frames++;
    if ((f->data[0] >> 4) != 3u) {
        if (!g_tally->data) g_tally->first_len = f->len;
        g_tally->data++;
    }
    g_tally->nom_bits += nb, g_tally->dat_bits += db;
    g_tally->nom_min += nm, g_tally->dat_min += dm;
    return QS_OK;
}

static double tally_us(const tally *t) { return t->nom_bits * 1e6 / NOM_BPS + t->dat_bits * 1e6 / DAT_BPS; }
static double tally_min_us(const tally *t) { return t->nom_min * 1e6 / NOM_BPS + t->dat_min * 1e6 / DAT_BPS; }

/* Send msg[0..len-1] from one link to the other; every frame both ways goes into *t. Exits
 * on any transport failure (it would make the figures meaningless). */
static void transfer(const uint8_t *msg, size_t len, bool fd, tally *t)
{
    static uint8_t rx_buf[MSG_MAX];
    qs_isotp l[2];
    qs_isotp_cfg c[2];
    qs_hal_can can[2];
    memset(t, 0, sizeof *t);
    g_tally = t;
    for (int i = 0; i < 2; i++) {
        qs_proto_isotp_cfg(&c[i], NODE, i == 1); /* 0: client (sender), 1: node */
        c[i].fd = c[i].brs = fd;
        c[i].tx_dl = fd ? 64u : 8u;
        g_q[i].head = g_q[i].tail = 0;
        can[i].ctx = &g_q[i], can[i].send = bus_send, can[i].recv = 0;
        if (qs_isotp_init(&l[i], &c[i], &can[i], rx_buf, sizeof rx_buf) != QS_OK) exit(2);
    }
    if (qs_isotp_send(&l[0], msg, len) != QS_OK) exit(2);
    bool done = false;
    for (int round = 0; round < 4 * LOG_MAX && !done; round++) {
        qs_isotp_ev ev = qs_isotp_poll(&l[0], 0);
        if (ev.flags & QS_ISOTP_EV_TX_ABORT) exit(3);
        for (int i = 0; i < 2; i++) {
            while (g_q[i].head != g_q[i].tail) {
                qs_can_frame f = g_q[i].q[g_q[i].head++ % LOG_MAX];
                ev = qs_isotp_on_frame(&l[1 - i], &f, 0);
                if (ev.flags & (QS_ISOTP_EV_RX_ABORT | QS_ISOTP_EV_IGNORED | QS_ISOTP_EV_TX_ABORT)) exit(3);
                if (ev.flags & QS_ISOTP_EV_RX_DONE) {
                    if (ev.rx_len != len || memcmp(rx_buf, msg, len) != 0) exit(3);
                    done = true;
                }
            }
        }
    }
    if (!done || !qs_isotp_tx_idle(&l[0])) exit(3);
}

/* ---- messages ------------------------------------------------------------------------------ */

typedef struct {
    const char *name;
    uint8_t rec[MSG_MAX];
    size_t rec_len;
    qs_auth_dir dir; /* sealed as a request, a reply or a refusal (the bytes are the same) */
    bool plain;   /* has a plain form (a refusal exists only authenticated) */
} kind;

static qs_cmd cmd_of(qs_cmd_type type)
{
    qs_cmd c;
    memset(&c, 0, sizeof c);
    c.type = type;
    for (int v = 0; v < 3; v++) {
        c.u.tri[v].p.x_q4 = 16 * (10 + 20 * v), c.u.tri[v].p.y_q4 = 16 * (5 + 7 * v);
        c.u.tri[v].rgb[0] = 200, c.u.tri[v].rgb[1] = (uint8_t)(60 * v), c.u.tri[v].rgb[2] = 9;
    }
    if (type == QS_CMD_PTRI)
        for (int v = 0; v < 3; v++) c.u.ptri[v].n[2] = 16384;
    if (type == QS_CMD_CLEAR) c.u.rgb[0] = 0x10, c.u.rgb[1] = 0x20, c.u.rgb[2] = 0x30;
    return c;
}

/* Build kind k's records with the library's writer; they are the plain message minus its
 * version byte and CRC. */
static void build(int k, kind *out)
{
    static uint8_t buf[MSG_MAX];
    static const uint8_t blob[QS_PROTO_DATA_MAX];
    qs_proto_writer w;
    qs_err e = qs_proto_writer_init(&w, buf, sizeof buf, 0);
    out->dir = QS_AUTH_REQUEST, out->plain = true;
    qs_cmd tri = cmd_of(QS_CMD_TRI), clr = cmd_of(QS_CMD_CLEAR), ptri = cmd_of(QS_CMD_PTRI);
    switch (k) {
    case 0: out->name = "one CLEAR"; e |= qs_proto_put_cmd(&w, &clr); break;
    case 1: out->name = "FRAME + CLEAR"; e |= qs_proto_put_frame(&w, 1); e |= qs_proto_put_cmd(&w, &clr); break;
    case 2: out->name = "one TRI"; e |= qs_proto_put_cmd(&w, &tri); break;
    case 3: out->name = "one PTRI"; e |= qs_proto_put_cmd(&w, &ptri); break;
    case 4: {
        qs_proto_draw d;
        memset(&d, 0, sizeof d);
        out->name = "MESH_DRAW";
        e |= qs_proto_put_mesh_draw(&w, &d);
        break;
    }
    case 5:
        out->name = "FRAME + 8 TRI + PRESENT";
        e |= qs_proto_put_frame(&w, 1);
        for (int i = 0; i < 8; i++) e |= qs_proto_put_cmd(&w, &tri);
        e |= qs_proto_put_present(&w, 1, 1);
        break;
    case 6: out->name = "MESH_DATA, 250 blob bytes"; e |= qs_proto_put_mesh_data(&w, 0, 0, blob, sizeof blob); break;
    case 7: {
        static const uint8_t ack[3] = {0, 1, 0};
        out->name = "reply: ACK";
        out->dir = QS_AUTH_REPLY;
        e |= qs_proto_put_raw(&w, QS_PROTO_ACK, ack, sizeof ack);
        break;
    }
    case 8: {
        static const uint8_t floor_[8] = {0}, err[7] = {0, 0xFF, 0xFF, 0, 0, QS_PROTO_R_AUTH, 0};
        out->name = "reply: refusal (FLOOR + ERROR)";
        out->dir = QS_AUTH_REFUSAL, out->plain = false;
        e |= qs_proto_put_raw(&w, QS_PROTO_FLOOR, floor_, sizeof floor_);
        e |= qs_proto_put_raw(&w, QS_PROTO_ERROR, err, sizeof err);
        break;
    }
    default: out->name = "no records (a flood's smallest)"; break;
    }
    size_t n = qs_proto_writer_finish(&w);
    if (e != QS_OK || n < QS_PROTO_MSG_MIN) exit(2);
    out->rec_len = n - QS_PROTO_MSG_MIN;
    memcpy(out->rec, buf + 1, out->rec_len);
}
#define N_KINDS 10

static qs_cmac_key g_key;

/* Kind k's message: plain (tag 0, version + records + CRC, via the writer) or sealed with T. */
static size_t message(const kind *k, unsigned tag, uint8_t *msg)
{
    if (tag == 0) {
        qs_proto_writer w;
        if (qs_proto_writer_init(&w, msg, MSG_MAX, 0) != QS_OK) exit(2);
        memcpy(msg + 1, k->rec, k->rec_len); /* the records as built, CRC appended below */
        w.len += k->rec_len;
        return qs_proto_writer_finish(&w);
    }
    qs_auth_cfg cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.key = &g_key, cfg.node_id = NODE, cfg.tag_len = (uint8_t)tag;
    size_t n = 0;
    if (qs_auth_seal(&cfg, k->dir, 1, msg, MSG_MAX, k->rec,
                     k->rec_len, &n) != QS_OK)
        exit(2);
    return n;
}

typedef struct {
    size_t bytes;
    tally cl, fd;
} fig;

static fig measure(const kind *k, unsigned tag)
{
    static uint8_t msg[MSG_MAX];
    fig f;
    f.bytes = message(k, tag, msg);
    transfer(msg, f.bytes, false, &f.cl);
    transfer(msg, f.bytes, true, &f.fd);
    return f;
}

static void fd_frames(char *s, size_t cap, const tally *t)
{
    if (t->data == 1) snprintf(s, cap, "1 (%u B)", t->first_len);
    else snprintf(s, cap, "%u", t->data);
}

int main(void)
{
    static const uint8_t key[16] = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                                    0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};
    static kind kinds[N_KINDS];
    fig f[N_KINDS][4]; /* [kind][0: plain, 1..3: tags] */
    if (qs_cmac_key_init(&g_key, key) != QS_OK) return 2;
    for (int k = 0; k < N_KINDS; k++) {
        build(k, &kinds[k]);
        for (int t = 0; t < 4; t++) f[k][t] = measure(&kinds[k], t ? tags[t - 1] : 0u);
    }

    printf("### Bytes, frames and bus time per message\n\n");
    printf("| message | records | bytes, plain | bytes, T 4 / 8 / 16 | classic frames, plain | classic, T 4 / 8 / 16 | "
           "classic us, plain | classic us, T 4 / 8 / 16 | CAN FD frames, plain | CAN FD, T 4 / 8 / 16 | "
           "CAN FD us, plain | CAN FD us, T 4 / 8 / 16 |\n");
    printf("|---|---:|---:|---|---:|---|---:|---|---|---|---:|---|\n");
    for (int k = 0; k < N_KINDS; k++) {
        const fig *p = &f[k][0];
        char pb[16], pcf[16], pcu[16], pff[24], pfu[16], fdt[3][24];
        if (kinds[k].plain) {
            snprintf(pb, sizeof pb, "%zu", p->bytes);
            snprintf(pcf, sizeof pcf, "%u", p->cl.data);
            snprintf(pcu, sizeof pcu, "%.0f", tally_us(&p->cl));
            fd_frames(pff, sizeof pff, &p->fd);
            snprintf(pfu, sizeof pfu, "%.0f", tally_us(&p->fd));
        } else {
            strcpy(pb, "-"), strcpy(pcf, "-"), strcpy(pcu, "-"), strcpy(pff, "-"), strcpy(pfu, "-");
        }
        for (int t = 0; t < 3; t++) fd_frames(fdt[t], sizeof fdt[t], &f[k][t + 1].fd);
        printf("| %s | %zu | %s | %zu / %zu / %zu | %s | %u / %u / %u | %s | %.0f / %.0f / %.0f | %s | %s / %s / %s | %s | "
               "%.0f / %.0f / %.0f |\n",
               kinds[k].name, kinds[k].rec_len, pb, f[k][1].bytes, f[k][2].bytes, f[k][3].bytes, pcf,
               f[k][1].cl.data, f[k][2].cl.data, f[k][3].cl.data, pcu, tally_us(&f[k][1].cl),
               tally_us(&f[k][2].cl), tally_us(&f[k][3].cl), pff, fdt[0], fdt[1], fdt[2], pfu,
               tally_us(&f[k][1].fd), tally_us(&f[k][2].fd), tally_us(&f[k][3].fd));
    }

    /* a request and its ACK (each with the FC its receiver sends, if multi-frame) */
    const int ack = 7;
    printf("\n### Bus time of a request and its ACK (both FCs included), T = 8\n\n");
    printf("| request | classic plain us | classic T 8 us | added | CAN FD plain us | CAN FD T 8 us | added |\n");
    printf("|---|---:|---:|---:|---:|---:|---:|\n");
    for (int k = 0; k < 7; k++) {
        double cp = tally_us(&f[k][0].cl) + tally_us(&f[ack][0].cl);
        double ca = tally_us(&f[k][2].cl) + tally_us(&f[ack][2].cl);
        double fp = tally_us(&f[k][0].fd) + tally_us(&f[ack][0].fd);
        double fa = tally_us(&f[k][2].fd) + tally_us(&f[ack][2].fd);
        printf("| %s | %.0f | %.0f | +%.0f (+%.0f %%) | %.0f | %.0f | +%.0f (+%.0f %%) |\n", kinds[k].name, cp, ca,
               ca - cp, 100 * (ca - cp) / cp, fp, fa, fa - fp, 100 * (fa - fp) / fp);
    }

    /* flood: forged requests back to back, the node's FC included, no refusal on the bus (a
     * refusal sent takes bus time too, so this is the most the bus can carry). An attacker
     * chooses its bytes (tag, fresh_lo, records; the CRC follows from them), so it can avoid
     * most stuff bits: the rates without dynamic stuffing bound the flood from above */
    printf("\n### Forged requests the bus carries per second (the node's FC included, no refusal sent)\n\n");
    printf("| T | message | classic 500k: us, worst stuffing | /s | no stuffing: us | /s | "
           "CAN FD 500k/2M: us, worst stuffing | /s | no stuffing: us | /s |\n");
    printf("|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (int t = 0; t < 3; t++) {
        const fig *m = &f[N_KINDS - 1][t + 1];
        printf("| %u | %zu B, no records | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f |\n", tags[t], m->bytes,
               tally_us(&m->cl), 1e6 / tally_us(&m->cl), tally_min_us(&m->cl), 1e6 / tally_min_us(&m->cl),
               tally_us(&m->fd), 1e6 / tally_us(&m->fd), tally_min_us(&m->fd), 1e6 / tally_min_us(&m->fd));
    }
    /* the lengths that buy the most AES blocks per bus second (T = 8; ties: the longest, whose
     * CRC costs the most). Blocks per tag computation: ceil((len + 6 - T) / 16); a floor at or
     * above 2^32 doubles them for a forgery (qs_auth_open's second try) */
    printf("\n### AES blocks per ms of bus a forged request can cost (T = 8, one tag computation; "
           "lengths %u..%u B scanned)\n\n", (unsigned)QS_AUTH_MSG_MIN(8), FLOOD_MAX);
    printf("| bus | stuffing | 17 B: us | blocks/ms | worst length | its blocks | its us | its /s | blocks/ms |\n");
    printf("|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
    for (int fd = 0; fd < 2; fd++) {
        for (int st = 0; st < 2; st++) {
            static kind k;
            double best = 0, us17 = 0, best_us = 0;
            size_t best_len = 0, best_blocks = 0;
            for (size_t r = 0; r + QS_AUTH_MSG_MIN(8) <= FLOOD_MAX; r++) {
                static uint8_t msg[MSG_MAX];
                k.rec_len = r;
                memset(k.rec, 0x5A, r);
                size_t len = message(&k, 8, msg);
                tally tl;
                transfer(msg, len, fd != 0, &tl);
                size_t blocks = (len + 6 - 8 + 15) / 16;
                double us = st ? tally_min_us(&tl) : tally_us(&tl), v = (double)blocks * 1e3 / us;
                if (r == 0) us17 = us;
                if (v >= best) best = v, best_len = len, best_blocks = blocks, best_us = us;
            }
            printf("| %s | %s | %.0f | %.2f | %zu B | %zu | %.0f | %.0f | %.2f |\n",
                   fd ? "CAN FD 500k/2M" : "classic 500k", st ? "none" : "worst case", us17, 1e3 / us17,
                   best_len, best_blocks, best_us, 1e6 / best_us, best);
        }
    }
    return 0;
}
