/* SPDX-License-Identifier: MIT */
/* tests/fuzz/fuzz_isotp.c - libFuzzer target for the ISO-TP link (firmware/src/proto/isotp.c).
 * Build: make fuzz (or clang -g -O1 -fsanitize=fuzzer,address,undefined -Ifirmware/include
 *   -Ifirmware/config tests/fuzz/fuzz_isotp.c $(FW_SRC) -o fuzz_isotp)
 *
 * The input configures one link (classic/FD, TX_DL, padding, BS, STmin, WFTmax, receive buffer
 * size) and then drives it: received frames of any content, time steps, messages to send, a
 * full or failing CAN queue. The receive buffer is malloc'ed at its exact size (ASan sees any
 * write past it). Checked besides memory safety: every event is well formed (known flags and
 * reasons, rx_len within 1..buffer), and every frame the link sends is a legal frame of its
 * configuration whose content is exactly the message being sent (an independent decoder of the
 * link's own SF/FF/CF output) or a FC with the configured BS/STmin. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/isotp.h"

static void check(int ok)
{
    if (!ok) abort();
}

typedef struct {
    const uint8_t *d;
    size_t n, i;
} input;

static uint8_t take(input *in) { return in->i < in->n ? in->d[in->i++] : 0; }
static int more(const input *in) { return in->i < in->n; }

/* ---- what the link sends, checked as it is sent ---------------------------------------------- */

typedef struct {
    qs_isotp_cfg cfg;
    const uint8_t *msg; /* message being sent (NULL when idle) */
    uint32_t len, pos;
    uint8_t sn;
    int cap, fail;      /* queue room (-1 unlimited), forced EIO */
    int sent_total;
} tracker;

static int fd_len_ok(uint8_t n) { return n <= 64 && qs_can_fd_len(n) == n; }

static qs_err sent(void *ctx, const qs_can_frame *f)
{
    tracker *t = (tracker *)ctx;
    if (t->fail) return QS_EIO;
    if (t->cap == 0) return QS_ENOSPC;
    if (t->cap > 0) t->cap--;
    t->sent_total++;
    check(f->id == t->cfg.tx_id);
    check(((f->flags & QS_CAN_FLAG_FD) != 0) == t->cfg.fd);
    check(((f->flags & QS_CAN_FLAG_EXT) != 0) == t->cfg.ext_id);
    check(!(f->flags & QS_CAN_FLAG_ERR));
    check(f->len >= 1 && (t->cfg.fd ? fd_len_ok(f->len) : f->len <= 8));
    check(f->len <= t->cfg.tx_dl || (f->data[0] >> 4) == 3);
    if (t->cfg.pad) check(f->len >= 8);
    const uint8_t *d = f->data;
    unsigned pci = d[0] >> 4;
    if (pci == 3) { /* our receiver's FC */
        check(f->len >= 3);
        unsigned fs = d[0] & 15u;
        check(fs == 0 || fs == 2);
        if (fs == 0) check(d[1] == t->cfg.bs && d[2] == t->cfg.stmin);
        return QS_OK;
    }
    check(t->msg != NULL);
    uint32_t off, n;
    if (pci == 0) {
        check(t->pos == 0);
        uint32_t dl = (d[0] & 15u) ? (d[0] & 15u) : d[1];
        off = (d[0] & 15u) ? 1u : 2u;
        check(f->len > 8 ? (d[0] & 15u) == 0 : (d[0] & 15u) != 0);
        check(dl == t->len && dl + off <= f->len);
        n = dl;
    } else if (pci == 1) {
        check(t->pos == 0 && f->len == t->cfg.tx_dl);
        uint32_t dl = ((uint32_t)(d[0] & 15u) << 8) | d[1];
        off = 2;
        if (dl == 0) {
            dl = ((uint32_t)d[2] << 24) | ((uint32_t)d[3] << 16) | ((uint32_t)d[4] << 8) | d[5];
            off = 6;
            check(dl > 4095);
        }
        check(dl == t->len);
        n = f->len - off;
        check(n < t->len);
        t->sn = 1;
    } else {
        check(pci == 2 && t->pos > 0 && (d[0] & 15u) == t->sn);
        off = 1;
        uint32_t rem = t->len - t->pos;
        n = rem < (uint32_t)t->cfg.tx_dl - 1u ? rem : (uint32_t)t->cfg.tx_dl - 1u;
        check(n + 1 <= f->len);
        if (rem > n) check(f->len == t->cfg.tx_dl);
        t->sn = (uint8_t)((t->sn + 1) & 15);
    }
    check(memcmp(d + off, t->msg + t->pos, n) == 0);
    for (unsigned i = off + n; i < f->len; i++) check(d[i] == t->cfg.pad_byte); /* fill */
    t->pos += n;
    return QS_OK;
}

static void check_ev(const qs_isotp_ev *ev, size_t cap, tracker *t, int *sending)
{
    check((ev->flags & ~31u) == 0);
    if (ev->flags & QS_ISOTP_EV_IGNORED) check(ev->ignored > 0 && ev->ignored < QS_ISOTP_R_COUNT);
    if (ev->flags & QS_ISOTP_EV_RX_ABORT) check(ev->rx_abort > 0 && ev->rx_abort < QS_ISOTP_R_COUNT);
    if (ev->flags & QS_ISOTP_EV_TX_ABORT) check(ev->tx_abort > 0 && ev->tx_abort < QS_ISOTP_R_COUNT);
    if (ev->flags & QS_ISOTP_EV_RX_DONE) check(ev->rx_len >= 1 && ev->rx_len <= cap);
    if (ev->flags & (QS_ISOTP_EV_TX_DONE | QS_ISOTP_EV_TX_ABORT)) {
        check(*sending);
        check(!((ev->flags & QS_ISOTP_EV_TX_DONE) && (ev->flags & QS_ISOTP_EV_TX_ABORT)));
        if (ev->flags & QS_ISOTP_EV_TX_DONE) check(t->pos == t->len);
        *sending = 0;
        t->msg = NULL;
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const uint8_t dls[8] = {8, 12, 16, 20, 24, 32, 48, 64};
    static const size_t caps[4] = {1, 7, 100, 5000};
    static uint8_t msg[6000];
    input in = {data, size, 0};
    tracker t;
    memset(&t, 0, sizeof t);
    t.cap = -1;
    uint8_t c0 = take(&in), c1 = take(&in), c2 = take(&in), c3 = take(&in);
    qs_isotp_cfg_default(&t.cfg, 0x685, 0x605);
    t.cfg.fd = c0 & 1;
    t.cfg.pad = (c0 >> 1) & 1;
    t.cfg.ext_id = (c0 >> 2) & 1;
    t.cfg.tx_dl = t.cfg.fd ? dls[(c0 >> 3) & 7] : 8;
    t.cfg.bs = c1;
    t.cfg.stmin = (c2 & 0x80) ? (uint8_t)(0xF1 + (c2 & 7) % 9) : (uint8_t)(c2 & 0x7F);
    t.cfg.wft_max = c3 & 15;
    t.cfg.tx_burst = (uint8_t)(1 + (c3 >> 4));
    t.cfg.n_as_us = t.cfg.n_bs_us = t.cfg.n_cr_us = 1000;
    size_t cap = caps[c0 >> 6];
    uint8_t *rx = malloc(cap);
    qs_hal_can can = {&t, sent, 0};
    qs_isotp l;
    check(qs_isotp_init(&l, &t.cfg, &can, rx, cap) == QS_OK);
    for (size_t i = 0; i < sizeof msg; i++) msg[i] = (uint8_t)(i * 7 + 3);
    uint64_t now = 0;
    int sending = 0;
    while (more(&in)) {
        uint8_t op = take(&in);
        qs_isotp_ev ev;
        switch (op & 3) {
        case 0: { /* a received frame */
            qs_can_frame f;
            memset(&f, 0, sizeof f);
            uint8_t fl = take(&in);
            f.len = (uint8_t)(take(&in) % 65);
            f.flags = (uint8_t)(((fl & 1) ? QS_CAN_FLAG_FD : 0) | ((fl & 2) ? QS_CAN_FLAG_ERR : 0) |
                                ((fl & 4) ? QS_CAN_FLAG_BRS : 0) |
                                (((fl & 8) != 0) != t.cfg.ext_id ? QS_CAN_FLAG_EXT : 0));
            f.id = (fl & 16) ? 0x605u + (fl >> 5) : 0x605u;
            for (unsigned k = 0; k < f.len; k++) f.data[k] = take(&in);
            ev = qs_isotp_on_frame(&l, &f, now);
            break;
        }
        case 1: /* time passes */
            now += (uint64_t)(op >> 2) * (op >> 2) * 13u;
            ev = qs_isotp_poll(&l, now);
            break;
        case 2: { /* send a message */
            size_t len = ((size_t)take(&in) << 8 | take(&in)) % sizeof msg;
            qs_err e = qs_isotp_send(&l, msg, len);
            if (len == 0) check(e == QS_ERANGE);
            else if (sending) check(e == QS_EPROTO);
            else {
                check(e == QS_OK);
                sending = 1;
                t.msg = msg, t.len = (uint32_t)len, t.pos = 0;
            }
            ev = qs_isotp_poll(&l, now);
            break;
        }
        default: /* the CAN queue: room for a few frames, unlimited, or failing */
            t.cap = (op >> 2) & 7 ? (int)((op >> 2) & 7) - 1 : -1;
            t.fail = (op >> 5) == 7;
            ev = qs_isotp_poll(&l, now);
            break;
        }
        check_ev(&ev, cap, &t, &sending);
        check(qs_isotp_tx_idle(&l) == !sending);
        uint64_t dl = qs_isotp_deadline(&l);
        if (!sending && !qs_isotp_rx_busy(&l)) check(dl == UINT64_MAX);
    }
    free(rx);
    return 0;
}
