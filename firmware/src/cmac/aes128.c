/* SPDX-License-Identifier: MIT */
/* aes128.c - AES-128 encryption on a bitsliced block (qshade/cmac.h, layout in aes128_slice.h).
 *
 * Constant time by construction: the S-box is a boolean circuit evaluated on all 16 bytes at
 * once, ShiftRows and MixColumns are fixed shifts and masks, and the only loops run over
 * constant counts. No array is indexed by anything derived from the key or the data. */
#include "aes128_slice.h"

/* 32-bit rotation right by a constant 1..31: one instruction on Cortex-M (ROR) and x86. */
static inline uint32_t ror32(uint32_t x, unsigned n)
{
    return (x >> n) | (x << (32u - n));
}

/* SWAPMOVE: exchange the bits of a selected by (mask << n) with the bits of b selected by
 * mask. Each call swaps one address bit of the 128-bit block between the two words. */
static inline void swapmove(uint32_t *a, uint32_t *b, uint32_t mask, unsigned n)
{
    uint32_t t = ((*a >> n) ^ *b) & mask;
    *b ^= t;
    *a ^= t << n;
}

/* The same inside one word: exchange bits (mask << n) with bits mask of w. */
static inline uint32_t swapmove1(uint32_t w, uint32_t mask, unsigned n)
{
    uint32_t t = ((w >> n) ^ w) & mask;
    return w ^ t ^ (t << n);
}

/* The transposition between bytes and slices, a permutation of the 7 address bits of the 128
 * bits (2 select the word, 5 the bit in it). Packed as the load does it, bit b of block byte
 * i = 8 i3 + 4 i2 + 2 i1 + i0 sits in word 2 i0 + i3 at bit 16 i2 + 8 i1 + b. Three swaps of
 * address bits (word-index bit 1 with in-word bit 2, word-index bit 0 with in-word bit 1,
 * in-word bit 0 with in-word bit 4) move it to word b >> 1, bit 16 (b & 1) + 4 (2 i1 + i0) +
 * (2 i3 + i2): slice b at bit 4r + c for row r = i mod 4, column c = i div 4, two slices per
 * word. The swaps touch disjoint address bits, so they commute and the same code undoes them.
 * 24 operations for the two word pairs, 24 for the in-word swaps. */
static void transpose(uint32_t w[4])
{
    swapmove(&w[0], &w[2], 0x0F0F0F0Fu, 4);
    swapmove(&w[1], &w[3], 0x0F0F0F0Fu, 4);
    swapmove(&w[0], &w[1], 0x33333333u, 2);
    swapmove(&w[2], &w[3], 0x33333333u, 2);
    for (unsigned k = 0; k < 4u; k++)
        w[k] = swapmove1(w[k], 0x0000AAAAu, 15);
}

void qs_aes128_load(uint32_t s[8], const uint8_t in[16])
{
    static const uint8_t base[4] = {0, 8, 1, 9}; /* first byte of word k (i0 = k >> 1, i3 = k & 1) */
    uint32_t w[4];
    for (unsigned k = 0; k < 4u; k++) {
        const uint8_t *p = in + base[k];
        w[k] = (uint32_t)p[0] | ((uint32_t)p[2] << 8) | ((uint32_t)p[4] << 16) | ((uint32_t)p[6] << 24);
    }
    transpose(w);
    for (unsigned k = 0; k < 4u; k++) {
        uint32_t lo = w[k] & 0xFFFFu, hi = w[k] >> 16;
        s[2u * k] = lo | (lo << 16);
        s[2u * k + 1u] = hi | (hi << 16);
    }
    qs_aes128_wipe32(w, 4);
}

void qs_aes128_store(uint8_t out[16], const uint32_t s[8])
{
    static const uint8_t base[4] = {0, 8, 1, 9};
    uint32_t w[4];
    for (unsigned k = 0; k < 4u; k++)
        w[k] = (s[2u * k] & 0xFFFFu) | (s[2u * k + 1u] << 16);
    transpose(w);
    for (unsigned k = 0; k < 4u; k++) {
        uint8_t *p = out + base[k];
        p[0] = (uint8_t)w[k];
        p[2] = (uint8_t)(w[k] >> 8);
        p[4] = (uint8_t)(w[k] >> 16);
        p[6] = (uint8_t)(w[k] >> 24);
    }
    qs_aes128_wipe32(w, 4);
}

void qs_aes128_sub_bytes(uint32_t out[8], const uint32_t s[8])
{
    /* Boyar and Peralta, "A depth-16 circuit for the AES S-box" (eprint 2011/332): a linear
     * top layer (t1..t27), the shared nonlinear middle (m1..m63, 34 ANDs: the inversion in
     * GF(2^8) through GF(2^4)), a linear bottom layer (l0..l29) giving the affine map. The
     * names follow the paper so the gates can be checked line by line. The paper's u0 is the
     * most significant bit (s[7]) and its output s0 as well. */
    const uint32_t u0 = s[7], u1 = s[6], u2 = s[5], u3 = s[4];
    const uint32_t u4 = s[3], u5 = s[2], u6 = s[1], u7 = s[0];

    /* top linear layer: 27 XORs */
    const uint32_t t1 = u0 ^ u3, t2 = u0 ^ u5, t3 = u0 ^ u6, t4 = u3 ^ u5;
    const uint32_t t5 = u4 ^ u6, t6 = t1 ^ t5, t7 = u1 ^ u2, t8 = u7 ^ t6;
    const uint32_t t9 = u7 ^ t7, t10 = t6 ^ t7, t11 = u1 ^ u5, t12 = u2 ^ u5;
    const uint32_t t13 = t3 ^ t4, t14 = t6 ^ t11, t15 = t5 ^ t11, t16 = t5 ^ t12;
    const uint32_t t17 = t9 ^ t16, t18 = u3 ^ u7, t19 = t7 ^ t18, t20 = t1 ^ t19;
    const uint32_t t21 = u6 ^ u7, t22 = t7 ^ t21, t23 = t2 ^ t22, t24 = t2 ^ t10;
    const uint32_t t25 = t20 ^ t17, t26 = t3 ^ t16, t27 = t1 ^ t12;

    /* nonlinear middle: 29 XORs, 34 ANDs */
    const uint32_t m1 = t13 & t6, m2 = t23 & t8, m3 = t14 ^ m1, m4 = t19 & u7;
    const uint32_t m5 = m4 ^ m1, m6 = t3 & t16, m7 = t22 & t9, m8 = t26 ^ m6;
    const uint32_t m9 = t20 & t17, m10 = m9 ^ m6, m11 = t1 & t15, m12 = t4 & t27;
    const uint32_t m13 = m12 ^ m11, m14 = t2 & t10, m15 = m14 ^ m11, m16 = m3 ^ m2;
    const uint32_t m17 = m5 ^ t24, m18 = m8 ^ m7, m19 = m10 ^ m15, m20 = m16 ^ m13;
    const uint32_t m21 = m17 ^ m15, m22 = m18 ^ m13, m23 = m19 ^ t25, m24 = m22 ^ m23;
    const uint32_t m25 = m22 & m20, m26 = m21 ^ m25, m27 = m20 ^ m21, m28 = m23 ^ m25;
    const uint32_t m29 = m28 & m27, m30 = m26 & m24, m31 = m20 & m23, m32 = m27 & m31;
    const uint32_t m33 = m27 ^ m25, m34 = m21 & m22, m35 = m24 & m34, m36 = m24 ^ m25;
    const uint32_t m37 = m21 ^ m29, m38 = m32 ^ m33, m39 = m23 ^ m30, m40 = m35 ^ m36;
    const uint32_t m41 = m38 ^ m40, m42 = m37 ^ m39, m43 = m37 ^ m38, m44 = m39 ^ m40;
    const uint32_t m45 = m42 ^ m41;
    const uint32_t m46 = m44 & t6, m47 = m40 & t8, m48 = m39 & u7, m49 = m43 & t16;
    const uint32_t m50 = m38 & t9, m51 = m37 & t17, m52 = m42 & t15, m53 = m45 & t27;
    const uint32_t m54 = m41 & t10, m55 = m44 & t13, m56 = m40 & t23, m57 = m39 & t19;
    const uint32_t m58 = m43 & t3, m59 = m38 & t22, m60 = m37 & t20, m61 = m42 & t1;
    const uint32_t m62 = m45 & t4, m63 = m41 & t2;

    /* bottom linear layer: 34 XORs and 4 XNORs (the affine constant 0x63 = bits 6, 5, 1, 0) */
    const uint32_t l0 = m61 ^ m62, l1 = m50 ^ m56, l2 = m46 ^ m48, l3 = m47 ^ m55;
    const uint32_t l4 = m54 ^ m58, l5 = m49 ^ m61, l6 = m62 ^ l5, l7 = m46 ^ l3;
    const uint32_t l8 = m51 ^ m59, l9 = m52 ^ m53, l10 = m53 ^ l4, l11 = m60 ^ l2;
    const uint32_t l12 = m48 ^ m51, l13 = m50 ^ l0, l14 = m52 ^ m61, l15 = m55 ^ l1;
    const uint32_t l16 = m56 ^ l0, l17 = m57 ^ l1, l18 = m58 ^ l8, l19 = m63 ^ l4;
    const uint32_t l20 = l0 ^ l1, l21 = l1 ^ l7, l22 = l3 ^ l12, l23 = l18 ^ l2;
    const uint32_t l24 = l15 ^ l9, l25 = l6 ^ l10, l26 = l7 ^ l9, l27 = l8 ^ l10;
    const uint32_t l28 = l11 ^ l14, l29 = l11 ^ l17;

    out[7] = l6 ^ l24;
    out[6] = ~(l16 ^ l26);
    out[5] = ~(l19 ^ l28);
    out[4] = l6 ^ l21;
    out[3] = l20 ^ l22;
    out[2] = l25 ^ l29;
    out[1] = ~(l13 ^ l27);
    out[0] = ~(l6 ^ l23);
}

/* ShiftRows of one slice: row r (nibble r) rotates by r columns, new (r, c) = old (r, c + r
 * mod 4), i.e. nibble r rotates right by r bits. Done as two steps of one rotation each (rows 1
 * and 3 by 1, then rows 2 and 3 by 2): 2 masked terms per step instead of 6 for the rows one by
 * one. The masks repeat in both halves, so the upper copy is shifted the same way. */
static inline uint32_t shift_rows1(uint32_t x)
{
    x = (x & 0x0F0F0F0Fu) | ((x >> 1) & 0x70707070u) | ((x << 3) & 0x80808080u);
    return (x & 0x00FF00FFu) | ((x >> 2) & 0x33003300u) | ((x << 2) & 0xCC00CC00u);
}

/* ShiftRows, MixColumns and AddRoundKey of rounds 1..9 in one pass over the slices (each
 * slice read once, written once). MixColumns: out(r) = 2 a(r) + 3 a(r+1) + a(r+2) + a(r+3)
 * per column, rows mod 4. With d = a + a(r+1) that is 2 d(r) + a(r+1) + d(r+2); a(r+k) of
 * the whole state is the 16-bit rotation right by 4k, one 32-bit rotation here. Multiplying
 * by 2 moves slice b to b + 1 and adds the old top slice into slices 0, 1, 3 and 4
 * (x^8 = x^4 + x^3 + x + 1). */
static void shift_mix_add(uint32_t s[8], const uint32_t rk[8])
{
    uint32_t d[8], e[8];
    for (unsigned b = 0; b < 8u; b++) {
        uint32_t a = shift_rows1(s[b]), a1 = ror32(a, 4);
        d[b] = a ^ a1;
        e[b] = a1 ^ ror32(d[b], 8) ^ rk[b];
    }
    s[0] = d[7] ^ e[0];
    s[1] = d[0] ^ d[7] ^ e[1];
    s[2] = d[1] ^ e[2];
    s[3] = d[2] ^ d[7] ^ e[3];
    s[4] = d[3] ^ d[7] ^ e[4];
    s[5] = d[4] ^ e[5];
    s[6] = d[5] ^ e[6];
    s[7] = d[6] ^ e[7];
}

void qs_aes128_encrypt_slices(const qs_aes128_key *ks, uint32_t s[8])
{
    for (unsigned b = 0; b < 8u; b++)
        s[b] ^= ks->rk[0][b];
    for (unsigned r = 1; r < QS_AES128_ROUNDS; r++) {
        qs_aes128_sub_bytes(s, s);
        shift_mix_add(s, ks->rk[r]);
    }
    qs_aes128_sub_bytes(s, s); /* the last round has no MixColumns */
    for (unsigned b = 0; b < 8u; b++)
        s[b] = shift_rows1(s[b]) ^ ks->rk[QS_AES128_ROUNDS][b];
}

qs_err qs_aes128_init(qs_aes128_key *ks, const uint8_t key[QS_AES128_KEY_BYTES])
{
    if (!ks || !key)
        return QS_EINVAL;
    /* FIPS-197 5.2 on one round key at a time: w[i] = w[i-4] ^ (i % 4 ? w[i-1] :
     * SubWord(RotWord(w[i-1])) ^ Rcon). SubWord runs the S-box circuit on the previous round
     * key's slices (all 16 bytes at the cost of 4; only w[i-1]'s are used), so key bytes never
     * index a table either. The round constant is public (it depends only on the round
     * number); it is doubled with a mask all the same, so the loop has no branch. */
    uint8_t rk[16], sb[16], t[4];
    uint32_t s[8];
    uint32_t rcon = 1u;
    for (unsigned i = 0; i < 16u; i++)
        rk[i] = key[i];
    qs_aes128_load(ks->rk[0], rk);
    for (unsigned r = 1; r <= QS_AES128_ROUNDS; r++) {
        qs_aes128_sub_bytes(s, ks->rk[r - 1u]);
        qs_aes128_store(sb, s);
        t[0] = (uint8_t)(sb[13] ^ rcon), t[1] = sb[14], t[2] = sb[15], t[3] = sb[12]; /* RotWord */
        rcon = ((rcon << 1) ^ (0x11Bu & (0u - (rcon >> 7)))) & 0xFFu;
        for (unsigned j = 0; j < 16u; j++) {
            rk[j] = (uint8_t)(rk[j] ^ t[j & 3u]);
            t[j & 3u] = rk[j]; /* the next word XORs in the one just made */
        }
        qs_aes128_load(ks->rk[r], rk);
    }
    qs_aes128_wipe8(rk, sizeof rk);
    qs_aes128_wipe8(sb, sizeof sb);
    qs_aes128_wipe8(t, sizeof t);
    qs_aes128_wipe32(s, 8);
    return QS_OK;
}

qs_err qs_aes128_encrypt(const qs_aes128_key *ks, const uint8_t in[QS_AES128_BLOCK_BYTES],
                         uint8_t out[QS_AES128_BLOCK_BYTES])
{
    if (!ks || !in || !out)
        return QS_EINVAL;
    uint32_t s[8];
    qs_aes128_load(s, in);
    qs_aes128_encrypt_slices(ks, s);
    qs_aes128_store(out, s);
    qs_aes128_wipe32(s, 8);
    return QS_OK;
}

void qs_aes128_wipe(qs_aes128_key *ks)
{
    if (ks)
        qs_aes128_wipe32(&ks->rk[0][0], sizeof ks->rk / sizeof ks->rk[0][0]);
}

void qs_aes128_wipe32(uint32_t *p, size_t n)
{
    volatile uint32_t *v = p;
    for (size_t i = 0; i < n; i++)
        v[i] = 0u;
}

void qs_aes128_wipe8(uint8_t *p, size_t n)
{
    volatile uint8_t *v = p;
    for (size_t i = 0; i < n; i++)
        v[i] = 0u;
}
