/* SPDX-License-Identifier: MIT */
/* qshade/proto.h - the CAN draw-command protocol, version 2 (docs/protocol.md): messages,
 * records, frames, the node that applies them (all or nothing) and the glue to ISO-TP.
 *
 * A message (one ISO-TP payload) is a version byte, records, and a CRC-32 (LE, as qs_crc32)
 * of every byte before it; a record is
 *   u8 type | u8 seq | u8 len | len payload bytes
 * little-endian, no padding, fixed point. The CRC catches what ISO-TP cannot see (a changed
 * payload byte); CAN's own frame CRC makes that rare on a real bus. Request records mirror the
 * executor's commands (exec.h) plus mesh upload/draw, present, stats and reset; the node
 * answers each message with reply records (ACK, or ERROR naming the record and the reason;
 * STATS). The node checks EVERY record of a message against a copy of its state before it
 * applies any, so a message with a bad record changes nothing and draws nothing. Drawing
 * happens inside frames: FRAME opens one, PRESENT shows it only if it is the open frame and
 * every one of its messages was applied; the panel keeps the last whole frame otherwise.
 *
 * Layers, each usable alone:
 *   writer / reader / decode   pure byte codecs (clients, the Linux tools, a bus dump)
 *   qs_proto_node              applies request messages, collects replies (transport-free: a
 *                              Linux node on the kernel's CAN_ISOTP socket uses only this)
 *   qs_node                    qs_proto_node + a qs_isotp link on the node's two CAN IDs
 * No heap; bounds per call are stated at each function. */
#ifndef QSHADE_PROTO_H
#define QSHADE_PROTO_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "qshade/auth.h"
#include "qshade/config.h"
#include "qshade/err.h"
#include "qshade/exec.h"
#include "qshade/hal.h"
#include "qshade/isotp.h"

#ifdef __cplusplus
extern "C" {
#endif

#define QS_PROTO_VERSION 2u
#define QS_PROTO_REC_HDR 3u            /* type, seq, len */
#define QS_PROTO_CRC_BYTES 4u          /* message trailer */
#define QS_PROTO_MSG_MIN 5u            /* version + CRC: a message has at least one record more */
#define QS_PROTO_REC_MAX 255u          /* payload bytes per record */
#define QS_PROTO_DATA_MAX 250u         /* blob bytes per MESH_DATA record (255 - slot - offset) */
#define QS_PROTO_INDEX_NONE 0xFFFFu    /* ERROR.index when no record is to blame */

/* CAN IDs of node 1..127 (11-bit): requests to the node, replies from it. */
#define QS_PROTO_NODE_MAX 127u
#define QS_PROTO_ID_REQ(node) (0x600u + (uint32_t)(node))
#define QS_PROTO_ID_RESP(node) (0x680u + (uint32_t)(node))


typedef enum {
    /* requests (client -> node); payload layout after each name, LE */
    QS_PROTO_VIEWPORT = 0x01,    /* u16 w, u16 h */
    QS_PROTO_FORMAT = 0x02,      /* u8 qs_format */
    QS_PROTO_CLEAR = 0x03,       /* u8 r, g, b */
    QS_PROTO_METHOD = 0x04,      /* u8 qs_method */
    QS_PROTO_LIGHT = 0x05,       /* i32 x, y, z: direction to the light, any nonzero scale */
    QS_PROTO_VIEW = 0x06,        /* i32 x, y, z: direction to the viewer */
    QS_PROTO_MATERIAL = 0x07,    /* i32 ka, kd, ks (Q16.16, 0..65536), u16 n (1..1000) */
    QS_PROTO_COLOR = 0x08,       /* u8 r, g, b */
    QS_PROTO_TRI = 0x09,         /* 3 x {i24 x_q4, i24 y_q4, u8 r, g, b}: 27 bytes */
    QS_PROTO_PTRI = 0x0A,        /* 3 x {i24 x_q4, i24 y_q4, i16 nx, ny, nz (Q1.14)}: 36 bytes */
    QS_PROTO_MESH_BEGIN = 0x10,  /* u8 slot, u32 size, u32 crc32 (of the whole blob) */
    QS_PROTO_MESH_DATA = 0x11,   /* u8 slot, u32 offset, 1..250 blob bytes */
    QS_PROTO_MESH_COMMIT = 0x12, /* u8 slot */
    QS_PROTO_MESH_DRAW = 0x13,   /* u8 slot, u8 cull, u8 flags, i32 r[9] (Q1.30, row-major),
                                    i32 t[3] (Q16.16), u32 fovy (binary angle), i32 near, far */
    QS_PROTO_PRESENT = 0x20,     /* u16 frame_id, u16 n_msgs: the open frame, if it is frame_id
                                    and n_msgs messages (FRAME's to this one) were applied, to
                                    the node's present callback (panel flush); closes it */
    QS_PROTO_STATS = 0x21,       /* u8 flags: bit 0 = zero the counters after the reply */
    QS_PROTO_RESET = 0x22,       /* u8 what: QS_PROTO_RESET_* bits */
    QS_PROTO_FRAME = 0x23,       /* u16 frame_id: a frame begins (an open one is abandoned) */
    /* replies (node -> client) */
    QS_PROTO_ACK = 0x80,         /* u8 first_seq, u16 n_records: the message was applied */
    QS_PROTO_ERROR = 0x81,       /* u8 seq, u16 index, u8 type, u8 err, u8 reason, u8 next_seq */
    QS_PROTO_STATS_REPLY = 0x82, /* 9 x u32: qs_proto_stats in field order */
    QS_PROTO_FLOOR = 0x83,       /* u32 lo, u32 hi: an authenticated node's freshness floor (the
                                    last accepted value); a sender continues above it */
    QS_PROTO_AUTH_STATS = 0x84   /* 7 x u32: qs_proto_auth_stats in field order (after a
                                    STATS_REPLY, authenticated mode only) */
} qs_proto_type;

#define QS_PROTO_RESET_EXEC 1u   /* executor defaults (qs_exec RESET), buffer cleared */
#define QS_PROTO_RESET_MESHES 2u /* every mesh slot emptied */
#define QS_PROTO_RESET_STATS 4u  /* counters zeroed */
#define QS_PROTO_STATS_CLEAR 1u

/* Why a record or a message was refused (ERROR.reason). 0x40 + qs_isotp_reason: transport. */
typedef enum {
    QS_PROTO_R_NONE = 0,
    QS_PROTO_R_VERSION = 1,     /* message shorter than 5 bytes or an unknown version byte */
    QS_PROTO_R_CRC = 2,         /* message CRC-32 wrong: a byte changed (or a cut message) */
    QS_PROTO_R_EMPTY = 3,       /* a message without a record */
    QS_PROTO_R_TRUNCATED = 4,   /* record header or payload beyond the end of the records */
    QS_PROTO_R_SEQ_GAP = 5,     /* seq ahead of the expected one: records were lost */
    QS_PROTO_R_SEQ_DUP = 6,     /* seq behind the expected one: already applied (a repeat) */
    QS_PROTO_R_TYPE = 7,        /* unknown type, or a reply type sent to the node */
    QS_PROTO_R_LENGTH = 8,      /* payload length wrong for the type */
    QS_PROTO_R_NAN = 9,         /* reserved pattern: INT32_MIN, INT16_MIN (normals), -2^23 (i24) */
    QS_PROTO_R_RANGE = 10,      /* coordinate beyond +-32767 px, unknown flag bits */
    QS_PROTO_R_EXEC = 11,       /* refused by the executor: err says why (ERANGE, ENOSPC, ..) */
    QS_PROTO_R_SLOT = 12,       /* mesh slot beyond the pool */
    QS_PROTO_R_SLOT_STATE = 13, /* DATA/COMMIT without BEGIN, DRAW of a slot not committed */
    QS_PROTO_R_MESH_SIZE = 14,  /* BEGIN size < 20 or beyond the slot's storage */
    QS_PROTO_R_MESH_GAP = 15,   /* DATA offset beyond the bytes received, or past the size */
    QS_PROTO_R_MESH_INCOMPLETE = 16, /* COMMIT before every byte was received */
    QS_PROTO_R_MESH_CRC = 17,   /* COMMIT: CRC-32 differs from BEGIN's */
    QS_PROTO_R_MESH_BLOB = 18,  /* COMMIT: qs_mesh_from_blob refused the blob (err says why) */
    QS_PROTO_R_COMMIT_ORDER = 19, /* COMMIT after BEGIN/DATA of its slot in the same message */
    QS_PROTO_R_NO_PRESENT = 20, /* PRESENT but the node has no present callback */
    QS_PROTO_R_PRESENT_IO = 21, /* the present callback failed (the message was applied) */
    QS_PROTO_R_INTERNAL = 22,   /* a validated record failed to apply (a bug: never expected) */
    QS_PROTO_R_NO_FRAME = 23,   /* a drawing record or PRESENT while no frame is open (its
                                   FRAME was lost, or the node restarted: the frame is refused) */
    QS_PROTO_R_FRAME_ID = 24,   /* PRESENT names another frame than the open one */
    QS_PROTO_R_FRAME_COUNT = 25, /* PRESENT: n_msgs differs from the messages applied in the frame */
    /* authenticated mode (docs/protocol-auth.md): the message is refused whole */
    QS_PROTO_R_AUTH_REQUIRED = 26, /* a plain (version 2) message to a node that needs a tag */
    QS_PROTO_R_AUTH = 27,       /* the tag does not verify: forged, tampered, another key, node or
                                   tag length */
    QS_PROTO_R_STALE = 28,      /* genuine but at or below the floor: a replay, or a sender behind
                                   the floor (the refusal's FLOOR says where to continue) */
    QS_PROTO_R_FRESH_EXHAUSTED = 29, /* the freshness reached its limit: the node needs a new key */
    QS_PROTO_R_FRESH_STORE = 30, /* storing the floor in non-volatile memory failed (err: why) */
    QS_PROTO_R_COUNT,
    QS_PROTO_R_TRANSPORT = 0x40 /* + qs_isotp_reason */
} qs_proto_reason;

/* ---- codecs ------------------------------------------------------------------------------- */

typedef struct {
    uint8_t type, seq, len;
    const uint8_t *p; /* len payload bytes, inside the message */
} qs_proto_rec;

typedef struct {
    const uint8_t *msg;
    size_t len, pos; /* len: end of the records (the CRC excluded) */
} qs_proto_reader;

/* Mesh draw parameters (MESH_DRAW); the node turns them into a QS_CMD_MESH. */
typedef struct {
    uint8_t slot, cull, flags; /* cull: qs_cull; flags: QS_EXEC_MESH_* */
    qs_xform mv;
    qs_bangle_t fovy;
    q16_16_t near_q16, far_q16;
} qs_proto_draw;

/* A decoded request record. */
typedef struct {
    uint8_t type, seq;
    union {
        qs_cmd cmd; /* VIEWPORT .. PTRI */
        struct { uint8_t slot; uint32_t size, crc; } begin;
        struct { uint8_t slot; uint8_t n; uint32_t offset; const uint8_t *data; } data;
        uint8_t slot;      /* MESH_COMMIT */
        qs_proto_draw draw;
        uint8_t flags;     /* STATS, RESET */
        struct { uint16_t id, n_msgs; } frame; /* FRAME (id), PRESENT (id, n_msgs) */
    } u;
} qs_proto_req;

typedef struct {
    uint32_t frames;           /* presents that succeeded */
    uint32_t tris;             /* triangles drawn (executor's tris_drawn) */
    uint32_t msgs_ok;          /* messages applied */
    uint32_t msgs_bad;         /* messages refused */
    uint32_t transport_errors; /* ISO-TP frames ignored, receptions and replies aborted */
    uint32_t replies_dropped;  /* reply records lost to a full reply buffer */
    uint32_t render_us_last;   /* time to check and apply the last message (node's clock) */
    uint32_t render_us_max;
    uint32_t render_us_total;  /* wraps */
} qs_proto_stats;

/* An authenticated node's receiver counters (qs_auth_rx), mod 2^32. */
typedef struct {
    uint32_t accepted;     /* messages whose tag and freshness passed */
    uint32_t malformed;    /* too short or a wrong version byte (plain messages among them) */
    uint32_t crc;          /* CRC-32 wrong: noise */
    uint32_t forged;       /* tag wrong */
    uint32_t stale;        /* replays, senders behind the floor */
    uint32_t exhausted;    /* freshness at its limit */
    uint32_t store_failed; /* the floor could not be stored */
} qs_proto_auth_stats;

/* A decoded reply record. */
typedef struct {
    uint8_t type, seq;
    union {
        struct { uint8_t first_seq; uint16_t n_records; } ack;
        struct { uint8_t seq, type, err, reason, next_seq; uint16_t index; } error;
        qs_proto_stats stats;
        uint64_t floor;           /* FLOOR */
        qs_proto_auth_stats auth; /* AUTH_STATS */
    } u;
} qs_proto_reply;

/* Start reading msg after checking its frame: QS_EPROTO if len < 5 or the version byte is not
 * QS_PROTO_VERSION (*reason VERSION), or the CRC-32 differs (CRC); QS_EINVAL for NULL.
 * reason may be NULL. O(len) (the CRC). */
qs_err qs_proto_reader_init(qs_proto_reader *r, const uint8_t *msg, size_t len, uint8_t *reason);
/* Start reading records[0..len-1] whose frame was checked elsewhere (an authenticated message:
 * qs_auth_open, qs_auth_check_reply, qs_auth_check_refusal hand out its records). QS_EINVAL for
 * NULL r, NULL records with len > 0. O(1). */
qs_err qs_proto_reader_records(qs_proto_reader *r, const uint8_t *records, size_t len);
/* Next record: *got = true and *rec filled, or *got = false at the end. QS_EPROTO (and
 * *got = false) for a record cut off by the end of the message. O(1). */
qs_err qs_proto_read(qs_proto_reader *r, qs_proto_rec *rec, bool *got);

/* Decode a request record and check what needs no state: exact length, reserved patterns,
 * coordinate range, flag bits. QS_EPROTO (reason LENGTH), QS_EINVAL (TYPE), QS_ERANGE (NAN,
 * RANGE); *reason says which (may be NULL). Enum values and the executor's ranges are checked
 * by the node. O(record). */
qs_err qs_proto_decode_req(const qs_proto_rec *rec, qs_proto_req *out, uint8_t *reason);
/* Decode a reply record: QS_EINVAL for a request type or unknown type, QS_EPROTO for a wrong
 * length. O(1). */
qs_err qs_proto_decode_reply(const qs_proto_rec *rec, qs_proto_reply *out);

/* Message builder: records are numbered first_seq, first_seq + 1, .. (mod 256); every put
 * keeps room for the CRC, which qs_proto_writer_finish appends. */
typedef struct {
    uint8_t *buf;
    size_t cap, len;
    uint8_t seq;          /* seq of the next record */
    uint32_t n_records;
} qs_proto_writer;

/* Start a message in buf (cap >= 5 + the records): writes the version byte. QS_EINVAL for
 * NULL, QS_ENOSPC for cap < 5. O(1). */
qs_err qs_proto_writer_init(qs_proto_writer *w, uint8_t *buf, size_t cap, uint8_t first_seq);
/* Append the CRC-32 and return the message length (buf[0 .. len-1] is ready to send); the
 * writer is then empty (w->len = 0, puts fail) until qs_proto_writer_init. 0 for NULL or an
 * already finished writer. O(len). */
size_t qs_proto_writer_finish(qs_proto_writer *w);
/* Append one record of any type with len payload bytes (no checks on the content: tests and
 * forwarding). QS_ENOSPC if it does not fit (nothing written), QS_ERANGE for len > 255. */
qs_err qs_proto_put_raw(qs_proto_writer *w, uint8_t type, const uint8_t *payload, size_t len);
/* Append an executor command VIEWPORT .. PTRI, or RESET (as RESET with QS_PROTO_RESET_EXEC).
 * QS_ERANGE if a field does not fit its wire width (coordinate beyond i24, material n > 65535,
 * enum > 255), QS_EINVAL for QS_CMD_MESH (use qs_proto_put_mesh_draw) or a bad type,
 * QS_ENOSPC if the record does not fit; nothing written on error. O(1). */
qs_err qs_proto_put_cmd(qs_proto_writer *w, const qs_cmd *c);
qs_err qs_proto_put_mesh_begin(qs_proto_writer *w, uint8_t slot, uint32_t size, uint32_t crc);
/* n 1..250 bytes of the blob at offset. QS_ERANGE for another n. */
qs_err qs_proto_put_mesh_data(qs_proto_writer *w, uint8_t slot, uint32_t offset,
                              const uint8_t *data, size_t n);
qs_err qs_proto_put_mesh_commit(qs_proto_writer *w, uint8_t slot);
qs_err qs_proto_put_mesh_draw(qs_proto_writer *w, const qs_proto_draw *d);
/* PRESENT of frame frame_id that holds n_msgs messages, from FRAME's to this one (1..65535). */
qs_err qs_proto_put_present(qs_proto_writer *w, uint16_t frame_id, uint16_t n_msgs);
qs_err qs_proto_put_frame(qs_proto_writer *w, uint16_t frame_id);
qs_err qs_proto_put_stats(qs_proto_writer *w, uint8_t flags);
qs_err qs_proto_put_reset(qs_proto_writer *w, uint8_t what);
/* Wire size of qs_proto_put_cmd's record (header included); 0 for a type it cannot encode. */
size_t qs_proto_cmd_bytes(const qs_cmd *c);

/* Names for logs and dumps ("TRI", "SEQ_GAP", "isotp:WRONG_SN"); "?" if unknown. */
const char *qs_proto_type_name(uint8_t type);
const char *qs_proto_reason_name(uint8_t reason);

/* ---- node: applies request messages -------------------------------------------------------- */

/* Flush the finished frame to the panel. fb: the executor's frame or band. */
typedef qs_err (*qs_proto_present_fn)(void *user, const qs_fb *fb);

typedef struct {
    uint8_t *buf; /* one blob: 2-byte aligned, cap bytes (<= 1376256 is all a blob needs) */
    uint32_t cap;
} qs_proto_slot_mem;

typedef struct {
    qs_exec *ex;                    /* initialized by the caller (qs_exec_init, scene memory) */
    const qs_proto_slot_mem *slots; /* mesh pool, n_slots <= QS_CFG_PROTO_MAX_SLOTS (may be 0) */
    uint8_t n_slots;
    qs_proto_present_fn present;    /* optional: PRESENT is refused without it */
    void *present_user;
    const qs_hal_time *time;        /* optional: render time in the stats (0 without) */
    /* optional: authenticated mode (qshade/auth.h; NULL: plain). Requests must then be sealed
     * for auth->node_id with auth->key; replies are sealed too. Copied at init; the key and
     * the store callback must outlive the node. */
    const qs_auth_cfg *auth;
    uint64_t auth_floor;            /* authenticated: the value the store last wrote (0: new key) */
} qs_proto_node_cfg;

typedef struct {
    uint8_t *buf;
    uint32_t cap, size, crc, received;
    uint8_t state;  /* empty, loading, ready */
    bool touched;   /* BEGIN or DATA in the message being checked/applied */
    qs_mesh mesh;   /* ready: points into buf */
} qs_proto_slot;

/* The frame being received: opened by FRAME (which abandons an open one), closed by PRESENT. */
typedef struct {
    bool open;
    uint16_t id;
    uint16_t msgs; /* messages applied in it before the current one (saturates) */
} qs_proto_frame;

typedef struct {
    qs_proto_node_cfg cfg;
    qs_exec staged;                                /* the dry-run copy of *cfg.ex */
    qs_proto_frame frame, staged_frame;
    qs_proto_slot slot[QS_CFG_PROTO_MAX_SLOTS];
    qs_proto_slot staged_slot[QS_CFG_PROTO_MAX_SLOTS];
    uint8_t next_seq, reply_seq;
    bool synced;                                   /* next_seq is known */
    qs_proto_stats stats;
    uint8_t reply[QS_CFG_PROTO_REPLY_MAX]; /* pending reply: header, records (+ room for the trailer) */
    size_t reply_len;                      /* <= reply_hdr: nothing pending */
    uint8_t reply_hdr;                     /* header bytes: 1, authenticated QS_AUTH_HDR_BYTES */
#if QS_CFG_PROTO_AUTH
    qs_auth_rx auth;                       /* authenticated mode's receiver (cfg.auth set) */
    uint64_t reply_fresh;                  /* the pending reply's binding (see reply_dir) */
    uint8_t reply_dir;                     /* QS_AUTH_REPLY: bound to the accepted request's
                                              freshness; QS_AUTH_REFUSAL: to a refused one's tag */
#endif
} qs_proto_node;

/* Start a node: every slot empty, counters 0, sequence unsynchronised (the first message sets
 * it); authenticated with cfg->auth from the floor cfg->auth_floor. QS_EINVAL for NULL ex,
 * n_slots > QS_CFG_PROTO_MAX_SLOTS, a slot NULL or not 2-byte aligned, an auth config
 * qs_auth_rx_init refuses; QS_ENOSPC if QS_CFG_PROTO_REPLY_MAX cannot hold a refusal with
 * auth's tag (5 + 21 + tag_len + 4 bytes); QS_ENOTSUP for auth in a build with
 * QS_CFG_PROTO_AUTH 0. O(slots). Memory: sizeof(qs_proto_node) (docs/protocol-auth.md). */
qs_err qs_proto_node_init(qs_proto_node *n, const qs_proto_node_cfg *cfg);

/* Check every record of one request message against a copy of the state, then apply them
 * all, or refuse it whole (nothing drawn, nothing changed). Authenticated: first
 * qs_auth_open (tag and freshness); a message it refuses gets a refusal (an ERROR naming the
 * reason, AUTH_REQUIRED .. FRESH_STORE, VERSION or CRC, and a FLOOR), sealed to its tag,
 * unless an accepted message's reply is still pending (then it is only counted). Drawing records (VIEWPORT ..
 * PTRI, MESH_DRAW) and PRESENT need an open frame (NO_FRAME); PRESENT needs the frame's id
 * (FRAME_ID) and its message count (FRAME_COUNT). Replies go to the reply buffer:
 * ACK (first seq, count), preceded by a STATS reply per STATS record and an ERROR per failed
 * present, or one ERROR naming the first bad record. Sequence: the records must carry
 * next_seq, next_seq + 1, ..; the first message after init, or one starting with RESET,
 * sets it. Returns QS_OK or the refusing error. Time: O(len + pixels drawn + n_vert + n_tri of
 * drawn meshes + size of committed blobs), twice (check, apply) for the checks. */
qs_err qs_proto_node_handle(qs_proto_node *n, const uint8_t *msg, size_t len);

/* Report a transport failure (an ignored frame, an aborted reception) as an ERROR reply with
 * reason QS_PROTO_R_TRANSPORT + r, and count it; authenticated, only count it (a reply must be
 * bound to a message, and a transport failure has none). O(1). */
void qs_proto_node_transport_error(qs_proto_node *n, qs_isotp_reason r);

/* Move the pending reply message, CRC appended (authenticated: sealed, qs_auth_seal), into out
 * (cap >= QS_CFG_PROTO_REPLY_MAX is always enough) and return its length; 0 if none is pending
 * or it does not fit (then it stays). O(reply) (+ its CMAC: ceil((len + 10) / 16) AES blocks). */
size_t qs_proto_node_take_reply(qs_proto_node *n, uint8_t *out, size_t cap);

/* ---- node on a CAN bus: qs_proto_node + ISO-TP --------------------------------------------- */

typedef struct {
    qs_proto_node_cfg proto;
    const qs_hal_can *can;
    qs_isotp_cfg isotp;  /* link parameters (fd, tx_dl, bs, stmin, pad, timeouts); tx_id and
                            rx_id are replaced by the node's: QS_PROTO_ID_RESP / _REQ */
    uint8_t node_id;     /* 1..127 */
    uint8_t *rx_buf;     /* the largest request message accepted, rx_bytes >= 1 */
    size_t rx_bytes;
} qs_node_cfg;

typedef struct {
    qs_proto_node proto;
    qs_isotp link;
    uint8_t tx[QS_CFG_PROTO_REPLY_MAX]; /* the reply being sent */
} qs_node;

/* ISO-TP defaults for node_id (1..127): the node side (node = true: send on RESP, receive on
 * REQ) or the client side. QS_ERANGE for a bad node_id. */
qs_err qs_proto_isotp_cfg(qs_isotp_cfg *c, uint8_t node_id, bool node);

/* Start a node on its IDs. Errors of qs_proto_node_init and qs_isotp_init; QS_ERANGE for a
 * bad node_id. */
qs_err qs_node_init(qs_node *n, const qs_node_cfg *cfg);
/* Feed a received CAN frame (any ID: others are skipped); a complete request is applied here
 * and its reply started. A frame the link ignored and a reception it aborted become ERROR
 * replies (qs_proto_node_transport_error); a reply whose transmission the link aborted
 * (TIMEOUT_BS, WFT_OVRN, FC_OVFLW, FC_FS, TIMEOUT_AS, SEND) is lost and only counted in
 * proto.stats.transport_errors: the client's wait for it times out (docs/protocol.md,
 * "Transport reasons"). Time: O(frame) + qs_proto_node_handle of a completed message. */
void qs_node_on_frame(qs_node *n, const qs_can_frame *f, uint64_t now_us);
/* Timers and pending sends; call every loop and by qs_node_deadline. O(tx_burst frames). */
void qs_node_poll(qs_node *n, uint64_t now_us);
/* Earliest time qs_node_poll has work (see qs_isotp_deadline); UINT64_MAX when idle. */
uint64_t qs_node_deadline(const qs_node *n);

#ifdef __cplusplus
}
#endif

#endif
