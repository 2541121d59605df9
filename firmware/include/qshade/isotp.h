/* SPDX-License-Identifier: MIT */
/* qshade/isotp.h - ISO 15765-2 (ISO-TP) transport over classic CAN and CAN FD, no heap.
 *
 * One link = one pair of CAN IDs, full duplex: a receive state machine (SF, FF, CF in; FC out)
 * and a send state machine (SF, FF, CF out; FC in) that run independently. Shape as isotp-c:
 * a static link struct, frames out through a qs_hal_can's send(), frames in through
 * qs_isotp_on_frame(), timers driven by qs_isotp_poll(); time is the caller's monotonic
 * microsecond clock, passed in (now_us). Normal addressing only (no extended/mixed address byte).
 *
 * Frame formats (N_PCI in the first byte's high nibble; docs/protocol.md has the tables):
 *   SF  0x0L data                 L = SF_DL 1..7, frame length <= 8
 *   SF  0x00 LL data              CAN FD frame longer than 8 bytes: SF_DL 1..62 in byte 1
 *   FF  0x1H LL data              FF_DL = 0xHLL, 8..4095 (frame length = the sender's TX_DL)
 *   FF  0x10 0x00 B3 B2 B1 B0     FF_DL > 4095 as a 32-bit big-endian value (escape)
 *   CF  0x2N data                 N = sequence number: 1, 2, .. 15, 0, 1, ..
 *   FC  0x3S BS STmin             S = 0 continue (CTS), 1 wait, 2 overflow
 * Receiving follows ISO 15765-2:2016's error handling: a malformed frame is IGNORED (an event
 * with a reason; the reception in progress, if any, goes on); a CF with the wrong sequence
 * number, a new SF/FF during a reception and an N_Cr timeout ABORT the reception; FC WAIT
 * beyond wft_max, FC OVFLW, a reserved flow status and an N_Bs timeout abort the transmission.
 * Pad bytes of received frames are not checked. Every reason is a qs_isotp_reason.
 *
 * Memory: the struct itself (120 bytes on Cortex-M0+) and the caller's receive buffer, whose
 * size is the largest message that can be received (a longer FF gets FC OVFLW). A message being sent
 * stays in the caller's memory until EV_TX_DONE or EV_TX_ABORT. Time per call: O(frame) for
 * on_frame plus at most cfg.tx_burst frames sent; poll the same. */
#ifndef QSHADE_ISOTP_H
#define QSHADE_ISOTP_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "qshade/config.h"
#include "qshade/err.h"
#include "qshade/hal.h"

#ifdef __cplusplus
extern "C" {
#endif

#define QS_ISOTP_FF_DL_MAX_12BIT 4095u    /* above: FF escape with a 32-bit FF_DL */
#define QS_ISOTP_MSG_MAX 0xFFFFFFFFu      /* largest message of the 32-bit escape */
#define QS_ISOTP_TIMEOUT_DEFAULT_US 1000000u /* N_As, N_Bs, N_Cr of ISO 15765-2: 1000 ms */
#define QS_ISOTP_PAD_DEFAULT 0xCCu        /* the pad byte ISO 15765-2 recommends */

/* Why a frame was ignored or a transfer aborted (values are stable: they travel in protocol
 * error records as 0x40 + reason). */
typedef enum {
    QS_ISOTP_R_NONE = 0,
    /* frame ignored (EV_IGNORED); a reception in progress continues */
    QS_ISOTP_R_DLC = 1,         /* length 0, > 8 in a classic frame, or not a CAN FD length */
    QS_ISOTP_R_PCI = 2,         /* reserved N_PCI type 4..15 */
    QS_ISOTP_R_SF_DL = 3,       /* SF_DL 0 or beyond the frame; escape in a frame <= 8 bytes */
    QS_ISOTP_R_FF_DL = 4,       /* FF frame < 8 bytes, FF_DL below the SF limit, escape <= 4095 */
    QS_ISOTP_R_OVERFLOW = 5,    /* SF_DL/FF_DL larger than the receive buffer (FF: FC OVFLW sent) */
    QS_ISOTP_R_CF_UNEXP = 6,    /* CF while no reception is in progress */
    QS_ISOTP_R_CF_DL = 7,       /* CF longer than the FF's frame, or short but not the last */
    QS_ISOTP_R_FC_UNEXP = 8,    /* FC while the sender waits for none */
    QS_ISOTP_R_FC_DL = 9,       /* FC shorter than 3 bytes */
    /* reception aborted (EV_RX_ABORT): the partial message is dropped */
    QS_ISOTP_R_WRONG_SN = 10,   /* CF out of order: lost, duplicated or reordered frame */
    QS_ISOTP_R_INTERRUPTED = 11, /* a new SF or FF arrived during a reception (N_UNEXP_PDU) */
    QS_ISOTP_R_TIMEOUT_CR = 12, /* no CF within n_cr_us (N_Cr) */
    /* transmission aborted (EV_TX_ABORT) */
    QS_ISOTP_R_TIMEOUT_BS = 13, /* no FC within n_bs_us (N_Bs) */
    QS_ISOTP_R_WFT_OVRN = 14,   /* more than wft_max FC WAIT in a row */
    QS_ISOTP_R_FC_OVFLW = 15,   /* the receiver answered FC OVFLW: message too long for it */
    QS_ISOTP_R_FC_FS = 16,      /* FC with a reserved flow status 3..15 */
    QS_ISOTP_R_TIMEOUT_AS = 17, /* the CAN queue stayed full for n_as_us (N_As) */
    QS_ISOTP_R_SEND = 18,       /* the CAN driver's send() failed (not ENOSPC); rx: FC not sent */
    QS_ISOTP_R_COUNT
} qs_isotp_reason;

/* Event bits of qs_isotp_ev.flags; one call may report several (e.g. RX_ABORT + RX_DONE when a
 * SF interrupts a reception). */
#define QS_ISOTP_EV_RX_DONE 1u  /* a message is complete: rx_len bytes at the receive buffer */
#define QS_ISOTP_EV_RX_ABORT 2u /* a reception in progress failed: rx_abort says why */
#define QS_ISOTP_EV_IGNORED 4u  /* the frame given was ignored: ignored says why */
#define QS_ISOTP_EV_TX_DONE 8u  /* the last frame of the message being sent is queued */
#define QS_ISOTP_EV_TX_ABORT 16u /* the message being sent failed: tx_abort says why */

typedef struct {
    uint8_t flags;    /* QS_ISOTP_EV_* */
    uint8_t ignored;  /* qs_isotp_reason of EV_IGNORED */
    uint8_t rx_abort; /* qs_isotp_reason of EV_RX_ABORT */
    uint8_t tx_abort; /* qs_isotp_reason of EV_TX_ABORT */
    uint32_t rx_len;  /* EV_RX_DONE: message length in bytes */
} qs_isotp_ev;

typedef struct {
    uint32_t tx_id;   /* ID of the frames this link sends (data frames and its FC) */
    uint32_t rx_id;   /* ID of the frames it takes (data frames and FC); != tx_id */
    bool ext_id;      /* 29-bit IDs (QS_CAN_FLAG_EXT) for both, else 11-bit */
    bool fd;          /* send CAN FD frames; reception takes classic and FD frames either way */
    bool brs;         /* FD bit-rate switch on sent frames (fd only) */
    uint8_t tx_dl;    /* sender's frame size TX_DL: 8, or with fd 12, 16, 20, 24, 32, 48, 64 */
    bool pad;         /* pad every sent frame to 8 bytes (longer FD frames are always padded
                         up to the next CAN FD length) */
    uint8_t pad_byte; /* value of pad bytes (default 0xCC) */
    uint8_t bs;       /* receiver: block size asked for in FC, 0 = no further FC (default 0) */
    uint8_t stmin;    /* receiver: STmin code asked for: 0x00-0x7F ms, 0xF1-0xF9 100-900 us */
    uint8_t wft_max;  /* sender: FC WAIT frames accepted in a row (N_WFTmax), default 8 */
    uint8_t tx_burst; /* sender: frames queued per call at most, >= 1 (default 16) */
    uint32_t n_as_us; /* sender: longest wait for room in the CAN queue, > 0 (default 1 s) */
    uint32_t n_bs_us; /* sender: longest wait for a FC, > 0 (default 1 s) */
    uint32_t n_cr_us; /* receiver: longest wait for the next CF, > 0 (default 1 s) */
} qs_isotp_cfg;

typedef struct {
    qs_isotp_cfg cfg;
    const qs_hal_can *can;
    uint8_t *rx_buf;
    size_t rx_cap;
    /* receiver */
    uint8_t rx_state, rx_sn, rx_dl, rx_bs_left, rx_fc_pending; /* fc_pending: FS + 1, 0 = none */
    uint32_t rx_len, rx_pos;
    uint64_t rx_t;             /* time of the last accepted FF/CF */
    /* sender */
    uint8_t tx_state, tx_sn, tx_bs_left, tx_wft;
    bool tx_blocked;           /* the CAN queue was full at the last attempt */
    const uint8_t *tx_data;
    uint32_t tx_len, tx_pos, tx_stmin_us;
    uint64_t tx_t;             /* start of the N_Bs wait */
    uint64_t tx_next;          /* earliest time of the next CF (STmin) */
    uint64_t tx_block_t;       /* first failed attempt of the frame pending (N_As) */
} qs_isotp;

/* Defaults for a classic CAN link: TX_DL 8, no padding, pad byte 0xCC, BS 0, STmin 0,
 * wft_max 8, tx_burst 16, every timeout 1 s. Cannot fail (c not NULL). */
void qs_isotp_cfg_default(qs_isotp_cfg *c, uint32_t tx_id, uint32_t rx_id);

/* Start a link in the idle state. rx_buf: rx_bytes >= 1 bytes of caller memory, the largest
 * message accepted. QS_EINVAL for NULLs (can->send included), equal IDs, tx_dl not allowed
 * for cfg->fd, stmin a reserved code, tx_burst 0 or a zero timeout; QS_ERANGE for an ID
 * beyond 11 (29) bits. O(1). */
qs_err qs_isotp_init(qs_isotp *l, const qs_isotp_cfg *cfg, const qs_hal_can *can,
                     uint8_t *rx_buf, size_t rx_bytes);

/* Back to idle without events (both directions; a message being sent is dropped). O(1). */
void qs_isotp_reset(qs_isotp *l);

/* Start sending len (1..2^32-1) bytes at data, which must stay unchanged until EV_TX_DONE or
 * EV_TX_ABORT. Frames go out from the next qs_isotp_poll (and on_frame for FC). QS_EPROTO if a
 * message is still being sent, QS_EINVAL for NULL, QS_ERANGE for len 0 or > 2^32-1. O(1). */
qs_err qs_isotp_send(qs_isotp *l, const uint8_t *data, size_t len);

/* Feed one received frame. Frames with another ID or ID type, or error frames, are not this
 * link's: no event. Otherwise the events it caused (possibly none, e.g. a CF in the middle of
 * a message). After EV_RX_DONE the message stays in the receive buffer until the next call
 * that takes a SF or FF. Time: O(frame length + tx_burst frames). */
qs_isotp_ev qs_isotp_on_frame(qs_isotp *l, const qs_can_frame *f, uint64_t now_us);

/* Run the timers and send what is due (first frame, CFs paced by STmin, a FC the full CAN
 * queue refused). Call at least every STmin and whenever qs_isotp_deadline() has passed.
 * Time: O(tx_burst frames). */
qs_isotp_ev qs_isotp_poll(qs_isotp *l, uint64_t now_us);

/* Earliest time (caller's clock, us) at which qs_isotp_poll has something to do; <= now means
 * call it now, UINT64_MAX means idle (nothing pending). O(1). */
uint64_t qs_isotp_deadline(const qs_isotp *l);

/* true while no message is being sent (qs_isotp_send may be called). */
bool qs_isotp_tx_idle(const qs_isotp *l);
/* true while a multi-frame message is being received. */
bool qs_isotp_rx_busy(const qs_isotp *l);

/* STmin code -> microseconds: 0x00-0x7F ms, 0xF1-0xF9 100-900 us, reserved codes 127000 (the
 * sender's rule of ISO 15765-2 for reserved values). Cannot fail. */
uint32_t qs_isotp_stmin_us(uint8_t code);

/* Smallest valid CAN FD data length >= n (0..8, 12, 16, 20, 24, 32, 48, 64); n <= 64. */
uint8_t qs_can_fd_len(size_t n);

/* Short name of a reason ("WRONG_SN"); "?" for an invalid value. Cannot fail. */
const char *qs_isotp_reason_name(qs_isotp_reason r);

#ifdef __cplusplus
}
#endif

#endif
