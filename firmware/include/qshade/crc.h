/* SPDX-License-Identifier: MIT */
/* qshade/crc.h - the CRC-32 that checks the mesh blob and every protocol message. */
#ifndef QSHADE_CRC_H
#define QSHADE_CRC_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* CRC-32 (IEEE 802.3, reflected, init and xorout 0xFFFFFFFF) of len bytes; 0 for NULL.
 * Bitwise, no table (small flash); O(len). Cannot fail. */
uint32_t qs_crc32(const uint8_t *p, size_t len);

#ifdef __cplusplus
}
#endif

#endif
