/* SPDX-License-Identifier: MIT */
/* sim/candump.h - can-utils candump logs (the `candump -L` text format and candump's plain
 * console output) and the simulated CAN display node they replay into (qshade-sim --candump,
 * qshade-can dump --log, qshade-can --sim, the CLI tests).
 *
 * Log line (candump -L): `(SECONDS.FRACTION) IFACE FRAME [R|T]`; the timestamp and the
 * interface may be left out (a bare `FRAME`, cansend's syntax); blank lines and `#` comments
 * are skipped.
 *   FRAME  = ID#DATA             classic: 0..8 bytes as hex pairs ('.' between bytes allowed),
 *                                optionally `_D` (DLC 9..F of an 8-byte frame)
 *          | ID#R[L]             remote frame, L = DLC 0..8
 *          | ID##F DATA          CAN FD: F = flags nibble (1 BRS, 2 ESI, 4 FDF as candump
 *                                prints on 6.x kernels), DATA 0..64 bytes of a CAN FD length
 *   ID     = 3 hex digits (11-bit, <= 7FF) or 8 hex digits (29-bit; bit 0x20000000 set: an
 *            error frame, candump's way of printing CAN_ERR_FLAG)
 * Plain line (candump without -L, -t a|d|z allowed):
 *   `[(SECONDS.FRACTION)] IFACE [RX|TX B|- E|-] ID [LEN] B0 B1 ..`
 *          LEN one digit (0..8): a classic frame; two digits (00..64, a CAN FD length): CAN FD,
 *          with BRS only where candump -x printed B; each byte two hex digits, exactly LEN of
 *          them, then optionally candump -a's ASCII column ('..') or ERRORFRAME (an error
 *          frame); `ID [LEN] remote request`: a remote frame. Not read: -t A dates, -S
 *          swapped bytes, -b binary bytes, the indented detail lines of -e.
 * Nothing here opens a socket: the node runs on a virtual clock (the log's timestamps). */
#ifndef QSIM_CANDUMP_H
#define QSIM_CANDUMP_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "qshade/exec.h"
#include "qshade/hal.h"
#include "qshade/proto.h"

#define QSIM_CANDUMP_MAX_LINE 512u /* longest line accepted (an FD frame is about 180 chars) */

typedef struct {
    bool has_ts;        /* the line had a (timestamp) */
    uint64_t t_us;      /* timestamp in microseconds (fraction digits beyond 6 dropped) */
    char ifname[17];    /* "" if the line had none */
    bool rtr;           /* remote frame (f.len = its DLC, no data) */
    qs_can_frame f;     /* flags: EXT, FD, BRS, ERR (id = the error class bits) */
} qsim_candump_rec;

/* Parse one line (len bytes, no newline needed; a trailing CR/LF is ignored). Returns 1 with
 * *rec filled for a frame, 0 for a blank or comment line, -1 with a message in err (may be
 * NULL) for a malformed one. Never reads beyond len. */
int qsim_candump_parse_line(const char *line, size_t len, qsim_candump_rec *rec, char *err,
                            size_t errlen);

/* Format rec as a `candump -L` line without newline, e.g. "(1700000000.123456) vcan0
 * 605#0211" (no timestamp / interface if rec has none; FD frames with flags nibble 4 | BRS).
 * Returns the length, or -1 if cap is too small. */
int qsim_candump_format(const qsim_candump_rec *rec, char *buf, size_t cap);

/* Print a protocol message (request or reply) decoded, one record per line, each prefixed by
 * indent: "TRI seq 0x12 (10.000,10.000 255,255,9) ...". Returns 0, or -1 for a message whose
 * frame (version, CRC) or records are malformed (also printed). */
int qsim_proto_print(FILE *out, const char *indent, const uint8_t *msg, size_t len, bool reply);

/* Print an authenticated message's records (records[0..len-1], as qs_auth_open hands them out)
 * as qsim_proto_print does. Returns 0 or -1 (malformed records, printed). */
int qsim_proto_print_records(FILE *out, const char *indent, const uint8_t *records, size_t len, bool reply);

/* Passive protocol decoder for one node's two IDs (a bus dump): ISO-TP reassembly without
 * sending anything, then qsim_proto_print of each message. An authenticated message (version
 * byte 0x82) is verified when a key was given (qsim_proto_listener_auth): a request as the node
 * would (freshness rebuilt above the last request that verified: a replay shows as STALE), a
 * reply against the last verified request (or as the refusal of the last request); without
 * a key its records are printed marked unverified. */
typedef struct {
    qs_isotp req, resp;
    qs_hal_can sink;
    uint8_t req_buf[8192], resp_buf[QS_CFG_PROTO_REPLY_MAX + 64];
    bool authed;
    qs_auth_rx rx;           /* the node's receiver rule, without storage */
    uint64_t last_fresh;     /* freshness of the last request that verified */
    bool have_fresh;
    uint8_t last_req[8192];  /* the last authenticated request (for its refusal) */
    size_t last_req_len;
    uint32_t verified, failed; /* authenticated messages that verified / did not */
} qsim_proto_listener;
void qsim_proto_listener_init(qsim_proto_listener *l, uint8_t node);
/* Verify authenticated messages with cfg (key, node id, tag length; store ignored). 0, or -1
 * for a config qs_auth_rx_init refuses. */
int qsim_proto_listener_auth(qsim_proto_listener *l, const qs_auth_cfg *cfg);
/* Feed a frame (any ID; others are skipped) at t_us; prints "request N bytes at T" + the
 * records when a message completes, and transport events (aborts, ignored frames) to out. */
void qsim_proto_listener_frame(qsim_proto_listener *l, const qs_can_frame *f, uint64_t t_us, FILE *out);

/* ---- the simulated display node ---------------------------------------------------------- */
typedef qs_err (*qsim_can_present_fn)(void *user, const qs_fb *fb);
typedef void (*qsim_can_tx_fn)(void *user, const qs_can_frame *f);
/* A reply message as the node starts sending it: all len bytes (version, records, CRC), even
 * if its later frames never go out (a client FC missing from a log). */
typedef void (*qsim_can_reply_fn)(void *user, const uint8_t *msg, size_t len);

typedef struct {
    uint8_t node_id;        /* 1..127 */
    bool fd, brs;           /* replies as CAN FD frames (TX_DL 64) */
    uint8_t bs, stmin;      /* the node's FC: block size, STmin code */
    size_t rx_bytes;        /* largest request (0 = 4095) */
    uint8_t n_slots;        /* mesh slots (0 = 4) of slot_bytes each (0 = 1 MiB) */
    size_t slot_bytes;
    qsim_can_present_fn present; /* NULL: PRESENT only counts (the node still accepts it) */
    void *present_user;
    qsim_can_tx_fn tx;      /* frames the node sends (NULL: dropped) */
    void *tx_user;
    qsim_can_reply_fn reply; /* optional, called before tx with the reply's first frame */
    void *reply_user;
    const qs_auth_cfg *auth; /* optional: authenticated mode (qs_proto_node_cfg.auth) */
    uint64_t auth_floor;
} qsim_can_node_cfg;

typedef struct {
    qsim_can_node_cfg cfg;
    qs_exec ex;
    uint8_t *frame, *rx;
    void *scratch;
    uint16_t *zbuf;
    qs_proto_slot_mem slot_mem[QS_CFG_PROTO_MAX_SLOTS];
    qs_node node;
    qs_hal_can can;
    qs_hal_time time;
    uint64_t now_us;        /* the virtual clock (set by the caller before each call) */
    uint64_t tx_frames, presents;
    /* A copy of the last frame presented (PRESENT applied and cfg.present, if any, returned
     * QS_OK), which is what a panel would show; the executor's buffer may hold later drawing
     * never presented. shown_fb describes it (pixels = shown) once shown_count > 0. */
    uint64_t shown_count;   /* frames copied there */
    qs_fb shown_fb;
    uint8_t *shown;
    size_t shown_cap;
} qsim_can_node;

/* Allocate and start a node: a full-size frame buffer (2048 x 2048 x 3 bytes, as qshade-sim
 * run), scene memory for meshes, the executor's defaults. -1 with err on a bad cfg or out of
 * memory. The struct must not move afterwards (the HAL tables point into it). */
int qsim_can_node_init(qsim_can_node *n, const qsim_can_node_cfg *cfg, char *err, size_t errlen);
void qsim_can_node_free(qsim_can_node *n);

typedef struct {
    uint64_t lines, frames, node_frames; /* lines read, frames parsed, frames on the node's IDs */
    uint64_t other_frames, error_frames; /* other IDs, error frames */
    uint8_t node_id;                     /* the node replayed into */
    uint64_t errors;       /* ERROR replies of the node (refused messages, transport errors) */
    uint64_t first_error_line; /* log line of the first of them, 0 = none */
    uint64_t lost_replies; /* reply records the node dropped (its reply buffer was full) */
    uint64_t present_line; /* log line completing the message of the last frame presented */
} qsim_candump_stats;

/* Replay the log at path into a new node (*n initialized here with cfg, cfg->node_id 0 = the
 * node of the first request frame, ID 0x601..0x67F), frames in file order at their timestamps
 * (a line without one: 1 us after the previous). Returns 0, or -1 with err:
 *   "PATH:LINE: why"  at the first malformed line, wherever it is (one before the first request
 *                     frame, or before cfg->node_id's, stops before anything is replayed);
 *   "PATH: ..."       an unreadable file, a log without a request frame, or without one for
 *                     cfg->node_id (err then lists up to 8 nodes the log's requests go to).
 * On 0 the caller owns *n (free it); n->shown_fb is the last frame presented if
 * n->shown_count > 0 (st->present_line: the line completing its message).
 * diag (may be NULL): every ERROR reply of the node as "PATH:LINE: what", LINE the log line
 * whose frame caused it (the frame completing a refused message, a frame the node's ISO-TP
 * refused; for a timeout, the node's last frame before it), in line order, even if the reply
 * itself never went out; a run of the same transport error on successive frames is one line
 * with its count. Reply records the node dropped (reply buffer full) are reported by count.
 * verbose (may be NULL): every request message and node reply decoded. */
int qsim_candump_replay(const char *path, const qsim_can_node_cfg *cfg, qsim_can_node *n,
                        qsim_candump_stats *st, FILE *diag, FILE *verbose, char *err,
                        size_t errlen);

#endif
