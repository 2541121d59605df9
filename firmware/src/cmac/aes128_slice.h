/* SPDX-License-Identifier: MIT */
/* aes128_slice.h - the bitsliced AES-128 state shared by aes128.c and cmac.c (internal).
 *
 * A 16-byte block is 8 slices, one per bit position b = 0 (LSB) .. 7 (MSB) of every byte: slice
 * b holds bit b of the 16 bytes, byte (row r, column c) = block byte 4c + r at bit 4r + c, so a
 * row is a nibble and "the next row of the same column" is 4 bits up. Each slice is a uint32_t
 * whose upper 16 bits repeat the lower 16: XOR, AND, NOT and the masked ShiftRows keep that
 * copy, and then every row rotation of MixColumns (a 16-bit rotation by 4, 8 or 12) is a
 * single 32-bit rotation. Round keys are stored in the same form. Every function here runs
 * the same instructions and touches the same addresses whatever the data (no branch, no index
 * on a bit of the state or the key). */
#ifndef QSHADE_CMAC_AES128_SLICE_H
#define QSHADE_CMAC_AES128_SLICE_H

#include <stddef.h>
#include <stdint.h>
#include "qshade/cmac.h"

/* Bytes in[0..15] (AES input order) into the sliced form s[8]. Cannot fail. ~70 operations. */
void qs_aes128_load(uint32_t s[8], const uint8_t in[16]);
/* The sliced state s[8] back into bytes out[0..15]; reads only the lower 16 bits of each slice.
 * Cannot fail. */
void qs_aes128_store(uint8_t out[16], const uint32_t s[8]);
/* out[8] = the AES S-box on all 32 bit positions of s[8] at once (s[b] = bit b of 32 bytes), as
 * the Boyar-Peralta boolean circuit: 128 gates, no table; out == s is allowed (every input is
 * read before the first output is written). Cannot fail. */
void qs_aes128_sub_bytes(uint32_t out[8], const uint32_t s[8]);
/* Encrypt the sliced block s[8] in place with the expanded key ks (10 rounds). Cannot fail. */
void qs_aes128_encrypt_slices(const qs_aes128_key *ks, uint32_t s[8]);
/* Zero n words / bytes at p through volatile stores, which the compiler must keep even where
 * p is not read again (a dead store would be dropped, and a plain loop may become a memset
 * call). Cannot fail. */
void qs_aes128_wipe32(uint32_t *p, size_t n);
void qs_aes128_wipe8(uint8_t *p, size_t n);

#endif
