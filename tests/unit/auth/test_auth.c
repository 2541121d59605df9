/* SPDX-License-Identifier: MIT */
/* tests/unit/auth/test_auth.c - qshade/auth.h: authenticated messages (docs/protocol-auth.md).
 * The worked example of the doc byte for byte; seal/open round trips for every record length
 * 0..300 at every tag length 4..16; every single-bit flip refused (as CRC), and every flip with
 * the CRC recomputed (an attacker who fixes it) refused as AUTH or MALFORMED; wrong key, node
 * and direction; replays: the same message twice, an older one after newer ones, one recorded
 * before a restart after re-init from the stored floor, one recorded before the low 32 bits
 * wrapped after the wrap; every truncation; the store rule (called only when crossing the
 * persisted value, at most once per accepted message; a failure changes nothing); exhaustion
 * at 2^64 - 2^32; replies bound to their request's freshness; argument errors; and the whole
 * sealed message against an independent construction with OpenSSL 3's CMAC and a table CRC.
 *
 * AES work is counted by wrapping the block function cmac.c calls (the link option
 * -Wl,--wrap=qs_aes128_encrypt_slices, Makefile: TEST_LIBS_auth/test_auth): the tests check
 * the exact number of blocks per message and that no refusal before the tag spends any. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if defined(__has_include)
#if !__has_include(<openssl/evp.h>) || !__has_include(<openssl/core_names.h>)
#error "test_auth needs OpenSSL 3 headers: apt-get install libssl-dev (make deps does)"
#endif
#endif
#include <openssl/core_names.h>
#include <openssl/evp.h>
#include <openssl/params.h>

#include "qshade/auth.h"
#include "qshade/crc.h"
#include "qshade/proto.h" /* QS_PROTO_VERSION: the auth byte is version 2 with the auth bit */

#define TEST_RNG_SEED 0xa07c0002u
#include "test_rng.h"
#include "test_bytes.h"
#include "test_ossl.h"

#include "test_aes_count.h" /* g_aes_blocks: AES blocks spent (link-time wrap) */

/* ---- helpers ----------------------------------------------------------------------------- */


static size_t ceil16(size_t n) { return (n + 15u) / 16u; }

/* The stand-in for non-volatile memory: what store wrote, how often, and whether it fails. */
typedef struct {
    uint64_t value;
    unsigned calls;
    qs_err fail; /* QS_OK: the write succeeds */
} nv_mem;

static qs_err nv_store(void *user, uint64_t value)
{
    nv_mem *nv = (nv_mem *)user;
    nv->calls++;
    if (nv->fail != QS_OK)
        return nv->fail;
    nv->value = value;
    return QS_OK;
}

static const char *const KEY_HEX = "2b7e1516 28aed2a6 abf71588 09cf4f3c"; /* RFC 4493's */
static qs_cmac_key g_key, g_key2;
static uint8_t g_key_raw[16];

static int group_setup(void **state)
{
    (void)state;
    uint8_t other[16];
    if (hex(g_key_raw, 16, KEY_HEX) != 16)
        return -1;
    for (unsigned i = 0; i < 16; i++)
        other[i] = (uint8_t)(g_key_raw[i] ^ (i == 7 ? 1 : 0)); /* one bit apart */
    if (qs_cmac_key_init(&g_key, g_key_raw) != QS_OK || qs_cmac_key_init(&g_key2, other) != QS_OK)
        return -1;
    return 0;
}

static qs_auth_cfg make_cfg(const qs_cmac_key *k, uint8_t node, uint8_t tag_len, uint32_t reserve,
                            nv_mem *nv)
{
    qs_auth_cfg c;
    memset(&c, 0, sizeof c);
    c.key = k;
    c.node_id = node;
    c.tag_len = tag_len;
    c.reserve = reserve;
    c.store = nv_store;
    c.user = nv;
    return c;
}

/* seal that must succeed; returns the length */
static size_t seal_ok(const qs_auth_cfg *c, qs_auth_dir dir, uint64_t f, uint8_t *buf, size_t cap,
                      const uint8_t *rec, size_t rec_len)
{
    size_t n = 0;
    assert_int_equal(qs_auth_seal(c, dir, f, buf, cap, rec, rec_len, &n), QS_OK);
    assert_int_equal(n, rec_len + QS_AUTH_MSG_MIN(c->tag_len));
    return n;
}

/* open that must be refused with `why`; checks that only that counter moved and that the
 * outputs were left alone */
static void open_refused(qs_auth_rx *rx, qs_auth_dir dir, const uint8_t *m, size_t n,
                         qs_auth_reason want)
{
    qs_auth_rx before = *rx;
    const uint8_t *rp = (const uint8_t *)rx; /* sentinels */
    size_t rl = 12345;
    uint64_t f = 777;
    qs_auth_reason why = QS_AUTH_R_COUNT;
    qs_err e = qs_auth_open(rx, dir, m, n, &rp, &rl, &f, &why);
    assert_int_equal(why, want);
    qs_err want_e = want == QS_AUTH_R_AUTH || want == QS_AUTH_R_STALE ? QS_EAUTH : want == QS_AUTH_R_EXHAUSTED ? QS_ERANGE : QS_EPROTO;
    if (want != QS_AUTH_R_STORE)
        assert_int_equal(e, want_e);
    else
        assert_int_not_equal(e, QS_OK);
    assert_ptr_equal(rp, (const uint8_t *)rx);
    assert_int_equal(rl, 12345);
    assert_int_equal(f, 777);
    assert_true(rx->last == before.last);
    assert_true(rx->persisted == before.persisted);
    assert_int_equal(rx->accepted, before.accepted);
    assert_int_equal(rx->malformed, before.malformed + (want == QS_AUTH_R_MALFORMED));
    assert_int_equal(rx->crc, before.crc + (want == QS_AUTH_R_CRC));
    assert_int_equal(rx->bad_tag, before.bad_tag + (want == QS_AUTH_R_AUTH));
    assert_int_equal(rx->stale, before.stale + (want == QS_AUTH_R_STALE));
    assert_int_equal(rx->exhausted, before.exhausted + (want == QS_AUTH_R_EXHAUSTED));
    assert_int_equal(rx->store_failed, before.store_failed + (want == QS_AUTH_R_STORE));
}

/* open that must succeed with freshness want_f and the records of the message */
static void open_accepted(qs_auth_rx *rx, qs_auth_dir dir, const uint8_t *m, size_t n, uint64_t want_f)
{
    unsigned acc = rx->accepted;
    const uint8_t *rp = NULL;
    size_t rl = 0;
    uint64_t f = 0;
    qs_auth_reason why = QS_AUTH_R_COUNT;
    assert_int_equal(qs_auth_open(rx, dir, m, n, &rp, &rl, &f, &why), QS_OK);
    assert_int_equal(why, QS_AUTH_R_NONE);
    assert_ptr_equal(rp, m + QS_AUTH_HDR_BYTES);
    assert_int_equal(rl, n - QS_AUTH_MSG_MIN(rx->cfg.tag_len));
    assert_true(f == want_f);
    assert_true(rx->last == want_f);
    assert_true(rx->persisted >= rx->last);
    assert_int_equal(rx->accepted, acc + 1);
}

/* ---- constants and layout ---------------------------------------------------------------- */

static void test_constants(void **state)
{
    (void)state;
    assert_int_equal(QS_AUTH_VERSION_BYTE, QS_PROTO_VERSION | QS_AUTH_BIT);
    assert_int_equal(QS_AUTH_VERSION_BYTE, 0x82);
    assert_int_equal(QS_AUTH_TAG_MIN, QS_CMAC_TAG_MIN_BYTES);
    assert_int_equal(QS_AUTH_TAG_MAX, QS_CMAC_TAG_BYTES);
    assert_int_equal(QS_AUTH_HDR_BYTES, 1 + QS_AUTH_FRESH_BYTES);
    assert_int_equal(QS_AUTH_CRC_BYTES, QS_PROTO_CRC_BYTES);
    assert_int_equal(QS_AUTH_MSG_MIN(8), 17);
    assert_int_equal(QS_AUTH_OVERHEAD(8), 12);
    assert_true(QS_AUTH_FRESH_LIMIT == UINT64_MAX - UINT32_MAX);
    assert_int_equal(QS_AUTH_TAG_DEFAULT, 8);
    assert_int_equal(QS_AUTH_RESERVE_DEFAULT, 1024);
}

/* ---- the worked example of docs/protocol-auth.md ------------------------------------------- */

/* docs/protocol-auth.md, "Worked example": RFC 4493's key, node 5, tag 8 bytes, freshness
 * 0x0000000200000007; the request is one CLEAR record (r, g, b = 0x10, 0x20, 0x30), the reply
 * one ACK (first_seq 0, 1 record). Computed independently (Python's cryptography CMAC and
 * zlib's CRC-32) when the doc was written. */
static const char *const EX_REQ_REC = "03 00 03 10 20 30";
static const char *const EX_REQ_MSG = "82 07 00 00 00 03 00 03 10 20 30 3e 86 ab 3e 1e 33 04 a8 be 01 27 2d";
static const char *const EX_RSP_REC = "80 00 03 00 01 00";
static const char *const EX_RSP_MSG = "82 07 00 00 00 80 00 03 00 01 00 b4 78 94 b9 7c 6c 84 1b 64 8a 19 6d";
#define EX_FRESH UINT64_C(0x0000000200000007)

static void test_worked_example(void **state)
{
    (void)state;
    nv_mem nv = {0, 0, QS_OK};
    qs_auth_cfg c = make_cfg(&g_key, 5, 8, QS_AUTH_RESERVE_DEFAULT, &nv);
    uint8_t rec[16], want[64], buf[64];
    size_t rl = hex(rec, sizeof rec, EX_REQ_REC), wl = hex(want, sizeof want, EX_REQ_MSG);
    size_t n = seal_ok(&c, QS_AUTH_REQUEST, EX_FRESH, buf, sizeof buf, rec, rl);
    assert_int_equal(n, 23);
    assert_int_equal(wl, 23);
    assert_memory_equal(buf, want, n);

    /* the node, whose floor is the last request it accepted (0x0000000200000003, say),
     * rebuilds 0x0000000200000007 from 07 00 00 00 and accepts */
    qs_auth_rx rx;
    assert_int_equal(qs_auth_rx_init(&rx, &c, UINT64_C(0x0000000200000003)), QS_OK);
    open_accepted(&rx, QS_AUTH_REQUEST, buf, n, EX_FRESH);
    assert_int_equal(nv.calls, 1);
    assert_true(nv.value == EX_FRESH + 1024u);

    /* the reply: dir 1, the request's freshness */
    rl = hex(rec, sizeof rec, EX_RSP_REC);
    wl = hex(want, sizeof want, EX_RSP_MSG);
    n = seal_ok(&c, QS_AUTH_REPLY, EX_FRESH, buf, sizeof buf, rec, rl);
    assert_int_equal(wl, n);
    assert_memory_equal(buf, want, n);
    const uint8_t *rp = NULL;
    size_t got = 0;
    qs_auth_reason why;
    assert_int_equal(qs_auth_check_reply(&c, EX_FRESH, buf, n, &rp, &got, &why), QS_OK);
    assert_ptr_equal(rp, buf + 5);
    assert_int_equal(got, 6);
    assert_memory_equal(rp, rec, 6);
}

/* ---- round trips --------------------------------------------------------------------------- */

static void test_roundtrip(void **state)
{
    (void)state;
    rng_state = TEST_RNG_SEED;
    static uint8_t rec[300], buf[300 + 32], inplace[300 + 32];
    unsigned long cases = 0;
    for (unsigned tl = QS_AUTH_TAG_MIN; tl <= QS_AUTH_TAG_MAX; tl++) {
        nv_mem nv = {0, 0, QS_OK};
        qs_auth_cfg c = make_cfg(&g_key, (uint8_t)(tl * 9u), (uint8_t)tl, 64, &nv);
        qs_auth_rx rx;
        uint64_t f = rnd() >> 2; /* anywhere below the limit */
        assert_int_equal(qs_auth_rx_init(&rx, &c, f), QS_OK);
        for (size_t len = 0; len <= sizeof rec; len++) {
            fill_rand(rec, len);
            f += 1u + (rnd() & 3u); /* the sender may skip values */
            unsigned long b0 = g_aes_blocks;
            size_t n = seal_ok(&c, len & 1u ? QS_AUTH_REPLY : QS_AUTH_REQUEST, f, buf, sizeof buf,
                               len ? rec : NULL, len);
            assert_int_equal(g_aes_blocks - b0, ceil16(len + 15u)); /* MAC input: 10 + 5 + len */
            assert_memory_equal(buf + 5, rec, len);
            /* records built in place give the same message */
            for (size_t i = 0; i < len; i++)
                inplace[5 + i] = rec[i];
            size_t n2 = seal_ok(&c, len & 1u ? QS_AUTH_REPLY : QS_AUTH_REQUEST, f, inplace,
                                sizeof inplace, inplace + 5, len);
            assert_int_equal(n2, n);
            assert_memory_equal(inplace, buf, n);
            b0 = g_aes_blocks;
            open_accepted(&rx, len & 1u ? QS_AUTH_REPLY : QS_AUTH_REQUEST, buf, n, f);
            /* the stated bound: ceil((len + 6 - tag_len) / 16) blocks, within ceil((len + 14) / 16) + 1 */
            assert_int_equal(g_aes_blocks - b0, ceil16(n + 6u - tl));
            assert_true(g_aes_blocks - b0 <= ceil16(n + 14u) + 1u);
            cases++;
        }
        assert_int_equal(rx.accepted, sizeof rec + 1);
    }
    printf("roundtrip: %lu messages (records 0..300 bytes, tags 4..16): sealed, in place, opened\n", cases);
}

/* ---- tampering --------------------------------------------------------------------------- */

static void fix_crc(uint8_t *m, size_t n)
{
    uint32_t c = qs_crc32(m, n - 4);
    m[n - 4] = (uint8_t)c, m[n - 3] = (uint8_t)(c >> 8), m[n - 2] = (uint8_t)(c >> 16), m[n - 1] = (uint8_t)(c >> 24);
}

static void test_bit_flips(void **state)
{
    (void)state;
    rng_state = TEST_RNG_SEED + 1;
    static const size_t lens[] = {0, 1, 6, 27, 64, 255};
    static const uint8_t tls[] = {4, 8, 16};
    uint8_t rec[255], m[255 + 32];
    unsigned long flips = 0, fixed = 0;
    for (unsigned li = 0; li < sizeof lens / sizeof lens[0]; li++) {
        for (unsigned ti = 0; ti < sizeof tls; ti++) {
            nv_mem nv = {0, 0, QS_OK};
            qs_auth_cfg c = make_cfg(&g_key, 3, tls[ti], 16, &nv);
            qs_auth_rx rx;
            assert_int_equal(qs_auth_rx_init(&rx, &c, 1000), QS_OK);
            fill_rand(rec, lens[li]);
            size_t n = seal_ok(&c, QS_AUTH_REQUEST, 1001, m, sizeof m, rec, lens[li]);
            for (size_t bit = 0; bit < n * 8u; bit++) {
                m[bit / 8] ^= (uint8_t)(1u << (bit % 8));
                unsigned long b0 = g_aes_blocks;
                open_refused(&rx, QS_AUTH_REQUEST, m, n, QS_AUTH_R_CRC); /* CRC-32: every 1-bit error */
                assert_int_equal(g_aes_blocks, b0);                          /* no AES work */
                if (bit < (n - 4) * 8u) {
                    /* an attacker who fixes the CRC: the version byte is MALFORMED, anything
                     * else (fresh_lo, records, tag) fails the tag */
                    uint8_t keep[4];
                    memcpy(keep, m + n - 4, 4);
                    fix_crc(m, n);
                    open_refused(&rx, QS_AUTH_REQUEST, m, n, bit < 8 ? QS_AUTH_R_MALFORMED : QS_AUTH_R_AUTH);
                    memcpy(m + n - 4, keep, 4);
                    fixed++;
                }
                m[bit / 8] ^= (uint8_t)(1u << (bit % 8));
                flips++;
            }
            assert_int_equal(nv.calls, 0); /* nothing refused reached the store */
            open_accepted(&rx, QS_AUTH_REQUEST, m, n, 1001); /* the original still passes */
        }
    }
    printf("bit flips: %lu refused by the CRC, %lu with the CRC fixed refused by version or tag\n",
           flips, fixed);
}

static void test_wrong_key_node_dir(void **state)
{
    (void)state;
    nv_mem nv = {0, 0, QS_OK};
    qs_auth_cfg c = make_cfg(&g_key, 5, 8, 16, &nv);
    qs_auth_cfg other_key = c, other_node = c;
    other_key.key = &g_key2;
    other_node.node_id = 6;
    uint8_t rec[40], m[64];
    fill_rand(rec, sizeof rec);
    qs_auth_rx rx;
    assert_int_equal(qs_auth_rx_init(&rx, &c, 0), QS_OK);
    size_t n = seal_ok(&other_key, QS_AUTH_REQUEST, 1, m, sizeof m, rec, sizeof rec);
    open_refused(&rx, QS_AUTH_REQUEST, m, n, QS_AUTH_R_AUTH);
    n = seal_ok(&other_node, QS_AUTH_REQUEST, 1, m, sizeof m, rec, sizeof rec);
    open_refused(&rx, QS_AUTH_REQUEST, m, n, QS_AUTH_R_AUTH);
    /* a reply offered as a request, and a request opened as a reply */
    n = seal_ok(&c, QS_AUTH_REPLY, 1, m, sizeof m, rec, sizeof rec);
    open_refused(&rx, QS_AUTH_REQUEST, m, n, QS_AUTH_R_AUTH);
    n = seal_ok(&c, QS_AUTH_REQUEST, 1, m, sizeof m, rec, sizeof rec);
    open_refused(&rx, QS_AUTH_REPLY, m, n, QS_AUTH_R_AUTH);
    const uint8_t *rp;
    size_t rl;
    qs_auth_reason why;
    assert_int_equal(qs_auth_check_reply(&c, 1, m, n, &rp, &rl, &why), QS_EAUTH);
    assert_int_equal(why, QS_AUTH_R_AUTH);
    /* another tag length: the tag and the records are cut elsewhere */
    qs_auth_cfg short_tag = c;
    short_tag.tag_len = 4;
    n = seal_ok(&short_tag, QS_AUTH_REQUEST, 1, m, sizeof m, rec, sizeof rec);
    open_refused(&rx, QS_AUTH_REQUEST, m, n, QS_AUTH_R_AUTH);
    /* the right one passes, after all those refusals */
    n = seal_ok(&c, QS_AUTH_REQUEST, 1, m, sizeof m, rec, sizeof rec);
    open_accepted(&rx, QS_AUTH_REQUEST, m, n, 1);
    assert_int_equal(rx.bad_tag, 5);
    assert_int_equal(nv.calls, 1);
}

/* ---- replay ------------------------------------------------------------------------------ */

static void test_replay(void **state)
{
    (void)state;
    nv_mem nv = {0, 0, QS_OK};
    qs_auth_cfg c = make_cfg(&g_key, 5, 8, 8, &nv);
    qs_auth_rx rx;
    assert_int_equal(qs_auth_rx_init(&rx, &c, 0), QS_OK);
    static uint8_t m[40][32];
    size_t n[40];
    const uint8_t rec[6] = {0x03, 0, 3, 1, 2, 3};
    for (unsigned i = 0; i < 40; i++)
        n[i] = seal_ok(&c, QS_AUTH_REQUEST, 1u + i, m[i], sizeof m[i], rec, sizeof rec);
    /* the same message twice */
    open_accepted(&rx, QS_AUTH_REQUEST, m[0], n[0], 1);
    open_refused(&rx, QS_AUTH_REQUEST, m[0], n[0], QS_AUTH_R_STALE);
    /* newer ones (with gaps: 1 -> 5 -> 9 ..), then every older one */
    for (unsigned i = 4; i < 40; i += 4)
        open_accepted(&rx, QS_AUTH_REQUEST, m[i], n[i], 1u + i);
    assert_true(qs_auth_floor(&rx) == 37);
    open_accepted(&rx, QS_AUTH_REQUEST, m[39], n[39], 40);
    /* every older one, also those skipped (2, 3, .., 38, 39): refused */
    for (unsigned i = 0; i < 40; i++)
        open_refused(&rx, QS_AUTH_REQUEST, m[i], n[i], QS_AUTH_R_STALE);
    assert_true(qs_auth_floor(&rx) == 40);
    assert_int_equal(rx.stale, 41);
    assert_int_equal(rx.bad_tag, 0);
}

static void test_replay_after_restart(void **state)
{
    (void)state;
    static const uint32_t reserves[] = {0, 1, 7, 1024};
    static uint8_t m[100][32];
    size_t n[100];
    const uint8_t rec[6] = {0x23, 0, 2, 9, 0, 0};
    for (unsigned ri = 0; ri < sizeof reserves / sizeof reserves[0]; ri++) {
        nv_mem nv = {0, 0, QS_OK};
        qs_auth_cfg c = make_cfg(&g_key, 9, 8, reserves[ri], &nv);
        qs_auth_rx rx;
        assert_int_equal(qs_auth_rx_init(&rx, &c, 0), QS_OK);
        for (unsigned i = 0; i < 100; i++) {
            n[i] = seal_ok(&c, QS_AUTH_REQUEST, 1u + i, m[i], sizeof m[i], rec, sizeof rec);
            open_accepted(&rx, QS_AUTH_REQUEST, m[i], n[i], 1u + i);
            assert_true(nv.value == rx.persisted);
        }
        /* power cut: all that survives is nv.value; the node starts again from it */
        qs_auth_rx again;
        assert_int_equal(qs_auth_rx_init(&again, &c, nv.value), QS_OK);
        assert_true(nv.value >= 100u);
        for (unsigned i = 0; i < 100; i++)
            open_refused(&again, QS_AUTH_REQUEST, m[i], n[i], QS_AUTH_R_STALE);
        /* the sender learns the floor (here: directly) and continues above it */
        uint64_t f = qs_auth_floor(&again) + 1u;
        uint8_t fresh[32];
        unsigned calls = nv.calls;
        size_t fl = seal_ok(&c, QS_AUTH_REQUEST, f, fresh, sizeof fresh, rec, sizeof rec);
        open_accepted(&again, QS_AUTH_REQUEST, fresh, fl, f);
        assert_int_equal(nv.calls, calls + 1); /* the first value above the floor is stored */
        assert_true(nv.value == f + reserves[ri]);
        /* at most `reserve` values were skipped by the restart */
        assert_true(f - 1u - 100u <= reserves[ri]);
    }
}

static void test_replay_after_wrap(void **state)
{
    (void)state;
    nv_mem nv = {0, 0, QS_OK};
    qs_auth_cfg c = make_cfg(&g_key, 5, 8, 1024, &nv);
    qs_auth_rx rx;
    assert_int_equal(qs_auth_rx_init(&rx, &c, 0), QS_OK);
    const uint8_t rec[3] = {0x21, 0, 0};
    static const uint64_t seq[] = {5, UINT64_C(0xFFFFFFFD), UINT64_C(0xFFFFFFFE), UINT64_C(0xFFFFFFFF),
                                   UINT64_C(0x100000000), UINT64_C(0x100000001), UINT64_C(0x100000007)};
    enum { N = sizeof seq / sizeof seq[0] };
    static uint8_t m[N][32];
    size_t n[N];
    for (unsigned i = 0; i < N; i++)
        n[i] = seal_ok(&c, QS_AUTH_REQUEST, seq[i], m[i], sizeof m[i], rec, sizeof rec);
    open_accepted(&rx, QS_AUTH_REQUEST, m[0], n[0], 5);
    /* drive last to 2^32 - 3 (a jump ahead: stored), then cross 2^32 one by one */
    unsigned calls = nv.calls;
    open_accepted(&rx, QS_AUTH_REQUEST, m[1], n[1], seq[1]);
    assert_int_equal(nv.calls, calls + 1);
    assert_true(nv.value == seq[1] + 1024u);
    open_accepted(&rx, QS_AUTH_REQUEST, m[2], n[2], seq[2]);
    open_accepted(&rx, QS_AUTH_REQUEST, m[3], n[3], seq[3]);
    /* fresh_lo 00 00 00 00 after ff ff ff ff: rebuilt to 2^32 */
    open_accepted(&rx, QS_AUTH_REQUEST, m[4], n[4], seq[4]);
    open_accepted(&rx, QS_AUTH_REQUEST, m[5], n[5], seq[5]);
    assert_int_equal(nv.calls, calls + 1); /* all within the reserve */
    /* every message recorded before the wrap (and the last accepted one) is refused: each is
     * rebuilt into the next period, where its tag fails, and verifies 2^32 lower: STALE */
    for (unsigned i = 0; i <= 5; i++)
        open_refused(&rx, QS_AUTH_REQUEST, m[i], n[i], QS_AUTH_R_STALE);
    /* life goes on */
    open_accepted(&rx, QS_AUTH_REQUEST, m[6], n[6], seq[6]);
    assert_true(qs_auth_floor(&rx) == UINT64_C(0x100000007));
    /* the same after a restart at the stored value, which lies past the wrap */
    qs_auth_rx again;
    assert_int_equal(qs_auth_rx_init(&again, &c, nv.value), QS_OK);
    /* (5 lies more than 2^32 below the stored floor 2^32 + 1021: indistinguishable from a
     * forgery, and refused as one) */
    for (unsigned i = 0; i < N; i++)
        open_refused(&again, QS_AUTH_REQUEST, m[i], n[i], i == 0 ? QS_AUTH_R_AUTH : QS_AUTH_R_STALE);
}

/* ---- stale versus forged, and refusals ------------------------------------------------------ */

static void test_stale_or_forged(void **state)
{
    (void)state;
    nv_mem nv = {0, 0, QS_OK};
    qs_auth_cfg c = make_cfg(&g_key, 5, 8, 1024, &nv);
    const uint8_t rec[6] = {0x03, 0, 3, 1, 2, 3};
    uint8_t m[32];
    size_t n;
    qs_auth_rx rx;
    /* floor 2^33 + 10: values down to 2^32 - 1 below the floor are recognised as stale; one
     * 2^32 below is rebuilt two periods up and is indistinguishable from a forgery */
    const uint64_t fl = (UINT64_C(1) << 33) + 10u;
    assert_int_equal(qs_auth_rx_init(&rx, &c, fl), QS_OK);
    n = seal_ok(&c, QS_AUTH_REQUEST, fl, m, sizeof m, rec, sizeof rec); /* = the floor */
    open_refused(&rx, QS_AUTH_REQUEST, m, n, QS_AUTH_R_STALE);
    n = seal_ok(&c, QS_AUTH_REQUEST, fl - 0xFFFFFFFFu, m, sizeof m, rec, sizeof rec); /* 2^32 - 1 below */
    open_refused(&rx, QS_AUTH_REQUEST, m, n, QS_AUTH_R_STALE);
    n = seal_ok(&c, QS_AUTH_REQUEST, fl - (UINT64_C(1) << 32), m, sizeof m, rec, sizeof rec);
    open_refused(&rx, QS_AUTH_REQUEST, m, n, QS_AUTH_R_AUTH); /* 2^32 below: two periods back */
    n = seal_ok(&c, QS_AUTH_REQUEST, fl + (UINT64_C(1) << 32) + 1u, m, sizeof m, rec, sizeof rec);
    open_refused(&rx, QS_AUTH_REQUEST, m, n, QS_AUTH_R_AUTH); /* too far ahead */
    /* a forgery at every position of the tag: AUTH, never STALE, and two tag computations */
    n = seal_ok(&c, QS_AUTH_REQUEST, fl - 3u, m, sizeof m, rec, sizeof rec);
    for (size_t i = n - 4 - 8; i < n - 4; i++) {
        m[i] ^= 0x10;
        fix_crc(m, n);
        unsigned long b0 = g_aes_blocks;
        open_refused(&rx, QS_AUTH_REQUEST, m, n, QS_AUTH_R_AUTH);
        unsigned long per_mac = (unsigned long)((QS_AUTH_MAC_HDR_BYTES + n - 4 - 8 + 15) / 16);
        assert_int_equal(g_aes_blocks - b0, 2 * per_mac);
        m[i] ^= 0x10;
    }
    fix_crc(m, n);
    open_refused(&rx, QS_AUTH_REQUEST, m, n, QS_AUTH_R_STALE);
    assert_int_equal(rx.stale, 3);
    assert_int_equal(rx.bad_tag, 10);
    /* no_stale_check: the same stale message is AUTH, with one tag computation */
    qs_auth_cfg one = c;
    one.no_stale_check = 1;
    assert_int_equal(qs_auth_rx_init(&rx, &one, fl), QS_OK);
    n = seal_ok(&c, QS_AUTH_REQUEST, fl - 3u, m, sizeof m, rec, sizeof rec);
    unsigned long b1 = g_aes_blocks;
    open_refused(&rx, QS_AUTH_REQUEST, m, n, QS_AUTH_R_AUTH);
    assert_int_equal(g_aes_blocks - b1, (QS_AUTH_MAC_HDR_BYTES + n - 4 - 8 + 15) / 16);
    n = seal_ok(&c, QS_AUTH_REQUEST, fl + 1u, m, sizeof m, rec, sizeof rec);
    open_accepted(&rx, QS_AUTH_REQUEST, m, n, fl + 1u);
    /* a floor below 2^32: no second try is possible for a value rebuilt below 2^32 */
    assert_int_equal(qs_auth_rx_init(&rx, &c, 100), QS_OK);
    n = seal_ok(&c, QS_AUTH_REQUEST, 200, m, sizeof m, rec, sizeof rec);
    m[n - 5] ^= 1;
    fix_crc(m, n);
    unsigned long b0 = g_aes_blocks;
    open_refused(&rx, QS_AUTH_REQUEST, m, n, QS_AUTH_R_AUTH);
    assert_int_equal(g_aes_blocks - b0, (QS_AUTH_MAC_HDR_BYTES + n - 4 - 8 + 15) / 16);
}

static void test_refusal(void **state)
{
    (void)state;
    nv_mem nv = {0, 0, QS_OK};
    const uint8_t tls[] = {4, 7, 8, 16};
    for (unsigned ti = 0; ti < sizeof tls; ti++) {
        qs_auth_cfg c = make_cfg(&g_key, 5, tls[ti], 16, &nv);
        const uint8_t rec[6] = {0x03, 0, 3, 1, 2, 3}, err_rec[10] = {0x81, 0, 7, 0, 0xFF, 0xFF, 0, 8, 27, 0};
        uint8_t req[64], req2[64], ref[64];
        size_t rn = seal_ok(&c, QS_AUTH_REQUEST, 77, req, sizeof req, rec, sizeof rec);
        size_t rn2 = seal_ok(&c, QS_AUTH_REQUEST, 78, req2, sizeof req2, rec, sizeof rec);
        uint64_t b = qs_auth_refusal_fresh(req, rn, tls[ti]);
        assert_true(b < QS_AUTH_FRESH_LIMIT);
        assert_true(b != qs_auth_refusal_fresh(req2, rn2, tls[ti]));
        /* the binding is the tag's first bytes */
        uint64_t want = 0;
        for (unsigned k = 0; k < (tls[ti] >= 8 ? 8u : 4u); k++)
            want |= (uint64_t)req[rn - 4 - tls[ti] + k] << (8 * k);
        assert_true(b == (want & UINT64_C(0x7FFFFFFFFFFFFFFF)));
        size_t fn = seal_ok(&c, QS_AUTH_REFUSAL, b, ref, sizeof ref, err_rec, sizeof err_rec);
        const uint8_t *rp;
        size_t rl;
        qs_auth_reason why;
        assert_int_equal(qs_auth_check_refusal(&c, req, rn, ref, fn, &rp, &rl, &why), QS_OK);
        assert_int_equal(rl, sizeof err_rec);
        assert_memory_equal(rp, err_rec, sizeof err_rec);
        /* not an answer to another message, nor a reply, nor openable as a request */
        assert_int_equal(qs_auth_check_refusal(&c, req2, rn2, ref, fn, &rp, &rl, &why), QS_EAUTH);
        assert_int_equal(why, QS_AUTH_R_AUTH);
        assert_int_equal(qs_auth_check_reply(&c, b, ref, fn, &rp, &rl, &why), QS_EAUTH);
        assert_int_equal(qs_auth_check_reply(&c, 77, ref, fn, &rp, &rl, &why), QS_EAUTH);
        qs_auth_rx rx;
        assert_int_equal(qs_auth_rx_init(&rx, &c, 0), QS_OK);
        open_refused(&rx, QS_AUTH_REQUEST, ref, fn, QS_AUTH_R_AUTH);
        open_refused(&rx, QS_AUTH_REPLY, ref, fn, QS_AUTH_R_AUTH);
        /* open does not take the refusal direction; a request too short is EINVAL */
        assert_int_equal(qs_auth_open(&rx, QS_AUTH_REFUSAL, ref, fn, &rp, &rl, NULL, &why), QS_EINVAL);
        assert_int_equal(qs_auth_check_refusal(&c, req, QS_AUTH_MSG_MIN(tls[ti]) - 1u, ref, fn, &rp, &rl, &why),
                         QS_EINVAL);
        assert_int_equal(qs_auth_check_refusal(&c, NULL, rn, ref, fn, &rp, &rl, &why), QS_EINVAL);
        /* a changed refusal */
        ref[QS_AUTH_HDR_BYTES + 8] ^= 1;
        fix_crc(ref, fn);
        assert_int_equal(qs_auth_check_refusal(&c, req, rn, ref, fn, &rp, &rl, &why), QS_EAUTH);
        ref[QS_AUTH_HDR_BYTES + 8] ^= 1;
        assert_int_equal(qs_auth_check_refusal(&c, req, rn, ref, fn, &rp, &rl, &why), QS_EPROTO);
        assert_int_equal(why, QS_AUTH_R_CRC);
    }
    assert_true(qs_auth_refusal_fresh(NULL, 40, 8) == 0);
    uint8_t z[20] = {0};
    assert_true(qs_auth_refusal_fresh(z, 16, 8) == 0); /* shorter than 5 + 8 + 4 */
    assert_true(qs_auth_refusal_fresh(z, 20, 3) == 0);
    assert_true(qs_auth_refusal_fresh(z, 20, 17) == 0);
}

/* ---- truncation -------------------------------------------------------------------------- */

static void test_truncated(void **state)
{
    (void)state;
    rng_state = TEST_RNG_SEED + 2;
    uint8_t rec[100], m[140];
    unsigned long cuts = 0;
    for (unsigned tl = QS_AUTH_TAG_MIN; tl <= QS_AUTH_TAG_MAX; tl += 4) {
        nv_mem nv = {0, 0, QS_OK};
        qs_auth_cfg c = make_cfg(&g_key, 1, (uint8_t)tl, 16, &nv);
        qs_auth_rx rx;
        assert_int_equal(qs_auth_rx_init(&rx, &c, 0), QS_OK);
        fill_rand(rec, sizeof rec);
        size_t n = seal_ok(&c, QS_AUTH_REQUEST, 1, m, sizeof m, rec, sizeof rec);
        for (size_t len = 0; len < n; len++) {
            /* a prefix in a heap block of exactly its length: ASan sees any read past it */
            uint8_t *p = len ? malloc(len) : NULL;
            if (len)
                memcpy(p, m, len);
            unsigned long b0 = g_aes_blocks;
            open_refused(&rx, QS_AUTH_REQUEST, p, len, len < QS_AUTH_MSG_MIN(tl) ? QS_AUTH_R_MALFORMED : QS_AUTH_R_CRC);
            assert_int_equal(g_aes_blocks, b0); /* the MAC never ran */
            const uint8_t *rp;
            size_t rl;
            qs_auth_reason why;
            assert_int_equal(qs_auth_check_reply(&c, 1, p, len, &rp, &rl, &why), QS_EPROTO);
            assert_true(why == QS_AUTH_R_MALFORMED || why == QS_AUTH_R_CRC);
            assert_int_equal(g_aes_blocks, b0);
            free(p);
            cuts++;
        }
        assert_int_equal(nv.calls, 0);
        open_accepted(&rx, QS_AUTH_REQUEST, m, n, 1);
    }
    /* the smallest message: no records */
    nv_mem nv = {0, 0, QS_OK};
    qs_auth_cfg c = make_cfg(&g_key, 1, 8, 16, &nv);
    qs_auth_rx rx;
    assert_int_equal(qs_auth_rx_init(&rx, &c, 0), QS_OK);
    size_t n = seal_ok(&c, QS_AUTH_REQUEST, 1, m, sizeof m, NULL, 0);
    assert_int_equal(n, 17);
    open_accepted(&rx, QS_AUTH_REQUEST, m, n, 1);
    /* a wrong version byte behind a right CRC: MALFORMED, still no AES work */
    m[0] = 0x02;
    fix_crc(m, n);
    unsigned long b0 = g_aes_blocks;
    open_refused(&rx, QS_AUTH_REQUEST, m, n, QS_AUTH_R_MALFORMED);
    assert_int_equal(g_aes_blocks, b0);
    printf("truncated: %lu prefixes refused as MALFORMED or CRC without AES work\n", cuts);
}

/* ---- persistence ------------------------------------------------------------------------- */

static void test_store(void **state)
{
    (void)state;
    nv_mem nv = {0, 0, QS_OK};
    qs_auth_cfg c = make_cfg(&g_key, 5, 8, 4, &nv);
    qs_auth_rx rx;
    assert_int_equal(qs_auth_rx_init(&rx, &c, 10), QS_OK);
    assert_int_equal(nv.calls, 0); /* init writes nothing */
    const uint8_t rec[3] = {0x21, 0, 0};
    uint8_t m[32];
    size_t n;
    /* expected store calls as freshness goes 11, 12, ..: at 11 (> persisted 10) -> 15; 16 -> 20 .. */
    for (uint64_t f = 11; f <= 40; f++) {
        unsigned calls = nv.calls;
        uint64_t persisted = rx.persisted;
        n = seal_ok(&c, QS_AUTH_REQUEST, f, m, sizeof m, rec, sizeof rec);
        open_accepted(&rx, QS_AUTH_REQUEST, m, n, f);
        assert_int_equal(nv.calls, calls + (f > persisted)); /* only when crossing, at most once */
        if (f > persisted)
            assert_true(nv.value == f + 4u && rx.persisted == f + 4u);
        else
            assert_true(rx.persisted == persisted);
    }
    /* 11, 16, 21, 26, 31, 36; 40 (= persisted) needed none */
    assert_int_equal(nv.calls, 6);
    assert_true(rx.last == 40 && rx.persisted == 40);
    n = seal_ok(&c, QS_AUTH_REQUEST, 41, m, sizeof m, rec, sizeof rec);
    open_accepted(&rx, QS_AUTH_REQUEST, m, n, 41); /* stores 45 */
    assert_true(nv.value == 45);

    /* a failing store: refused as STORE with the callback's error, nothing accepted */
    nv.fail = QS_EIO;
    unsigned calls = nv.calls;
    uint64_t big = 1000;
    n = seal_ok(&c, QS_AUTH_REQUEST, big, m, sizeof m, rec, sizeof rec);
    const uint8_t *rp = NULL;
    size_t rl = 0;
    uint64_t f = 0;
    qs_auth_reason why;
    qs_auth_rx before = rx;
    assert_int_equal(qs_auth_open(&rx, QS_AUTH_REQUEST, m, n, &rp, &rl, &f, &why), QS_EIO);
    assert_int_equal(why, QS_AUTH_R_STORE);
    assert_int_equal(nv.calls, calls + 1);
    assert_true(rx.last == before.last && rx.persisted == before.persisted);
    assert_int_equal(rx.store_failed, 1);
    assert_int_equal(rx.accepted, before.accepted);
    assert_null(rp);
    /* the helper agrees (and the store is tried again, failing again) */
    open_refused(&rx, QS_AUTH_REQUEST, m, n, QS_AUTH_R_STORE);
    /* a message within the reserve needs no store: accepted even while the store fails */
    uint8_t m2[32];
    size_t n2 = seal_ok(&c, QS_AUTH_REQUEST, 44, m2, sizeof m2, rec, sizeof rec);
    calls = nv.calls;
    open_accepted(&rx, QS_AUTH_REQUEST, m2, n2, 44);
    assert_int_equal(nv.calls, calls);
    /* once the store works again the same message is accepted (it was not consumed) */
    nv.fail = QS_OK;
    open_accepted(&rx, QS_AUTH_REQUEST, m, n, big);
    assert_true(nv.value == big + 4u);
    /* a forgery above persisted never reaches the store */
    calls = nv.calls;
    n = seal_ok(&c, QS_AUTH_REQUEST, 5000, m, sizeof m, rec, sizeof rec);
    m[7] ^= 1;
    fix_crc(m, n);
    open_refused(&rx, QS_AUTH_REQUEST, m, n, QS_AUTH_R_AUTH);
    assert_int_equal(nv.calls, calls);
    /* reserve 0: every accepted message is stored */
    qs_auth_cfg c0 = make_cfg(&g_key, 5, 8, 0, &nv);
    assert_int_equal(qs_auth_rx_init(&rx, &c0, 0), QS_OK);
    calls = nv.calls;
    for (uint64_t g = 1; g <= 5; g++) {
        n = seal_ok(&c0, QS_AUTH_REQUEST, g * 3u, m, sizeof m, rec, sizeof rec);
        open_accepted(&rx, QS_AUTH_REQUEST, m, n, g * 3u);
        assert_true(nv.value == g * 3u);
    }
    assert_int_equal(nv.calls, calls + 5);
}

/* ---- exhaustion -------------------------------------------------------------------------- */

static void test_exhaustion(void **state)
{
    (void)state;
    const uint64_t L = QS_AUTH_FRESH_LIMIT;
    nv_mem nv = {0, 0, QS_OK};
    qs_auth_cfg c = make_cfg(&g_key, 5, 8, UINT32_MAX, &nv);
    const uint8_t rec[3] = {0x21, 0, 0};
    uint8_t m[32];
    size_t n = 99;
    /* seal: the last usable value, then the limit and beyond */
    n = seal_ok(&c, QS_AUTH_REQUEST, L - 1u, m, sizeof m, rec, sizeof rec);
    size_t keep = n;
    assert_int_equal(qs_auth_seal(&c, QS_AUTH_REQUEST, L, m, sizeof m, rec, sizeof rec, &n), QS_ERANGE);
    assert_int_equal(qs_auth_seal(&c, QS_AUTH_REQUEST, UINT64_MAX, m, sizeof m, rec, sizeof rec, &n), QS_ERANGE);
    assert_int_equal(n, keep);
    /* a node near the end accepts up to L - 1 (the store of L - 1 + 2^32 - 1 does not wrap) */
    qs_auth_rx rx;
    assert_int_equal(qs_auth_rx_init(&rx, &c, L - 3u), QS_OK);
    uint8_t m2[32];
    size_t n2 = seal_ok(&c, QS_AUTH_REQUEST, L - 2u, m2, sizeof m2, rec, sizeof rec);
    open_accepted(&rx, QS_AUTH_REQUEST, m2, n2, L - 2u);
    assert_true(nv.value == L - 2u + UINT32_MAX);
    open_accepted(&rx, QS_AUTH_REQUEST, m, keep, L - 1u);
    /* now every low half rebuilds to L or above: EXHAUSTED, without AES work */
    uint8_t m3[32];
    size_t n3 = seal_ok(&c, QS_AUTH_REQUEST, 0, m3, sizeof m3, rec, sizeof rec); /* lo 0 */
    unsigned long b0 = g_aes_blocks;
    open_refused(&rx, QS_AUTH_REQUEST, m, keep, QS_AUTH_R_EXHAUSTED);  /* lo 0xFFFFFFFF */
    open_refused(&rx, QS_AUTH_REQUEST, m2, n2, QS_AUTH_R_EXHAUSTED);   /* lo 0xFFFFFFFE */
    open_refused(&rx, QS_AUTH_REQUEST, m3, n3, QS_AUTH_R_EXHAUSTED);
    assert_int_equal(g_aes_blocks, b0);
    assert_int_equal(rx.exhausted, 3);
    /* a floor at or past the limit (a stored value may lie up to 2^32 - 1 above it) */
    static const uint64_t floors[] = {L, L + 5u, UINT64_MAX - 1u, UINT64_MAX};
    for (unsigned i = 0; i < sizeof floors / sizeof floors[0]; i++) {
        assert_int_equal(qs_auth_rx_init(&rx, &c, floors[i]), QS_OK);
        open_refused(&rx, QS_AUTH_REQUEST, m3, n3, QS_AUTH_R_EXHAUSTED);
        open_refused(&rx, QS_AUTH_REQUEST, m, keep, QS_AUTH_R_EXHAUSTED);
        assert_true(qs_auth_floor(&rx) == floors[i]);
    }
    /* the last period below the limit still works: floor L - 2^32 + 5, lo 7 -> L - 2^32 + 7 */
    assert_int_equal(qs_auth_rx_init(&rx, &c, L - UINT64_C(0x100000000) + 5u), QS_OK);
    n = seal_ok(&c, QS_AUTH_REQUEST, L - UINT64_C(0x100000000) + 7u, m, sizeof m, rec, sizeof rec);
    open_accepted(&rx, QS_AUTH_REQUEST, m, n, L - UINT64_C(0x100000000) + 7u);
    /* a reply to a request that cannot exist */
    const uint8_t *rp;
    size_t rl;
    qs_auth_reason why;
    assert_int_equal(qs_auth_check_reply(&c, L, m, n, &rp, &rl, &why), QS_ERANGE);
    assert_int_equal(why, QS_AUTH_R_EXHAUSTED);
}

/* ---- replies ----------------------------------------------------------------------------- */

static void test_reply_binding(void **state)
{
    (void)state;
    qs_auth_cfg c = make_cfg(&g_key, 5, 8, 0, NULL);
    c.store = NULL; /* a client needs none */
    const uint8_t ack[6] = {0x80, 7, 3, 0, 1, 0};
    uint8_t m[32];
    const uint64_t f = UINT64_C(0x123456789a);
    size_t n = seal_ok(&c, QS_AUTH_REPLY, f, m, sizeof m, ack, sizeof ack);
    const uint8_t *rp = NULL;
    size_t rl = 0;
    qs_auth_reason why = QS_AUTH_R_COUNT;
    assert_int_equal(qs_auth_check_reply(&c, f, m, n, &rp, &rl, &why), QS_OK);
    assert_int_equal(why, QS_AUTH_R_NONE);
    assert_ptr_equal(rp, m + 5);
    assert_int_equal(rl, 6);
    assert_int_equal(qs_auth_check_reply(&c, f, m, n, &rp, &rl, NULL), QS_OK); /* reason optional */
    /* another request's freshness: f + 1 differs in fresh_lo (refused without AES work), f +
     * 2^32 only in the high half (the tag refuses it) */
    rp = NULL, rl = 99;
    unsigned long b0 = g_aes_blocks;
    assert_int_equal(qs_auth_check_reply(&c, f + 1u, m, n, &rp, &rl, &why), QS_EAUTH);
    assert_int_equal(why, QS_AUTH_R_AUTH);
    assert_int_equal(g_aes_blocks, b0);
    assert_int_equal(qs_auth_check_reply(&c, f - 1u, m, n, &rp, &rl, &why), QS_EAUTH);
    assert_int_equal(qs_auth_check_reply(&c, f - 1u, m, n, &rp, &rl, NULL), QS_EAUTH);
    assert_int_equal(qs_auth_check_reply(&c, f + UINT64_C(0x100000000), m, n, &rp, &rl, &why), QS_EAUTH);
    assert_int_equal(why, QS_AUTH_R_AUTH);
    assert_int_equal(g_aes_blocks - b0, ceil16(n + 6u - 8u));
    assert_null(rp);
    assert_int_equal(rl, 99);
    /* another key, another node */
    qs_auth_cfg k2 = c, n2 = c;
    k2.key = &g_key2;
    n2.node_id = 4;
    assert_int_equal(qs_auth_check_reply(&k2, f, m, n, &rp, &rl, &why), QS_EAUTH);
    assert_int_equal(qs_auth_check_reply(&n2, f, m, n, &rp, &rl, &why), QS_EAUTH);
    /* a tampered reply with a fixed CRC */
    m[6] ^= 0x40;
    fix_crc(m, n);
    assert_int_equal(qs_auth_check_reply(&c, f, m, n, &rp, &rl, &why), QS_EAUTH);
    m[6] ^= 0x40;
    fix_crc(m, n);
    assert_int_equal(qs_auth_check_reply(&c, f, m, n, &rp, &rl, &why), QS_OK);
    /* the node's side: a reply cannot be opened as a request (dir) even at the right value */
    nv_mem nv = {0, 0, QS_OK};
    qs_auth_cfg node = make_cfg(&g_key, 5, 8, 0, &nv);
    qs_auth_rx rx;
    assert_int_equal(qs_auth_rx_init(&rx, &node, f - 1u), QS_OK);
    open_refused(&rx, QS_AUTH_REQUEST, m, n, QS_AUTH_R_AUTH);
    open_accepted(&rx, QS_AUTH_REPLY, m, n, f); /* open takes either direction */
}

/* ---- arguments --------------------------------------------------------------------------- */

static void test_bad_args(void **state)
{
    (void)state;
    nv_mem nv = {0, 0, QS_OK};
    qs_auth_cfg c = make_cfg(&g_key, 5, 8, 16, &nv);
    const uint8_t rec[6] = {0x03, 0, 3, 1, 2, 3};
    uint8_t m[64], keep[64];
    size_t n = 4242;
    memset(m, 0xA5, sizeof m);
    memcpy(keep, m, sizeof m);
    qs_auth_cfg bad = c;
    bad.key = NULL;
    assert_int_equal(qs_auth_seal(&bad, QS_AUTH_REQUEST, 1, m, sizeof m, rec, 6, &n), QS_EINVAL);
    assert_int_equal(qs_auth_seal(NULL, QS_AUTH_REQUEST, 1, m, sizeof m, rec, 6, &n), QS_EINVAL);
    for (unsigned tl = 0; tl <= 40; tl++) {
        bad = c;
        bad.tag_len = (uint8_t)tl;
        qs_err want = tl >= 4 && tl <= 16 ? QS_OK : QS_EINVAL;
        size_t dummy;
        uint8_t scratch[64];
        assert_int_equal(qs_auth_seal(&bad, QS_AUTH_REQUEST, 1, scratch, sizeof scratch, rec, 6, &dummy), want);
        qs_auth_rx r;
        assert_int_equal(qs_auth_rx_init(&r, &bad, 0), want);
    }
    assert_int_equal(qs_auth_seal(&c, (qs_auth_dir)3, 1, m, sizeof m, rec, 6, &n), QS_EINVAL);
    assert_int_equal(qs_auth_seal(&c, QS_AUTH_REQUEST, 1, NULL, sizeof m, rec, 6, &n), QS_EINVAL);
    assert_int_equal(qs_auth_seal(&c, QS_AUTH_REQUEST, 1, m, sizeof m, NULL, 6, &n), QS_EINVAL);
    assert_int_equal(qs_auth_seal(&c, QS_AUTH_REQUEST, 1, m, sizeof m, rec, 6, NULL), QS_EINVAL);
    /* room: exactly 6 + 17 bytes fit, one less does not; a huge rec_len does not wrap */
    assert_int_equal(qs_auth_seal(&c, QS_AUTH_REQUEST, 1, m, 22, rec, 6, &n), QS_ENOSPC);
    assert_int_equal(qs_auth_seal(&c, QS_AUTH_REQUEST, 1, m, 0, NULL, 0, &n), QS_ENOSPC);
    assert_int_equal(qs_auth_seal(&c, QS_AUTH_REQUEST, 1, m, 16, NULL, 0, &n), QS_ENOSPC);
    assert_int_equal(qs_auth_seal(&c, QS_AUTH_REQUEST, 1, m, sizeof m, rec, SIZE_MAX, &n), QS_ENOSPC);
    assert_int_equal(qs_auth_seal(&c, QS_AUTH_REQUEST, 1, m, SIZE_MAX, rec, SIZE_MAX - 8, &n), QS_ENOSPC);
    assert_int_equal(n, 4242);
    assert_memory_equal(m, keep, sizeof m); /* nothing written on error */
    assert_int_equal(qs_auth_seal(&c, QS_AUTH_REQUEST, 1, m, 23, rec, 6, &n), QS_OK);
    assert_int_equal(n, 23);
    assert_int_equal(qs_auth_seal(&c, QS_AUTH_REQUEST, 1, m, 17, NULL, 0, &n), QS_OK);
    assert_int_equal(n, 17);

    /* rx_init */
    qs_auth_rx rx, rkeep;
    memset(&rx, 0x5A, sizeof rx);
    rkeep = rx;
    bad = c;
    bad.store = NULL;
    assert_int_equal(qs_auth_rx_init(&rx, &bad, 0), QS_EINVAL);
    bad = c;
    bad.key = NULL;
    assert_int_equal(qs_auth_rx_init(&rx, &bad, 0), QS_EINVAL);
    assert_int_equal(qs_auth_rx_init(&rx, NULL, 0), QS_EINVAL);
    assert_int_equal(qs_auth_rx_init(NULL, &c, 0), QS_EINVAL);
    assert_memory_equal(&rx, &rkeep, sizeof rx);
    assert_int_equal(qs_auth_rx_init(&rx, &c, 77), QS_OK);
    assert_true(rx.last == 77 && rx.persisted == 77);
    assert_int_equal(rx.accepted + rx.malformed + rx.crc + rx.bad_tag + rx.exhausted + rx.store_failed, 0);
    assert_ptr_equal(rx.cfg.key, &g_key);
    assert_int_equal(rx.cfg.node_id, 5);
    assert_int_equal(rx.cfg.tag_len, 8);
    assert_int_equal(rx.cfg.reserve, 16);
    assert_ptr_equal(rx.cfg.user, &nv);
    assert_true(qs_auth_floor(&rx) == 77);
    assert_true(qs_auth_floor(NULL) == 0);

    /* open */
    n = seal_ok(&c, QS_AUTH_REQUEST, 78, m, sizeof m, rec, 6);
    const uint8_t *rp = NULL;
    size_t rl = 0;
    uint64_t f = 0;
    qs_auth_reason why = QS_AUTH_R_COUNT;
    rkeep = rx;
    assert_int_equal(qs_auth_open(NULL, QS_AUTH_REQUEST, m, n, &rp, &rl, &f, &why), QS_EINVAL);
    assert_int_equal(why, QS_AUTH_R_NONE);
    assert_int_equal(qs_auth_open(&rx, (qs_auth_dir)2, m, n, &rp, &rl, &f, &why), QS_EINVAL);
    assert_int_equal(qs_auth_open(&rx, QS_AUTH_REQUEST, NULL, n, &rp, &rl, &f, &why), QS_EINVAL);
    assert_int_equal(qs_auth_open(&rx, QS_AUTH_REQUEST, m, n, NULL, &rl, &f, &why), QS_EINVAL);
    assert_int_equal(qs_auth_open(&rx, QS_AUTH_REQUEST, m, n, &rp, NULL, &f, &why), QS_EINVAL);
    qs_auth_rx broken = rx;
    broken.cfg.tag_len = 3;
    assert_int_equal(qs_auth_open(&broken, QS_AUTH_REQUEST, m, n, &rp, &rl, &f, &why), QS_EINVAL);
    broken = rx;
    broken.cfg.store = NULL;
    assert_int_equal(qs_auth_open(&broken, QS_AUTH_REQUEST, m, n, &rp, &rl, &f, &why), QS_EINVAL);
    assert_memory_equal(&rx, &rkeep, sizeof rx);
    assert_null(rp);
    assert_int_equal(nv.calls, 0);
    /* NULL msg with len 0: just too short; freshness and reason optional */
    open_refused(&rx, QS_AUTH_REQUEST, NULL, 0, QS_AUTH_R_MALFORMED);
    assert_int_equal(qs_auth_open(&rx, QS_AUTH_REQUEST, m, n, &rp, &rl, NULL, NULL), QS_OK);
    assert_ptr_equal(rp, m + 5);
    assert_int_equal(rl, 6);
    assert_int_equal(qs_auth_open(&rx, QS_AUTH_REQUEST, m, n, &rp, &rl, NULL, NULL), QS_EAUTH);

    /* check_reply */
    assert_int_equal(qs_auth_check_reply(NULL, 1, m, n, &rp, &rl, &why), QS_EINVAL);
    bad = c;
    bad.tag_len = 17;
    assert_int_equal(qs_auth_check_reply(&bad, 1, m, n, &rp, &rl, &why), QS_EINVAL);
    bad = c;
    bad.key = NULL;
    assert_int_equal(qs_auth_check_reply(&bad, 1, m, n, &rp, &rl, &why), QS_EINVAL);
    assert_int_equal(qs_auth_check_reply(&c, 1, NULL, n, &rp, &rl, &why), QS_EINVAL);
    assert_int_equal(qs_auth_check_reply(&c, 1, m, n, NULL, &rl, &why), QS_EINVAL);
    assert_int_equal(qs_auth_check_reply(&c, 1, m, n, &rp, NULL, &why), QS_EINVAL);
    assert_int_equal(why, QS_AUTH_R_NONE);
    assert_int_equal(qs_auth_check_reply(&c, 1, NULL, 0, &rp, &rl, &why), QS_EPROTO);
    assert_int_equal(why, QS_AUTH_R_MALFORMED);
}

/* ---- against OpenSSL ----------------------------------------------------------------------- */

/* An independent CRC-32 (table-driven, zlib's): the wire CRC is checked without qs_crc32. */
static uint32_t crc_table_impl(const uint8_t *p, size_t n)
{
    static uint32_t t[256];
    if (!t[1])
        for (uint32_t i = 0; i < 256; i++) {
            uint32_t c = i;
            for (int k = 0; k < 8; k++)
                c = c & 1u ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            t[i] = c;
        }
    uint32_t c = 0xFFFFFFFFu;
    while (n--)
        c = t[(c ^ *p++) & 0xFFu] ^ (c >> 8);
    return c ^ 0xFFFFFFFFu;
}


#define N_OSSL 1500
#define MAX_REC 300

static void test_openssl(void **state)
{
    (void)state;
    rng_state = TEST_RNG_SEED + 3;
    EVP_MAC *mac = EVP_MAC_fetch(NULL, "CMAC", NULL);
    assert_non_null(mac);
    static qs_cmac_key k;
    static uint8_t key[16], rec[MAX_REC], got[MAX_REC + 32], want[MAX_REC + 32], macin[MAX_REC + 32];
    uint8_t tag[16];
    for (unsigned t = 0; t < N_OSSL; t++) {
        fill_rand(key, 16);
        assert_int_equal(qs_cmac_key_init(&k, key), QS_OK);
        size_t len = (size_t)rr(0, MAX_REC);
        fill_rand(rec, len);
        uint8_t node = (uint8_t)rnd(), tl = (uint8_t)rr(4, 16);
        qs_auth_dir dir = (qs_auth_dir)(rnd() & 1u);
        uint64_t f = rnd() % QS_AUTH_FRESH_LIMIT;
        if (t < 4)
            f = t < 2 ? t : QS_AUTH_FRESH_LIMIT - 1u - (t & 1u); /* the ends of the range */
        qs_auth_cfg c = make_cfg(&k, node, tl, 0, NULL);
        size_t n = seal_ok(&c, dir, f, got, sizeof got, rec, len);
        /* the same message built here from the spec's words */
        size_t w = 0;
        want[w++] = 0x82;
        for (int i = 0; i < 4; i++)
            want[w++] = (uint8_t)(f >> (8 * i));
        memcpy(want + w, rec, len);
        w += len;
        size_t mi = 0;
        macin[mi++] = node;
        macin[mi++] = (uint8_t)dir;
        for (int i = 0; i < 8; i++)
            macin[mi++] = (uint8_t)(f >> (8 * i));
        memcpy(macin + mi, want, w);
        mi += w;
        ossl_cmac(mac, key, macin, mi, tag);
        memcpy(want + w, tag, tl);
        w += tl;
        uint32_t crc = crc_table_impl(want, w);
        for (int i = 0; i < 4; i++)
            want[w++] = (uint8_t)(crc >> (8 * i));
        assert_int_equal(n, w);
        if (memcmp(got, want, n) != 0)
            fail_msg("case %u: %zu-byte records, tag %u: the sealed message differs from OpenSSL's", t, len, tl);
        /* and it opens (as request or reply) at the rebuilt value */
        if (dir == QS_AUTH_REPLY) {
            const uint8_t *rp;
            size_t rl;
            assert_int_equal(qs_auth_check_reply(&c, f, want, w, &rp, &rl, NULL), QS_OK);
        } else {
            /* a receiver up to 2^31 values behind (f = 0 is never accepted: floors start at 0) */
            nv_mem nv = {0, 0, QS_OK};
            c.store = nv_store, c.user = &nv;
            qs_auth_rx rx;
            uint64_t back = 1u + (rnd() & 0x7FFFFFFFu);
            assert_int_equal(qs_auth_rx_init(&rx, &c, f >= back ? f - back : 0u), QS_OK);
            if (f > 0)
                open_accepted(&rx, dir, want, w, f);
            else
                open_refused(&rx, dir, want, w, QS_AUTH_R_STALE); /* rebuilt to 2^32 */
        }
    }
    EVP_MAC_free(mac);
    printf("openssl: %d random keys, nodes, directions, freshness values and records (0..%d bytes): "
           "sealed messages equal the independent construction\n", N_OSSL, MAX_REC);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_constants),      cmocka_unit_test(test_worked_example),
        cmocka_unit_test(test_roundtrip),      cmocka_unit_test(test_bit_flips),
        cmocka_unit_test(test_wrong_key_node_dir), cmocka_unit_test(test_replay),
        cmocka_unit_test(test_replay_after_restart), cmocka_unit_test(test_replay_after_wrap),
        cmocka_unit_test(test_stale_or_forged), cmocka_unit_test(test_refusal),
        cmocka_unit_test(test_truncated),      cmocka_unit_test(test_store),
        cmocka_unit_test(test_exhaustion),     cmocka_unit_test(test_reply_binding),
        cmocka_unit_test(test_bad_args),       cmocka_unit_test(test_openssl),
    };
    return cmocka_run_group_tests(tests, group_setup, NULL);
}
