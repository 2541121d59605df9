/* SPDX-License-Identifier: MIT */
/* err.c - names of the qshade error codes. */
#include "qshade/err.h"

const char *qs_err_name(qs_err e)
{
    switch (e) {
    case QS_OK:
        return "QS_OK";
    case QS_EINVAL:
        return "QS_EINVAL";
    case QS_ERANGE:
        return "QS_ERANGE";
    case QS_ENOSPC:
        return "QS_ENOSPC";
    case QS_EPROTO:
        return "QS_EPROTO";
    case QS_EIO:
        return "QS_EIO";
    case QS_ENOTSUP:
        return "QS_ENOTSUP";
    case QS_EDEGEN:
        return "QS_EDEGEN";
    case QS_EAUTH:
        return "QS_EAUTH";
    default:
        return "QS_E?"; /* out-of-range value: still never NULL */
    }
}
