/* SPDX-License-Identifier: MIT */
/* The Phong family's base (phong_base.h): plane setup. */
#include "qshade/config.h"
#include "../needs.h"
#include "phong_base.h"
#if QS_NEED_PHONG_BASE

void qs_phong_planes(qs_plane pl[3], qs_plane col[3], const qs_plane_basis *b, const int32_t n_q29[3][3],
                     const uint32_t rgb_q16[3][3], int32_t n_shift)
{
    for (int k = 0; k < 3; k++) {
        int32_t val[3];
        for (int i = 0; i < 3; i++)
            val[i] = n_shift >= 0 ? qs_u2s((uint32_t)n_q29[i][k] << n_shift) : n_q29[i][k] >> -n_shift;
        qs_plane_fit(&pl[k], b, val);
        int32_t c[3] = {(int32_t)rgb_q16[0][k], (int32_t)rgb_q16[1][k], (int32_t)rgb_q16[2][k]};
        qs_plane_fit(&col[k], b, c);
    }
}
#endif
