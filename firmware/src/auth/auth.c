/* SPDX-License-Identifier: MIT */
/* auth.c - authenticated messages: seal, open and the freshness rule (qshade/auth.h; the
 * normative text is docs/protocol-auth.md).
 *
 * Order of the checks in open, cheapest first, so that noise and forgeries cost little: the
 * length and the CRC-32 (no AES work for a corrupted message), the version byte, the
 * freshness rebuilt from its low 32 bits (integer work only), then the CMAC over
 * node id | dir | freshness | message (ceil((len + 6 - tag_len) / 16) AES blocks; once more
 * over the value 2^32 below for a tag that failed, to tell a stale message from a forgery),
 * and only for a message whose tag verified the store callback. Nothing in the receiver's
 * state changes before the last check passed, except the counter of the refusal. The secret
 * (the key, and the CMAC computed for a received message, which would be its valid tag) goes
 * through qshade/cmac.h only, whose compare is constant time; this file branches on public
 * data (lengths, CRC, freshness) and on the verdict. */
#include <stdbool.h>
#include "qshade/auth.h"
#include "qshade/config.h"
#include "qshade/crc.h"

static uint32_t get_u32le(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static void put_u32le(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}

/* A byte loop gcc must not turn into a memcpy call (freestanding: there is none). */
static QS_NO_LIBC_IDIOMS void copy_bytes(uint8_t *d, const uint8_t *s, size_t n)
{
    for (size_t i = 0; i < n; i++)
        d[i] = s[i];
}

static bool cfg_ok(const qs_auth_cfg *cfg)
{
    return cfg && cfg->key && cfg->tag_len >= QS_AUTH_TAG_MIN && cfg->tag_len <= QS_AUTH_TAG_MAX;
}

/* Directions a receiver opens with freshness state; a refusal is only checked by its client. */
static bool dir_ok(qs_auth_dir dir) { return dir == QS_AUTH_REQUEST || dir == QS_AUTH_REPLY; }

/* Start the CMAC with node_id | dir | freshness (u64 LE): 10 bytes, buffered by the context
 * until the message follows (no AES block spent on them alone). */
static void mac_start(qs_cmac_ctx *ctx, const qs_auth_cfg *cfg, qs_auth_dir dir, uint64_t f)
{
    uint8_t h[QS_AUTH_MAC_HDR_BYTES];
    h[0] = cfg->node_id;
    h[1] = (uint8_t)dir;
    put_u32le(h + 2, (uint32_t)f);
    put_u32le(h + 6, (uint32_t)(f >> 32));
    (void)qs_cmac_init(ctx, cfg->key);                /* cannot fail: key checked */
    (void)qs_cmac_update(ctx, h, sizeof h);
}

/* The checks every received message goes through before any AES work: long enough for
 * version, fresh_lo, tag and CRC; the CRC; the version byte (after the CRC, so that a
 * corrupted version byte counts as noise). */
static qs_auth_reason frame_check(const uint8_t *msg, size_t len, size_t tag_len)
{
    if (len < QS_AUTH_MSG_MIN(tag_len))
        return QS_AUTH_R_MALFORMED;
    size_t body = len - QS_AUTH_CRC_BYTES;
    if (qs_crc32(msg, body) != get_u32le(msg + body))
        return QS_AUTH_R_CRC;
    if (msg[0] != QS_AUTH_VERSION_BYTE)
        return QS_AUTH_R_MALFORMED;
    return QS_AUTH_R_NONE;
}

/* The tag of msg[0..len-1] (a message that passed frame_check) over freshness f: QS_OK or
 * QS_EAUTH, compared in constant time by qs_cmac_final_verify. */
static qs_err tag_check(const qs_auth_cfg *cfg, qs_auth_dir dir, uint64_t f, const uint8_t *msg,
                        size_t len)
{
    size_t mac_len = len - QS_AUTH_CRC_BYTES - cfg->tag_len; /* version .. end of the records */
    qs_cmac_ctx ctx;
    mac_start(&ctx, cfg, dir, f);
    (void)qs_cmac_update(&ctx, msg, mac_len);
    return qs_cmac_final_verify(&ctx, msg + mac_len, cfg->tag_len);
}

/* The smallest value > last whose low 32 bits are lo, into *f; false if it is at or above
 * QS_AUTH_FRESH_LIMIT (= high word 0xFFFFFFFF). In two 32-bit halves: no carry out of 64 bits
 * even for a floor at the limit, and no 64-bit shift helper on Cortex-M0+. */
static bool rebuild(uint64_t last, uint32_t lo, uint64_t *f)
{
    uint32_t hi = (uint32_t)(last >> 32);
    if (lo <= (uint32_t)last) { /* (hi, lo) <= last: the next period of 2^32 */
        if (hi == 0xFFFFFFFFu)
            return false;
        hi++;
    }
    if (hi == 0xFFFFFFFFu)
        return false;
    *f = (uint64_t)hi << 32 | lo;
    return true;
}

qs_err qs_auth_rx_init(qs_auth_rx *rx, const qs_auth_cfg *cfg, uint64_t floor)
{
    if (!rx || !cfg_ok(cfg) || !cfg->store)
        return QS_EINVAL;
    /* field by field: a struct copy or a zeroing initializer may become a memcpy / memset call */
    rx->cfg.key = cfg->key;
    rx->cfg.node_id = cfg->node_id;
    rx->cfg.tag_len = cfg->tag_len;
    rx->cfg.no_stale_check = cfg->no_stale_check;
    rx->cfg.reserve = cfg->reserve;
    rx->cfg.store = cfg->store;
    rx->cfg.user = cfg->user;
    rx->last = floor;
    rx->persisted = floor;
    rx->accepted = 0u;
    rx->malformed = 0u;
    rx->crc = 0u;
    rx->bad_tag = 0u;
    rx->stale = 0u;
    rx->exhausted = 0u;
    rx->store_failed = 0u;
    return QS_OK;
}

uint64_t qs_auth_floor(const qs_auth_rx *rx) { return rx ? rx->last : 0u; }

uint64_t qs_auth_refusal_fresh(const uint8_t *msg, size_t len, uint8_t tag_len)
{
    if (!msg || tag_len < QS_AUTH_TAG_MIN || tag_len > QS_AUTH_TAG_MAX || len < QS_AUTH_MSG_MIN(tag_len))
        return 0u;
    const uint8_t *t = msg + len - QS_AUTH_CRC_BYTES - tag_len;
    uint32_t lo = get_u32le(t), hi = tag_len >= 8u ? get_u32le(t + 4) & 0x7FFFFFFFu : 0u;
    return (uint64_t)hi << 32 | lo;
}

qs_err qs_auth_seal(const qs_auth_cfg *cfg, qs_auth_dir dir, uint64_t freshness, uint8_t *buf,
                    size_t cap, const uint8_t *records, size_t rec_len, size_t *out_len)
{
    if (!cfg_ok(cfg) || (!dir_ok(dir) && dir != QS_AUTH_REFUSAL) || !buf || !out_len ||
        (!records && rec_len > 0u))
        return QS_EINVAL;
    if (freshness >= QS_AUTH_FRESH_LIMIT)
        return QS_ERANGE;
    size_t tl = cfg->tag_len;
    if (rec_len > cap || cap - rec_len < QS_AUTH_MSG_MIN(tl)) /* no size_t overflow */
        return QS_ENOSPC;
    size_t mac_len = QS_AUTH_HDR_BYTES + rec_len;
    if (rec_len > 0u && records != buf + QS_AUTH_HDR_BYTES) /* built in place: nothing to move */
        copy_bytes(buf + QS_AUTH_HDR_BYTES, records, rec_len);
    buf[0] = QS_AUTH_VERSION_BYTE;
    put_u32le(buf + 1, (uint32_t)freshness);
    qs_cmac_ctx ctx;
    uint8_t tag[QS_CMAC_TAG_BYTES];
    mac_start(&ctx, cfg, dir, freshness);
    (void)qs_cmac_update(&ctx, buf, mac_len);
    (void)qs_cmac_final(&ctx, tag); /* wipes ctx */
    copy_bytes(buf + mac_len, tag, tl);
    put_u32le(buf + mac_len + tl, qs_crc32(buf, mac_len + tl));
    *out_len = mac_len + tl + QS_AUTH_CRC_BYTES;
    return QS_OK;
}

qs_err qs_auth_open(qs_auth_rx *rx, qs_auth_dir dir, const uint8_t *msg, size_t len,
                    const uint8_t **records, size_t *rec_len, uint64_t *freshness,
                    qs_auth_reason *reason)
{
    if (reason)
        *reason = QS_AUTH_R_NONE;
    if (!rx || !cfg_ok(&rx->cfg) || !rx->cfg.store || !dir_ok(dir) || !records || !rec_len ||
        (!msg && len > 0u))
        return QS_EINVAL;
    qs_auth_reason why = frame_check(msg, len, rx->cfg.tag_len);
    qs_err e = QS_EPROTO;
    uint64_t f = 0u;
    if (why == QS_AUTH_R_MALFORMED) {
        rx->malformed++;
    } else if (why == QS_AUTH_R_CRC) {
        rx->crc++;
    } else if (!rebuild(rx->last, get_u32le(msg + 1), &f)) {
        why = QS_AUTH_R_EXHAUSTED, e = QS_ERANGE;
        rx->exhausted++;
    } else if (tag_check(&rx->cfg, dir, f, msg, len) != QS_OK) {
        /* f - 2^32 <= last: the value a replay, or a sender behind the floor, sealed it with */
        e = QS_EAUTH;
        if (!rx->cfg.no_stale_check && f >> 32 != 0u &&
            tag_check(&rx->cfg, dir, f - (UINT64_C(1) << 32), msg, len) == QS_OK) {
            why = QS_AUTH_R_STALE;
            rx->stale++;
        } else {
            why = QS_AUTH_R_AUTH;
            rx->bad_tag++;
        }
    } else if (f > rx->persisted && (e = rx->cfg.store(rx->cfg.user, f + rx->cfg.reserve)) != QS_OK) {
        /* f < 2^64 - 2^32 and reserve < 2^32: the sum does not wrap */
        why = QS_AUTH_R_STORE;
        rx->store_failed++;
    } else {
        if (f > rx->persisted)
            rx->persisted = f + rx->cfg.reserve;
        rx->last = f;
        rx->accepted++;
        *records = msg + QS_AUTH_HDR_BYTES;
        *rec_len = len - QS_AUTH_MSG_MIN(rx->cfg.tag_len);
        if (freshness)
            *freshness = f;
        return QS_OK;
    }
    if (reason)
        *reason = why;
    return e;
}

/* A reply or refusal bound to freshness f (no state): frame, f's range, fresh_lo, tag. */
static qs_err check_bound(const qs_auth_cfg *cfg, qs_auth_dir dir, uint64_t f, const uint8_t *msg,
                          size_t len, const uint8_t **records, size_t *rec_len, qs_auth_reason *reason)
{
    qs_auth_reason why = frame_check(msg, len, cfg->tag_len);
    qs_err e = QS_EPROTO;
    if (why != QS_AUTH_R_NONE) {
        /* e stays QS_EPROTO */
    } else if (f >= QS_AUTH_FRESH_LIMIT) {
        why = QS_AUTH_R_EXHAUSTED, e = QS_ERANGE;
    } else if (get_u32le(msg + 1) != (uint32_t)f || /* public: no AES work */
               tag_check(cfg, dir, f, msg, len) != QS_OK) {
        why = QS_AUTH_R_AUTH, e = QS_EAUTH;
    } else {
        *records = msg + QS_AUTH_HDR_BYTES;
        *rec_len = len - QS_AUTH_MSG_MIN(cfg->tag_len);
        return QS_OK;
    }
    if (reason)
        *reason = why;
    return e;
}

qs_err qs_auth_check_reply(const qs_auth_cfg *cfg, uint64_t request_freshness, const uint8_t *msg,
                           size_t len, const uint8_t **records, size_t *rec_len,
                           qs_auth_reason *reason)
{
    if (reason)
        *reason = QS_AUTH_R_NONE;
    if (!cfg_ok(cfg) || !records || !rec_len || (!msg && len > 0u))
        return QS_EINVAL;
    return check_bound(cfg, QS_AUTH_REPLY, request_freshness, msg, len, records, rec_len, reason);
}

qs_err qs_auth_check_refusal(const qs_auth_cfg *cfg, const uint8_t *request, size_t request_len,
                             const uint8_t *msg, size_t len, const uint8_t **records,
                             size_t *rec_len, qs_auth_reason *reason)
{
    if (reason)
        *reason = QS_AUTH_R_NONE;
    if (!cfg_ok(cfg) || !request || request_len < QS_AUTH_MSG_MIN(cfg->tag_len) || !records ||
        !rec_len || (!msg && len > 0u))
        return QS_EINVAL;
    uint64_t f = qs_auth_refusal_fresh(request, request_len, cfg->tag_len);
    return check_bound(cfg, QS_AUTH_REFUSAL, f, msg, len, records, rec_len, reason);
}
