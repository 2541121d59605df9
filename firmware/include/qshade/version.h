/* SPDX-License-Identifier: MIT */
/* qshade/version.h - the library's version: semantic versioning (MAJOR changes break the API or
 * the wire protocol's compatibility, MINOR adds, PATCH fixes); CHANGELOG.md says what changed. */
#ifndef QSHADE_VERSION_H
#define QSHADE_VERSION_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define QS_VERSION_MAJOR 0
#define QS_VERSION_MINOR 2
#define QS_VERSION_PATCH 0
#define QS_VERSION_STRING "0.2.0"
/* MAJOR << 16 | MINOR << 8 | PATCH, for compile-time checks (#if QS_VERSION >= 0x000200) */
#define QS_VERSION ((QS_VERSION_MAJOR << 16) | (QS_VERSION_MINOR << 8) | QS_VERSION_PATCH)

/* The version the library was built as (QS_VERSION's encoding), to compare with the header
 * a program was compiled against. Cannot fail. */
uint32_t qs_version(void);

#ifdef __cplusplus
}
#endif

#endif
