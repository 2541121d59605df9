/* SPDX-License-Identifier: MIT */
/* sim/bench/auth_cost.c - one call of qshade/auth.h inside measure(), for callgrind
 * (sim/bench/callgrind_auth.sh runs it under --toggle-collect=measure):
 *   auth_cost OP REC_LEN [TAG_LEN]
 * OP: open (a valid request), forged (the tag changed, the CRC fixed: the full MAC work),
 * forged2 (the same at a floor of 2^32 + 100, freshness floor + 1: the tag is tried twice,
 * qs_auth_open telling a stale message from a forgery), crc (a record byte changed: refused by
 * the CRC), seal. RFC 4493's key, node 5, freshness 1 after a floor of 0, reserve 1024 (the
 * store callback runs once, an empty function).
 * Prints the call's result; exit status 0 if it is the expected one. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/auth.h"
#include "qshade/crc.h"

static qs_err store_nop(void *user, uint64_t value)
{
    (void)user, (void)value;
    return QS_OK;
}

static qs_auth_cfg cfg;
static qs_auth_rx rx;
static uint8_t rec[4096], msg[4096 + 32], out[4096 + 32];

__attribute__((noinline, noipa)) static qs_err measure(int seal, size_t len, size_t rec_len, size_t *n)
{
    const uint8_t *rp;
    size_t rl;
    uint64_t f;
    qs_auth_reason why;
    if (seal)
        return qs_auth_seal(&cfg, QS_AUTH_REQUEST, 1, out, sizeof out, rec, rec_len, n);
    return qs_auth_open(&rx, QS_AUTH_REQUEST, msg, len, &rp, &rl, &f, &why);
}

int main(int argc, char **argv)
{
    static const uint8_t key[16] = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                                    0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};
    static qs_cmac_key k;
    if (argc < 3) {
        fprintf(stderr, "usage: auth_cost open|forged|forged2|crc|seal REC_LEN [TAG_LEN]\n");
        return 2;
    }
    size_t rec_len = strtoul(argv[2], NULL, 10), n = 0;
    unsigned tl = argc > 3 ? (unsigned)strtoul(argv[3], NULL, 10) : QS_AUTH_TAG_DEFAULT;
    if (rec_len > sizeof rec || qs_cmac_key_init(&k, key) != QS_OK)
        return 2;
    for (size_t i = 0; i < rec_len; i++)
        rec[i] = (uint8_t)(i * 7u + 1u);
    cfg.key = &k, cfg.node_id = 5, cfg.tag_len = (uint8_t)tl, cfg.reserve = QS_AUTH_RESERVE_DEFAULT;
    cfg.store = store_nop;
    const uint64_t floor = strcmp(argv[1], "forged2") ? 0u : (UINT64_C(1) << 32) + 100u;
    if (qs_auth_rx_init(&rx, &cfg, floor) != QS_OK ||
        qs_auth_seal(&cfg, QS_AUTH_REQUEST, floor + 1u, msg, sizeof msg, rec, rec_len, &n) != QS_OK)
        return 2;
    qs_err want = QS_OK;
    if (!strcmp(argv[1], "forged") || !strcmp(argv[1], "forged2")) {
        msg[n - 5] ^= 1u; /* the last tag byte */
        uint32_t c = qs_crc32(msg, n - 4);
        for (int i = 0; i < 4; i++)
            msg[n - 4 + i] = (uint8_t)(c >> (8 * i));
        want = QS_EAUTH;
    } else if (!strcmp(argv[1], "crc")) {
        msg[5] ^= 1u;
        want = QS_EPROTO;
    } else if (strcmp(argv[1], "open") && strcmp(argv[1], "seal")) {
        return 2;
    }
    size_t n2 = 0;
    qs_err e = measure(!strcmp(argv[1], "seal"), n, rec_len, &n2);
    printf("%s %zu-byte records, %u-byte tag, %zu-byte message: %s\n", argv[1], rec_len, tl, n,
           qs_err_name(e));
    return e == want ? 0 : 1;
}
