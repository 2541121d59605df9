/* SPDX-License-Identifier: MIT */
/* qshade/auth.h - authenticated protocol messages (SecOC-style, docs/protocol-auth.md): a
 * truncated AES-128-CMAC over node id, direction, a 64-bit freshness value and the message,
 * and the receiver's freshness rule, which refuses every replay, also after a restart of the
 * node and after the low 32 bits of the freshness wrapped.
 *
 * An authenticated message (request or reply) is one ISO-TP payload:
 *   u8 0x82 | u32 fresh_lo | records ... | tag (tag_len bytes) | u32 crc
 * 0x82 = protocol version 2 with the auth bit 0x80; fresh_lo = the low 32 bits of the
 * freshness value, little-endian; records as in docs/protocol.md; tag = the first tag_len
 * (4..16) bytes of AES-CMAC(key, node_id | dir | freshness (u64 LE, all 64 bits) | the bytes
 * from 0x82 to the end of the records); crc = qs_crc32 of every byte before it, LE. A reply
 * carries the freshness of the request it answers (dir 1), which binds it to that request.
 *
 * Receiver (qs_auth_rx): keeps `last`, the freshness of the last accepted message, and
 * `persisted` >= last, the value the caller's store callback last wrote to non-volatile
 * memory. A message's freshness is rebuilt as the smallest value > last with the received low
 * 32 bits (so a sender stays within last + 1 .. last + 2^32); the tag must verify over that
 * value. A tag that fails is tried once more over that value - 2^32, the value a replay of a
 * message accepted before (or a sender behind the floor) was sealed with: if it verifies, the
 * message is genuine but stale (STALE), else forged (AUTH). Before accepting a value above
 * `persisted` the receiver stores value + reserve; after a restart the caller starts it from
 * the stored value.
 *
 * A refusal (dir 2) is the node's authenticated answer to a message it refused: sealed with,
 * as freshness, qs_auth_refusal_fresh of the refused message (its tag's first bytes), which
 * only the sender of that message knows in advance, so a recorded refusal cannot answer a
 * later message.
 *
 * This layer only seals and opens whole messages; which node sends and checks what is the
 * protocol's business. No heap; the caller's structs hold all state; the key must outlive the
 * configuration that points at it. Work per received message of len bytes: one CRC pass over
 * it and at most ceil((len + 6 - tag_len) / 16) AES blocks (the MAC input: 10 bytes of node
 * id, dir and freshness, then len - 4 - tag_len message bytes), twice for a refused tag,
 * none before the CRC and the version byte passed. */
#ifndef QSHADE_AUTH_H
#define QSHADE_AUTH_H

#include <stddef.h>
#include <stdint.h>
#include "qshade/cmac.h"
#include "qshade/err.h"

#ifdef __cplusplus
extern "C" {
#endif

#define QS_AUTH_VERSION_BYTE 0x82u  /* protocol version 2 (QS_PROTO_VERSION) | QS_AUTH_BIT */
#define QS_AUTH_BIT 0x80u           /* in the version byte: the message is authenticated */
#define QS_AUTH_FRESH_BYTES 4u      /* fresh_lo on the wire */
#define QS_AUTH_HDR_BYTES 5u        /* version + fresh_lo: the records start here */
#define QS_AUTH_CRC_BYTES 4u
#define QS_AUTH_TAG_MIN 4u          /* = QS_CMAC_TAG_MIN_BYTES */
#define QS_AUTH_TAG_MAX 16u         /* = QS_CMAC_TAG_BYTES: the untruncated CMAC */
#define QS_AUTH_TAG_DEFAULT 8u      /* 64 bits, SP 800-38B's recommended minimum */
#define QS_AUTH_RESERVE_DEFAULT 1024u
#define QS_AUTH_MAC_HDR_BYTES 10u   /* node_id, dir, freshness u64: MACed before the message */
/* Bytes an authenticated message adds to a plain one (fresh_lo + tag), and its smallest size
 * (no records): version, fresh_lo, tag, CRC. */
#define QS_AUTH_OVERHEAD(tag_len) (QS_AUTH_FRESH_BYTES + (size_t)(tag_len))
#define QS_AUTH_MSG_MIN(tag_len) (QS_AUTH_HDR_BYTES + (size_t)(tag_len) + QS_AUTH_CRC_BYTES)
/* Freshness values stop below 2^64 - 2^32, so that rebuilding a value from its low 32 bits
 * never overflows: a node that reaches it needs a new key (EXHAUSTED). */
#define QS_AUTH_FRESH_LIMIT UINT64_C(0xFFFFFFFF00000000)

/* The direction MACed with every message: a request sealed by a client cannot pass as a reply
 * and the other way round. */
typedef enum {
    QS_AUTH_REQUEST = 0, /* client -> node */
    QS_AUTH_REPLY = 1,   /* node -> client, carrying the request's freshness */
    QS_AUTH_REFUSAL = 2  /* node -> client: a message refused, bound to its tag */
} qs_auth_dir;

/* Why qs_auth_open or qs_auth_check_reply refused a message. Checked in the order length,
 * CRC, version, EXHAUSTED, AUTH or STALE, STORE: the first that fails names the reason. */
typedef enum {
    QS_AUTH_R_NONE = 0,      /* accepted (or an argument error: QS_EINVAL) */
    QS_AUTH_R_MALFORMED = 1, /* shorter than QS_AUTH_MSG_MIN(tag_len), or the version byte is
                                not 0x82 (checked after the CRC) */
    QS_AUTH_R_CRC = 2,       /* the CRC-32 is wrong: noise, checked before any AES work */
    QS_AUTH_R_AUTH = 3,      /* the tag does not verify: forged, tampered, another key, node,
                                direction or tag length; for a reply, also one sealed for
                                another request */
    QS_AUTH_R_EXHAUSTED = 4, /* the freshness would reach QS_AUTH_FRESH_LIMIT: rekey (checked
                                before the tag: nothing could be accepted anyway) */
    QS_AUTH_R_STORE = 5,     /* the store callback failed: nothing accepted */
    QS_AUTH_R_STALE = 6,     /* genuine, but its freshness is at or below the floor: a replay,
                                or a sender behind the floor (it resynchronises above it) */
    QS_AUTH_R_COUNT
} qs_auth_reason;

/* A node's (or a client's) authentication settings. */
typedef struct {
    const qs_cmac_key *key; /* expanded with qs_cmac_key_init; must outlive the config */
    uint8_t node_id;        /* MACed as is (docs/protocol.md numbers nodes 1..127) */
    uint8_t tag_len;        /* bytes of the CMAC on the wire: 4..16, QS_AUTH_TAG_DEFAULT 8 */
    uint32_t reserve;       /* counter values stored ahead of the accepted one, 0..2^32-1
                               (QS_AUTH_RESERVE_DEFAULT 1024): one store per `reserve` messages,
                               and at most `reserve` values lost at a restart */
    /* Write value to non-volatile memory; return QS_OK only once it will survive a reset
     * (receivers only; a sender's config may leave it NULL). */
    qs_err (*store)(void *user, uint64_t value);
    void *user;             /* passed to store */
    uint8_t no_stale_check; /* receivers: 1 refuses a failed tag as AUTH at once, without the
                               second computation that tells STALE (halves the worst-case cost
                               of a forgery; a sender behind the floor then sees AUTH); 0 */
} qs_auth_cfg;

/* A receiver's freshness state. Counters wrap mod 2^32; one per refusal reason. */
typedef struct {
    qs_auth_cfg cfg;
    uint64_t last;      /* freshness of the last accepted message (the floor) */
    uint64_t persisted; /* >= last: the value store last wrote (the floor after a restart) */
    uint32_t accepted;
    uint32_t malformed;    /* QS_AUTH_R_MALFORMED */
    uint32_t crc;          /* QS_AUTH_R_CRC */
    uint32_t bad_tag;      /* QS_AUTH_R_AUTH: forgeries */
    uint32_t stale;        /* QS_AUTH_R_STALE: replays, senders behind the floor */
    uint32_t exhausted;    /* QS_AUTH_R_EXHAUSTED */
    uint32_t store_failed; /* QS_AUTH_R_STORE */
} qs_auth_rx;

/* Start a receiver at `floor`: last = persisted = floor (0 for a new key, else the value the
 * store callback last wrote). Copies *cfg. QS_EINVAL for NULL rx, cfg, key or store, or
 * tag_len outside 4..16 (*rx untouched). O(1). */
qs_err qs_auth_rx_init(qs_auth_rx *rx, const qs_auth_cfg *cfg, uint64_t floor);

/* The receiver's floor: the freshness of the last accepted message (a sender continues above
 * it). 0 for NULL. Cannot fail. */
uint64_t qs_auth_floor(const qs_auth_rx *rx);

/* The freshness a refusal of msg[0..len-1] is sealed with: the first min(8, tag_len) bytes of
 * its tag field, LE, top bit cleared (below QS_AUTH_FRESH_LIMIT); 0 for a message too short to
 * have one (or NULL). The node computes it from what it received, the sender from what it
 * sent. O(1). */
uint64_t qs_auth_refusal_fresh(const uint8_t *msg, size_t len, uint8_t tag_len);

/* Write the authenticated message of records[0..rec_len-1] (any bytes, rec_len may be 0) with
 * `freshness` and `dir` into buf[0..cap-1]; *out_len = its length, rec_len + 9 + tag_len.
 * records may be NULL when rec_len is 0, and may be buf + QS_AUTH_HDR_BYTES (records built in
 * place); otherwise it must not overlap buf. QS_EINVAL for NULL cfg, key, buf or out_len,
 * NULL records with rec_len > 0, tag_len outside 4..16 or a dir other than 0..2; QS_ERANGE for freshness
 * >= QS_AUTH_FRESH_LIMIT; QS_ENOSPC if cap is short (buf and *out_len untouched on error).
 * Time: a CRC of the message and ceil((rec_len + 15) / 16) AES blocks. */
qs_err qs_auth_seal(const qs_auth_cfg *cfg, qs_auth_dir dir, uint64_t freshness, uint8_t *buf,
                    size_t cap, const uint8_t *records, size_t rec_len, size_t *out_len);

/* Check the message msg[0..len-1] sent in direction dir and apply the freshness rule: length,
 * CRC, version byte, freshness rebuilt above rx->last (EXHAUSTED at QS_AUTH_FRESH_LIMIT), tag
 * (constant-time compare; a failed one retried over value - 2^32 to tell STALE from AUTH, unless
 * cfg.no_stale_check), then,
 * for a value above rx->persisted, store(value + reserve).
 * Accepted: QS_OK, *records / *rec_len = the records inside msg, *freshness = the full value,
 * rx->last = it (rx->persisted = value + reserve if stored). Refused: *reason says why and the
 * err is QS_EPROTO (MALFORMED, CRC), QS_ERANGE (EXHAUSTED), QS_EAUTH (AUTH, STALE) or the store
 * callback's own (STORE); only the reason's counter in *rx changes, the outputs but *reason
 * are untouched. QS_EINVAL for NULL rx, records or rec_len, NULL msg with len > 0, a dir other
 * than REQUEST or REPLY (nothing changes, *reason NONE). freshness and reason may be NULL. Time: see the top. */
qs_err qs_auth_open(qs_auth_rx *rx, qs_auth_dir dir, const uint8_t *msg, size_t len,
                    const uint8_t **records, size_t *rec_len, uint64_t *freshness,
                    qs_auth_reason *reason);

/* Client side: check a reply msg[0..len-1] to the request sealed with request_freshness (dir
 * QS_AUTH_REPLY, no freshness state). The same checks and errors as qs_auth_open: MALFORMED,
 * CRC, then a fresh_lo other than request_freshness's low 32 bits is AUTH without AES work,
 * then the tag (AUTH). QS_ERANGE (EXHAUSTED) for request_freshness >= QS_AUTH_FRESH_LIMIT (no
 * request can carry it). QS_EINVAL for NULL cfg, key, records or rec_len, NULL msg with len > 0
 * or tag_len outside 4..16. reason may be NULL. Time: as qs_auth_open. */
qs_err qs_auth_check_reply(const qs_auth_cfg *cfg, uint64_t request_freshness, const uint8_t *msg,
                           size_t len, const uint8_t **records, size_t *rec_len,
                           qs_auth_reason *reason);

/* Client side: check a refusal msg[0..len-1] of the message request[0..request_len-1] this
 * client sent (dir QS_AUTH_REFUSAL, freshness qs_auth_refusal_fresh(request)): the errors and
 * reasons of qs_auth_check_reply (a fresh_lo other than the binding's is AUTH without AES
 * work). QS_EINVAL also for NULL request or a request shorter than QS_AUTH_MSG_MIN(tag_len).
 * Time: as qs_auth_open. */
qs_err qs_auth_check_refusal(const qs_auth_cfg *cfg, const uint8_t *request, size_t request_len,
                             const uint8_t *msg, size_t len, const uint8_t **records,
                             size_t *rec_len, qs_auth_reason *reason);

#ifdef __cplusplus
}
#endif

#endif
