/* SPDX-License-Identifier: MIT */
/* tests/ct/ct_cmac.c - constant-time check of qshade/cmac.h under valgrind's memcheck (the
 * ctgrind method): the key, the messages and the tags are marked undefined ("secret"), so
 * memcheck reports every conditional jump and every memory address computed from them (verify
 * one-shot and, as qshade/auth.h uses it, after incremental updates). Run by
 * tests/ct/check.sh on the host build at -O2 and -Os; a clean run means no branch and no
 * address in the machine code depends on a secret byte, for every length exercised. Only the
 * lengths (public) steer the code. With -DCT_PLANT a table lookup indexed by a key byte is
 * added, which the check must catch. */
#include <stdint.h>
#include <stdio.h>
#include <valgrind/memcheck.h>

#include "qshade/cmac.h"

#define SECRET(p, n) VALGRIND_MAKE_MEM_UNDEFINED((p), (n))
#define PUBLIC(p, n) VALGRIND_MAKE_MEM_DEFINED((p), (n))

static uint32_t rng = 0x2545F491u;
static uint8_t rnd8(void)
{
    rng ^= rng << 13, rng ^= rng >> 17, rng ^= rng << 5;
    return (uint8_t)rng;
}

int main(void)
{
    static uint8_t key[16], msg[300], tag[16], guess[16], blk[16];
    static qs_cmac_key k;
    unsigned bad = 0; /* API errors: the calls below must all succeed or fail as expected */
    for (unsigned i = 0; i < sizeof msg; i++)
        msg[i] = rnd8();
    for (unsigned i = 0; i < 16; i++)
        key[i] = rnd8(), guess[i] = rnd8(), blk[i] = rnd8();
    SECRET(key, sizeof key);
    SECRET(msg, sizeof msg);
    SECRET(guess, sizeof guess);
    SECRET(blk, sizeof blk);

#ifdef CT_PLANT
    static const uint8_t table[256] = {1};
    volatile uint8_t leak = table[key[3]]; /* a secret-indexed load: must be reported */
    (void)leak;
#endif

    bad += qs_cmac_key_init(&k, key) != QS_OK;
    bad += qs_aes128_encrypt(&k.aes, blk, blk) != QS_OK;
    for (size_t len = 0; len <= sizeof msg; len += len < 70 ? 1 : 23) {
        bad += qs_cmac_aes128(&k, msg, len, tag) != QS_OK;
        /* incremental, in pieces of 1..17 bytes */
        qs_cmac_ctx c;
        bad += qs_cmac_init(&c, &k) != QS_OK;
        for (size_t at = 0, p = 1; at < len; at += p, p = p % 17 + 1)
            bad += qs_cmac_update(&c, msg + at, at + p <= len ? p : len - at) != QS_OK;
        bad += qs_cmac_final(&c, tag) != QS_OK;
        /* verify against the right tag and against a secret guess; the verdict is the one
         * thing allowed to leave: made public only after the call */
        for (size_t tl = QS_CMAC_TAG_MIN_BYTES; tl <= QS_CMAC_TAG_BYTES; tl += 4) {
            qs_err e = qs_cmac_verify(&k, msg, len, tag, tl);
            PUBLIC(&e, sizeof e);
            bad += e != QS_OK;
            e = qs_cmac_verify(&k, msg, len, guess, tl);
            PUBLIC(&e, sizeof e);
            bad += e != QS_EAUTH && e != QS_OK;
            /* the same after incremental updates (a header, then the message) */
            bad += qs_cmac_init(&c, &k) != QS_OK;
            bad += qs_cmac_update(&c, msg, len < 10 ? len : 10) != QS_OK;
            bad += qs_cmac_update(&c, msg + (len < 10 ? len : 10), len < 10 ? 0 : len - 10) != QS_OK;
            e = qs_cmac_final_verify(&c, tl & 4u ? tag : guess, tl); /* right tag at 4, 12 */
            PUBLIC(&e, sizeof e);
            bad += tl & 4u ? e != QS_OK : e != QS_EAUTH && e != QS_OK;
        }
    }
    qs_cmac_key_wipe(&k);
    printf("ct_cmac: %u API errors\n", bad);
    return bad != 0;
}
