/* SPDX-License-Identifier: MIT */
/* tests/unit/proto/test_isotp.c - qshade/isotp.h: sender against receiver (every size 1..4095,
 * classic and CAN FD, block sizes and STmin codes, the > 4095 escape), hand-written frame
 * sequences in the formats of ISO 15765-2, every malformed frame (ignored or aborting, with its
 * reason), flow control WAIT/OVFLW, N_As/N_Bs/N_Cr timeouts, and fault injection (drop,
 * duplicate, reorder, corrupt, delay) with an error event for each and no wrong message. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/isotp.h"
#include "isotp_harness.h"

#define ID_A 0x605u /* end 0 sends here (client -> node) */
#define ID_B 0x685u /* end 1 sends here */

static pair P; /* large: static */

static uint32_t rng = 12345u;
static uint32_t rnd(void)
{
    rng ^= rng << 13, rng ^= rng >> 17, rng ^= rng << 5;
    return rng;
}

static void cfgs(qs_isotp_cfg *a, qs_isotp_cfg *b)
{
    qs_isotp_cfg_default(a, ID_A, ID_B);
    qs_isotp_cfg_default(b, ID_B, ID_A);
}

/* "10 14 00 01" -> frame on id (FD if flags say so) */
static qs_can_frame hexf(uint32_t id, uint8_t flags, const char *hex)
{
    qs_can_frame f;
    memset(&f, 0, sizeof f);
    f.id = id;
    f.flags = flags;
    unsigned v;
    int n;
    while (sscanf(hex, " %2x%n", &v, &n) == 1) {
        f.data[f.len++] = (uint8_t)v;
        hex += n;
    }
    return f;
}

static void assert_frame(const qs_can_frame *f, uint32_t id, const char *hex)
{
    qs_can_frame w = hexf(id, 0, hex);
    if (f->id != id || f->len != w.len || memcmp(f->data, w.data, w.len) != 0) {
        char got[256] = "";
        for (unsigned i = 0; i < f->len; i++) sprintf(got + strlen(got), "%02X ", f->data[i]);
        fail_msg("frame id %03X len %u [%s], want id %03X [%s]", (unsigned)f->id, f->len, got,
                 (unsigned)id, hex);
    }
}

static uint8_t *random_msg(size_t len)
{
    uint8_t *m = malloc(len ? len : 1);
    for (size_t i = 0; i < len; i++) m[i] = (uint8_t)rnd();
    return m;
}

/* Send len bytes from end 0 to end 1; assert clean delivery and the timing/shape rules. */
static void roundtrip(const qs_isotp_cfg *c0, const qs_isotp_cfg *c1, size_t len, size_t rxcap)
{
    static uint8_t rx0[64];
    uint8_t *rx1 = malloc(rxcap);
    assert_int_equal(pair_init(&P, c0, c1, rx0, sizeof rx0, rx1, rxcap), 0);
    uint8_t *msg = random_msg(len);
    P.expect[1] = msg;
    P.expect_len[1] = len;
    assert_int_equal(qs_isotp_send(&P.l[0], msg, len), QS_OK);
    pair_run(&P, 10000000);
    end_stats *s0 = &P.st[0], *s1 = &P.st[1];
    if (s1->rx_done != 1 || s1->wrong || s0->tx_done != 1 || s0->tx_abort || s1->rx_abort ||
        s0->ignored || s1->ignored)
        fail_msg("len %zu tx_dl %u bs %u stmin %02X: rx_done %d wrong %d tx_done %d tx_abort %d(%u) "
                 "rx_abort %d(%u) ign %d/%d(%u)", len, c0->tx_dl, c1->bs, c1->stmin, s1->rx_done,
                 s1->wrong, s0->tx_done, s0->tx_abort, s0->last_tx_abort, s1->rx_abort,
                 s1->last_rx_abort, s0->ignored, s1->ignored, s1->last_ignored);
    assert_true(qs_isotp_tx_idle(&P.l[0]) && !qs_isotp_rx_busy(&P.l[1]));
    assert_true(qs_isotp_deadline(&P.l[0]) == UINT64_MAX && qs_isotp_deadline(&P.l[1]) == UINT64_MAX);

    /* shape: every sent frame a legal length, full TX_DL except SF and the last CF */
    const bus *b = &P.b[0];
    size_t n_cf = 0, n_fc = P.b[1].sent;
    uint32_t st_us = qs_isotp_stmin_us(c1->stmin);
    for (size_t i = 0; i < b->sent && i < BUS_LOG; i++) {
        const qs_can_frame *f = &b->log[i];
        assert_int_equal(f->id, c0->tx_id);
        assert_int_equal(!!(f->flags & QS_CAN_FLAG_FD), c0->fd);
        assert_int_equal(qs_can_fd_len(f->len), f->len);
        if (!c0->fd) assert_true(f->len <= 8);
        if (c0->pad) assert_true(f->len >= 8);
        bool last = i + 1 == b->sent;
        if (!last) assert_int_equal(f->len, c0->tx_dl);
        if ((f->data[0] >> 4) == 2) {
            n_cf++;
            /* STmin between CFs of one block (a block's first CF follows its FC at once) */
            bool block_start = c1->bs && (n_cf - 1) % c1->bs == 0;
            if (n_cf > 1 && !block_start) assert_true(b->log_t[i] - b->log_t[i - 1] >= st_us);
        }
    }
    if (b->sent > 1) {
        size_t blocks = c1->bs ? (n_cf + c1->bs - 1) / c1->bs : 1;
        assert_int_equal(n_fc, blocks);
    } else {
        assert_int_equal(n_fc, 0);
    }
    pair_free(&P);
    free(msg);
    free(rx1);
}

static void test_every_size_classic(void **state)
{
    (void)state;
    qs_isotp_cfg a, b;
    cfgs(&a, &b);
    for (size_t n = 1; n <= 4095; n++) roundtrip(&a, &b, n, 4095);
    a.pad = b.pad = true;
    for (size_t n = 1; n <= 300; n++) roundtrip(&a, &b, n, 4095);
}

static void test_every_size_fd(void **state)
{
    (void)state;
    static const uint8_t dls[] = {8, 12, 16, 20, 24, 32, 48, 64};
    qs_isotp_cfg a, b;
    cfgs(&a, &b);
    a.fd = b.fd = true;
    a.brs = true;
    a.tx_dl = 64;
    for (size_t n = 1; n <= 4095; n++) roundtrip(&a, &b, n, 4095);
    for (size_t d = 0; d < sizeof dls; d++) {
        a.tx_dl = dls[d];
        for (size_t n = 1; n <= 200; n++) roundtrip(&a, &b, n, 4095);
        for (size_t n = 201; n <= 4095; n += 97) roundtrip(&a, &b, n, 4095);
        a.pad = true;
        for (size_t n = 1; n <= 140; n += 3) roundtrip(&a, &b, n, 4095);
        a.pad = false;
    }
}

static void test_block_size_stmin(void **state)
{
    (void)state;
    static const uint8_t bss[] = {0, 1, 2, 3, 8, 15, 255};
    static const uint8_t sts[] = {0x00, 0x01, 0x05, 0x7F, 0xF1, 0xF5, 0xF9};
    qs_isotp_cfg a, b;
    for (int fd = 0; fd < 2; fd++)
        for (size_t i = 0; i < sizeof bss; i++)
            for (size_t j = 0; j < sizeof sts; j++) {
                cfgs(&a, &b);
                a.fd = b.fd = fd;
                a.tx_dl = fd ? 20 : 8;
                b.bs = bss[i];
                b.stmin = sts[j];
                static const size_t lens[] = {1, 7, 8, 62, 63, 100, 777, 4095};
                for (size_t k = 0; k < sizeof lens / sizeof lens[0]; k++)
                    roundtrip(&a, &b, lens[k], 4095);
            }
    /* reserved STmin codes in a FC are taken as 127 ms (the sender's rule) */
    for (unsigned c = 0; c < 256; c++) {
        uint32_t us = qs_isotp_stmin_us((uint8_t)c);
        if (c <= 0x7F) assert_int_equal(us, c * 1000);
        else if (c >= 0xF1 && c <= 0xF9) assert_int_equal(us, (c - 0xF0) * 100);
        else assert_int_equal(us, 127000);
    }
}

static void test_escape_large(void **state)
{
    (void)state;
    qs_isotp_cfg a, b;
    cfgs(&a, &b);
    static const size_t lens[] = {4096, 4097, 5000, 65536, 100000};
    for (int fd = 0; fd < 2; fd++) {
        a.fd = b.fd = fd;
        a.tx_dl = fd ? 64 : 8;
        for (size_t k = 0; k < 5; k++) roundtrip(&a, &b, lens[k], 100000);
    }
    /* the FF of a 4096-byte message uses the 32-bit escape */
    cfgs(&a, &b);
    static uint8_t rx0[8], rx1[8];
    assert_int_equal(pair_init(&P, &a, &b, rx0, 8, rx1, 8), 0);
    uint8_t *m = random_msg(4096);
    m[0] = 0xD0, m[1] = 0xD1;
    assert_int_equal(qs_isotp_send(&P.l[0], m, 4096), QS_OK);
    (void)qs_isotp_poll(&P.l[0], 0);
    assert_int_equal(P.b[0].sent, 1);
    assert_frame(&P.b[0].log[0], ID_A, "10 00 00 00 10 00 D0 D1");
    /* the receiver (8-byte buffer) refuses it with FC OVFLW; the sender aborts */
    pair_run(&P, 1000);
    assert_int_equal(P.st[1].ignored, 1);
    assert_int_equal(P.st[1].last_ignored, QS_ISOTP_R_OVERFLOW);
    assert_frame(&P.b[1].log[0], ID_B, "32 00 00");
    assert_int_equal(P.st[0].tx_abort, 1);
    assert_int_equal(P.st[0].last_tx_abort, QS_ISOTP_R_FC_OVFLW);
    pair_free(&P);
    free(m);
    /* too long for the 32-bit FF_DL / zero length */
    assert_int_equal(qs_isotp_send(&P.l[0], rx0, 0), QS_ERANGE);
#if SIZE_MAX > 0xFFFFFFFFu
    assert_int_equal(qs_isotp_send(&P.l[0], rx0, (size_t)0x100000000ull), QS_ERANGE);
#endif
}

/* ---- hand-written sequences (formats of ISO 15765-2, normal addressing) --------------------- */

static void feed(int end, const qs_can_frame *f, qs_isotp_ev *ev)
{
    *ev = qs_isotp_on_frame(&P.l[end], f, P.now);
}

static void test_recorded_sender(void **state)
{
    (void)state;
    qs_isotp_cfg a, b;
    static uint8_t r0[4096], r1[4096];
    uint8_t m[100];
    for (int i = 0; i < 100; i++) m[i] = (uint8_t)i;
    qs_isotp_ev ev;

    /* classic SF, unpadded and padded */
    cfgs(&a, &b);
    pair_init(&P, &a, &b, r0, sizeof r0, r1, sizeof r1);
    qs_isotp_send(&P.l[0], m + 1, 3);
    ev = qs_isotp_poll(&P.l[0], 0);
    assert_int_equal(ev.flags, QS_ISOTP_EV_TX_DONE);
    assert_frame(&P.b[0].log[0], ID_A, "03 01 02 03");
    a.pad = true;
    pair_init(&P, &a, &b, r0, sizeof r0, r1, sizeof r1);
    qs_isotp_send(&P.l[0], m + 1, 7);
    qs_isotp_poll(&P.l[0], 0);
    assert_frame(&P.b[0].log[0], ID_A, "07 01 02 03 04 05 06 07");
    qs_isotp_send(&P.l[0], m + 1, 2);
    qs_isotp_poll(&P.l[0], 0);
    assert_frame(&P.b[0].log[1], ID_A, "02 01 02 CC CC CC CC CC");

    /* classic 20 bytes: FF, FC from the receiver, 2 CFs (the last one short) */
    cfgs(&a, &b);
    pair_init(&P, &a, &b, r0, sizeof r0, r1, sizeof r1);
    qs_isotp_send(&P.l[0], m, 20);
    ev = qs_isotp_poll(&P.l[0], 0);
    assert_int_equal(ev.flags, 0);
    assert_frame(&P.b[0].log[0], ID_A, "10 14 00 01 02 03 04 05");
    assert_true(qs_isotp_deadline(&P.l[0]) == QS_ISOTP_TIMEOUT_DEFAULT_US); /* N_Bs */
    qs_can_frame fc = hexf(ID_B, 0, "30 00 00");
    feed(0, &fc, &ev);
    assert_int_equal(ev.flags, QS_ISOTP_EV_TX_DONE); /* both CFs queued at once (STmin 0) */
    assert_frame(&P.b[0].log[1], ID_A, "21 06 07 08 09 0A 0B 0C");
    assert_frame(&P.b[0].log[2], ID_A, "22 0D 0E 0F 10 11 12 13");

    /* FC with BS 2, STmin 0xF5 (500 us): two CFs, wait for FC, STmin respected */
    pair_init(&P, &a, &b, r0, sizeof r0, r1, sizeof r1);
    qs_isotp_send(&P.l[0], m, 40); /* FF 6 + 5 CFs */
    qs_isotp_poll(&P.l[0], 0);
    fc = hexf(ID_B, 0, "30 02 F5");
    P.now = 10;
    feed(0, &fc, &ev);
    assert_int_equal(P.b[0].sent, 2); /* CF1 at once */
    P.now = 509;
    qs_isotp_poll(&P.l[0], P.now);
    assert_int_equal(P.b[0].sent, 2); /* 499 us: not yet */
    assert_true(qs_isotp_deadline(&P.l[0]) == 510);
    P.now = 510;
    qs_isotp_poll(&P.l[0], P.now);
    assert_int_equal(P.b[0].sent, 3);
    assert_frame(&P.b[0].log[2], ID_A, "22 0D 0E 0F 10 11 12 13");
    P.now = 5000;
    qs_isotp_poll(&P.l[0], P.now);
    assert_int_equal(P.b[0].sent, 3); /* block of 2 done: waits for FC */
    fc = hexf(ID_B, 0, "30 00 00");
    feed(0, &fc, &ev);
    assert_int_equal(ev.flags, QS_ISOTP_EV_TX_DONE);
    assert_int_equal(P.b[0].sent, 6);
    assert_frame(&P.b[0].log[5], ID_A, "25 22 23 24 25 26 27");

    /* CAN FD, TX_DL 64: SF up to 62 bytes with the escape, 8..10 bytes in a 12-byte frame */
    cfgs(&a, &b);
    a.fd = true;
    a.tx_dl = 64;
    pair_init(&P, &a, &b, r0, sizeof r0, r1, sizeof r1);
    qs_isotp_send(&P.l[0], m, 7);
    qs_isotp_poll(&P.l[0], 0);
    assert_frame(&P.b[0].log[0], ID_A, "07 00 01 02 03 04 05 06");
    assert_int_equal(P.b[0].log[0].flags, QS_CAN_FLAG_FD);
    qs_isotp_send(&P.l[0], m, 9);
    qs_isotp_poll(&P.l[0], 0);
    assert_frame(&P.b[0].log[1], ID_A, "00 09 00 01 02 03 04 05 06 07 08 CC");
    qs_isotp_send(&P.l[0], m, 62);
    qs_isotp_poll(&P.l[0], 0);
    assert_int_equal(P.b[0].log[2].len, 64);
    assert_int_equal(P.b[0].log[2].data[0], 0x00);
    assert_int_equal(P.b[0].log[2].data[1], 62);
    assert_int_equal(P.b[0].log[2].data[63], 61);
    qs_isotp_send(&P.l[0], m, 63); /* FF_DL 63: FF with 62 bytes, one CF with 1 */
    qs_isotp_poll(&P.l[0], 0);
    assert_int_equal(P.b[0].log[3].len, 64);
    assert_int_equal(P.b[0].log[3].data[0], 0x10);
    assert_int_equal(P.b[0].log[3].data[1], 63);
    fc = hexf(ID_B, QS_CAN_FLAG_FD, "30 00 00");
    feed(0, &fc, &ev);
    assert_frame(&P.b[0].log[4], ID_A, "21 3E");
    /* 100 bytes: FF_DL 0x064 */
    qs_isotp_send(&P.l[0], m, 100);
    qs_isotp_poll(&P.l[0], 0);
    assert_int_equal(P.b[0].log[5].data[0], 0x10);
    assert_int_equal(P.b[0].log[5].data[1], 100);
    pair_free(&P);
}

static void test_recorded_receiver(void **state)
{
    (void)state;
    qs_isotp_cfg a, b;
    static uint8_t r0[4096], r1[4096];
    qs_isotp_ev ev;
    cfgs(&a, &b);
    b.bs = 2;
    b.stmin = 0x14; /* the receiver asks for BS 2, STmin 20 ms */
    pair_init(&P, &a, &b, r0, sizeof r0, r1, sizeof r1);
    const char *seq[] = {"10 1B 00 01 02 03 04 05", "21 06 07 08 09 0A 0B 0C",
                         "22 0D 0E 0F 10 11 12 13", "23 14 15 16 17 18 19 1A"};
    qs_can_frame f = hexf(ID_A, 0, seq[0]);
    feed(1, &f, &ev);
    assert_int_equal(ev.flags, 0);
    assert_true(qs_isotp_rx_busy(&P.l[1]));
    assert_frame(&P.b[1].log[0], ID_B, "30 02 14");
    f = hexf(ID_A, 0, seq[1]);
    feed(1, &f, &ev);
    assert_int_equal(P.b[1].sent, 1);
    f = hexf(ID_A, 0, seq[2]);
    feed(1, &f, &ev);
    assert_int_equal(P.b[1].sent, 2); /* block of 2 done: next FC */
    assert_frame(&P.b[1].log[1], ID_B, "30 02 14");
    f = hexf(ID_A, 0, seq[3]);
    feed(1, &f, &ev);
    assert_int_equal(ev.flags, QS_ISOTP_EV_RX_DONE);
    assert_int_equal(ev.rx_len, 27);
    for (int i = 0; i < 27; i++) assert_int_equal(r1[i], i);

    /* padded classic SF, and a CAN FD SF with the escape (pad bytes not checked) */
    f = hexf(ID_A, 0, "03 AA BB CC 55 55 55 55");
    feed(1, &f, &ev);
    assert_int_equal(ev.flags, QS_ISOTP_EV_RX_DONE);
    assert_int_equal(ev.rx_len, 3);
    assert_int_equal(r1[2], 0xCC);
    f = hexf(ID_A, QS_CAN_FLAG_FD, "00 0A 01 02 03 04 05 06 07 08 09 0A");
    feed(1, &f, &ev);
    assert_int_equal(ev.flags, QS_ISOTP_EV_RX_DONE);
    assert_int_equal(ev.rx_len, 10);
    /* CAN FD FF (RX_DL 12) and CFs of 11 bytes, the last one short */
    f = hexf(ID_A, QS_CAN_FLAG_FD, "10 18 00 01 02 03 04 05 06 07 08 09");
    feed(1, &f, &ev);
    assert_int_equal(ev.flags, 0);
    f = hexf(ID_A, QS_CAN_FLAG_FD, "21 0A 0B 0C 0D 0E 0F 10 11 12 13 14");
    feed(1, &f, &ev);
    f = hexf(ID_A, QS_CAN_FLAG_FD, "22 15 16 17 CC CC CC CC CC");
    assert_int_equal(f.len, 9); /* not a CAN FD length: ignored */
    feed(1, &f, &ev);
    assert_int_equal(ev.flags, QS_ISOTP_EV_IGNORED);
    assert_int_equal(ev.ignored, QS_ISOTP_R_DLC);
    f = hexf(ID_A, QS_CAN_FLAG_FD, "22 15 16 17");
    feed(1, &f, &ev);
    assert_int_equal(ev.flags, QS_ISOTP_EV_RX_DONE);
    assert_int_equal(ev.rx_len, 24);
    for (int i = 0; i < 24; i++) assert_int_equal(r1[i], i);
    /* classic FF with the 32-bit escape, FF_DL 4096 */
    f = hexf(ID_A, 0, "10 00 00 00 10 00 00 01");
    feed(1, &f, &ev);
    assert_int_equal(ev.flags, 0);
    assert_true(qs_isotp_rx_busy(&P.l[1]));
    /* frames of other IDs, ID types and error frames are not this link's: no event */
    f = hexf(ID_A + 1, 0, "21 00");
    feed(1, &f, &ev);
    assert_int_equal(ev.flags, 0);
    f = hexf(ID_A, QS_CAN_FLAG_EXT, "21 00");
    feed(1, &f, &ev);
    assert_int_equal(ev.flags, 0);
    f = hexf(ID_A, QS_CAN_FLAG_ERR, "21 00");
    feed(1, &f, &ev);
    assert_int_equal(ev.flags, 0);
    assert_true(qs_isotp_rx_busy(&P.l[1]));
    pair_free(&P);
}

/* ---- malformed frames ---------------------------------------------------------------------- */

static void expect_ev(int end, const char *hex, uint8_t flags, uint8_t want_flags, uint8_t reason)
{
    qs_isotp_ev ev;
    qs_can_frame f = hexf(end == 1 ? ID_A : ID_B, flags, hex);
    feed(end, &f, &ev);
    if (ev.flags != want_flags ||
        ((want_flags & QS_ISOTP_EV_IGNORED) && ev.ignored != reason) ||
        ((want_flags & QS_ISOTP_EV_RX_ABORT) && !(want_flags & QS_ISOTP_EV_IGNORED) && ev.rx_abort != reason) ||
        ((want_flags & QS_ISOTP_EV_TX_ABORT) && ev.tx_abort != reason))
        fail_msg("[%s]: flags %u ign %s rx %s tx %s, want flags %u reason %s", hex, ev.flags,
                 qs_isotp_reason_name(ev.ignored), qs_isotp_reason_name(ev.rx_abort),
                 qs_isotp_reason_name(ev.tx_abort), want_flags, qs_isotp_reason_name(reason));
}

#define IGN QS_ISOTP_EV_IGNORED
#define ABT QS_ISOTP_EV_RX_ABORT
#define DONE QS_ISOTP_EV_RX_DONE

static void test_malformed_frames(void **state)
{
    (void)state;
    qs_isotp_cfg a, b;
    static uint8_t r0[64], r1[100];
    cfgs(&a, &b);
    pair_init(&P, &a, &b, r0, sizeof r0, r1, sizeof r1);
    const uint8_t FD = QS_CAN_FLAG_FD;
    /* idle receiver */
    expect_ev(1, "", 0, IGN, QS_ISOTP_R_DLC);
    expect_ev(1, "01 02 03 04 05 06 07 08 09", 0, IGN, QS_ISOTP_R_DLC);  /* 9 bytes classic */
    expect_ev(1, "00 02 03 04 05 06 07 08 09 10 11 12 13", FD, IGN, QS_ISOTP_R_DLC); /* 13 */
    expect_ev(1, "41 00", 0, IGN, QS_ISOTP_R_PCI);
    expect_ev(1, "F0", 0, IGN, QS_ISOTP_R_PCI);
    expect_ev(1, "00 11 22", 0, IGN, QS_ISOTP_R_SF_DL);           /* SF_DL 0 */
    expect_ev(1, "05 01 02", 0, IGN, QS_ISOTP_R_SF_DL);           /* beyond the frame */
    expect_ev(1, "08 01 02 03 04 05 06 07", 0, IGN, QS_ISOTP_R_SF_DL);
    expect_ev(1, "00 07 01 02 03 04 05 06", FD, IGN, QS_ISOTP_R_SF_DL); /* escape in 8 bytes */
    expect_ev(1, "03 01 02 03 04 05 06 07 08 09 10 11", FD, IGN, QS_ISOTP_R_SF_DL); /* no escape */
    expect_ev(1, "00 0B 01 02 03 04 05 06 07 08 09 10", FD, IGN, QS_ISOTP_R_SF_DL); /* 11 > 10 */
    expect_ev(1, "00 00 01 02 03 04 05 06 07 08 09 10", FD, IGN, QS_ISOTP_R_SF_DL);
    expect_ev(1, "07 01 02 03 04 05 06 07", 0, DONE, 0);
    expect_ev(1, "10 14 00 01 02 03 04", 0, IGN, QS_ISOTP_R_FF_DL); /* FF in 7 bytes */
    expect_ev(1, "10 07 00 01 02 03 04 05", 0, IGN, QS_ISOTP_R_FF_DL); /* fits a SF */
    expect_ev(1, "10 00 00 00 0F FF 00 01", 0, IGN, QS_ISOTP_R_FF_DL); /* escape with 4095 */
    expect_ev(1, "10 0A 01 02 03 04 05 06 07 08 09 10", FD, IGN, QS_ISOTP_R_FF_DL); /* 10 < 12-1 */
    assert_int_equal(P.b[1].sent, 0);
    expect_ev(1, "10 65 00 01 02 03 04 05", 0, IGN, QS_ISOTP_R_OVERFLOW); /* 101 > 100 */
    assert_frame(&P.b[1].log[0], ID_B, "32 00 00");
    expect_ev(1, "21 00 01 02 03 04 05 06", 0, IGN, QS_ISOTP_R_CF_UNEXP);
    expect_ev(1, "30 00 00", 0, IGN, QS_ISOTP_R_FC_UNEXP);
    expect_ev(1, "30 00", 0, IGN, QS_ISOTP_R_FC_DL);
    assert_false(qs_isotp_rx_busy(&P.l[1]));

    /* during a reception: bad CF lengths are ignored and the reception goes on */
    expect_ev(1, "10 14 00 01 02 03 04 05", 0, 0, 0); /* 20 bytes */
    expect_ev(1, "21 06 07 08 09 0A 0B", 0, IGN, QS_ISOTP_R_CF_DL);     /* short, not last */
    expect_ev(1, "21 06 07 08 09 0A 0B 0C 0D 0E 0F 10", FD, IGN, QS_ISOTP_R_CF_DL); /* > RX_DL */
    expect_ev(1, "41 06", 0, IGN, QS_ISOTP_R_PCI);
    expect_ev(1, "21 06 07 08 09 0A 0B 0C", 0, 0, 0);
    expect_ev(1, "22 0D 0E 0F 10 11 12", 0, IGN, QS_ISOTP_R_CF_DL);     /* last needs 7 */
    assert_true(qs_isotp_rx_busy(&P.l[1]));
    expect_ev(1, "22 0D 0E 0F 10 11 12 13", 0, DONE, 0);
    /* wrong SN aborts; later CFs are unexpected */
    expect_ev(1, "10 20 00 01 02 03 04 05", 0, 0, 0);
    expect_ev(1, "22 06 07 08 09 0A 0B 0C", 0, ABT, QS_ISOTP_R_WRONG_SN);
    assert_false(qs_isotp_rx_busy(&P.l[1]));
    expect_ev(1, "23 06 07 08 09 0A 0B 0C", 0, IGN, QS_ISOTP_R_CF_UNEXP);
    /* a duplicated CF is a wrong SN */
    expect_ev(1, "10 20 00 01 02 03 04 05", 0, 0, 0);
    expect_ev(1, "21 06 07 08 09 0A 0B 0C", 0, 0, 0);
    expect_ev(1, "21 06 07 08 09 0A 0B 0C", 0, ABT, QS_ISOTP_R_WRONG_SN);
    /* SF or FF during a reception: abort (N_UNEXP_PDU), then take the new one */
    expect_ev(1, "10 20 00 01 02 03 04 05", 0, 0, 0);
    expect_ev(1, "02 AA BB", 0, ABT | DONE, QS_ISOTP_R_INTERRUPTED);
    expect_ev(1, "10 20 00 01 02 03 04 05", 0, 0, 0);
    expect_ev(1, "00 AA BB", 0, ABT | IGN, QS_ISOTP_R_SF_DL);
    expect_ev(1, "10 20 00 01 02 03 04 05", 0, 0, 0);
    expect_ev(1, "10 09 00 01 02 03 04 05", 0, ABT, QS_ISOTP_R_INTERRUPTED);
    assert_true(qs_isotp_rx_busy(&P.l[1]));
    expect_ev(1, "21 06 07 08", 0, DONE, 0);
    assert_int_equal(r1[7], 7);
    /* sequence numbers wrap 15 -> 0 */
    expect_ev(1, "10 64 00 01 02 03 04 05", 0, 0, 0); /* 100 bytes: 14 CFs + last */
    char cf[64];
    for (int k = 1; k <= 14; k++) {
        sprintf(cf, "%X%X 01 02 03 04 05 06 07", 2, k & 15);
        expect_ev(1, cf, 0, k == 14 ? DONE : 0, 0);
    }
    pair_free(&P);
}

/* ---- timeouts and flow control ------------------------------------------------------------- */

static void test_timeouts_and_flow_control(void **state)
{
    (void)state;
    qs_isotp_cfg a, b;
    static uint8_t r0[64], r1[4096];
    uint8_t m[64] = {0};
    qs_isotp_ev ev;
    cfgs(&a, &b);
    a.n_bs_us = 1000;
    a.wft_max = 2;
    b.n_cr_us = 500;
    pair_init(&P, &a, &b, r0, sizeof r0, r1, sizeof r1);

    /* N_Cr: no CF within 500 us aborts the reception */
    P.now = 100;
    expect_ev(1, "10 14 00 01 02 03 04 05", 0, 0, 0);
    assert_true(qs_isotp_deadline(&P.l[1]) == 600);
    ev = qs_isotp_poll(&P.l[1], 599);
    assert_int_equal(ev.flags, 0);
    P.now = 599;
    expect_ev(1, "21 06 07 08 09 0A 0B 0C", 0, 0, 0); /* restarts N_Cr */
    ev = qs_isotp_poll(&P.l[1], 1098);
    assert_int_equal(ev.flags, 0);
    ev = qs_isotp_poll(&P.l[1], 1099);
    assert_int_equal(ev.flags, QS_ISOTP_EV_RX_ABORT);
    assert_int_equal(ev.rx_abort, QS_ISOTP_R_TIMEOUT_CR);
    assert_false(qs_isotp_rx_busy(&P.l[1]));

    /* N_Bs: no FC within 1000 us aborts the transmission */
    P.now = 0;
    assert_int_equal(qs_isotp_send(&P.l[0], m, 20), QS_OK);
    assert_int_equal(qs_isotp_send(&P.l[0], m, 20), QS_EPROTO); /* busy */
    qs_isotp_poll(&P.l[0], 0);
    ev = qs_isotp_poll(&P.l[0], 999);
    assert_int_equal(ev.flags, 0);
    ev = qs_isotp_poll(&P.l[0], 1000);
    assert_int_equal(ev.flags, QS_ISOTP_EV_TX_ABORT);
    assert_int_equal(ev.tx_abort, QS_ISOTP_R_TIMEOUT_BS);
    assert_true(qs_isotp_tx_idle(&P.l[0]));

    /* FC WAIT restarts N_Bs, up to wft_max in a row; then CTS completes */
    P.now = 0;
    qs_isotp_send(&P.l[0], m, 20);
    qs_isotp_poll(&P.l[0], 0);
    P.now = 900;
    expect_ev(0, "31 00 00", 0, 0, 0);
    P.now = 1800;
    expect_ev(0, "31 00 00", 0, 0, 0);
    ev = qs_isotp_poll(&P.l[0], 2799);
    assert_int_equal(ev.flags, 0);
    P.now = 2799;
    expect_ev(0, "30 00 00", 0, QS_ISOTP_EV_TX_DONE, 0);
    /* one WAIT more than wft_max aborts */
    qs_isotp_send(&P.l[0], m, 20);
    qs_isotp_poll(&P.l[0], P.now);
    expect_ev(0, "31 00 00", 0, 0, 0);
    expect_ev(0, "31 00 00", 0, 0, 0);
    expect_ev(0, "31 00 00", 0, QS_ISOTP_EV_TX_ABORT, QS_ISOTP_R_WFT_OVRN);
    /* OVFLW and reserved flow status abort; FC while sending CFs is ignored */
    qs_isotp_send(&P.l[0], m, 20);
    qs_isotp_poll(&P.l[0], P.now);
    expect_ev(0, "32 00 00", 0, QS_ISOTP_EV_TX_ABORT, QS_ISOTP_R_FC_OVFLW);
    qs_isotp_send(&P.l[0], m, 20);
    qs_isotp_poll(&P.l[0], P.now);
    expect_ev(0, "37 00 00", 0, QS_ISOTP_EV_TX_ABORT, QS_ISOTP_R_FC_FS);
    qs_isotp_send(&P.l[0], m, 60);
    qs_isotp_poll(&P.l[0], P.now);
    expect_ev(0, "30 00 0A", 0, 0, 0); /* STmin 10 ms: one CF now */
    expect_ev(0, "30 00 00", 0, IGN, QS_ISOTP_R_FC_UNEXP);
    expect_ev(0, "30 00", 0, IGN, QS_ISOTP_R_FC_DL);
    assert_false(qs_isotp_tx_idle(&P.l[0]));
    qs_isotp_reset(&P.l[0]);
    assert_true(qs_isotp_tx_idle(&P.l[0]));
    assert_true(qs_isotp_deadline(&P.l[0]) == UINT64_MAX);
    pair_free(&P);
}

static void test_queue_full_and_driver_errors(void **state)
{
    (void)state;
    qs_isotp_cfg a, b;
    static uint8_t r0[64], r1[4096];
    cfgs(&a, &b);
    a.n_as_us = 300;
    uint8_t *m = random_msg(300);
    /* a one-frame queue: the sender waits for room and still delivers everything */
    pair_init(&P, &a, &b, r0, sizeof r0, r1, sizeof r1);
    P.b[0].cap = 1;
    P.b[1].cap = 1;
    P.expect[1] = m;
    P.expect_len[1] = 300;
    qs_isotp_send(&P.l[0], m, 300);
    pair_run(&P, 100000);
    assert_int_equal(P.st[1].rx_done, 1);
    assert_int_equal(P.st[1].wrong, 0);
    assert_int_equal(P.st[0].tx_done, 1);
    /* a queue that never drains: N_As */
    pair_init(&P, &a, &b, r0, sizeof r0, r1, sizeof r1);
    P.b[0].cap = 1;
    qs_isotp_send(&P.l[0], m, 5);
    qs_isotp_send(&P.l[1], m, 5); /* end 1 fills its own queue: irrelevant */
    qs_isotp_poll(&P.l[0], 0);   /* the SF takes the only place */
    assert_int_equal(qs_isotp_send(&P.l[0], m, 5), QS_OK);
    qs_isotp_ev ev = qs_isotp_poll(&P.l[0], 10); /* full: blocked at 10 */
    assert_int_equal(ev.flags, 0);
    assert_true(qs_isotp_deadline(&P.l[0]) == 0);
    ev = qs_isotp_poll(&P.l[0], 309);
    assert_int_equal(ev.flags, 0);
    ev = qs_isotp_poll(&P.l[0], 310);
    assert_int_equal(ev.flags, QS_ISOTP_EV_TX_ABORT);
    assert_int_equal(ev.tx_abort, QS_ISOTP_R_TIMEOUT_AS);
    /* a driver error aborts at once; a FC the receiver cannot send aborts the reception */
    P.b[0].fail = QS_EIO;
    qs_isotp_send(&P.l[0], m, 5);
    ev = qs_isotp_poll(&P.l[0], 400);
    assert_int_equal(ev.flags, QS_ISOTP_EV_TX_ABORT);
    assert_int_equal(ev.tx_abort, QS_ISOTP_R_SEND);
    P.b[1].fail = QS_EIO;
    expect_ev(1, "10 14 00 01 02 03 04 05", 0, ABT, QS_ISOTP_R_SEND);
    /* a FC refused by a full queue is retried by poll */
    P.b[1].fail = QS_OK;
    P.b[1].cap = 1;
    P.b[1].head = P.b[1].tail = 0;
    qs_can_frame junk = hexf(ID_B, 0, "00");
    bus_send(&P.b[1], &junk); /* queue full */
    size_t before = P.b[1].sent;
    expect_ev(1, "10 14 00 01 02 03 04 05", 0, 0, 0);
    assert_int_equal(P.b[1].sent, before);
    assert_true(qs_isotp_deadline(&P.l[1]) == 0);
    P.b[1].head = P.b[1].tail; /* drained */
    ev = qs_isotp_poll(&P.l[1], P.now);
    assert_int_equal(ev.flags, 0);
    assert_int_equal(P.b[1].sent, before + 1);
    assert_frame(&P.b[1].log[before], ID_B, "30 00 00");
    pair_free(&P);
    free(m);
}

static void test_init_and_args(void **state)
{
    (void)state;
    qs_isotp l;
    qs_isotp_cfg c;
    uint8_t buf[8];
    qs_hal_can can = {0, bus_send, 0}, nosend = {0, 0, 0};
    qs_isotp_cfg_default(&c, 1, 2);
    assert_int_equal(qs_isotp_init(&l, &c, &can, buf, 8), QS_OK);
    assert_int_equal(qs_isotp_init(0, &c, &can, buf, 8), QS_EINVAL);
    assert_int_equal(qs_isotp_init(&l, &c, &nosend, buf, 8), QS_EINVAL);
    assert_int_equal(qs_isotp_init(&l, &c, &can, buf, 0), QS_EINVAL);
    c.tx_dl = 12;
    assert_int_equal(qs_isotp_init(&l, &c, &can, buf, 8), QS_EINVAL); /* needs fd */
    c.fd = true;
    assert_int_equal(qs_isotp_init(&l, &c, &can, buf, 8), QS_OK);
    c.tx_dl = 13;
    assert_int_equal(qs_isotp_init(&l, &c, &can, buf, 8), QS_EINVAL);
    c.tx_dl = 64;
    c.stmin = 0x80;
    assert_int_equal(qs_isotp_init(&l, &c, &can, buf, 8), QS_EINVAL);
    c.stmin = 0xF9;
    c.tx_id = 0x800;
    assert_int_equal(qs_isotp_init(&l, &c, &can, buf, 8), QS_ERANGE);
    c.ext_id = true;
    assert_int_equal(qs_isotp_init(&l, &c, &can, buf, 8), QS_OK);
    c.rx_id = 0x800;
    assert_int_equal(qs_isotp_init(&l, &c, &can, buf, 8), QS_EINVAL); /* equal IDs */
    c.rx_id = 0x20000000;
    assert_int_equal(qs_isotp_init(&l, &c, &can, buf, 8), QS_ERANGE);
    c.rx_id = 5;
    c.tx_burst = 0;
    assert_int_equal(qs_isotp_init(&l, &c, &can, buf, 8), QS_EINVAL);
    c.tx_burst = 1;
    c.n_cr_us = 0;
    assert_int_equal(qs_isotp_init(&l, &c, &can, buf, 8), QS_EINVAL);
    assert_int_equal(qs_isotp_send(0, buf, 1), QS_EINVAL);
    assert_string_equal(qs_isotp_reason_name(QS_ISOTP_R_WRONG_SN), "WRONG_SN");
    assert_string_equal(qs_isotp_reason_name(QS_ISOTP_R_COUNT), "?");
    for (size_t n = 0; n <= 64; n++) {
        uint8_t d = qs_can_fd_len(n);
        assert_true(d >= n && (d <= 8 || d == 12 || d == 16 || d == 20 || d == 24 || d == 32 ||
                               d == 48 || d == 64));
    }
    /* 29-bit IDs end to end */
    qs_isotp_cfg a, b;
    cfgs(&a, &b);
    a.ext_id = b.ext_id = true;
    a.tx_id = b.rx_id = 0x18DA05F1u;
    a.rx_id = b.tx_id = 0x18DAF105u;
    roundtrip(&a, &b, 100, 100);
}

static void test_full_duplex(void **state)
{
    (void)state;
    qs_isotp_cfg a, b;
    static uint8_t r0[4096], r1[4096];
    cfgs(&a, &b);
    b.bs = 3;
    a.bs = 5;
    a.stmin = 0xF2;
    pair_init(&P, &a, &b, r0, sizeof r0, r1, sizeof r1);
    uint8_t *m0 = random_msg(1000), *m1 = random_msg(2000);
    P.expect[1] = m0, P.expect_len[1] = 1000;
    P.expect[0] = m1, P.expect_len[0] = 2000;
    qs_isotp_send(&P.l[0], m0, 1000);
    qs_isotp_send(&P.l[1], m1, 2000);
    pair_run(&P, 1000000);
    for (int i = 0; i < 2; i++) {
        assert_int_equal(P.st[i].rx_done, 1);
        assert_int_equal(P.st[i].tx_done, 1);
        assert_int_equal(P.st[i].wrong + P.st[i].ignored + P.st[i].rx_abort + P.st[i].tx_abort, 0);
    }
    pair_free(&P);
    free(m0);
    free(m1);
}

/* ---- fault injection ----------------------------------------------------------------------- */

typedef struct {
    int kind;      /* 0 drop, 1 dup, 2 hold (reorder with the next), 3 corrupt PCI, 4 truncate,
                      5 delay beyond N_Cr/N_Bs, 6 delay within the timeouts (harmless) */
    int dir;
    size_t k;
    int bit;
    bool fired;
} fault_spec;

static fault_act inject(pair *p, int dir, size_t k, qs_can_frame *f, uint64_t *delay)
{
    fault_spec *s = (fault_spec *)p->fault_user;
    if (dir != s->dir || k != s->k) return ACT_DELIVER;
    s->fired = true;
    switch (s->kind) {
    case 0: return ACT_DROP;
    case 1: return ACT_DUP;
    case 2: return ACT_HOLD;
    case 3: f->data[0] ^= (uint8_t)(1u << s->bit); return ACT_DELIVER;
    case 4: f->len = (uint8_t)(f->len - 1u); return ACT_DELIVER;
    case 5: *delay = 5000; return ACT_DELAY;
    default: *delay = 200; return ACT_DELAY;
    }
}

/* Every fault at every frame position of a multi-frame message, both directions (data frames
 * and FC): each fault with an effect gives an error event on one end, and the receiver never
 * delivers a message that differs from the one sent unless the PCI was corrupted into a SF
 * (ISO-TP has no checksum: the protocol's CRC-32 catches that, see test_proto.c). */
static void test_fault_injection(void **state)
{
    (void)state;
    static uint8_t r0[64], r1[4096];
    int cases = 0;
    for (int fd = 0; fd < 2; fd++)
        for (int bs = 0; bs < 2; bs++) {
            qs_isotp_cfg a, b;
            cfgs(&a, &b);
            a.n_bs_us = b.n_cr_us = 1000;
            a.fd = b.fd = fd;
            a.tx_dl = fd ? 16 : 8;
            b.bs = bs ? 4 : 0;
            uint8_t *m = random_msg(150);
            /* how many frames each way without faults */
            pair_init(&P, &a, &b, r0, sizeof r0, r1, sizeof r1);
            qs_isotp_send(&P.l[0], m, 150);
            pair_run(&P, 100000);
            size_t frames[2] = {P.b[0].sent, P.b[1].sent};
            pair_free(&P);
            for (int kind = 0; kind <= 6; kind++)
                for (int dir = 0; dir < 2; dir++)
                    for (size_t k = 0; k < frames[dir]; k++)
                        for (int bit = 0; bit < (kind == 3 ? 8 : 1); bit++) {
                            if (kind == 4 && dir == 1) continue; /* FC len 3 -> 2 covered below */
                            fault_spec s = {kind, dir, k, bit, false};
                            pair_init(&P, &a, &b, r0, sizeof r0, r1, sizeof r1);
                            P.fault = inject;
                            P.fault_user = &s;
                            qs_isotp_send(&P.l[0], m, 150);
                            pair_run(&P, 1000000);
                            assert_true(s.fired);
                            cases++;
                            int errors = P.st[0].ignored + P.st[0].rx_abort + P.st[0].tx_abort +
                                         P.st[1].ignored + P.st[1].rx_abort + P.st[1].tx_abort;
                            bool intact = P.st[1].got && P.st[1].got_len == 150 &&
                                          memcmp(P.st[1].got, m, 150) == 0;
                            bool harmless = kind == 6;
                            if (harmless) {
                                if (!(intact && errors == 0 && P.st[1].rx_done == 1))
                                    fail_msg("harmless delay dir %d k %zu: errors %d", dir, k, errors);
                            } else if (errors == 0) {
                                /* a fault the receiver cannot notice must leave the message intact */
                                if (!intact || P.st[1].rx_done != 1)
                                    fail_msg("fault %d dir %d k %zu bit %d: no error, intact %d",
                                             kind, dir, k, bit, intact);
                                /* only a held frame nothing overtook (FF, last CF) is such a fault */
                                assert_int_equal(kind, 2);
                            }
                            /* never a corrupted 150-byte message */
                            if (P.st[1].got_len == 150) assert_true(intact);
                            pair_free(&P);
                        }
            free(m);
        }
    print_message("fault injection: %d cases\n", cases);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_size_classic), cmocka_unit_test(test_every_size_fd),
        cmocka_unit_test(test_block_size_stmin),   cmocka_unit_test(test_escape_large),
        cmocka_unit_test(test_recorded_sender),    cmocka_unit_test(test_recorded_receiver),
        cmocka_unit_test(test_malformed_frames),   cmocka_unit_test(test_timeouts_and_flow_control),
        cmocka_unit_test(test_queue_full_and_driver_errors), cmocka_unit_test(test_init_and_args),
        cmocka_unit_test(test_full_duplex),        cmocka_unit_test(test_fault_injection),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
