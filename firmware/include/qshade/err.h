/* SPDX-License-Identifier: MIT */
/* qshade/err.h - error codes shared by every qshade module.
 *
 * Every public function returns a qs_err (0 on success) or is documented as unable to fail.
 * A function that fails changes nothing observable (no partial draw, no state change). */
#ifndef QSHADE_ERR_H
#define QSHADE_ERR_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    QS_OK = 0,      /* success */
    QS_EINVAL = 1,  /* malformed argument: NULL pointer, bad enum, inconsistent sizes */
    QS_ERANGE = 2,  /* value outside its documented range (coordinate, n, coefficient) */
    QS_ENOSPC = 3,  /* caller-provided storage too small */
    QS_EPROTO = 4,  /* protocol or command-sequence violation */
    QS_EIO = 5,     /* a HAL transfer failed */
    QS_ENOTSUP = 6, /* feature or method compiled out by qshade_config.h */
    QS_EDEGEN = 7,  /* degenerate input refused where the API says so (e.g. zero normal) */
    QS_EAUTH = 8    /* authentication failed: a message's tag does not match (qshade/cmac.h) */
} qs_err;

/* Short constant name for an error code ("QS_ERANGE"); never NULL. Cannot fail. */
const char *qs_err_name(qs_err e);

#ifdef __cplusplus
}
#endif

#endif
