/* SPDX-License-Identifier: MIT */
/* tests/fuzz/fuzz_auth.c - libFuzzer target for the authenticated-message decoder
 * (qs_auth_open, qs_auth_check_reply; firmware/src/auth/auth.c, docs/protocol-auth.md).
 * Build: make fuzz (FUZZ_CC, linked with build/fuzz/libqshade_fuzz.a). Seeds: tests/fuzz/corpus_auth.
 *
 * Input: a 16-byte control header, then the bytes.
 *   ctl[0..7]   the receiver's floor (u64 LE), also the reply check's request freshness
 *   ctl[8]      tag_len = 4 + ctl[8] % 13; ctl[9]: direction (bit 0); ctl[10]: node id
 *   ctl[11]     bit 0: seal the bytes as records first (freshness floor + 1 + ctl[12..13]) and
 *               open that, then the same message with byte ctl[14] % len XORed with ctl[15]
 *               (0: unchanged); bit 1: the store callback fails; bit 2: reserve 0 (store on
 *               every accepted message); bit 3: no_stale_check
 *   else        the bytes are the message as received.
 * The message sits in an exact-size heap copy (ASan sees any read past its end). Checked:
 *   - a refusal changes nothing in the receiver but one counter, by one;
 *   - an acceptance points the records into the message, with the length the layout gives, at a
 *     freshness above the old floor, which becomes the floor, stored (persisted >= floor);
 *   - a message sealed here is accepted unless the floor is exhausted or the store fails, with
 *     its records and freshness; a changed byte of it is refused;
 *   - the reply check never accepts a changed sealed message either. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/auth.h"
#include "qshade/cmac.h"
#include "fuzz_util.h"


static qs_cmac_key key;
static int key_ready;
static int store_fails;
static uint64_t stored;

static qs_err store(void *user, uint64_t value)
{
    (void)user;
    if (store_fails) return QS_EIO;
    stored = value;
    return QS_OK;
}

static uint32_t counters(const qs_auth_rx *rx)
{
    return rx->accepted + rx->malformed + rx->crc + rx->bad_tag + rx->stale + rx->exhausted + rx->store_failed;
}

/* Open msg on rx and check the receiver's invariants; 1 when accepted. */
static int open_checked(qs_auth_rx *rx, qs_auth_dir dir, const uint8_t *src, size_t len, const uint8_t **rec,
                        size_t *rec_len, uint64_t *fresh, qs_auth_reason *reason)
{
    uint8_t *msg = malloc(len ? len : 1);
    check(msg != NULL);
    memcpy(msg, src, len);
    const qs_auth_rx before = *rx;
    qs_auth_reason why = QS_AUTH_R_COUNT;
    qs_err e = qs_auth_open(rx, dir, msg, len, rec, rec_len, fresh, &why);
    check(counters(rx) == counters(&before) + 1u);
    int ok = e == QS_OK;
    if (ok) {
        check(why == QS_AUTH_R_NONE);
        check(rx->accepted == before.accepted + 1u);
        check(*rec == msg + QS_AUTH_HDR_BYTES);
        check(*rec_len + QS_AUTH_MSG_MIN(rx->cfg.tag_len) == len);
        check(*fresh > before.last && rx->last == *fresh && rx->persisted >= rx->last);
        check(rx->persisted == before.persisted || rx->persisted == stored);
        *rec = src + QS_AUTH_HDR_BYTES; /* the copy is freed below */
    } else {
        check(why > QS_AUTH_R_NONE && why < QS_AUTH_R_COUNT);
        check(rx->last == before.last && rx->persisted == before.persisted && rx->accepted == before.accepted);
    }
    free(msg);
    *reason = why;
    return ok;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 16) return 0;
    if (!key_ready) {
        uint8_t k[16];
        for (int i = 0; i < 16; i++) k[i] = (uint8_t)(i * 17 + 3);
        check(qs_cmac_key_init(&key, k) == QS_OK);
        key_ready = 1;
    }
    uint64_t floor = 0;
    for (int i = 7; i >= 0; i--) floor = floor << 8 | data[i];
    const uint8_t flags = data[11];
    qs_auth_cfg cfg = {&key, data[10], (uint8_t)(4u + data[8] % 13u), (flags & 4) ? 0u : QS_AUTH_RESERVE_DEFAULT, store, NULL,
                       (uint8_t)((flags >> 3) & 1u)};
    const qs_auth_dir dir = (data[9] & 1) ? QS_AUTH_REPLY : QS_AUTH_REQUEST;
    store_fails = (flags & 2) != 0;
    stored = 0;
    qs_auth_rx rx;
    check(qs_auth_rx_init(&rx, &cfg, floor) == QS_OK);
    const uint8_t *body = data + 16;
    const size_t n = size - 16;
    const uint8_t *rec;
    size_t rec_len;
    uint64_t fresh;
    if (!(flags & 1)) {
        qs_auth_reason why;
        (void)open_checked(&rx, dir, body, n, &rec, &rec_len, &fresh, &why);
        (void)qs_auth_check_reply(&cfg, floor, body, n, &rec, &rec_len, &why);
        return 0;
    }
    /* seal, open, then a changed copy */
    const uint64_t f = floor + 1u + (uint64_t)(data[12] | data[13] << 8);
    if (f <= floor || f >= QS_AUTH_FRESH_LIMIT) return 0; /* seal refuses these (ERANGE) */
    const size_t cap = n + QS_AUTH_MSG_MIN(QS_AUTH_TAG_MAX);
    uint8_t *msg = malloc(cap);
    check(msg != NULL);
    size_t len = 0;
    check(qs_auth_seal(&cfg, dir, f, msg, cap, body, n, &len) == QS_OK);
    check(len == n + QS_AUTH_MSG_MIN(cfg.tag_len));
    qs_auth_reason why;
    if (dir == QS_AUTH_REPLY) check(qs_auth_check_reply(&cfg, f, msg, len, &rec, &rec_len, &why) == QS_OK);
    const qs_auth_rx fresh_rx = rx;
    const int ok = open_checked(&rx, dir, msg, len, &rec, &rec_len, &fresh, &why);
    /* refused only for the store (f is above the floor, which init also persisted) or, near
     * the limit, exhaustion */
    check(ok || why == (store_fails ? QS_AUTH_R_STORE : QS_AUTH_R_EXHAUSTED) || why == QS_AUTH_R_EXHAUSTED);
    if (ok) check(fresh == f && rec_len == n && memcmp(msg + QS_AUTH_HDR_BYTES, body, n) == 0);
    if (data[15]) {
        msg[data[14] % len] ^= data[15];
        qs_auth_rx again = fresh_rx; /* as if the original had not arrived */
        check(!open_checked(&again, dir, msg, len, &rec, &rec_len, &fresh, &why));
        if (dir == QS_AUTH_REPLY) check(qs_auth_check_reply(&cfg, f, msg, len, &rec, &rec_len, &why) != QS_OK);
    }
    free(msg);
    return 0;
}
