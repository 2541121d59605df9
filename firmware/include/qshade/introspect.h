/* SPDX-License-Identifier: MIT */
/* qshade/introspect.h - internal states of the methods, for measurement tools and tests.
 *
 * What the bench, the trade report (its auto table generator) and the slerp explorer read
 * from inside the methods, in one place, so that host tools use public headers only. Not a
 * stable API: it follows the methods it describes. */
#ifndef QSHADE_INTROSPECT_H
#define QSHADE_INTROSPECT_H

#include <stdbool.h>
#include <stdint.h>
#include "qshade/light.h"
#include "qshade/raster.h"
#include "qshade/shade.h"
#include "qshade/vec.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ==== gouraud-sierpinski ==================================================================== */

/* true if t is split into four lanes (its top lane spans QS_CFG_SHADE_SIERPINSKI_MIN_ROWS). */
bool qs_sierpinski_splits(const qs_raster_tri *t);

/* ==== phong-slerp: the kernel (docs/phong/slerp.md) =========================================
 * Along a piece of a span the unit normal turns at a constant angle theta per pixel on the
 * great circle through the exact (plane-interpolated, normalized) normals Na, Nb at its ends,
 * so every dot product x(t) = N(t).V obeys x(t+1) = 2 cos(theta) x(t) - x(t-1). It is run in
 * the difference form (exact in fixed point except for one product):
 *     D(t+1) = D(t) - d x(t),   x(t+1) = x(t) + D(t+1),   d = 2 - 2 cos(theta) = 4 sin^2(theta/2)
 * (the state holds x(t) and D(t) = x(t) - x(t-1); D(0) from the backward extrapolation x(-1))
 * Formats (why: docs/phong/slerp.md, the error-versus-span measurement):
 *   x, D   int64 Q3.61 (|v| < 4). Bound: |x| <= 1 + 2^-20 and |D| <= 2 sin(theta/2) + 2^-20 < 0.4
 *          (amplitude of the sinusoid <= 1, theta <= QS_SLERP_THETA_CAP); a 1-step piece has
 *          D = b - a, |D| <= 2, and the step past its last pixel gives |x| <= 3 < 4 (that x is
 *          never read: the product reads x(t) of a drawn pixel only).
 *   d      m * 2^-(s+31), m in [2^30, 2^31] (31 significant bits whatever theta: the
 *          coefficient's relative error 2^-31 shifts theta by 2^-32 relative, nothing), s in
 *          [2, 52]; d = 0 as m = 0. The product uses x >> 31 (Q1.30, |.| <= 2^30 + 2^11):
 *          hi * m < 2^62. Truncating x to Q30 perturbs d x by <= 2^-30 relative.
 * The per-step cos(theta) error of a plain Q30 coefficient (e / sin(theta) in angle, drift
 * ~ L^2 for small theta) is what this avoids. The restart (qs_shade_opts.slerp_restart_px) and
 * the model rule (qs_slerp_piece_ok) cut spans into pieces; each piece starts exactly. */

/* Default restart interval in px (qs_shade_opts.slerp_restart_px == 0), from the measured
 * kernel error (sim/tools/qshade_slerp.c curve, docs/phong/slerp.md): it grows about linearly,
 * ~4e-10 per px (sin(theta/2) held in Q32: its absolute rounding), whatever theta: worst 1.7e-7
 * in N.L, N.H at 256 px (1/45 of an 8-bit step at n = 1000, ks = 1/2), 8.7e-7 at 2048. A
 * restart costs one end normalization (< 1 instr/px at 256 px). */
#define QS_SLERP_RESTART_DEFAULT 256u
#define QS_SLERP_RESTART_MAX 2048u /* longer values act as 2048 (spans never exceed 2048 px) */

/* Spans of at most this many px are shaded by phong's exact per-pixel kernel: two ends, the
 * angle and the start cost about as much as normalizing 3 pixels (callgrind, docs/phong/slerp.md),
 * and hidden pixels (depth test) then cost nothing. */
#define QS_SLERP_SHORT_PX 3

/* Largest per-pixel angle the recurrence runs with: pi/8 (binary angle). Above it a piece is
 * halved. Keeps d < 0.153 (< 2^-2: the coefficient's shift s >= 1, |D| < 0.4). */
#define QS_SLERP_THETA_CAP ((uint32_t)1 << 28)
/* Largest angle between a piece's end normals: pi/2 (sin(phi) >= 2 phi / pi, so 1/sin(phi)
 * in the start values amplifies nothing). Above it a piece is halved. */
#define QS_SLERP_PHI_CAP ((uint32_t)1 << 30)
/* Below this angle between the ends (2^15 units = 4.8e-5 rad) the piece is linear in the dots:
 * the chord's sag phi^2 / 8 < 2.9e-10 there, and no division by sin(phi) ~ 0 happens. */
#define QS_SLERP_PHI_LINEAR ((uint32_t)1 << 15)
/* Model budget: the slerp's angular deviation from Phong's normalized linear interpolation,
 * bounded per piece by E = phi (|rho - 1| / 4 + phi^2 / 48) (rho: ratio of the end normals'
 * lengths; checked against dense double sampling, docs/phong/slerp.md), may move the colour by
 * at most this many 8-bit steps (Q8: 128 = 1/2 step): E 255 (kd + ks sqrt(n)) <= tol. */
#define QS_SLERP_MODEL_TOL_Q8 128u

/* One end of a piece: exact Phong normal at a pixel. */
typedef struct {
    q1_30_t dl, dh;  /* N.L, N.H (0, 0 for a zero normal: ambient only, as phong) */
    qs_vec3_q30 n;   /* unit normal (0 for a zero one) */
    uint64_t sq;     /* squared length of the interpolated normal, (Q2.29)^2 = Q58, < 3 * 2^62 */
} qs_slerp_end;

/* Recurrence state of one dot product: x, D in Q3.61. */
typedef struct {
    int64_t x, d;
} qs_slerp_acc;

/* d = m * 2^-(s + 31) (m = 0: d = 0). */
typedef struct {
    uint32_t m, s;
} qs_slerp_coef;

/* End from an interpolated normal in any int32 scale (the Q2.29 planes). Cannot fail. */
void qs_slerp_end_set(qs_slerp_end *e, const qs_light *light, int32_t nx, int32_t ny, int32_t nz);

/* End from a unit normal given directly (tests and the tool): sq = 2^58 (length 1). */
void qs_slerp_end_unit(qs_slerp_end *e, const qs_light *light, const qs_vec3_q30 *n);

/* Angle between the ends' unit normals, binary angle in [0, 2^31] (0..pi): h = sin(phi/2) =
 * |Nb - Na| / 2 from the exact chord, asin series (to h^13) for h <= 1/4, pi/2 - acos(h) up to
 * phi = pi/2, 2 acos(|Na + Nb| / 2) beyond (nearly opposite). Stays accurate as phi -> 0 and
 * -> pi: measured <= 3.3e-9 rad (tested 4e-9), where acos(Na.Nb) would give 1e-5 at 1e-4 rad.
 * A zero end gives 0. Cannot fail. */
uint32_t qs_slerp_angle(const qs_slerp_end *a, const qs_slerp_end *b);

/* Model-error budget of a material: E_max in Q20 radians (see QS_SLERP_MODEL_TOL_Q8),
 * clamped to 2^24 (kd = ks = 0: no limit). One 64-bit division. Cannot fail. */
uint32_t qs_slerp_emax_q20(const qs_material *mat);

/* true if the piece from a to b over `steps` px (b is `steps` px after a) may run the
 * recurrence: steps <= 1 (no interior pixel), or no zero end (both zero: constant), phi <=
 * QS_SLERP_PHI_CAP, phi / steps <= QS_SLERP_THETA_CAP and the model bound E <= emax. */
bool qs_slerp_piece_ok(const qs_slerp_end *a, const qs_slerp_end *b, uint32_t phi, uint32_t steps,
                       uint32_t emax_q20);

/* Start values for a piece the rule accepted: x(0) = a, x(steps) ~ b on the great circle,
 * theta = phi / steps (in 2^-40 turn), for N.L into l and N.H into h.
 * steps 1: D = b - a exactly (x(1) = b); phi < QS_SLERP_PHI_LINEAR: linear (d = 0). */
void qs_slerp_start(const qs_slerp_end *a, const qs_slerp_end *b, uint32_t phi, uint32_t steps,
                    qs_slerp_coef *k, qs_slerp_acc *l, qs_slerp_acc *h);

/* The dot product of the current pixel, Q1.30: |x| <= 1 + 2^-20 at every drawn pixel, so
 * |.| <= 2^30 + 2^10 (the state past a piece's last pixel is never read). */
static inline q1_30_t qs_slerp_hi(const qs_slerp_acc *a)
{
    return (q1_30_t)(a->x >> 31);
}

/* One pixel step: one 32x32->64 multiply, a shift, two 64-bit adds. */
static inline void qs_slerp_step(qs_slerp_acc *a, const qs_slerp_coef *k)
{
    a->d -= ((int64_t)qs_slerp_hi(a) * (int64_t)k->m) >> k->s; /* D(t+1) = D(t) - d x(t) */
    a->x += a->d;                                               /* x(t+1) = x(t) + D(t+1) */
}

/* ==== auto: the per-triangle features and decision ==========================================
 * Shared by auto.c, its table generator (qshade-trade autotable) and the tests, so that the
 * generator bins its measurements exactly as the method reads them. */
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
/* The largest area the cost model sees (px): the largest clip, 2048 x 2048. */
#define QS_AUTO_AREA_CAP_PX (1u << 22)

/* Margin between a bound and the budget, 1/4 of a step (Q8): the tables are measured maxima. */
#define QS_AUTO_MARGIN_Q8 64u

typedef struct {
    bool ok;               /* false: a zero normal, normals not in a hemisphere, or NULLs:
                              only the fallback (phong) is safe */
    uint8_t sig, z, p, size; /* bins */
    uint32_t spread_q30;   /* s */
    uint32_t peak_q30;     /* peak^n, Q1.30 (2^30 = 1) */
    uint32_t area_px;      /* |area| in px (for the cost model), at most QS_AUTO_AREA_CAP_PX */
    int32_t diff_q24[3];   /* vertex diffuse factor ka + kd max(0, N.L), Q8.24 */
    int32_t spec_q24[3];   /* vertex specular ks N.H^n, Q8.24 (mat's specular implementation) */
} qs_auto_feat;

/* Features of triangle p (28.4, unclipped) with normals n_q29 (any length) under light and
 * mat: they depend on the triangle, light and material only (never on a band or clip). Cannot
 * fail (ok = false for what it cannot analyse). Cost: 3 normalizations, 9 dot products, one
 * square root, and the peak search of peak.h where the cap bound leaves p above bin 0. */
void qs_auto_features(const qs_light *light, const qs_material *mat, const qs_pt_q4 p[3],
                      const int32_t n_q29[3][3], qs_auto_feat *f);

/* The method auto draws the triangle with (a qs_method, or QS_AUTO_DIFFUSE_ONLY), for the
 * budget max_error_q8 (Q24.8, 0 = QS_AUTO_DEFAULT_Q8), the fb format class rgb565 (true for
 * every 16-bit format and GRAY8), the base colours rgb_q16 (Q16.16) and the features f;
 * fd_table: phong-fd draws with its specular table (in a qs_draw_batch; else it is no candidate,
 * its cost being measured with the table). If bound_q8 is not NULL it gets the predicted max
 * error (Q8, 1/255 = 256; UINT32_MAX for the unanalysed fallback). Cannot fail. */
int qs_auto_choose(const qs_material *mat, const uint32_t rgb_q16[3][3], const qs_auto_feat *f,
                   uint32_t max_error_q8, bool rgb565, bool fd_table, uint32_t *bound_q8);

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

#ifdef __cplusplus
}
#endif

#endif
