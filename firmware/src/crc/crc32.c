/* SPDX-License-Identifier: MIT */
/* CRC-32 of the wire formats (qshade/crc.h). */
#include "qshade/crc.h"

uint32_t qs_crc32(const uint8_t *p, size_t len)
{
    /* Bitwise reflected CRC-32, polynomial 0xEDB88320; 8 steps per byte, O(len). */
    uint32_t c = 0xFFFFFFFFu;
    if (!p)
        return 0u; /* CRC of nothing: 0xFFFFFFFF ^ 0xFFFFFFFF */
    for (size_t i = 0; i < len; i++) {
        c ^= p[i];
        for (unsigned k = 0; k < 8u; k++)
            c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return c ^ 0xFFFFFFFFu;
}
