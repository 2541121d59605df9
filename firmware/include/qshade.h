/* SPDX-License-Identifier: MIT */
/* qshade.h - the public API in one include: every header of qshade/ in the module order of
 * tests/layering/modules.txt, which checks that none is missing. Not included:
 * qshade/introspect.h (internal states of the methods for the measurement tools, not a stable
 * API). Including only the headers a file uses works the same and compiles less. */
#ifndef QSHADE_H
#define QSHADE_H

#include "qshade/config.h"
#include "qshade/version.h"
#include "qshade/err.h"
#include "qshade/fixed.h"
#include "qshade/crc.h"
#include "qshade/cmac.h"
#include "qshade/auth.h"
#include "qshade/fb.h"
#include "qshade/raster.h"
#include "qshade/specular.h"
#include "qshade/vec.h"
#include "qshade/light.h"
#include "qshade/shade.h"
#include "qshade/mesh.h"
#include "qshade/scene.h"
#include "qshade/exec.h"
#include "qshade/hal.h"
#include "qshade/isotp.h"
#include "qshade/proto.h"
#include "qshade/panel.h"

#endif
