/* SPDX-License-Identifier: MIT */
/* ISO 15765-2 transport (see qshade/isotp.h): receive and send state machines, no heap. */
#include "qshade/isotp.h"
#include "qshade/config.h"

#define PCI_SF 0u
#define PCI_FF 1u
#define PCI_CF 2u
#define PCI_FC 3u
#define FS_CTS 0u
#define FS_WAIT 1u
#define FS_OVFLW 2u

enum { RX_IDLE = 0, RX_RECV = 1 };
enum { TX_IDLE = 0, TX_FIRST = 1, TX_WAIT_FC = 2, TX_SEND_CF = 3 };

static const char *const reason_names[QS_ISOTP_R_COUNT] = {
    "NONE", "DLC", "PCI", "SF_DL", "FF_DL", "OVERFLOW", "CF_UNEXP", "CF_DL", "FC_UNEXP",
    "FC_DL", "WRONG_SN", "INTERRUPTED", "TIMEOUT_CR", "TIMEOUT_BS", "WFT_OVRN", "FC_OVFLW",
    "FC_FS", "TIMEOUT_AS", "SEND"};

const char *qs_isotp_reason_name(qs_isotp_reason r)
{
    return (unsigned)r < QS_ISOTP_R_COUNT ? reason_names[r] : "?";
}

uint32_t qs_isotp_stmin_us(uint8_t code)
{
    if (code <= 0x7Fu) return (uint32_t)code * 1000u;
    if (code >= 0xF1u && code <= 0xF9u) return (uint32_t)(code - 0xF0u) * 100u;
    return 127000u;
}

uint8_t qs_can_fd_len(size_t n)
{
    if (n <= 8u) return (uint8_t)n;
    if (n <= 24u) return (uint8_t)((n + 3u) & ~(size_t)3u); /* 12, 16, 20, 24 */
    if (n <= 32u) return 32u;
    if (n <= 48u) return 48u;
    return 64u;
}

static bool stmin_code_valid(uint8_t c) { return c <= 0x7Fu || (c >= 0xF1u && c <= 0xF9u); }

static bool fd_len_valid(uint8_t n) { return n <= 64u && qs_can_fd_len(n) == n; }

/* elapsed time, 0 if the clock went backwards */
static uint64_t since(uint64_t now, uint64_t t) { return now > t ? now - t : 0u; }

void qs_isotp_cfg_default(qs_isotp_cfg *c, uint32_t tx_id, uint32_t rx_id)
{
    c->tx_id = tx_id;
    c->rx_id = rx_id;
    c->ext_id = false;
    c->fd = false;
    c->brs = false;
    c->tx_dl = 8u;
    c->pad = false;
    c->pad_byte = QS_ISOTP_PAD_DEFAULT;
    c->bs = 0u;
    c->stmin = 0u;
    c->wft_max = 8u;
    c->tx_burst = QS_CFG_PROTO_ISOTP_TX_BURST;
    c->n_as_us = QS_ISOTP_TIMEOUT_DEFAULT_US;
    c->n_bs_us = QS_ISOTP_TIMEOUT_DEFAULT_US;
    c->n_cr_us = QS_ISOTP_TIMEOUT_DEFAULT_US;
}

void qs_isotp_reset(qs_isotp *l)
{
    l->rx_state = RX_IDLE;
    l->rx_sn = l->rx_dl = l->rx_bs_left = l->rx_fc_pending = 0u;
    l->rx_len = l->rx_pos = 0u;
    l->rx_t = 0u;
    l->tx_state = TX_IDLE;
    l->tx_sn = l->tx_bs_left = l->tx_wft = 0u;
    l->tx_blocked = false;
    l->tx_data = 0;
    l->tx_len = l->tx_pos = l->tx_stmin_us = 0u;
    l->tx_t = l->tx_next = l->tx_block_t = 0u;
}

QS_NO_LIBC_IDIOMS qs_err qs_isotp_init(qs_isotp *l, const qs_isotp_cfg *cfg, const qs_hal_can *can,
                     uint8_t *rx_buf, size_t rx_bytes)
{
    if (!l || !cfg || !can || !can->send || !rx_buf || rx_bytes == 0u) return QS_EINVAL;
    uint32_t id_max = cfg->ext_id ? 0x1FFFFFFFu : 0x7FFu;
    if (cfg->tx_id > id_max || cfg->rx_id > id_max) return QS_ERANGE;
    if (cfg->tx_id == cfg->rx_id) return QS_EINVAL;
    if (cfg->fd ? (cfg->tx_dl < 8u || !fd_len_valid(cfg->tx_dl)) : cfg->tx_dl != 8u)
        return QS_EINVAL;
    if (!stmin_code_valid(cfg->stmin) || cfg->tx_burst == 0u || cfg->n_as_us == 0u ||
        cfg->n_bs_us == 0u || cfg->n_cr_us == 0u)
        return QS_EINVAL;
    { /* byte loop: a struct assignment may become a memcpy call (RV32 -Os) */
        uint8_t *d = (uint8_t *)&l->cfg;
        const uint8_t *s = (const uint8_t *)cfg;
        for (size_t i = 0; i < sizeof l->cfg; i++) d[i] = s[i];
    }
    l->can = can;
    l->rx_buf = rx_buf;
    l->rx_cap = rx_bytes;
    qs_isotp_reset(l);
    return QS_OK;
}

qs_err qs_isotp_send(qs_isotp *l, const uint8_t *data, size_t len)
{
    if (!l || !data) return QS_EINVAL;
    if (len == 0u || len - 1u > (size_t)(QS_ISOTP_MSG_MAX - 1u)) return QS_ERANGE; /* 1..2^32-1 */
    if (l->tx_state != TX_IDLE) return QS_EPROTO;
    l->tx_data = data;
    l->tx_len = (uint32_t)len;
    l->tx_pos = 0u;
    l->tx_sn = 1u;
    l->tx_wft = 0u;
    l->tx_blocked = false;
    l->tx_state = TX_FIRST;
    return QS_OK;
}

bool qs_isotp_tx_idle(const qs_isotp *l) { return l->tx_state == TX_IDLE; }
bool qs_isotp_rx_busy(const qs_isotp *l) { return l->rx_state == RX_RECV; }

uint64_t qs_isotp_deadline(const qs_isotp *l)
{
    uint64_t d = UINT64_MAX;
    if (l->rx_fc_pending) return 0u;
    if (l->rx_state == RX_RECV) d = l->rx_t + l->cfg.n_cr_us;
    switch (l->tx_state) {
    case TX_FIRST: return 0u;
    case TX_WAIT_FC: {
        uint64_t t = l->tx_t + l->cfg.n_bs_us;
        return t < d ? t : d;
    }
    case TX_SEND_CF:
        if (l->tx_blocked) return 0u;
        return l->tx_next < d ? l->tx_next : d;
    default: return d;
    }
}

/* ---- frames out ------------------------------------------------------------------------------ */

/* Frame header for this link; data zeroed (all 64 bytes: deterministic frames, no memset). */
static QS_NO_LIBC_IDIOMS void frame_start(const qs_isotp *l, qs_can_frame *f)
{
    f->id = l->cfg.tx_id;
    f->flags = (uint8_t)((l->cfg.ext_id ? QS_CAN_FLAG_EXT : 0u) |
                         (l->cfg.fd ? QS_CAN_FLAG_FD | (l->cfg.brs ? QS_CAN_FLAG_BRS : 0u) : 0u));
    f->len = 0u;
    for (unsigned i = 0; i < sizeof f->data; i++) f->data[i] = 0u;
}

/* Set the length for n used bytes (n <= 64): padded to 8 if cfg.pad, to the next CAN FD
 * length above 8 always. */
static QS_NO_LIBC_IDIOMS void frame_finish(const qs_isotp *l, qs_can_frame *f, unsigned n)
{
    unsigned len = n;
    if (l->cfg.pad && len < 8u) len = 8u;
    if (len > 8u) len = qs_can_fd_len(len);
    for (unsigned i = n; i < len; i++) f->data[i] = l->cfg.pad_byte;
    f->len = (uint8_t)len;
}

static qs_err put_frame(const qs_isotp *l, const qs_can_frame *f)
{
    return l->can->send(l->can->ctx, f);
}

/* Send a FC with flow status fs; QS_ENOSPC if the queue is full. */
static qs_err send_fc(const qs_isotp *l, unsigned fs)
{
    qs_can_frame f;
    frame_start(l, &f);
    f.data[0] = (uint8_t)(0x30u | fs);
    f.data[1] = fs == FS_CTS ? l->cfg.bs : 0u;
    f.data[2] = fs == FS_CTS ? l->cfg.stmin : 0u;
    frame_finish(l, &f, 3u);
    return put_frame(l, &f);
}

static void tx_abort(qs_isotp *l, qs_isotp_ev *ev, qs_isotp_reason r)
{
    l->tx_state = TX_IDLE;
    l->tx_data = 0;
    l->tx_blocked = false;
    ev->flags |= QS_ISOTP_EV_TX_ABORT;
    ev->tx_abort = (uint8_t)r;
}

static void rx_abort(qs_isotp *l, qs_isotp_ev *ev, qs_isotp_reason r)
{
    l->rx_state = RX_IDLE;
    l->rx_fc_pending = 0u;
    ev->flags |= QS_ISOTP_EV_RX_ABORT;
    ev->rx_abort = (uint8_t)r;
}

/* Build the first frame (SF or FF) into f; returns the payload bytes it carries. */
static QS_NO_LIBC_IDIOMS uint32_t build_first(const qs_isotp *l, qs_can_frame *f, bool *single)
{
    const uint8_t *d = l->tx_data;
    uint32_t len = l->tx_len, dl = l->cfg.tx_dl, off, n;
    frame_start(l, f);
    if (len <= 7u || (dl > 8u && len <= dl - 2u)) { /* SF, with the escape above 7 bytes */
        *single = true;
        if (len <= 7u) {
            f->data[0] = (uint8_t)len;
            off = 1u;
        } else {
            f->data[0] = 0u;
            f->data[1] = (uint8_t)len;
            off = 2u;
        }
        n = len;
    } else {
        *single = false;
        if (len <= QS_ISOTP_FF_DL_MAX_12BIT) {
            f->data[0] = (uint8_t)(0x10u | (len >> 8));
            f->data[1] = (uint8_t)len;
            off = 2u;
        } else {
            f->data[0] = 0x10u;
            f->data[1] = 0u;
            f->data[2] = (uint8_t)(len >> 24);
            f->data[3] = (uint8_t)(len >> 16);
            f->data[4] = (uint8_t)(len >> 8);
            f->data[5] = (uint8_t)len;
            off = 6u;
        }
        n = dl - off; /* < len: len > dl - 2 here */
    }
    for (uint32_t i = 0; i < n; i++) f->data[off + i] = d[i]; /* n <= 62 */
    frame_finish(l, f, off + n);
    return n;
}

static QS_NO_LIBC_IDIOMS uint32_t build_cf(const qs_isotp *l, qs_can_frame *f)
{
    uint32_t rem = l->tx_len - l->tx_pos, n = l->cfg.tx_dl - 1u;
    if (n > rem) n = rem;
    frame_start(l, f);
    f->data[0] = (uint8_t)(0x20u | l->tx_sn);
    for (uint32_t i = 0; i < n; i++) f->data[1u + i] = l->tx_data[l->tx_pos + i]; /* <= 63 */
    frame_finish(l, f, 1u + n);
    return n;
}

/* Result of one send attempt: true if sent; on a full queue, false and the N_As clock runs. */
static bool sent_ok(qs_isotp *l, qs_err e, uint64_t now, qs_isotp_ev *ev)
{
    if (e == QS_OK) {
        l->tx_blocked = false;
        return true;
    }
    if (e == QS_ENOSPC) {
        if (!l->tx_blocked) {
            l->tx_blocked = true;
            l->tx_block_t = now;
        } else if (since(now, l->tx_block_t) >= l->cfg.n_as_us) {
            tx_abort(l, ev, QS_ISOTP_R_TIMEOUT_AS);
        }
        return false;
    }
    tx_abort(l, ev, QS_ISOTP_R_SEND);
    return false;
}

/* Send what is due: the first frame, then CFs (STmin, block size), at most tx_burst frames. */
static void tx_pump(qs_isotp *l, uint64_t now, qs_isotp_ev *ev)
{
    qs_can_frame f;
    for (unsigned sent = 0; sent < l->cfg.tx_burst; sent++) {
        if (l->tx_state == TX_FIRST) {
            bool single;
            uint32_t n = build_first(l, &f, &single);
            if (!sent_ok(l, put_frame(l, &f), now, ev)) return;
            l->tx_pos = n;
            if (single) {
                l->tx_state = TX_IDLE;
                l->tx_data = 0;
                ev->flags |= QS_ISOTP_EV_TX_DONE;
                return;
            }
            l->tx_state = TX_WAIT_FC;
            l->tx_t = now;
            return;
        }
        if (l->tx_state != TX_SEND_CF || now < l->tx_next) return;
        uint32_t n = build_cf(l, &f);
        if (!sent_ok(l, put_frame(l, &f), now, ev)) return;
        l->tx_pos += n;
        l->tx_sn = (uint8_t)((l->tx_sn + 1u) & 0xFu);
        if (l->tx_pos == l->tx_len) {
            l->tx_state = TX_IDLE;
            l->tx_data = 0;
            ev->flags |= QS_ISOTP_EV_TX_DONE;
            return;
        }
        l->tx_next = now + l->tx_stmin_us;
        if (l->tx_bs_left && --l->tx_bs_left == 0u) {
            l->tx_state = TX_WAIT_FC;
            l->tx_t = now;
            return;
        }
    }
}

/* ---- frames in ------------------------------------------------------------------------------- */

static void ignore(qs_isotp_ev *ev, qs_isotp_reason r)
{
    ev->flags |= QS_ISOTP_EV_IGNORED;
    ev->ignored = (uint8_t)r;
}

/* Send a FC CTS/OVFLW now, or keep it pending (poll retries) if the queue is full. */
static void rx_send_fc(qs_isotp *l, unsigned fs, qs_isotp_ev *ev)
{
    qs_err e = send_fc(l, fs);
    if (e == QS_OK) {
        l->rx_fc_pending = 0u;
    } else if (e == QS_ENOSPC) {
        l->rx_fc_pending = (uint8_t)(fs + 1u);
    } else {
        rx_abort(l, ev, QS_ISOTP_R_SEND);
    }
}

static QS_NO_LIBC_IDIOMS void copy_in(uint8_t *dst, const uint8_t *src, uint32_t n)
{
    for (uint32_t i = 0; i < n; i++) dst[i] = src[i]; /* n <= 63 */
}

static void rx_sf(qs_isotp *l, const qs_can_frame *f, qs_isotp_ev *ev)
{
    const uint8_t *d = f->data;
    uint32_t dl, off;
    if (l->rx_state == RX_RECV) rx_abort(l, ev, QS_ISOTP_R_INTERRUPTED);
    if (f->len <= 8u) {
        dl = d[0] & 0xFu;
        off = 1u;
    } else {
        dl = (d[0] & 0xFu) ? 0u : d[1]; /* a long FD frame must use the escape */
        off = 2u;
    }
    if (dl == 0u || dl > f->len - off) {
        ignore(ev, QS_ISOTP_R_SF_DL);
        return;
    }
    if (dl > l->rx_cap) {
        ignore(ev, QS_ISOTP_R_OVERFLOW);
        return;
    }
    copy_in(l->rx_buf, d + off, dl);
    ev->flags |= QS_ISOTP_EV_RX_DONE;
    ev->rx_len = dl;
}

static void rx_ff(qs_isotp *l, const qs_can_frame *f, qs_isotp_ev *ev)
{
    const uint8_t *d = f->data;
    if (l->rx_state == RX_RECV) rx_abort(l, ev, QS_ISOTP_R_INTERRUPTED);
    if (f->len < 8u) {
        ignore(ev, QS_ISOTP_R_FF_DL);
        return;
    }
    uint32_t dl = ((uint32_t)(d[0] & 0xFu) << 8) | d[1], off = 2u;
    if (dl == 0u) {
        dl = ((uint32_t)d[2] << 24) | ((uint32_t)d[3] << 16) | ((uint32_t)d[4] << 8) | d[5];
        off = 6u;
        if (dl <= QS_ISOTP_FF_DL_MAX_12BIT) {
            ignore(ev, QS_ISOTP_R_FF_DL);
            return;
        }
    }
    /* a message that fits a SF must not be segmented: FF_DL >= 8 (classic), RX_DL - 1 (FD) */
    if (dl < (f->len == 8u ? 8u : (uint32_t)f->len - 1u)) {
        ignore(ev, QS_ISOTP_R_FF_DL);
        return;
    }
    if (dl > l->rx_cap) {
        (void)send_fc(l, FS_OVFLW); /* best effort: the sender times out otherwise */
        ignore(ev, QS_ISOTP_R_OVERFLOW);
        return;
    }
    uint32_t n = f->len - off; /* < dl by the check above */
    copy_in(l->rx_buf, d + off, n);
    l->rx_len = dl;
    l->rx_pos = n;
    l->rx_dl = f->len;
    l->rx_sn = 1u;
    l->rx_bs_left = l->cfg.bs;
    l->rx_state = RX_RECV;
    rx_send_fc(l, FS_CTS, ev);
}

static void rx_cf(qs_isotp *l, const qs_can_frame *f, uint64_t now, qs_isotp_ev *ev)
{
    if (l->rx_state != RX_RECV) {
        ignore(ev, QS_ISOTP_R_CF_UNEXP);
        return;
    }
    uint32_t rem = l->rx_len - l->rx_pos, room = l->rx_dl - 1u;
    bool last = rem <= room;
    if (f->len > l->rx_dl || (last ? f->len - 1u < rem : f->len != l->rx_dl)) {
        ignore(ev, QS_ISOTP_R_CF_DL);
        return;
    }
    if ((f->data[0] & 0xFu) != l->rx_sn) {
        rx_abort(l, ev, QS_ISOTP_R_WRONG_SN);
        return;
    }
    uint32_t n = last ? rem : room;
    copy_in(l->rx_buf + l->rx_pos, f->data + 1, n);
    l->rx_pos += n;
    l->rx_sn = (uint8_t)((l->rx_sn + 1u) & 0xFu);
    l->rx_t = now;
    if (l->rx_pos == l->rx_len) {
        l->rx_state = RX_IDLE;
        l->rx_fc_pending = 0u;
        ev->flags |= QS_ISOTP_EV_RX_DONE;
        ev->rx_len = l->rx_len;
        return;
    }
    if (l->rx_bs_left && --l->rx_bs_left == 0u) {
        l->rx_bs_left = l->cfg.bs;
        rx_send_fc(l, FS_CTS, ev);
    }
}

static void rx_fc(qs_isotp *l, const qs_can_frame *f, uint64_t now, qs_isotp_ev *ev)
{
    const uint8_t *d = f->data;
    if (f->len < 3u) {
        ignore(ev, QS_ISOTP_R_FC_DL);
        return;
    }
    if (l->tx_state != TX_WAIT_FC) {
        ignore(ev, QS_ISOTP_R_FC_UNEXP);
        return;
    }
    switch (d[0] & 0xFu) {
    case FS_CTS:
        l->tx_bs_left = d[1];
        l->tx_stmin_us = qs_isotp_stmin_us(d[2]);
        l->tx_wft = 0u;
        l->tx_next = now; /* the first CF of a block may follow at once */
        l->tx_state = TX_SEND_CF;
        tx_pump(l, now, ev);
        return;
    case FS_WAIT:
        if (++l->tx_wft > l->cfg.wft_max) {
            tx_abort(l, ev, QS_ISOTP_R_WFT_OVRN);
            return;
        }
        l->tx_t = now; /* N_Bs restarts */
        return;
    case FS_OVFLW: tx_abort(l, ev, QS_ISOTP_R_FC_OVFLW); return;
    default: tx_abort(l, ev, QS_ISOTP_R_FC_FS); return;
    }
}

qs_isotp_ev qs_isotp_on_frame(qs_isotp *l, const qs_can_frame *f, uint64_t now_us)
{
    qs_isotp_ev ev;
    ev.flags = ev.ignored = ev.rx_abort = ev.tx_abort = 0u;
    ev.rx_len = 0u;
    if (!l || !f || (f->flags & QS_CAN_FLAG_ERR) || f->id != l->cfg.rx_id ||
        ((f->flags & QS_CAN_FLAG_EXT) != 0u) != l->cfg.ext_id)
        return ev;
    if (f->len == 0u || ((f->flags & QS_CAN_FLAG_FD) ? !fd_len_valid(f->len) : f->len > 8u)) {
        ignore(&ev, QS_ISOTP_R_DLC);
        return ev;
    }
    switch (f->data[0] >> 4) {
    case PCI_SF: rx_sf(l, f, &ev); break;
    case PCI_FF:
        rx_ff(l, f, &ev);
        if (l->rx_state == RX_RECV) l->rx_t = now_us;
        break;
    case PCI_CF: rx_cf(l, f, now_us, &ev); break;
    case PCI_FC: rx_fc(l, f, now_us, &ev); break;
    default: ignore(&ev, QS_ISOTP_R_PCI); break;
    }
    return ev;
}

qs_isotp_ev qs_isotp_poll(qs_isotp *l, uint64_t now_us)
{
    qs_isotp_ev ev;
    ev.flags = ev.ignored = ev.rx_abort = ev.tx_abort = 0u;
    ev.rx_len = 0u;
    if (!l) return ev;
    if (l->rx_state == RX_RECV) {
        if (since(now_us, l->rx_t) >= l->cfg.n_cr_us)
            rx_abort(l, &ev, QS_ISOTP_R_TIMEOUT_CR);
        else if (l->rx_fc_pending)
            rx_send_fc(l, l->rx_fc_pending - 1u, &ev);
    }
    if (l->tx_state == TX_WAIT_FC && since(now_us, l->tx_t) >= l->cfg.n_bs_us)
        tx_abort(l, &ev, QS_ISOTP_R_TIMEOUT_BS);
    tx_pump(l, now_us, &ev);
    return ev;
}
