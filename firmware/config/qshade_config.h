/* SPDX-License-Identifier: MIT */
/* Default qshade_config.h: everything compiled in (host builds, tests, the demo).
 * Copy this file next to your application and switch off what it does not use. */
#ifndef QSHADE_CONFIG_USER_H
#define QSHADE_CONFIG_USER_H
/* #define QS_CFG_METHOD_PHONG 0 */
#endif
