/* SPDX-License-Identifier: MIT */
/* tests/unit/cmac/test_cmac.c - qshade/cmac.h: AES-128 against FIPS-197 (the Appendix C.1 block
 * and the Appendix A.1 key expansion), the S-box circuit against GF(2^8) inversion and the
 * affine map for all 256 inputs, AES-CMAC against the four examples of RFC 4493 (subkeys too),
 * the incremental API against the one-shot one at every split, truncated verification (every
 * tag length 4..16, every single-bit flip of tag and message, wrong lengths; one-shot and
 * after incremental updates), argument errors,
 * and OpenSSL 3's CMAC and AES-128-ECB on 2000 random keys and messages of 0..300 bytes
 * (fixed seed). OpenSSL is linked into this test only (Makefile: TEST_LIBS_cmac/test_cmac). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>

#if defined(__has_include)
#if !__has_include(<openssl/evp.h>) || !__has_include(<openssl/core_names.h>)
#error "test_cmac needs OpenSSL 3 headers: apt-get install libssl-dev (make deps does)"
#endif
#endif
#include <openssl/core_names.h>
#include <openssl/evp.h>
#include <openssl/params.h>

#include "qshade/cmac.h"
#include "cmac/aes128_slice.h" /* the S-box circuit and the sliced form */

#define TEST_RNG_SEED 0xc3ac0001u
#include "test_rng.h"
#include "test_bytes.h"
#include "test_ossl.h"

/* ---- helpers ----------------------------------------------------------------------------- */


static const char *const RFC_KEY = "2b7e1516 28aed2a6 abf71588 09cf4f3c";
/* RFC 4493 section 4: the 64-byte message; examples 1..4 use its first 0, 16, 40, 64 bytes */
static const char *const RFC_MSG = "6bc1bee2 2e409f96 e93d7e11 7393172a ae2d8a57 1e03ac9c 9eb76fac 45af8e51"
                                   "30c81c46 a35ce411 e5fbc119 1a0a52ef f69f2445 df4f9b17 ad2b417b e66c3710";
static const struct {
    size_t len;
    const char *tag;
} RFC_EX[4] = {
    {0, "bb1d6929 e9593728 7fa37d12 9b756746"},
    {16, "070a16b4 6b4d4144 f79bdd9d d04a287c"},
    {40, "dfa66747 de9ae630 30ca3261 1497c827"},
    {64, "51f0bebf 7e3b9d92 fc497417 79363cfe"},
};

static qs_cmac_key g_rfc_key; /* 384 bytes: static */
static uint8_t g_rfc_msg[64];

static void rfc_setup(void)
{
    uint8_t key[16];
    assert_int_equal(hex(key, sizeof key, RFC_KEY), 16);
    assert_int_equal(hex(g_rfc_msg, sizeof g_rfc_msg, RFC_MSG), 64);
    assert_int_equal(qs_cmac_key_init(&g_rfc_key, key), QS_OK);
}

/* ---- AES-128 ------------------------------------------------------------------------------ */

/* FIPS-197 Appendix C.1 (AES-128), also in place (in == out) */
static void test_fips197_block(void **state)
{
    (void)state;
    uint8_t key[16], pt[16], ct[16], want[16];
    for (unsigned i = 0; i < 16; i++)
        key[i] = (uint8_t)i, pt[i] = (uint8_t)(0x11u * i);
    hex(want, 16, "69c4e0d8 6a7b0430 d8cdb780 70b4c55a");
    static qs_aes128_key ks;
    assert_int_equal(qs_aes128_init(&ks, key), QS_OK);
    assert_int_equal(qs_aes128_encrypt(&ks, pt, ct), QS_OK);
    assert_memory_equal(ct, want, 16);
    assert_int_equal(qs_aes128_encrypt(&ks, pt, pt), QS_OK);
    assert_memory_equal(pt, want, 16);
}

/* FIPS-197 Appendix A.1 / B: the key expansion of 2b7e1516.. (every round key's words) and
 * the Appendix B block 3243f6a8.. -> 3925841d.. */
static void test_fips197_schedule(void **state)
{
    (void)state;
    static const char *const rk_hex[11] = {
        "2b7e1516 28aed2a6 abf71588 09cf4f3c", "a0fafe17 88542cb1 23a33939 2a6c7605",
        "f2c295f2 7a96b943 5935807a 7359f67f", "3d80477d 4716fe3e 1e237e44 6d7a883b",
        "ef44a541 a8525b7f b671253b db0bad00", "d4d1c6f8 7c839d87 caf2b8bc 11f915bc",
        "6d88a37a 110b3efd dbf98641 ca0093fd", "4e54f70e 5f5fc9f3 84a64fb2 4ea6dc4f",
        "ead27321 b58dbad2 312bf560 7f8d292f", "ac7766f3 19fadc21 28d12941 575c006e",
        "d014f9a8 c9ee2589 e13f0cc8 b6630ca6",
    };
    uint8_t key[16], want[16], got[16], pt[16];
    hex(key, 16, rk_hex[0]);
    static qs_aes128_key ks;
    assert_int_equal(qs_aes128_init(&ks, key), QS_OK);
    for (unsigned r = 0; r <= QS_AES128_ROUNDS; r++) {
        hex(want, 16, rk_hex[r]);
        for (unsigned b = 0; b < 8; b++) /* the upper half of every slice repeats the lower */
            assert_int_equal(ks.rk[r][b] >> 16, ks.rk[r][b] & 0xFFFFu);
        qs_aes128_store(got, ks.rk[r]);
        assert_memory_equal(got, want, 16);
    }
    hex(pt, 16, "3243f6a8 885a308d 313198a2 e0370734");
    hex(want, 16, "3925841d 02dc09fb dc118597 196a0b32");
    assert_int_equal(qs_aes128_encrypt(&ks, pt, got), QS_OK);
    assert_memory_equal(got, want, 16);
    qs_aes128_wipe(&ks);
    for (unsigned r = 0; r <= QS_AES128_ROUNDS; r++)
        for (unsigned b = 0; b < 8; b++)
            assert_int_equal(ks.rk[r][b], 0);
    qs_aes128_wipe(NULL); /* ignored */
}

/* multiply in GF(2^8) mod x^8 + x^4 + x^3 + x + 1, bit by bit */
static uint8_t gmul(uint8_t a, uint8_t b)
{
    uint8_t p = 0;
    while (b) {
        if (b & 1u)
            p ^= a;
        a = (uint8_t)((a << 1) ^ ((a & 0x80u) ? 0x1Bu : 0u));
        b >>= 1;
    }
    return p;
}

/* FIPS-197 5.1.1: the multiplicative inverse (0 -> 0), then the affine map
 * b ^ rotl(b,1) ^ rotl(b,2) ^ rotl(b,3) ^ rotl(b,4) ^ 0x63 */
static uint8_t sbox_ref(uint8_t x)
{
    uint8_t inv = 0;
    for (unsigned y = 1; y < 256u && x; y++)
        if (gmul(x, (uint8_t)y) == 1u) {
            inv = (uint8_t)y;
            break;
        }
    unsigned s = inv;
    for (unsigned k = 1; k <= 4; k++)
        s ^= ((inv << k) | (inv >> (8 - k))) & 0xFFu;
    return (uint8_t)(s ^ 0x63u);
}

/* the circuit on 32 bytes at a time (bit j of every slice = byte j): all 256 inputs, each at
 * every bit position once over the rounds of rotation */
static void test_sbox_circuit(void **state)
{
    (void)state;
    uint8_t ref[256];
    for (unsigned x = 0; x < 256; x++)
        ref[x] = sbox_ref((uint8_t)x);
    /* spot values of the FIPS-197 table, so the reference itself is pinned */
    assert_int_equal(ref[0x00], 0x63);
    assert_int_equal(ref[0x01], 0x7c);
    assert_int_equal(ref[0x53], 0xed);
    assert_int_equal(ref[0xff], 0x16);
    for (unsigned rot = 0; rot < 32; rot++) {
        for (unsigned batch = 0; batch < 8; batch++) {
            uint32_t s[8] = {0};
            uint8_t in[32];
            for (unsigned j = 0; j < 32; j++) {
                in[j] = (uint8_t)(batch * 32u + ((j + rot) & 31u));
                for (unsigned b = 0; b < 8; b++)
                    s[b] |= (uint32_t)((in[j] >> b) & 1u) << j;
            }
            uint32_t o[8], keep[8];
            memcpy(keep, s, sizeof s);
            qs_aes128_sub_bytes(o, s); /* out of place: the input is left as it was */
            assert_memory_equal(s, keep, sizeof s);
            qs_aes128_sub_bytes(s, s); /* in place: the same */
            assert_memory_equal(s, o, sizeof s);
            for (unsigned j = 0; j < 32; j++) {
                unsigned out = 0;
                for (unsigned b = 0; b < 8; b++)
                    out |= ((o[b] >> j) & 1u) << b;
                if (out != ref[in[j]])
                    fail_msg("S(%02x) = %02x by the circuit, %02x by the reference", in[j], out, ref[in[j]]);
            }
        }
    }
}

/* bytes -> slices -> bytes is the identity; the sliced form has the documented layout */
static void test_slice_layout(void **state)
{
    (void)state;
    for (unsigned t = 0; t < 1000; t++) {
        uint8_t in[16], out[16];
        uint32_t s[8];
        fill_rand(in, 16);
        qs_aes128_load(s, in);
        for (unsigned b = 0; b < 8; b++) {
            assert_int_equal(s[b] >> 16, s[b] & 0xFFFFu);
            for (unsigned i = 0; i < 16; i++) /* byte 4c + r at bit 4r + c */
                assert_int_equal((s[b] >> (4u * (i & 3u) + (i >> 2))) & 1u, (in[i] >> b) & 1u);
        }
        qs_aes128_store(out, s);
        assert_memory_equal(in, out, 16);
    }
}

/* ---- AES-CMAC: RFC 4493 -------------------------------------------------------------------- */

static void test_rfc4493(void **state)
{
    (void)state;
    rfc_setup();
    uint8_t want[16], tag[16];
    hex(want, 16, "fbeed618 35713366 7c85e08f 7236a8de"); /* K1 */
    assert_memory_equal(g_rfc_key.k1, want, 16);
    hex(want, 16, "f7ddac30 6ae266cc f90bc11e e46d513b"); /* K2 */
    assert_memory_equal(g_rfc_key.k2, want, 16);
    for (unsigned e = 0; e < 4; e++) {
        hex(want, 16, RFC_EX[e].tag);
        memset(tag, 0xA5, sizeof tag);
        assert_int_equal(qs_cmac_aes128(&g_rfc_key, g_rfc_msg, RFC_EX[e].len, tag), QS_OK);
        assert_memory_equal(tag, want, 16);
        assert_int_equal(qs_cmac_verify(&g_rfc_key, g_rfc_msg, RFC_EX[e].len, want, 16), QS_OK);
    }
    /* the empty message also with msg = NULL */
    hex(want, 16, RFC_EX[0].tag);
    assert_int_equal(qs_cmac_aes128(&g_rfc_key, NULL, 0, tag), QS_OK);
    assert_memory_equal(tag, want, 16);
    assert_int_equal(qs_cmac_verify(&g_rfc_key, NULL, 0, want, 4), QS_OK);
}

/* ---- incremental == one-shot ------------------------------------------------------------- */

static void incr(const qs_cmac_key *k, const uint8_t *m, const size_t *cuts, size_t ncuts, size_t len,
                 uint8_t tag[16])
{
    qs_cmac_ctx c;
    assert_int_equal(qs_cmac_init(&c, k), QS_OK);
    size_t at = 0;
    for (size_t i = 0; i <= ncuts; i++) {
        size_t to = i < ncuts ? cuts[i] : len;
        assert_int_equal(qs_cmac_update(&c, m + at, to - at), QS_OK);
        at = to;
    }
    assert_int_equal(qs_cmac_final(&c, tag), QS_OK);
}

static void test_incremental(void **state)
{
    (void)state;
    rfc_setup();
    static const size_t lens[] = {0, 1, 15, 16, 17, 31, 32, 33, 40, 47, 48, 49, 64, 65, 100};
    uint8_t m[100];
    fill_rand(m, sizeof m);
    memcpy(m, g_rfc_msg, 64); /* the RFC messages are prefixes */
    unsigned runs = 0;
    for (size_t li = 0; li < sizeof lens / sizeof lens[0]; li++) {
        size_t len = lens[li];
        uint8_t one[16], got[16];
        assert_int_equal(qs_cmac_aes128(&g_rfc_key, m, len, one), QS_OK);
        /* every split into two pieces (empty pieces included) and into three for len <= 65 */
        for (size_t a = 0; a <= len; a++) {
            size_t cuts[2] = {a, 0};
            incr(&g_rfc_key, m, cuts, 1, len, got);
            assert_memory_equal(got, one, 16);
            runs++;
            if (len > 65)
                continue;
            for (size_t b = a; b <= len; b++) {
                cuts[1] = b;
                incr(&g_rfc_key, m, cuts, 2, len, got);
                assert_memory_equal(got, one, 16);
                runs++;
            }
        }
        /* byte by byte, with an empty (NULL) update between bytes */
        qs_cmac_ctx c;
        assert_int_equal(qs_cmac_init(&c, &g_rfc_key), QS_OK);
        for (size_t i = 0; i < len; i++) {
            assert_int_equal(qs_cmac_update(&c, m + i, 1), QS_OK);
            assert_int_equal(qs_cmac_update(&c, NULL, 0), QS_OK);
        }
        assert_int_equal(qs_cmac_final(&c, got), QS_OK);
        assert_memory_equal(got, one, 16);
    }
    /* the RFC examples through the incremental API in 16-byte and odd pieces */
    for (unsigned e = 0; e < 4; e++) {
        uint8_t want[16], got[16];
        hex(want, 16, RFC_EX[e].tag);
        size_t cuts[4] = {5, 16, 21, 37}, n = 0;
        while (n < 4 && cuts[n] <= RFC_EX[e].len)
            n++;
        incr(&g_rfc_key, g_rfc_msg, cuts, n, RFC_EX[e].len, got);
        assert_memory_equal(got, want, 16);
    }
    printf("incremental: %u split runs equal to the one-shot tag\n", runs);
}

/* ---- truncated verification -------------------------------------------------------------- */

static void test_verify(void **state)
{
    (void)state;
    rfc_setup();
    static const size_t lens[] = {0, 1, 8, 15, 16, 17, 40, 64};
    uint8_t m[65];
    memcpy(m, g_rfc_msg, 64);
    m[64] = 0x5A;
    unsigned rejected = 0;
    for (size_t li = 0; li < sizeof lens / sizeof lens[0]; li++) {
        size_t len = lens[li];
        uint8_t tag[16];
        assert_int_equal(qs_cmac_aes128(&g_rfc_key, m, len, tag), QS_OK);
        for (size_t tl = QS_CMAC_TAG_MIN_BYTES; tl <= QS_CMAC_TAG_BYTES; tl++) {
            uint8_t t[16];
            memcpy(t, tag, 16);
            assert_int_equal(qs_cmac_verify(&g_rfc_key, m, len, t, tl), QS_OK);
            /* every single-bit flip of the tag prefix */
            for (size_t bit = 0; bit < 8u * tl; bit++) {
                t[bit / 8] ^= (uint8_t)(1u << (bit % 8));
                assert_int_equal(qs_cmac_verify(&g_rfc_key, m, len, t, tl), QS_EAUTH);
                t[bit / 8] ^= (uint8_t)(1u << (bit % 8));
                rejected++;
            }
            /* bytes past tag_len are not read: garbage there changes nothing */
            for (size_t i = tl; i < 16; i++)
                t[i] = (uint8_t)~t[i];
            assert_int_equal(qs_cmac_verify(&g_rfc_key, m, len, t, tl), QS_OK);
            /* every single-bit flip of the message */
            for (size_t bit = 0; bit < 8u * len; bit++) {
                m[bit / 8] ^= (uint8_t)(1u << (bit % 8));
                assert_int_equal(qs_cmac_verify(&g_rfc_key, m, len, tag, tl), QS_EAUTH);
                m[bit / 8] ^= (uint8_t)(1u << (bit % 8));
                rejected++;
            }
            /* wrong lengths: one byte short, one byte long, a zero byte appended (padding is
             * not ambiguous: 0x80 is added to the message, not to zeros) */
            if (len > 0) {
                assert_int_equal(qs_cmac_verify(&g_rfc_key, m, len - 1, tag, tl), QS_EAUTH);
                rejected++;
            }
            assert_int_equal(qs_cmac_verify(&g_rfc_key, m, len + 1, tag, tl), QS_EAUTH);
            uint8_t z[65] = {0};
            memcpy(z, m, len);
            assert_int_equal(qs_cmac_verify(&g_rfc_key, z, len + 1, tag, tl), QS_EAUTH);
            rejected += 2;
        }
        /* tag lengths outside 4..16 are refused, not compared */
        static const size_t bad_tl[] = {0, 1, 2, 3, 17, 32, (size_t)-1};
        for (size_t i = 0; i < sizeof bad_tl / sizeof bad_tl[0]; i++)
            assert_int_equal(qs_cmac_verify(&g_rfc_key, m, len, tag, bad_tl[i]), QS_EINVAL);
    }
    /* a tag under another key is refused */
    static qs_cmac_key other;
    uint8_t k2[16] = {0}, tag[16];
    assert_int_equal(qs_cmac_key_init(&other, k2), QS_OK);
    assert_int_equal(qs_cmac_aes128(&other, m, 16, tag), QS_OK);
    assert_int_equal(qs_cmac_verify(&g_rfc_key, m, 16, tag, 16), QS_EAUTH);
    printf("verify: %u altered tags, messages and lengths refused\n", rejected);
}

/* qs_cmac_final_verify: the verdict of qs_cmac_verify for a CMAC fed in pieces, at every tag
 * length and split; a flipped tag bit refused; the context wiped and finished either way */
static void test_final_verify(void **state)
{
    (void)state;
    rfc_setup();
    unsigned checked = 0;
    for (size_t len = 0; len <= 64; len += len < 20 ? 1 : 11) {
        uint8_t tag[16];
        assert_int_equal(qs_cmac_aes128(&g_rfc_key, g_rfc_msg, len, tag), QS_OK);
        for (size_t cut = 0; cut <= len; cut += 3) {
            for (size_t tl = QS_CMAC_TAG_MIN_BYTES; tl <= QS_CMAC_TAG_BYTES; tl++) {
                for (int flip = 0; flip < 2; flip++) {
                    uint8_t t[16];
                    memcpy(t, tag, 16);
                    if (flip)
                        t[(cut + tl) % tl] ^= (uint8_t)(1u << (len % 8));
                    qs_cmac_ctx c;
                    assert_int_equal(qs_cmac_init(&c, &g_rfc_key), QS_OK);
                    assert_int_equal(qs_cmac_update(&c, g_rfc_msg, cut), QS_OK);
                    assert_int_equal(qs_cmac_update(&c, g_rfc_msg + cut, len - cut), QS_OK);
                    assert_int_equal(qs_cmac_final_verify(&c, t, tl), flip ? QS_EAUTH : QS_OK);
                    assert_int_equal(qs_cmac_verify(&g_rfc_key, g_rfc_msg, len, t, tl),
                                     flip ? QS_EAUTH : QS_OK);
                    for (unsigned b = 0; b < 8; b++)
                        assert_int_equal(c.x[b], 0);
                    assert_null(c.key); /* finished */
                    assert_int_equal(qs_cmac_final_verify(&c, tag, tl), QS_EINVAL);
                    checked++;
                }
            }
        }
    }
    /* argument errors leave the context as it was */
    qs_cmac_ctx c;
    uint8_t tag[16] = {0};
    assert_int_equal(qs_cmac_init(&c, &g_rfc_key), QS_OK);
    assert_int_equal(qs_cmac_update(&c, g_rfc_msg, 7), QS_OK);
    qs_cmac_ctx before = c;
    static const size_t bad_tl[] = {0, 3, 17, (size_t)-1};
    for (size_t i = 0; i < sizeof bad_tl / sizeof bad_tl[0]; i++)
        assert_int_equal(qs_cmac_final_verify(&c, tag, bad_tl[i]), QS_EINVAL);
    assert_int_equal(qs_cmac_final_verify(&c, NULL, 16), QS_EINVAL);
    assert_int_equal(qs_cmac_final_verify(NULL, tag, 16), QS_EINVAL);
    assert_memory_equal(&c, &before, sizeof c);
    assert_int_equal(qs_cmac_aes128(&g_rfc_key, g_rfc_msg, 7, tag), QS_OK);
    assert_int_equal(qs_cmac_final_verify(&c, tag, 16), QS_OK);
    printf("final_verify: %u incremental verdicts equal qs_cmac_verify's\n", checked);
}

/* ---- argument errors ----------------------------------------------------------------------- */

static void test_bad_args(void **state)
{
    (void)state;
    rfc_setup();
    uint8_t key[16] = {0}, blk[16] = {0}, tag[16], keep[16];
    static qs_aes128_key ks;
    static qs_cmac_key ck, ck_keep;
    assert_int_equal(qs_aes128_init(NULL, key), QS_EINVAL);
    memset(&ks, 0x5C, sizeof ks);
    assert_int_equal(qs_aes128_init(&ks, NULL), QS_EINVAL);
    for (size_t i = 0; i < sizeof ks; i++) /* untouched */
        assert_int_equal(((const uint8_t *)&ks)[i], 0x5C);
    assert_int_equal(qs_aes128_init(&ks, key), QS_OK);
    memset(tag, 0xA5, 16);
    memcpy(keep, tag, 16);
    assert_int_equal(qs_aes128_encrypt(NULL, blk, tag), QS_EINVAL);
    assert_int_equal(qs_aes128_encrypt(&ks, NULL, tag), QS_EINVAL);
    assert_int_equal(qs_aes128_encrypt(&ks, blk, NULL), QS_EINVAL);
    assert_memory_equal(tag, keep, 16);

    assert_int_equal(qs_cmac_key_init(NULL, key), QS_EINVAL);
    memset(&ck, 0x3C, sizeof ck);
    memcpy(&ck_keep, &ck, sizeof ck);
    assert_int_equal(qs_cmac_key_init(&ck, NULL), QS_EINVAL);
    assert_memory_equal(&ck, &ck_keep, sizeof ck);

    assert_int_equal(qs_cmac_aes128(NULL, blk, 16, tag), QS_EINVAL);
    assert_int_equal(qs_cmac_aes128(&g_rfc_key, blk, 16, NULL), QS_EINVAL);
    assert_int_equal(qs_cmac_aes128(&g_rfc_key, NULL, 1, tag), QS_EINVAL);
    assert_memory_equal(tag, keep, 16);
    assert_int_equal(qs_cmac_verify(NULL, blk, 16, tag, 16), QS_EINVAL);
    assert_int_equal(qs_cmac_verify(&g_rfc_key, blk, 16, NULL, 16), QS_EINVAL);
    assert_int_equal(qs_cmac_verify(&g_rfc_key, NULL, 1, tag, 16), QS_EINVAL);
    assert_int_equal(qs_cmac_verify(&g_rfc_key, blk, 16, tag, 3), QS_EINVAL);
    assert_int_equal(qs_cmac_verify(&g_rfc_key, blk, 16, tag, 17), QS_EINVAL);

    qs_cmac_ctx c;
    assert_int_equal(qs_cmac_init(NULL, &g_rfc_key), QS_EINVAL);
    assert_int_equal(qs_cmac_init(&c, NULL), QS_EINVAL);
    assert_int_equal(qs_cmac_update(NULL, blk, 1), QS_EINVAL);
    assert_int_equal(qs_cmac_final(NULL, tag), QS_EINVAL);
    assert_int_equal(qs_cmac_init(&c, &g_rfc_key), QS_OK);
    assert_int_equal(qs_cmac_update(&c, blk, 5), QS_OK);
    qs_cmac_ctx before = c;
    assert_int_equal(qs_cmac_update(&c, NULL, 3), QS_EINVAL);
    assert_memory_equal(&c, &before, sizeof c); /* unchanged */
    assert_int_equal(qs_cmac_final(&c, NULL), QS_EINVAL);
    assert_memory_equal(&c, &before, sizeof c);
    assert_int_equal(qs_cmac_final(&c, tag), QS_OK);
    uint8_t want[16];
    assert_int_equal(qs_cmac_aes128(&g_rfc_key, blk, 5, want), QS_OK);
    assert_memory_equal(tag, want, 16);
    /* finished: wiped, and refused until started again */
    for (unsigned b = 0; b < 8; b++)
        assert_int_equal(c.x[b], 0);
    for (unsigned i = 0; i < 16; i++)
        assert_int_equal(c.buf[i], 0);
    memcpy(keep, tag, 16);
    assert_int_equal(qs_cmac_update(&c, blk, 1), QS_EINVAL);
    assert_int_equal(qs_cmac_final(&c, tag), QS_EINVAL);
    assert_memory_equal(tag, keep, 16);

    /* key wipe */
    assert_int_equal(qs_cmac_key_init(&ck, key), QS_OK);
    qs_cmac_key_wipe(&ck);
    for (size_t i = 0; i < sizeof ck; i++)
        assert_int_equal(((const uint8_t *)&ck)[i], 0);
    qs_cmac_key_wipe(NULL);
}

/* ---- against OpenSSL 3 --------------------------------------------------------------------- */


static void ossl_aes(const uint8_t key[16], const uint8_t in[16], uint8_t out[16])
{
    EVP_CIPHER_CTX *c = EVP_CIPHER_CTX_new();
    int n = 0, n2 = 0;
    assert_non_null(c);
    assert_int_equal(EVP_EncryptInit_ex(c, EVP_aes_128_ecb(), NULL, key, NULL), 1);
    assert_int_equal(EVP_CIPHER_CTX_set_padding(c, 0), 1);
    assert_int_equal(EVP_EncryptUpdate(c, out, &n, in, 16), 1);
    assert_int_equal(EVP_EncryptFinal_ex(c, out + n, &n2), 1);
    assert_int_equal(n + n2, 16);
    EVP_CIPHER_CTX_free(c);
}

#define N_OSSL 2000
#define MAX_LEN 300

static void test_openssl(void **state)
{
    (void)state;
    rng_state = TEST_RNG_SEED; /* the same 2000 cases on every run */
    EVP_MAC *mac = EVP_MAC_fetch(NULL, "CMAC", NULL);
    assert_non_null(mac);
    static qs_cmac_key k;
    uint8_t key[16], m[MAX_LEN], want[16], got[16], blk[16], ct[16];
    size_t total = 0;
    for (unsigned t = 0; t < N_OSSL; t++) {
        fill_rand(key, 16);
        size_t len = (size_t)rr(0, MAX_LEN);
        fill_rand(m, len);
        total += len;
        assert_int_equal(qs_cmac_key_init(&k, key), QS_OK);
        ossl_cmac(mac, key, m, len, want);
        assert_int_equal(qs_cmac_aes128(&k, len ? m : NULL, len, got), QS_OK);
        if (memcmp(got, want, 16) != 0)
            fail_msg("case %u: CMAC of %zu bytes differs from OpenSSL's", t, len);
        /* incremental in random pieces */
        qs_cmac_ctx c;
        assert_int_equal(qs_cmac_init(&c, &k), QS_OK);
        for (size_t at = 0; at < len;) {
            size_t piece = (size_t)rr(0, 40);
            if (piece > len - at)
                piece = len - at;
            assert_int_equal(qs_cmac_update(&c, m + at, piece), QS_OK);
            at += piece;
        }
        assert_int_equal(qs_cmac_final(&c, got), QS_OK);
        assert_memory_equal(got, want, 16);
        /* OpenSSL's tag verifies at a random truncation; the raw block cipher agrees too */
        size_t tl = (size_t)rr(4, 16);
        assert_int_equal(qs_cmac_verify(&k, m, len, want, tl), QS_OK);
        fill_rand(blk, 16);
        ossl_aes(key, blk, want);
        assert_int_equal(qs_aes128_encrypt(&k.aes, blk, ct), QS_OK);
        assert_memory_equal(ct, want, 16);
    }
    EVP_MAC_free(mac);
    printf("openssl: %d random keys, %zu message bytes (0..%d per message): CMAC, incremental CMAC, "
           "verify and AES-128 equal\n", N_OSSL, total, MAX_LEN);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fips197_block), cmocka_unit_test(test_fips197_schedule),
        cmocka_unit_test(test_sbox_circuit),  cmocka_unit_test(test_slice_layout),
        cmocka_unit_test(test_rfc4493),       cmocka_unit_test(test_incremental),
        cmocka_unit_test(test_verify),        cmocka_unit_test(test_final_verify),
        cmocka_unit_test(test_bad_args),
        cmocka_unit_test(test_openssl),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
