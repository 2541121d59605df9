/* SPDX-License-Identifier: MIT */
/* tests/fuzz/fuzz_node.c - libFuzzer target for the whole node on CAN frames: qs_node (ISO-TP
 * link, protocol node, executor, mesh slots; firmware/src/proto/node.c, isotp.c, proto.c).
 * Build: make fuzz (FUZZ_CC, linked with build/fuzz/libqshade_fuzz.a).
 * Seeds (tests/fuzz/corpus_node): `make fuzz-seeds`, written by tests/fuzz/gen_seeds.c with the
 * protocol writer (qs_proto_writer: a frame of TRI/PTRI, a mesh upload and draw, STATS, bad
 * messages) on classic and CAN FD links with various block sizes, STmin and timeouts;
 * regress_* are minimized crashes (kept: each must pass).
 *
 * Input: a 10-byte link configuration, then operations (at most 256):
 *   cfg[0] bit 0 FD, bit 1 BRS, bit 2 pad, bit 3 present fails every 3rd call, bits 4-6 the
 *          node's TX_DL (FD only); cfg[1] bits 0-1 node id (1, 5, 64, 127), bits 2-3 receive
 *          buffer (4095, 64, 7, 300 bytes), bits 4-6 the client's TX_DL (FD only);
 *   cfg[2] node's FC block size; cfg[3] node's STmin code (reserved ones folded to 0..7F);
 *   cfg[4] N_As, N_Bs, N_Cr 2 bits each (1 s, 50 ms, 1 ms, 1 us); cfg[5] wft_max (mod 10);
 *   cfg[6] tx_burst (1..16); cfg[7] client's FC block size; cfg[8] client's STmin code;
 *   cfg[9] the node's 4-row band (of the 240 rows), at row 4 (cfg[9] mod 60)
 *   op & 7 == 0  RAW: a frame to the node: selector (ID: request, response, any 11-bit, request
 *                as 29-bit; FD, BRS, error flags), length 0..64, data
 *   op & 7 == 1  MSG: u16 length, bytes; sealed (version byte, CRC-32, with op bit 3 the seqs
 *                rewritten to the expected ones) unless op bit 4; sent by the harness's
 *                client-side ISO-TP link (qs_isotp) and the bus run until it is quiet
 *   op & 7 == 2  TIME: the clock advances by 0..6.35 ms or 0..2.54 s
 *   op & 7 == 3  POLL: qs_node_poll now
 *   op & 7 == 4  FC: a flow control frame to the node: status, BS, STmin
 *   op & 7 == 5  BUS: the node's next 0..15 sends are refused as a full queue, optionally one
 *                more fails (EIO)
 *   op & 7 == 6  CTRL: bit 3 the client stops/starts taking the node's replies (it always
 *                takes its FCs), bit 4 the client link resets
 *   op & 7 == 7  RUN: the bus runs until it is quiet (clock jumps to the next deadline)
 * At the end the client listens and the bus runs until quiet.
 *
 * Checked besides memory safety (the receive buffer is an exact-size heap block):
 *   - every frame the node sends is on its response ID with the link's flags and a valid
 *     length, is a well-formed ISO-TP frame (SF/FF/CF/FC as the sender rules give them, pad
 *     bytes), and the frames follow the sender's state machine as modelled here independently:
 *     no CF without a FC CTS or beyond its block size, sequence numbers in order, STmin kept
 *     between CFs, a new message only after the last one was finished or aborted for a reason
 *     the model saw (N_Bs / N_As timeout, FC WAIT overrun, OVFLW, reserved status, send error);
 *     FC CTS carry the node's BS and STmin, FC OVFLW answer only a FF longer than its buffer
 *   - every reply message reassembled from those frames has the right version and CRC,
 *     decodes into reply records with consecutive seqs (continuing the previous reply unless
 *     one was lost on the way), ERROR records with an error code and never reason INTERNAL;
 *     the client link, when it completes a reply, got the same bytes
 *   - a call that applies no message changes nothing: executor, pixels, mesh slots and their
 *     storage, frame state, sequence (and the present callback is only called when one is)
 *   - bounded work: at most 2 tx_burst + 4 send attempts per call; a poll at or after the
 *     node's deadline either sends or moves the deadline into the future; the bus becomes
 *     quiet within a bounded number of steps. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/mesh.h"
#include "qshade/proto.h"
#include "fuzz_util.h"


#define BAND_ROWS 4
#define FB_BYTES (320 * BAND_ROWS * 3)
#define SLOT_BYTES 512
#define CFG_BYTES 10u
#define OPS_MAX 256
#define PUMP_MAX 6000
#define CQ 64


/* ---- the node and its memory --------------------------------------------------------------- */

static qs_node node;
static qs_node_cfg ncfg;
static qs_exec ex, ex_snap;
static uint8_t fb[FB_BYTES], fb_snap[FB_BYTES];
static uint16_t zbuf[320 * BAND_ROWS];
static uint32_t scratch[64 * 11]; /* 64 vertices of 44 bytes */
static uint16_t slot_buf[2][SLOT_BYTES / 2], slot_buf_snap[2][SLOT_BYTES / 2];
static qs_proto_slot slot_snap[QS_CFG_PROTO_MAX_SLOTS];
static qs_proto_frame frame_snap;
static qs_proto_slot_mem mem[2];
static uint8_t *rx_buf;
static size_t rx_bytes;
static uint64_t now;
static bool present_fails;
static unsigned present_calls;
static unsigned bus_full;   /* sends left to refuse with QS_ENOSPC */
static bool bus_fail;       /* then one QS_EIO */
static unsigned attempts;   /* send attempts in the current call */

/* The node reads its clock once when a message starts and once more when it was applied
 * (render time, qs_proto_stats): two reads in one call are an applied message, one a refused
 * one (STATS and RESET records may zero the counters, so those cannot tell). */
static unsigned clock_reads;
static uint64_t clock_now(void *ctx)
{
    (void)ctx;
    clock_reads++;
    return now;
}
static void clock_delay(void *ctx, uint32_t us)
{
    (void)ctx;
    now += us;
}
static const qs_hal_time clock_hal = {NULL, clock_delay, clock_now};

static qs_err present(void *u, const qs_fb *f)
{
    (void)u;
    check(f == &ex.fb);
    const unsigned k = present_calls++;
    return (present_fails && k % 3 == 2) ? QS_EIO : QS_OK;
}

/* ---- the model of the node's sending side -------------------------------------------------- */

enum { M_IDLE, M_WAIT_FC, M_SEND };
static struct {
    int st;
    uint32_t dl, got;      /* FF_DL, bytes so far */
    uint8_t sn;            /* next CF sequence number */
    uint8_t bs_left;       /* CFs left in the block, 0 = no limit */
    uint32_t stmin_us;
    bool block_start;      /* the next CF is the first of its block */
    uint64_t last_cf_t, wait_t;
    unsigned wft;
    bool blocked;          /* the last data frame attempt was refused as a full queue */
    uint64_t block_t;
    bool lost;             /* a reply was lost since the last whole one */
    bool have_seq;
    uint8_t next_seq;      /* seq of the next reply record */
    uint8_t msg[QS_CFG_PROTO_REPLY_MAX + 64];
    bool done;             /* the last frame completed a message of len got */
    bool fc_pending;       /* a FC CTS of the node was refused: it may come in any call */
    /* what the current call into the node is, for the node's own FCs */
    bool call_ff, call_cf, call_ff_long;
} m;

static unsigned tx_dl(void) { return ncfg.isotp.tx_dl; }

static uint32_t stmin_us(uint8_t c)
{
    if (c <= 0x7F) return c * 1000u;
    if (c >= 0xF1 && c <= 0xF9) return (c - 0xF0u) * 100u;
    return 127000u; /* a reserved code: the sender waits the longest (ISO 15765-2) */
}

static unsigned frame_len(unsigned used) /* the sender's length for used bytes */
{
    unsigned len = used;
    if (ncfg.isotp.pad && len < 8) len = 8;
    if (len > 8) len = qs_can_fd_len(len);
    return len;
}

static void model_abort(void)
{
    m.st = M_IDLE;
    m.lost = true;
    m.blocked = false;
}

/* A reassembled reply message: frame, records, seqs. */
static void reply_done(const uint8_t *msg, size_t len)
{
    check(len >= QS_PROTO_MSG_MIN + QS_PROTO_REC_HDR && len <= QS_CFG_PROTO_REPLY_MAX);
    qs_proto_reader rd_;
    check(qs_proto_reader_init(&rd_, msg, len, NULL) == QS_OK);
    qs_proto_rec rec;
    bool got;
    int n = 0;
    while (qs_proto_read(&rd_, &rec, &got) == QS_OK && got) {
        qs_proto_reply rep;
        check(qs_proto_decode_reply(&rec, &rep) == QS_OK);
        if (rep.type == QS_PROTO_ERROR) {
            check(rep.u.error.err != 0);
            check(rep.u.error.reason != QS_PROTO_R_INTERNAL); /* "a bug: never expected" */
        }
        if (m.have_seq && !(n == 0 && m.lost)) check(rec.seq == m.next_seq);
        m.next_seq = (uint8_t)(rec.seq + 1);
        m.have_seq = true;
        n++;
    }
    check(n > 0 && !got); /* no cut record */
    m.lost = false;
    m.done = true;
}

static void check_pad(const qs_can_frame *f, unsigned used)
{
    check(f->len == frame_len(used));
    for (unsigned i = used; i < f->len; i++) check(f->data[i] == ncfg.isotp.pad_byte);
}

/* A new message starts (its SF or FF was attempted): the last one must be over. */
static void model_first(void)
{
    check(m.st == M_IDLE);
}

/* A frame the node sent (the bus took it). */
static void model_frame(const qs_can_frame *f)
{
    const uint8_t flags = ncfg.isotp.fd ? (uint8_t)(QS_CAN_FLAG_FD | (ncfg.isotp.brs ? QS_CAN_FLAG_BRS : 0)) : 0;
    check(f->id == QS_PROTO_ID_RESP(ncfg.node_id) && f->flags == flags);
    check(f->len >= 1 && f->len <= (ncfg.isotp.fd ? 64 : 8) && qs_can_fd_len(f->len) == f->len);
    const uint8_t *d = f->data;
    m.done = false;
    switch (d[0] >> 4) {
    case 0: { /* SF: the whole reply */
        unsigned dl, off;
        if (f->len <= 8) {
            dl = d[0] & 15u, off = 1;
            check(dl >= 1 && dl <= 7);
        } else {
            check(d[0] == 0);
            dl = d[1], off = 2;
            check(dl > 7 && dl <= tx_dl() - 2);
        }
        check_pad(f, off + dl);
        model_first();
        m.blocked = false;
        memcpy(m.msg, d + off, dl);
        m.got = dl;
        reply_done(m.msg, dl);
        return;
    }
    case 1: { /* FF: a reply that needs CFs (the 12-bit form: replies are short) */
        const uint32_t dl = (uint32_t)(d[0] & 15u) << 8 | d[1];
        check(f->len == tx_dl());
        check(dl > (tx_dl() > 8 ? tx_dl() - 2 : 7) && dl <= QS_CFG_PROTO_REPLY_MAX);
        model_first();
        m.blocked = false;
        m.dl = dl;
        m.got = tx_dl() - 2;
        memcpy(m.msg, d + 2, m.got);
        m.sn = 1;
        m.wft = 0;
        m.st = M_WAIT_FC;
        m.wait_t = now;
        return;
    }
    case 2: { /* CF: only after a CTS, in order, within the block, STmin apart */
        check(m.st == M_SEND);
        check((d[0] & 15u) == m.sn);
        const uint32_t rem = m.dl - m.got, n = rem < tx_dl() - 1 ? rem : tx_dl() - 1;
        check_pad(f, 1 + n);
        if (!m.block_start) check(now - m.last_cf_t >= m.stmin_us);
        m.block_start = false;
        m.blocked = false;
        memcpy(m.msg + m.got, d + 1, n);
        m.got += n;
        m.sn = (uint8_t)((m.sn + 1) & 15);
        m.last_cf_t = now;
        if (m.got == m.dl) {
            m.st = M_IDLE;
            reply_done(m.msg, m.dl);
        } else if (m.bs_left && --m.bs_left == 0) {
            m.st = M_WAIT_FC;
            m.wait_t = now;
        }
        return;
    }
    case 3: { /* the node's FC for a request: CTS with its BS and STmin, or OVFLW */
        const unsigned fs = d[0] & 15u;
        check_pad(f, 3);
        if (fs == 0) {
            check(d[1] == ncfg.isotp.bs && d[2] == ncfg.isotp.stmin);
            check(m.call_ff || m.call_cf || m.fc_pending);
            m.fc_pending = false;
        } else {
            check(fs == 2 && d[1] == 0 && d[2] == 0);
            check(m.call_ff_long);
        }
        return;
    }
    default: check(0);
    }
}

/* A send the bus refused: err QS_ENOSPC (full queue) or QS_EIO. */
static void model_refused(const qs_can_frame *f, qs_err err)
{
    const unsigned pci = f->data[0] >> 4;
    if (pci == 3) { /* the node's FC: kept pending (full queue) or the reception dropped */
        if ((f->data[0] & 15u) == 0 && err == QS_ENOSPC) m.fc_pending = true;
        return;
    }
    if (pci <= 1) model_first();
    if (err != QS_ENOSPC) {
        model_abort(); /* the message is given up (SEND) */
        return;
    }
    if (!m.blocked) {
        m.blocked = true;
        m.block_t = now;
    } else if (now - m.block_t >= ncfg.isotp.n_as_us) {
        model_abort(); /* N_As */
    }
}

/* A frame about to be given to the node: a FC steers its sender. */
static void model_fed(const qs_can_frame *f)
{
    m.call_ff = m.call_cf = m.call_ff_long = false;
    if (f->id != QS_PROTO_ID_REQ(ncfg.node_id) || (f->flags & (QS_CAN_FLAG_EXT | QS_CAN_FLAG_ERR))) return;
    if (f->len == 0 || ((f->flags & QS_CAN_FLAG_FD) ? qs_can_fd_len(f->len) != f->len || f->len > 64 : f->len > 8))
        return; /* ignored: DLC */
    const uint8_t *d = f->data;
    switch (d[0] >> 4) {
    case 1: {
        m.call_ff = true;
        uint32_t dl = (uint32_t)(d[0] & 15u) << 8 | d[1];
        if (dl == 0 && f->len >= 6) dl = (uint32_t)d[2] << 24 | (uint32_t)d[3] << 16 | (uint32_t)d[4] << 8 | d[5];
        m.call_ff_long = dl > rx_bytes;
        return;
    }
    case 2: m.call_cf = true; return;
    case 3: break;
    default: return;
    }
    if (f->len < 3 || m.st != M_WAIT_FC) return; /* FC_DL, FC_UNEXP: ignored */
    switch (d[0] & 15u) {
    case 0:
        m.st = M_SEND;
        m.bs_left = d[1];
        m.stmin_us = stmin_us(d[2]);
        m.wft = 0;
        m.block_start = true;
        return;
    case 1:
        if (++m.wft > ncfg.isotp.wft_max) model_abort();
        else m.wait_t = now;
        return;
    default: model_abort(); return; /* OVFLW, reserved status */
    }
}

/* ---- the harness's client link ----------------------------------------------------------------- */

static qs_isotp cl;
static uint8_t cl_rx[4096];
static bool listening;
static bool cl_saw_first; /* the client took the first frame of the node's current message */
static qs_can_frame cq[CQ];
static unsigned cq_head, cq_n;

static qs_err cl_send(void *ctx, const qs_can_frame *f)
{
    (void)ctx;
    if (cq_n == CQ) return QS_ENOSPC;
    cq[(cq_head + cq_n++) % CQ] = *f;
    return QS_OK;
}
static const qs_hal_can cl_can = {NULL, cl_send, NULL};

static qs_err node_send(void *ctx, const qs_can_frame *f)
{
    (void)ctx;
    attempts++;
    if (bus_full || bus_fail) {
        qs_err e = bus_full ? QS_ENOSPC : QS_EIO;
        if (bus_full) bus_full--;
        else bus_fail = false;
        model_refused(f, e);
        return e;
    }
    model_frame(f);
    const unsigned pci = f->data[0] >> 4;
    /* the client always takes the node's FCs (its requests need them); replies only while it
     * listens */
    if (listening || pci == 3) {
        if (pci <= 1) cl_saw_first = true;
        qs_isotp_ev ev = qs_isotp_on_frame(&cl, f, now);
        /* the same reply as the model put together (if the client saw all of it) */
        if ((ev.flags & QS_ISOTP_EV_RX_DONE) && cl_saw_first)
            check(m.done && ev.rx_len == m.got && memcmp(cl_rx, m.msg, m.got) == 0);
    }
    return QS_OK;
}
static const qs_hal_can node_can = {NULL, node_send, NULL};

/* ---- calls into the node, each checked --------------------------------------------------------- */

static void snap(void)
{
    memcpy(&ex_snap, &ex, sizeof ex);
    memcpy(fb_snap, fb, sizeof fb);
    memcpy(slot_buf_snap, slot_buf, sizeof slot_buf);
    memcpy(slot_snap, node.proto.slot, sizeof slot_snap);
    frame_snap = node.proto.frame;
}

static void node_call(const qs_can_frame *f)
{
    const uint32_t ok0 = node.proto.stats.msgs_ok, bad0 = node.proto.stats.msgs_bad;
    const uint32_t frames0 = node.proto.stats.frames;
    const unsigned presents0 = present_calls, reads0 = clock_reads;
    const uint8_t seq0 = node.proto.next_seq;
    const bool synced0 = node.proto.synced;
    snap();
    attempts = 0;
    if (f) {
        model_fed(f);
        qs_node_on_frame(&node, f, now);
    } else {
        m.call_ff = m.call_cf = m.call_ff_long = false;
        /* the node's N_Bs runs out in its poll (before anything is sent there) */
        if (m.st == M_WAIT_FC && now - m.wait_t >= ncfg.isotp.n_bs_us) model_abort();
        qs_node_poll(&node, now);
    }
    check(attempts <= 2u * ncfg.isotp.tx_burst + 4u);
    const unsigned reads = clock_reads - reads0; /* at most one message completes per call */
    const qs_proto_stats *st = &node.proto.stats;
    check(reads <= 2);
    if (reads == 2) check(st->msgs_ok == ok0 + 1 || st->msgs_ok == 1); /* 1: a STATS/RESET cleared */
    if (reads == 1) check(st->msgs_ok == ok0 && st->msgs_bad == bad0 + 1);
    if (reads == 0) check(st->msgs_ok == ok0 && st->msgs_bad == bad0);
    if (reads < 2) {
        /* no message applied: nothing changed (a refused one, transport, replies) */
        check(memcmp(&ex_snap, &ex, sizeof ex) == 0);
        check(memcmp(fb_snap, fb, sizeof fb) == 0);
        check(memcmp(slot_buf_snap, slot_buf, sizeof slot_buf) == 0);
        check(memcmp(slot_snap, node.proto.slot, sizeof slot_snap) == 0);
        check(memcmp(&frame_snap, &node.proto.frame, sizeof frame_snap) == 0);
        check(node.proto.next_seq == seq0 && node.proto.synced == synced0);
        check(node.proto.stats.frames == frames0 && present_calls == presents0);
    } else {
        check(node.proto.synced && ex.fb.pixels == fb);
    }
}

static void feed(const qs_can_frame *f) { node_call(f); }

/* Run the bus until it is quiet: client frames to the node, both links' timers; the clock
 * jumps to the earlier deadline. */
static void pump(void)
{
    unsigned spin = 0;
    for (int it = 0; it < PUMP_MAX; it++) {
        (void)qs_isotp_poll(&cl, now);
        while (cq_n) {
            qs_can_frame f = cq[cq_head];
            cq_head = (cq_head + 1) % CQ, cq_n--;
            feed(&f);
        }
        const uint64_t d0 = qs_node_deadline(&node);
        node_call(NULL);
        const uint64_t d1 = qs_node_deadline(&node);
        /* due work is done or the deadline moves on: a main loop never spins on the node */
        if (d0 <= now && attempts == 0 && d1 <= now) check(++spin < 3);
        else spin = 0;
        const uint64_t dc = qs_isotp_deadline(&cl);
        if (cq_n == 0 && d1 == UINT64_MAX && dc == UINT64_MAX) return;
        const uint64_t d = d1 < dc ? d1 : dc;
        if (d > now && d != UINT64_MAX) now = d;
    }
    check(0); /* not quiet after PUMP_MAX steps */
}

/* ---- messages ------------------------------------------------------------------------------------ */

static uint8_t msg[4200 + 8];

static size_t seal(const uint8_t *rec, size_t n, bool fix_seq)
{
    msg[0] = QS_PROTO_VERSION;
    memcpy(msg + 1, rec, n);
    if (fix_seq) {
        uint8_t s = node.proto.next_seq;
        if (!node.proto.synced && n >= 2) s = msg[2];
        for (size_t p = 1; p + 3 <= n + 1; p += 3u + msg[p + 2]) msg[p + 1] = s++;
    }
    uint32_t crc = qs_crc32(msg, n + 1);
    for (int i = 0; i < 4; i++) msg[n + 1 + (size_t)i] = (uint8_t)(crc >> (8 * i));
    return n + 5;
}

/* ---- setup ----------------------------------------------------------------------------------------- */

static bool setup(rd *r)
{
    static const uint8_t dls[8] = {8, 12, 16, 20, 24, 32, 48, 64};
    static const uint8_t ids[4] = {1, 5, 64, 127};
    static const size_t rxs[4] = {4095, 64, 7, 300};
    static const uint32_t tmo[4] = {1000000, 50000, 1000, 1};
    const uint32_t c0 = take(r, 1), c1 = take(r, 1), bs = take(r, 1), stmin = take(r, 1), t = take(r, 1);
    const uint32_t wft = take(r, 1), burst = take(r, 1), cbs = take(r, 1), cstmin = take(r, 1), y0 = take(r, 1);

    memset(&m, 0, sizeof m);
    now = 1000000;
    bus_full = 0, bus_fail = false;
    present_fails = (c0 & 8) != 0, present_calls = 0;
    listening = true;
    cl_saw_first = false;
    cq_head = cq_n = 0;

    check(qs_exec_init(&ex, fb, sizeof fb, (uint16_t)(y0 % 60 * BAND_ROWS), BAND_ROWS) == QS_OK);
    check(qs_exec_set_scene_mem(&ex, scratch, sizeof scratch, zbuf, 320 * BAND_ROWS) == QS_OK);
    memset(slot_buf, 0, sizeof slot_buf);
    for (int i = 0; i < 2; i++) mem[i].buf = (uint8_t *)slot_buf[i], mem[i].cap = SLOT_BYTES;

    memset(&ncfg, 0, sizeof ncfg);
    ncfg.proto.ex = &ex, ncfg.proto.slots = mem, ncfg.proto.n_slots = 2;
    ncfg.proto.present = present, ncfg.proto.time = &clock_hal;
    qs_isotp_cfg_default(&ncfg.isotp, 0, 0);
    ncfg.isotp.fd = c0 & 1;
    ncfg.isotp.brs = ncfg.isotp.fd && (c0 & 2);
    ncfg.isotp.pad = (c0 & 4) != 0;
    ncfg.isotp.tx_dl = ncfg.isotp.fd ? dls[(c0 >> 4) & 7] : 8;
    ncfg.isotp.bs = (uint8_t)bs;
    ncfg.isotp.stmin = (uint8_t)(stmin <= 0x7F || (stmin >= 0xF1 && stmin <= 0xF9) ? stmin : stmin & 0x7F);
    ncfg.isotp.n_as_us = tmo[t & 3], ncfg.isotp.n_bs_us = tmo[(t >> 2) & 3], ncfg.isotp.n_cr_us = tmo[(t >> 4) & 3];
    ncfg.isotp.wft_max = (uint8_t)(wft % 10);
    ncfg.isotp.tx_burst = (uint8_t)(1 + burst % 16);
    ncfg.node_id = ids[c1 & 3];
    rx_bytes = rxs[(c1 >> 2) & 3];
    rx_buf = malloc(rx_bytes); /* exact size: ASan sees an overrun */
    check(rx_buf != NULL);
    ncfg.can = &node_can, ncfg.rx_buf = rx_buf, ncfg.rx_bytes = rx_bytes;
    check(qs_node_init(&node, &ncfg) == QS_OK);

    qs_isotp_cfg cc;
    check(qs_proto_isotp_cfg(&cc, ncfg.node_id, false) == QS_OK);
    cc.fd = ncfg.isotp.fd, cc.brs = ncfg.isotp.brs;
    cc.tx_dl = ncfg.isotp.fd ? dls[(c1 >> 4) & 7] : 8;
    cc.bs = (uint8_t)cbs;
    cc.stmin = (uint8_t)(cstmin <= 0x7F || (cstmin >= 0xF1 && cstmin <= 0xF9) ? cstmin : cstmin & 0x7F);
    check(qs_isotp_init(&cl, &cc, &cl_can, cl_rx, sizeof cl_rx) == QS_OK);
    return true;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < CFG_BYTES) return 0;
    rd r = {data, size};
    setup(&r);
    for (int ops = 0; r.n && ops < OPS_MAX; ops++) {
        const uint32_t op = take(&r, 1);
        switch (op & 7) {
        case 0: { /* RAW */
            static const uint32_t other[] = {0x000, 0x7FF, 0x600, 0x680};
            const uint32_t sel = take(&r, 1);
            qs_can_frame f;
            memset(&f, 0, sizeof f);
            switch (sel & 3) {
            case 0: f.id = QS_PROTO_ID_REQ(ncfg.node_id); break;
            case 1: f.id = QS_PROTO_ID_RESP(ncfg.node_id); break;
            case 2: f.id = (sel & 0x80) ? other[(sel >> 5) & 3] : take(&r, 2) & 0x7FF; break;
            default: f.id = QS_PROTO_ID_REQ(ncfg.node_id), f.flags |= QS_CAN_FLAG_EXT; break;
            }
            if (sel & 4) f.flags |= QS_CAN_FLAG_FD;
            if (sel & 8) f.flags |= QS_CAN_FLAG_BRS;
            if (sel & 16) f.flags |= QS_CAN_FLAG_ERR;
            f.len = (uint8_t)(take(&r, 1) % 65);
            for (unsigned i = 0; i < f.len; i++) f.data[i] = (uint8_t)take(&r, 1);
            feed(&f);
            break;
        }
        case 1: { /* MSG */
            size_t n = take(&r, 2) % 4200;
            if (n > r.n) n = r.n;
            size_t len;
            if (op & 16) {
                memcpy(msg, r.p, n);
                len = n;
            } else {
                len = seal(r.p, n, (op & 8) != 0);
            }
            r.p += n, r.n -= n;
            if (!qs_isotp_tx_idle(&cl)) qs_isotp_reset(&cl), cl_saw_first = false;
            if (len) check(qs_isotp_send(&cl, msg, len) == QS_OK);
            pump();
            break;
        }
        case 2: {
            const uint32_t v = take(&r, 1);
            now += v < 128 ? v * 50u : (v - 128u) * 20000u;
            break;
        }
        case 3: node_call(NULL); break;
        case 4: { /* FC */
            const uint32_t st = take(&r, 1);
            qs_can_frame f;
            memset(&f, 0, sizeof f);
            f.id = QS_PROTO_ID_REQ(ncfg.node_id);
            f.data[0] = (uint8_t)(0x30 | ((st & 3) == 3 ? st >> 4 : st & 3));
            f.data[1] = (uint8_t)take(&r, 1);
            f.data[2] = (uint8_t)take(&r, 1);
            f.len = (st & 4) ? 8 : 3;
            feed(&f);
            break;
        }
        case 5: {
            const uint32_t v = take(&r, 1);
            bus_full = v & 15;
            bus_fail = (v >> 4) == 15;
            break;
        }
        case 6:
            if (op & 8) listening = !listening;
            if (op & 16) qs_isotp_reset(&cl);
            if (!listening || (op & 16)) cl_saw_first = false;
            break;
        default: pump(); break;
        }
    }
    bus_full = 0, bus_fail = false;
    listening = true;
    pump();
    /* quiet: the node sends nothing more, so the model has nothing in flight either */
    check(m.st == M_IDLE);
    free(rx_buf);
    return 0;
}
