/* SPDX-License-Identifier: MIT */
/* tests/unit/test_bytes.h - byte helpers the crypto tests share: hex strings to bytes and random
 * fills. Include after <cmocka.h>, <stdio.h> and test_rng.h. */
#ifndef QSHADE_TEST_BYTES_H
#define QSHADE_TEST_BYTES_H

#include <stddef.h>
#include <stdint.h>

/* "2b7e 1516 .." -> bytes; returns the count (spaces ignored; a bad digit or overflow fails the test) */
static size_t hex(uint8_t *out, size_t cap, const char *s)
{
    size_t n = 0;
    while (*s) {
        if (*s == ' ') {
            s++;
            continue;
        }
        unsigned v;
        assert_int_equal(sscanf(s, "%2x", &v), 1);
        assert_true(n < cap);
        out[n++] = (uint8_t)v;
        s += 2;
    }
    return n;
}

static void fill_rand(uint8_t *p, size_t n)
{
    for (size_t i = 0; i < n; i++)
        p[i] = (uint8_t)rnd();
}

#endif
