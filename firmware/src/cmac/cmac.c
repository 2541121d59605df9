/* SPDX-License-Identifier: MIT */
/* cmac.c - AES-CMAC (RFC 4493) and truncated-tag verification (qshade/cmac.h).
 *
 * The CBC chaining value stays bitsliced between blocks (the slicing is linear, so
 * slice(X ^ M) = slice(X) ^ slice(M)): a block costs one load of the message and one
 * encryption, and only the final value is turned back into bytes. Control flow depends on
 * lengths only. */
#include "aes128_slice.h"

/* RFC 4493 2.3: dbl(L) = L << 1, and 0x87 into the last byte if L's top bit was set; the
 * condition as a mask, so the subkeys' top bits do not steer a branch. */
static void dbl(uint8_t out[16], const uint8_t in[16])
{
    uint32_t carry = 0u;
    for (unsigned i = 16u; i-- > 0u;) {
        uint32_t v = ((uint32_t)in[i] << 1) | carry;
        carry = (uint32_t)in[i] >> 7;
        out[i] = (uint8_t)v;
    }
    out[15] = (uint8_t)(out[15] ^ (0x87u & (0u - carry)));
}

qs_err qs_cmac_key_init(qs_cmac_key *k, const uint8_t key[QS_AES128_KEY_BYTES])
{
    if (!k || !key)
        return QS_EINVAL;
    (void)qs_aes128_init(&k->aes, key); /* cannot fail: both pointers checked */
    uint32_t s[8];
    uint8_t l[16];
    qs_aes128_wipe32(s, 8); /* the zero block (an initialiser would be a memset call on M0+) */
    qs_aes128_encrypt_slices(&k->aes, s); /* L = E_K(0^128) */
    qs_aes128_store(l, s);
    dbl(k->k1, l);
    dbl(k->k2, k->k1);
    qs_aes128_wipe32(s, 8);
    qs_aes128_wipe8(l, sizeof l);
    return QS_OK;
}

void qs_cmac_key_wipe(qs_cmac_key *k)
{
    if (!k)
        return;
    qs_aes128_wipe(&k->aes);
    qs_aes128_wipe8(k->k1, sizeof k->k1);
    qs_aes128_wipe8(k->k2, sizeof k->k2);
}

qs_err qs_cmac_init(qs_cmac_ctx *ctx, const qs_cmac_key *k)
{
    if (!ctx || !k)
        return QS_EINVAL;
    ctx->key = k;
    for (unsigned b = 0; b < 8u; b++)
        ctx->x[b] = 0u;
    for (unsigned i = 0; i < 16u; i++)
        ctx->buf[i] = 0u;
    ctx->n = 0u;
    return QS_OK;
}

/* x = E_K(x ^ m) for one 16-byte block m. */
static void absorb(qs_cmac_ctx *ctx, const uint8_t m[16])
{
    uint32_t s[8];
    qs_aes128_load(s, m);
    for (unsigned b = 0; b < 8u; b++)
        ctx->x[b] ^= s[b];
    qs_aes128_encrypt_slices(&ctx->key->aes, ctx->x);
}

qs_err qs_cmac_update(qs_cmac_ctx *ctx, const uint8_t *msg, size_t len)
{
    if (!ctx || !ctx->key || (!msg && len > 0u) || ctx->n > 16u)
        return QS_EINVAL;
    /* A full block is kept until more data arrives: the last block of the message (full or
     * partial) is the one final() masks with K1 or K2, and update cannot know it is last. */
    while (len > 0u) {
        if (ctx->n == 16u) {
            absorb(ctx, ctx->buf);
            ctx->n = 0u;
        }
        if (ctx->n == 0u) {
            while (len > 16u) { /* whole blocks with more data after them: straight from msg */
                absorb(ctx, msg);
                msg += 16;
                len -= 16u;
            }
        }
        size_t take = 16u - ctx->n;
        if (take > len)
            take = len;
        for (size_t i = 0; i < take; i++)
            ctx->buf[ctx->n + i] = msg[i];
        ctx->n = (uint8_t)(ctx->n + take);
        msg += take;
        len -= take;
    }
    return QS_OK;
}

qs_err qs_cmac_final(qs_cmac_ctx *ctx, uint8_t tag[QS_CMAC_TAG_BYTES])
{
    if (!ctx || !tag || !ctx->key || ctx->n > 16u)
        return QS_EINVAL;
    const qs_cmac_key *k = ctx->key;
    unsigned n = ctx->n;
    /* RFC 4493 2.4 step 4: a complete last block is XORed with K1; a partial (or empty) one is
     * padded with 0x80 0x00.. and XORed with K2. n is a length: public. */
    const uint8_t *sub = n == 16u ? k->k1 : k->k2;
    if (n < 16u) {
        ctx->buf[n] = 0x80u;
        for (unsigned i = n + 1u; i < 16u; i++)
            ctx->buf[i] = 0u;
    }
    for (unsigned i = 0; i < 16u; i++)
        ctx->buf[i] = (uint8_t)(ctx->buf[i] ^ sub[i]);
    absorb(ctx, ctx->buf);
    qs_aes128_store(tag, ctx->x);
    qs_aes128_wipe32(ctx->x, 8);
    qs_aes128_wipe8(ctx->buf, sizeof ctx->buf);
    ctx->n = 0u;
    ctx->key = NULL; /* finished: update and final refuse it until init */
    return QS_OK;
}

qs_err qs_cmac_aes128(const qs_cmac_key *k, const uint8_t *msg, size_t len,
                      uint8_t tag[QS_CMAC_TAG_BYTES])
{
    if (!k || !tag || (!msg && len > 0u))
        return QS_EINVAL;
    qs_cmac_ctx ctx;
    (void)qs_cmac_init(&ctx, k);
    (void)qs_cmac_update(&ctx, msg, len);
    return qs_cmac_final(&ctx, tag); /* wipes ctx */
}

/* QS_OK if full[0..tag_len-1] == tag[0..tag_len-1], else QS_EAUTH; then full is wiped. Every
 * byte is compared and the differences ORed: the time does not depend on where (or whether)
 * the tags differ, only on tag_len. */
static qs_err tag_compare(uint8_t full[QS_CMAC_TAG_BYTES], const uint8_t *tag, size_t tag_len)
{
    uint32_t diff = 0u;
    for (size_t i = 0; i < tag_len; i++)
        diff |= (uint32_t)(full[i] ^ tag[i]);
    qs_aes128_wipe8(full, QS_CMAC_TAG_BYTES);
    return diff == 0u ? QS_OK : QS_EAUTH;
}

qs_err qs_cmac_verify(const qs_cmac_key *k, const uint8_t *msg, size_t len, const uint8_t *tag,
                      size_t tag_len)
{
    if (!k || !tag || (!msg && len > 0u) || tag_len < QS_CMAC_TAG_MIN_BYTES ||
        tag_len > QS_CMAC_TAG_BYTES)
        return QS_EINVAL;
    uint8_t full[QS_CMAC_TAG_BYTES];
    (void)qs_cmac_aes128(k, msg, len, full);
    return tag_compare(full, tag, tag_len);
}

qs_err qs_cmac_final_verify(qs_cmac_ctx *ctx, const uint8_t *tag, size_t tag_len)
{
    if (!ctx || !tag || !ctx->key || ctx->n > 16u || tag_len < QS_CMAC_TAG_MIN_BYTES ||
        tag_len > QS_CMAC_TAG_BYTES)
        return QS_EINVAL;
    uint8_t full[QS_CMAC_TAG_BYTES];
    (void)qs_cmac_final(ctx, full); /* cannot fail: ctx checked; wipes ctx */
    return tag_compare(full, tag, tag_len);
}
