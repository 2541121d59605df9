/* SPDX-License-Identifier: MIT */
/* The built library's version (qshade/version.h). */
#include "qshade/version.h"

uint32_t qs_version(void) { return (uint32_t)QS_VERSION; }
