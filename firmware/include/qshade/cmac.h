/* SPDX-License-Identifier: MIT */
/* qshade/cmac.h - AES-128 (encryption only, FIPS-197) and AES-CMAC (RFC 4493, NIST SP 800-38B)
 * with truncated-tag verification: the cryptographic core of authenticated CAN messages.
 *
 * Keys: a node expands its 16-byte key once (qs_cmac_key_init: AES round keys + CMAC subkeys
 * K1, K2) into caller storage and MACs every message with it. Nothing here allocates or keeps
 * state outside the caller's structs.
 *
 * Constant time (docs/cmac.md): the instructions executed and the addresses touched depend only
 * on the lengths passed (public), never on the key, the message or the tag. The S-box is a
 * boolean circuit on bitsliced state (Boyar-Peralta, 128 gates), so no table is indexed by
 * secret data; every shift and rotation is by a constant and nothing multiplies; the subkey
 * doubling uses a mask, not a branch; qs_cmac_verify and qs_cmac_final_verify compare every
 * tag byte (OR of XORs, no early exit). Checked on generated code: tests/ct/check.sh runs the
 * x86-64 build (-O2, -Os) under valgrind with key, message and tag marked secret. Out of scope: power and
 * electromagnetic side channels, fault injection.
 * Wiping (best effort, volatile stores the compiler must keep): the key expansion's buffers,
 * the block of qs_aes128_encrypt, L = E_K(0), the full tag in qs_cmac_verify and a finished
 * context; not the per-round temporaries (S-box spills, MixColumns arrays) in registers and
 * on the stack, which later calls overwrite. qs_cmac_key_wipe clears a key no longer needed.
 *
 * Cost (instructions counted under QEMU, -O2; docs/cmac.md has -Os and the method): one AES
 * block 4 700 on Cortex-M4, 7 300 on Cortex-M0+; a CMAC of n bytes is max(1, ceil(n / 16))
 * blocks plus about 350 (16 bytes: 5 000 / 7 700); qs_cmac_key_init 12 400 / 17 500. Flash
 * about 2.3 KB at -Os. Memory on a 32-bit target: qs_aes128_key 352 B, qs_cmac_key 384 B,
 * qs_cmac_ctx 56 B; stack at most about 420 B per call (Cortex-M0+), most of it the S-box
 * circuit's spilled temporaries.
 */
#ifndef QSHADE_CMAC_H
#define QSHADE_CMAC_H

#include <stddef.h>
#include <stdint.h>
#include "qshade/err.h"

#ifdef __cplusplus
extern "C" {
#endif

#define QS_AES128_KEY_BYTES 16u   /* AES-128 key */
#define QS_AES128_BLOCK_BYTES 16u /* AES block, CMAC block and full tag */
#define QS_AES128_ROUNDS 10u
#define QS_CMAC_TAG_BYTES 16u     /* the untruncated CMAC */
#define QS_CMAC_TAG_MIN_BYTES 4u  /* shortest tag qs_cmac_verify accepts (32 bits, as SecOC's
                                   * shortest profiles; SP 800-38B warns below 64 bits) */

/* Expanded AES-128 encryption key: 11 round keys in the bitsliced form (internal layout). */
typedef struct {
    uint32_t rk[QS_AES128_ROUNDS + 1u][8];
} qs_aes128_key;

/* A CMAC key: the AES key schedule and the subkeys K1 = dbl(E_K(0)), K2 = dbl(K1). */
typedef struct {
    qs_aes128_key aes;
    uint8_t k1[QS_AES128_BLOCK_BYTES];
    uint8_t k2[QS_AES128_BLOCK_BYTES];
} qs_cmac_key;

/* A CMAC in progress (init, update..., final). Holds a pointer to the key, which must stay
 * valid and unchanged until qs_cmac_final. Fields are internal. */
typedef struct {
    const qs_cmac_key *key;
    uint32_t x[8];                       /* CBC chaining value, bitsliced */
    uint8_t buf[QS_AES128_BLOCK_BYTES];  /* the last block seen so far: bytes 0..n-1 */
    uint8_t n;                           /* 0..16 bytes in buf; 16 = full, kept for final */
} qs_cmac_ctx;

/* ---- AES-128 --------------------------------------------------------------------------- */

/* Expand key[0..15] into *ks (FIPS-197 key expansion). QS_EINVAL for a NULL argument (then
 * *ks is untouched). Constant time; about 1.6 blocks (7 600 instructions on Cortex-M4). */
qs_err qs_aes128_init(qs_aes128_key *ks, const uint8_t key[QS_AES128_KEY_BYTES]);

/* out[0..15] = AES-128 encryption of in[0..15] under ks; in == out is allowed. QS_EINVAL for a
 * NULL argument (out untouched). Constant time; one block, see the cost above. */
qs_err qs_aes128_encrypt(const qs_aes128_key *ks, const uint8_t in[QS_AES128_BLOCK_BYTES],
                         uint8_t out[QS_AES128_BLOCK_BYTES]);

/* Zero *ks (volatile stores). NULL is ignored. Cannot fail. */
void qs_aes128_wipe(qs_aes128_key *ks);

/* ---- AES-CMAC -------------------------------------------------------------------------- */

/* Expand key[0..15] into *k: the AES schedule and the subkeys K1, K2 (one block encrypted).
 * QS_EINVAL for a NULL argument (*k untouched). Constant time. */
qs_err qs_cmac_key_init(qs_cmac_key *k, const uint8_t key[QS_AES128_KEY_BYTES]);

/* Zero *k (volatile stores). NULL is ignored. Cannot fail. */
void qs_cmac_key_wipe(qs_cmac_key *k);

/* Start a CMAC under k (expanded with qs_cmac_key_init). QS_EINVAL for a NULL argument (*ctx
 * untouched). O(1). */
qs_err qs_cmac_init(qs_cmac_ctx *ctx, const qs_cmac_key *k);

/* Feed msg[0..len-1], any length, in as many pieces as wanted: the tag equals the one-shot
 * tag of the concatenation. msg may be NULL when len is 0. QS_EINVAL for a NULL ctx, a
 * finished ctx (final was called; init starts it again) or NULL msg with len > 0 (ctx
 * unchanged). Time: one AES block per 16 bytes that complete a block and are followed by more
 * data, so O(len); the last block waits for final. */
qs_err qs_cmac_update(qs_cmac_ctx *ctx, const uint8_t *msg, size_t len);

/* tag[0..15] = the CMAC of everything fed; then *ctx is wiped and must be started again
 * before reuse. QS_EINVAL for a NULL argument or a finished ctx (tag and ctx untouched). One
 * AES block. */
qs_err qs_cmac_final(qs_cmac_ctx *ctx, uint8_t tag[QS_CMAC_TAG_BYTES]);

/* tag[0..15] = AES-CMAC of msg[0..len-1] under k (RFC 4493), in one call; msg may be NULL
 * when len is 0. Truncate by keeping the first bytes of tag. QS_EINVAL for NULL k or tag, or
 * NULL msg with len > 0 (tag untouched). Time: max(1, ceil(len / 16)) AES blocks. */
qs_err qs_cmac_aes128(const qs_cmac_key *k, const uint8_t *msg, size_t len,
                      uint8_t tag[QS_CMAC_TAG_BYTES]);

/* Check tag[0..tag_len-1] against the first tag_len bytes of the CMAC of msg[0..len-1].
 * QS_OK if equal, QS_EAUTH if not; QS_EINVAL for NULL k or tag, NULL msg with len > 0, or
 * tag_len outside QS_CMAC_TAG_MIN_BYTES..QS_CMAC_TAG_BYTES (4..16). The comparison reads every
 * byte whatever the data (no early exit), so its time tells nothing about how many leading
 * bytes matched. Time: as qs_cmac_aes128. */
qs_err qs_cmac_verify(const qs_cmac_key *k, const uint8_t *msg, size_t len, const uint8_t *tag,
                      size_t tag_len);

/* The same check for a CMAC fed piece by piece (init, update...): compare tag[0..tag_len-1]
 * with the first tag_len bytes of the CMAC of everything fed, then wipe *ctx as final does
 * (start it again before reuse). QS_OK if equal, QS_EAUTH if not; QS_EINVAL for NULL ctx or
 * tag, a finished ctx, or tag_len outside 4..16 (ctx unchanged). Constant time as
 * qs_cmac_verify (every tag byte compared); one AES block. For MAC inputs that are not one
 * contiguous buffer (a header and a message: qshade/auth.h). */
qs_err qs_cmac_final_verify(qs_cmac_ctx *ctx, const uint8_t *tag, size_t tag_len);

#ifdef __cplusplus
}
#endif

#endif
