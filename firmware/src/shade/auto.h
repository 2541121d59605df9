/* Internal: the per-triangle features and decision of the auto method (issue 10), shared by
 * auto.c, its table generator (sim/tools/qshade_trade.c autotable) and tests/unit/test_auto.c,
 * so that the generator bins its measurements exactly as the method reads them. */
#ifndef QSHADE_SRC_SHADE_AUTO_H
#define QSHADE_SRC_SHADE_AUTO_H

#include <stdbool.h>
#include <stdint.h>
#include "qshade/light.h"
#include "qshade/raster.h"
#include "qshade/shade.h"

/* Bins of the error tables (auto_table.h). Every bin index is clamped to its range.
 *   sig  normal spread s = 1 - min_ij(u_i . u_j) of the unit vertex normals (Q1.30, 0..2):
 *        bin = clamp(floor(log2(s_q30)) - 15, 0, 15): bin 0 below 2^-14, 15 from 2^0 (90 deg)
 *   z    n s (shininess times spread; ~ (angular size / highlight width)^2):
 *        bin = clamp(floor(log2(n s_q30)) - 24, 0, 11): bin 0 below 2^-5, 11 from 2^6
 *   p    peak^n, the largest specular factor N.H^n over the triangle (1 with H in the cone
 *        of the normals): 0 below 2^-12, then [2^-12, 2^-9), [2^-9, 2^-6), [2^-6, 2^-3),
 *        [2^-3, 2^-1), from 2^-1
 *   size largest extent of the (unclipped) triangle in px along x or y: <= 24, <= 96, more */
#define QS_AUTO_SIG_BINS 16
#define QS_AUTO_Z_BINS 12
#define QS_AUTO_P_BINS 6
#define QS_AUTO_SIZE_BINS 3
#define QS_AUTO_SIZE_EDGE0_PX 24
#define QS_AUTO_SIZE_EDGE1_PX 96

/* Error table entries: max error in 1/16 of an 8-bit step (0..254 = 0..15.9/255);
 * QS_AUTO_UNKNOWN: not measured or larger, never chosen. */
#define QS_AUTO_UNKNOWN 255u

/* Pseudo-method: gouraud-incr of the diffuse-only vertex colours (the specular term dropped). */
#define QS_AUTO_DIFFUSE_ONLY ((int)QS_METHOD_COUNT)

/* Default budget when qs_shade_opts.max_error_q8 is 0: 2/255 (Q24.8). */
#define QS_AUTO_DEFAULT_Q8 512u
/* Margin between a bound and the budget, 1/4 of a step (Q8): the tables are measured maxima. */
#define QS_AUTO_MARGIN_Q8 64u

typedef struct {
    bool ok;               /* false: a zero normal, normals not in a hemisphere, or NULLs:
                              only the fallback (phong) is safe */
    uint8_t sig, z, p, size; /* bins */
    uint32_t spread_q30;   /* s */
    uint32_t peak_q30;     /* peak^n, Q1.30 (2^30 = 1) */
    uint32_t area_px;      /* |area| in px (for the cost model), clipped to the clip rect's */
    int32_t diff_q24[3];   /* vertex diffuse factor ka + kd max(0, N.L), Q8.24 */
    int32_t spec_q24[3];   /* vertex specular ks N.H^n, Q8.24 (mat's specular implementation) */
} qs_auto_feat;

/* Features of triangle p (28.4, unclipped) with normals n_q29 (any length) under light and
 * mat; clip: the target's rect (for area_px). Cannot fail (ok = false for what it cannot
 * analyse). Cost: 3 normalizations, 6 dot products, the peak search of peak.h, 3 powers. */
void qs_auto_features(const qs_light *light, const qs_material *mat, const qs_pt_q4 p[3],
                      const int32_t n_q29[3][3], const qs_rect *clip, qs_auto_feat *f);

/* The method auto draws the triangle with (a qs_method, or QS_AUTO_DIFFUSE_ONLY), for the
 * budget max_error_q8 (Q24.8, 0 = QS_AUTO_DEFAULT_Q8), the fb format class rgb565 (true for
 * every 16-bit format and GRAY8), the base colours rgb_q16 (Q16.16) and the features f. If
 * bound_q8 is not NULL it gets the predicted max error (Q8, 1/255 = 256; UINT32_MAX for the
 * unanalysed fallback). Cannot fail. */
int qs_auto_choose(const qs_material *mat, const uint32_t rgb_q16[3][3], const qs_auto_feat *f,
                   uint32_t max_error_q8, bool rgb565, uint32_t *bound_q8);

/* Bin of a value as documented above (for the generator and the tests). */
uint8_t qs_auto_sig_bin(uint32_t spread_q30);
uint8_t qs_auto_z_bin(uint32_t spread_q30, uint32_t n);
uint8_t qs_auto_p_bin(uint32_t peak_q30);
uint8_t qs_auto_size_bin(uint32_t extent_px);

/* One candidate of the generated table: the method and its cost model, x86 instructions per
 * triangle t + a * area_px / 16 (callgrind, per format class: [0] RGB888, [1] RGB565). */
typedef struct {
    uint8_t method;   /* qs_method */
    uint32_t t[2];    /* per triangle (setup, spans), instructions */
    uint32_t a_x16[2]; /* per covered px, instructions x 16 */
} qs_auto_cand;

#endif
