/* SPDX-License-Identifier: MIT */
/* tests/unit/test_ossl.h - OpenSSL 3's AES-CMAC, the independent reference of the crypto tests
 * (libssl-dev; the tests that include this link -lcrypto). Include after <cmocka.h>. */
#ifndef QSHADE_TEST_OSSL_H
#define QSHADE_TEST_OSSL_H

#include <stddef.h>
#include <stdint.h>
#include <openssl/core_names.h>
#include <openssl/evp.h>
#include <openssl/params.h>

/* tag = AES-CMAC(key, m) by OpenSSL (mac: EVP_MAC_fetch(NULL, "CMAC", NULL)) */
static void ossl_cmac(EVP_MAC *mac, const uint8_t key[16], const uint8_t *m, size_t len, uint8_t tag[16])
{
    EVP_MAC_CTX *c = EVP_MAC_CTX_new(mac);
    assert_non_null(c);
    char cipher[] = "AES-128-CBC";
    OSSL_PARAM params[] = {OSSL_PARAM_construct_utf8_string(OSSL_MAC_PARAM_CIPHER, cipher, 0),
                           OSSL_PARAM_construct_end()};
    size_t out = 0;
    assert_int_equal(EVP_MAC_init(c, key, 16, params), 1);
    assert_int_equal(EVP_MAC_update(c, m, len), 1);
    assert_int_equal(EVP_MAC_final(c, tag, &out, 16), 1);
    assert_int_equal(out, 16);
    EVP_MAC_CTX_free(c);
}

#endif
