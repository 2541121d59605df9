/* SPDX-License-Identifier: MIT */
/* Image support (not library code): memcpy, memmove, memset and memcmp for the test images.
 * gcc may emit calls to them for struct copies and simple loops even with -ffreestanding;
 * the library itself needs none (make check-freestanding links it without them), but the
 * images' own code (tests/firmware/) may. Byte loops, compiled without the loop-to-call
 * transformation so they do not call themselves. */
#include <stddef.h>

#define NO_LIBC_IDIOMS __attribute__((optimize("no-tree-loop-distribute-patterns")))

void *memcpy(void *restrict d, const void *restrict s, size_t n);
void *memmove(void *d, const void *s, size_t n);
void *memset(void *d, int c, size_t n);
int memcmp(const void *a, const void *b, size_t n);

NO_LIBC_IDIOMS void *memcpy(void *restrict d, const void *restrict s, size_t n)
{
    unsigned char *dp = d;
    const unsigned char *sp = s;
    while (n--) *dp++ = *sp++;
    return d;
}

NO_LIBC_IDIOMS void *memmove(void *d, const void *s, size_t n)
{
    unsigned char *dp = d;
    const unsigned char *sp = s;
    if (dp < sp)
        while (n--) *dp++ = *sp++;
    else
        while (n--) dp[n] = sp[n];
    return d;
}

NO_LIBC_IDIOMS void *memset(void *d, int c, size_t n)
{
    unsigned char *dp = d;
    while (n--) *dp++ = (unsigned char)c;
    return d;
}

int memcmp(const void *a, const void *b, size_t n)
{
    const unsigned char *x = a, *y = b;
    for (; n; n--, x++, y++)
        if (*x != *y) return *x < *y ? -1 : 1;
    return 0;
}
