/* SPDX-License-Identifier: MIT */
/* tests/unit/test_aes_count.h - the AES block counter of the crypto tests: every CMAC block of
 * cmac.c goes through qs_aes128_encrypt_slices, which a test binary linked with
 * -Wl,--wrap=qs_aes128_encrypt_slices (TEST_LIBS_<dir>/<test> in the Makefile) routes through
 * the wrapper below, so g_aes_blocks counts the blocks a call spends. Include once per test. */
#ifndef QSHADE_TEST_AES_COUNT_H
#define QSHADE_TEST_AES_COUNT_H

#include <stdint.h>
#include "qshade/cmac.h"

void __real_qs_aes128_encrypt_slices(const qs_aes128_key *ks, uint32_t s[8]);
void __wrap_qs_aes128_encrypt_slices(const qs_aes128_key *ks, uint32_t s[8]);
static unsigned long g_aes_blocks;
void __wrap_qs_aes128_encrypt_slices(const qs_aes128_key *ks, uint32_t s[8])
{
    g_aes_blocks++;
    __real_qs_aes128_encrypt_slices(ks, s);
}

#endif
