/* SPDX-License-Identifier: MIT */
/* The 3-D pipeline (see qshade/scene.h): vertex pass into caller scratch, then per band:
 * reject, clip, project, cull and draw each triangle through qs_draw_vtx. */
#include "qshade/scene.h"

#include "qshade/config.h"
#include "qshade/vec.h"
#include "../raster/edge_q8.h" /* the cull's determinant, inline */

/* Guard band: projected vertices stay within +-16384 px of the centre (raster limit 32767). */
#define QS_GUARD_PX 16384

enum { OUT_NEAR = 1, OUT_FAR = 2, OUT_XP = 4, OUT_XN = 8, OUT_YP = 16, OUT_YN = 32 };
#define QS_CLIP_PLANES 6
#define QS_CLIP_MAX_VERTS (3 + QS_CLIP_PLANES)

/* One prepared vertex: 44 bytes (QS_SCENE_VTX_BYTES). Colours are kept in Q8.8 (1/512 of an
 * 8-bit step of rounding) to save 6 bytes a vertex. */
typedef struct {
    int32_t eye[3];       /* Q16.16 eye position, |.| < 2^31 */
    int32_t n_q29[3];     /* eye normal (R * n): Q2.29, |.| < 2^31 */
    int32_t x_q4, y_q4;   /* projection (valid when out == 0) */
    uint32_t depth_q8;    /* 65535 * near / -z in Q16.8, < 2^24 */
    uint16_t rgb_q8[3];   /* Gouraud family: lit colour; flat, Phong: base colour; <= 255 << 8 */
    uint8_t out;          /* OUT_* planes this vertex violates */
    uint8_t sliver_map;   /* a draw qs_scene_depth_free accepts: bit k set when triangle
                             8 i + k is a sliver to draw first (map_slivers); else unread */
} scene_vtx;

typedef char scene_vtx_fits[sizeof(scene_vtx) <= QS_SCENE_VTX_BYTES ? 1 : -1];
typedef char scene_vtx_keeps_alignment[QS_SCENE_VTX_BYTES % 4 == 0 ? 1 : -1];

/* ---- transforms and camera ------------------------------------------------------------ */

void qs_xform_identity(qs_xform *x)
{
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) x->r[i][j] = i == j ? QS_Q30_ONE : 0;
        x->t[i] = 0;
    }
}

/* rn(a * b) for Q1.30 operands whose product stays below 2 in magnitude */
static int32_t mul30(int32_t a, int32_t b)
{
    return (int32_t)(((int64_t)a * b + ((int64_t)1 << 29)) >> 30);
}

qs_err qs_xform_rotate(qs_xform *x, int axis, qs_bangle_t angle)
{
    if (!x || axis < 0 || axis > 2) return QS_EINVAL;
    int32_t c = qs_cos_q30(angle), s = qs_sin_q30(angle);
    int i = (axis + 1) % 3, j = (axis + 2) % 3; /* the rotated plane (i, j) */
    /* rows i and j of R' = G * R, and the same for t: each result <= 1 (rotation), |t'| = |t| */
    for (int k = 0; k < 3; k++) {
        int32_t ri = x->r[i][k], rj = x->r[j][k];
        x->r[i][k] = mul30(c, ri) - mul30(s, rj);
        x->r[j][k] = mul30(s, ri) + mul30(c, rj);
    }
    int64_t ti = x->t[i], tj = x->t[j];
    x->t[i] = (int32_t)((c * ti - s * tj + ((int64_t)1 << 29)) >> 30);
    x->t[j] = (int32_t)((s * ti + c * tj + ((int64_t)1 << 29)) >> 30);
    return QS_OK;
}

qs_err qs_xform_translate(qs_xform *x, const q16_16_t d[3])
{
    if (!x || !d) return QS_EINVAL;
    int64_t t[3];
    for (int k = 0; k < 3; k++) {
        t[k] = (int64_t)x->t[k] + d[k];
        if (t[k] > INT32_MAX || t[k] < INT32_MIN) return QS_ERANGE;
    }
    for (int k = 0; k < 3; k++) x->t[k] = (int32_t)t[k];
    return QS_OK;
}

qs_err qs_camera_perspective(qs_camera *c, qs_bangle_t fovy, q16_16_t near_q16, q16_16_t far_q16,
                             uint16_t w, uint16_t h)
{
    if (!c) return QS_EINVAL;
    if (fovy == 0 || fovy >= 0x80000000u || near_q16 <= 0 || far_q16 <= near_q16 ||
        w == 0 || h == 0 || w > QS_FB_MAX_DIM || h > QS_FB_MAX_DIM)
        return QS_ERANGE;
    int64_t cs = qs_cos_q30(fovy / 2), sn = qs_sin_q30(fovy / 2); /* sn > 0 on (0, pi/2) */
    if (sn <= 0) return QS_ERANGE;
    int64_t focal = ((int64_t)h * 32768 * cs) / sn; /* (h/2) * cot in Q16: < 2^31 needed */
    if (focal > INT32_MAX) return QS_ERANGE;
    if (focal < 1) focal = 1; /* fovy within ~2^-16 of pi: the smallest focal length, 2^-16 px */
    c->near_q16 = near_q16;
    c->far_q16 = far_q16;
    c->focal_px_q16 = (q16_16_t)focal;
    c->width_px = w;
    c->height_px = h;
    return QS_OK;
}

/* ---- projection: one reciprocal per vertex ----------------------------------------------- */

typedef struct { uint32_t inv; int s; } recip_w; /* 1/w ~ inv * 2^s / 2^63, relative err < 2^-31 */

static recip_w recip_of(uint32_t w) /* w >= 1 */
{
    recip_w r;
    r.s = __builtin_clz(w);
    uint32_t wn = w << r.s; /* in [2^31, 2^32) */
    /* (2^63 - 1) / wn in (2^31 - 1, 2^32): the high word 2^31 - 1 < wn, a 64/32 division */
    r.inv = qs_udiv64_32(0x7FFFFFFFu, 0xFFFFFFFFu, wn, 0);
    return r;
}

/* rn(m / (w * 2^e)) for |m| < 2^63, e >= 0: m is cut to 31 significant bits first, so the
 * product with inv stays below 2^63. */
static inline __attribute__((always_inline)) int64_t div_w(int64_t m, recip_w r, int e)
{
    uint64_t a = m < 0 ? 0u - (uint64_t)m : (uint64_t)m;
    int sh = a >> 31 ? 33 - __builtin_clzll(a) : 0; /* a >> sh < 2^31 */
    uint64_t p = (a >> sh) * r.inv;                  /* < 2^63 */
    int rs = 63 + e - r.s - sh;                      /* >= 0: s <= 31, sh <= 32 */
    /* rs >= 64: the quotient is below one unit (p < 2^63); shifting by 64+ would be UB */
    uint64_t q = rs >= 64 ? 0 : rs > 0 ? (p + ((uint64_t)1 << (rs - 1))) >> rs : p;
    return m < 0 ? -(int64_t)q : (int64_t)q;
}

static uint8_t outcode(const qs_camera *cam, const int32_t eye[3])
{
    int64_t w = -(int64_t)eye[2];
    int64_t g = (int64_t)QS_GUARD_PX * w;                       /* < 2^46 */
    int64_t fx = ((int64_t)cam->focal_px_q16 * eye[0]) >> 16;   /* px * units, < 2^46 */
    int64_t fy = ((int64_t)cam->focal_px_q16 * eye[1]) >> 16;
    uint8_t o = 0;
    if (w < cam->near_q16) o |= OUT_NEAR;
    if (w > cam->far_q16) o |= OUT_FAR;
    if (fx > g) o |= OUT_XP;
    if (-fx > g) o |= OUT_XN;
    if (fy > g) o |= OUT_YP;
    if (-fy > g) o |= OUT_YN;
    return o;
}

/* Screen position and depth of an eye point in front of the near plane, inside the guard. */
static void project(const qs_camera *cam, scene_vtx *v)
{
    int64_t w = -(int64_t)v->eye[2];
    if (w < cam->near_q16) w = cam->near_q16; /* clipped points may round a hair below */
    recip_w r = recip_of((uint32_t)w);
    /* x_q4 = 16 * focal * x / w = (focal_q16 * x_q16) / (w * 2^12); |.| <= 16 * guard */
    v->x_q4 = cam->width_px * 8 + (int32_t)div_w((int64_t)cam->focal_px_q16 * v->eye[0], r, 12);
    v->y_q4 = cam->height_px * 8 - (int32_t)div_w((int64_t)cam->focal_px_q16 * v->eye[1], r, 12);
    /* depth_q8 = 65535 * 256 * near / w <= 65535 * 256 < 2^24 */
    int64_t d = div_w((int64_t)65535 * 256 * cam->near_q16, r, 0);
    v->depth_q8 = d > 65535 * 256 ? 65535u * 256u : (uint32_t)d;
}

/* field by field: a struct copy may become a memcpy call */
static void material_with(qs_material *d, const qs_material *s, const uint8_t *rgb)
{
    d->ka = s->ka, d->kd = s->kd, d->ks = s->ks, d->n = s->n, d->spec = s->spec;
    for (int k = 0; k < 3; k++) d->rgb[k] = rgb ? rgb[k] : s->rgb[k];
}

/* ---- vertex pass ------------------------------------------------------------------------- */

/* The checks both calls make (O(1)): pointers, alignment, method, scratch size. */
static qs_err check_common(const qs_scene_params *sp, const qs_mesh *m, const void *scratch,
                           size_t scratch_bytes)
{
    if (!sp || !sp->cam || !sp->mv || !sp->light || !sp->mat || !m || !scratch) return QS_EINVAL;
    if (((uintptr_t)scratch & 3u) != 0) return QS_EINVAL;
    if ((unsigned)sp->method >= QS_METHOD_COUNT || (unsigned)sp->cull > QS_CULL_FRONT) return QS_EINVAL;
    if (!qs_method_available(sp->method)) return QS_ENOTSUP;
    if ((size_t)m->n_vert * QS_SCENE_VTX_BYTES > scratch_bytes) return QS_ENOSPC;
    return QS_OK;
}

/* Eye position of vertex i: false if a coordinate leaves int32. pm = pos * scale < 2^31
 * (qs_mesh_check); Q30 * Q16 products < 2^61, the sum of three < 2^63. */
static inline bool eye_of(const qs_xform *x, const qs_mesh *m, uint32_t i, int32_t eye[3])
{
    const int16_t *p = &m->pos[3 * i];
    int64_t pm[3];
    for (int k = 0; k < 3; k++) pm[k] = (int64_t)p[k] * m->scale;
    for (int r = 0; r < 3; r++) {
        int64_t s = (int64_t)x->r[r][0] * pm[0] + (int64_t)x->r[r][1] * pm[1] + (int64_t)x->r[r][2] * pm[2];
        int64_t v = ((s + ((int64_t)1 << 29)) >> 30) + x->t[r];
        if (v > INT32_MAX || v < INT32_MIN) return false;
        eye[r] = (int32_t)v;
    }
    return true;
}

/* true if no vertex of m can leave int32 in eye space under x: with M = max |pos| * scale
 * (< 2^31), |eye_r| <= (sum_k |r_rk|) * M / 2^30 + 1 + |t_r| (the rounding adds at most 1).
 * sum_k |r_rk| <= 3 * 2^31, so the product stays below 3 * 2^62 < 2^64. O(n_vert), a few
 * instructions a vertex, instead of a second transform pass. */
static bool eye_fits(const qs_xform *x, const qs_mesh *m, uint32_t maxabs)
{
    uint64_t mm = (uint64_t)maxabs * (uint32_t)m->scale; /* < 2^31 */
    for (int r = 0; r < 3; r++) {
        uint64_t b = 0;
        for (int k = 0; k < 3; k++) b += x->r[r][k] < 0 ? 0u - (uint64_t)(int64_t)x->r[r][k] : (uint64_t)x->r[r][k];
        uint64_t t = x->t[r] < 0 ? 0u - (uint64_t)(int64_t)x->t[r] : (uint64_t)x->t[r];
        if (((b * mm) >> 30) + 1u + t > (uint64_t)INT32_MAX) return false;
    }
    return true;
}

/* Colour marker of a vertex no drawable triangle uses (no colour is above 255 << 8). */
#define VTX_UNLIT 0xFFFFu

/* true if draw_one rejects (a, b, c) by its winding: zero area, or culled. */
static bool culled(const qs_scene_params *sp, int64_t det)
{
    if (det == 0) return true;
    /* front faces (counter-clockwise in eye space) are clockwise on the y-down screen: det < 0 */
    bool back = det > 0;
    return (sp->cull == QS_CULL_BACK && back) || (sp->cull == QS_CULL_FRONT && !back);
}

static int64_t det_of(const scene_vtx *a, const scene_vtx *b, const scene_vtx *c)
{
    qs_pt_q4 p[3];
    p[0].x_q4 = a->x_q4, p[0].y_q4 = a->y_q4;
    p[1].x_q4 = b->x_q4, p[1].y_q4 = b->y_q4;
    p[2].x_q4 = c->x_q4, p[2].y_q4 = c->y_q4;
    return qs_edge_q8_inline(&p[0], &p[1], &p[2]);
}

/* Mark (colour != VTX_UNLIT) the vertices of every triangle qs_scene_draw may read the colour
 * of: not wholly outside one plane, and clipped or not culled (the same outcodes, positions,
 * winding and cull rule as draw). Gouraud lights only those: on a closed mesh about half the
 * vertices face away. O(n_tri). */
static void mark_used(const qs_scene_params *sp, const qs_mesh *m, scene_vtx *vc)
{
    for (uint32_t t = 0; t < m->n_tri; t++) {
        scene_vtx *a = &vc[m->idx[3 * t]], *b = &vc[m->idx[3 * t + 1]], *c = &vc[m->idx[3 * t + 2]];
        if (a->out & b->out & c->out) continue;
        if (!(a->out | b->out | c->out) && culled(sp, det_of(a, b, c))) continue;
        a->rgb_q8[0] = b->rgb_q8[0] = c->rgb_q8[0] = 0;
    }
}

#if QS_CFG_SCENE_DEPTH_FREE
static void map_slivers(const qs_scene_params *sp, const qs_mesh *m, scene_vtx *vc);
#endif

qs_err qs_scene_prepare(const qs_scene_params *sp, const qs_mesh *m, void *scratch,
                        size_t scratch_bytes)
{
    uint32_t pos_max = 0; /* the largest |pos| component: the transform's range bound */
    qs_err e = check_common(sp, m, scratch, scratch_bytes);
    if (e == QS_OK) e = qs_mesh_check_max(m, &pos_max);
    if (e != QS_OK) return e;
    const qs_xform *x = sp->mv;
    /* a lit colour per vertex, or the base colour (with the normal, always kept) for the
     * methods that light the triangle themselves */
    bool base = qs_method_takes_base(sp->method);
    scene_vtx *out = (scene_vtx *)scratch;
    int32_t eye[3];
    /* an error leaves the scratch untouched: check every vertex first unless a bound proves
     * that none can leave int32 (the usual case: one transform pass) */
    if (!eye_fits(x, m, pos_max))
        for (uint32_t i = 0; i < m->n_vert; i++)
            if (!eye_of(x, m, i, eye)) return QS_ERANGE;
    for (uint32_t i = 0; i < m->n_vert; i++) {
        scene_vtx *o = &out[i];
        (void)eye_of(x, m, i, eye); /* cannot fail now */
        const q1_14_t *n = &m->nrm[3 * i];
        for (int r = 0; r < 3; r++) {
            o->eye[r] = eye[r];
            /* Q30 * Q14 = Q44, |R n| <= |n| < 2^15.8 -> Q29 < 2^31 */
            int64_t s = (int64_t)x->r[r][0] * n[0] + (int64_t)x->r[r][1] * n[1] +
                        (int64_t)x->r[r][2] * n[2];
            o->n_q29[r] = (int32_t)((s + (1 << 14)) >> 15);
        }
        o->out = outcode(sp->cam, o->eye);
        if (o->out == 0) project(sp->cam, o);
        if (base) { /* base colour: flat lights per triangle, the others as they need */
            const uint8_t *rgb = m->rgb ? &m->rgb[3 * i] : sp->mat->rgb;
            for (int k = 0; k < 3; k++) o->rgb_q8[k] = (uint16_t)(rgb[k] << 8);
        } else {
            o->rgb_q8[0] = VTX_UNLIT;
        }
    }
#if QS_CFG_SCENE_DEPTH_FREE
    map_slivers(sp, m, out); /* a pass over the triangles, for a mesh qs_scene_depth_free accepts */
#endif
    if (base) return QS_OK;
    mark_used(sp, m, out);
    for (uint32_t i = 0; i < m->n_vert; i++) {
        scene_vtx *o = &out[i];
        if (o->rgb_q8[0] == VTX_UNLIT) { /* never read by qs_scene_draw: a defined value */
            o->rgb_q8[0] = o->rgb_q8[1] = o->rgb_q8[2] = 0;
            continue;
        }
        qs_material mv;
        material_with(&mv, sp->mat, m->rgb ? &m->rgb[3 * i] : 0);
        uint32_t lit[3]; /* <= 255 << 16: rn to Q8.8 stays <= 255 << 8 */
        qs_light_normal(sp->light, &mv, o->n_q29[0], o->n_q29[1], o->n_q29[2], lit);
        for (int k = 0; k < 3; k++) o->rgb_q8[k] = (uint16_t)((lit[k] + 128u) >> 8);
    }
    return QS_OK;
}

/* ---- clipping ---------------------------------------------------------------------------- */

/* Signed distance of v to plane k (>= 0 inside), int64 in Q16 eye units (times px for guards). */
static int64_t plane_dist(const qs_camera *cam, const scene_vtx *v, int k)
{
    int64_t w = -(int64_t)v->eye[2];
    int64_t g = (int64_t)QS_GUARD_PX * w;
    int64_t fx = ((int64_t)cam->focal_px_q16 * v->eye[0]) >> 16;
    int64_t fy = ((int64_t)cam->focal_px_q16 * v->eye[1]) >> 16;
    switch (k) {
    case 0: return w - cam->near_q16;
    case 1: return cam->far_q16 - w;
    case 2: return g - fx;
    case 3: return g + fx;
    case 4: return g - fy;
    default: return g + fy;
    }
}

static int32_t lerp32(int32_t a, int32_t b, int64_t t_q30)
{
    /* |b - a| < 2^32, t <= 2^30: product < 2^62 */
    return (int32_t)(a + ((((int64_t)b - a) * t_q30 + ((int64_t)1 << 29)) >> 30));
}

/* The point where edge a (inside, da >= 0) -> b (outside, db < 0) meets the plane. */
static void clip_point(const scene_vtx *a, const scene_vtx *b, int64_t da, int64_t db, scene_vtx *o)
{
    uint64_t num = (uint64_t)da, den = (uint64_t)(da - db); /* den > num >= 0, den < 2^48 */
    int sh = den >> 32 ? 32 - __builtin_clzll(den) : 0;     /* den >> sh < 2^32 */
    num >>= sh;
    den >>= sh;
    int64_t t = den ? (int64_t)((num << 30) / den) : 0; /* t in [0, 2^30], one division */
    for (int k = 0; k < 3; k++) {
        o->eye[k] = lerp32(a->eye[k], b->eye[k], t);
        o->n_q29[k] = lerp32(a->n_q29[k], b->n_q29[k], t);
        o->rgb_q8[k] = (uint16_t)lerp32(a->rgb_q8[k], b->rgb_q8[k], t); /* between the two */
    }
}

static void copy_vtx(scene_vtx *d, const scene_vtx *s)
{
    for (int k = 0; k < 3; k++) d->eye[k] = s->eye[k], d->n_q29[k] = s->n_q29[k], d->rgb_q8[k] = s->rgb_q8[k];
    d->x_q4 = s->x_q4, d->y_q4 = s->y_q4, d->depth_q8 = s->depth_q8, d->out = s->out;
}

/* Sutherland-Hodgman against the planes in `mask`; returns the vertex count (0..9) in poly. */
static int clip_poly(const qs_camera *cam, uint32_t mask, scene_vtx poly[QS_CLIP_MAX_VERTS], int n)
{
    scene_vtx tmp[QS_CLIP_MAX_VERTS];
    for (int k = 0; k < QS_CLIP_PLANES && n > 0; k++) {
        if (!(mask & (1u << k))) continue;
        int m = 0;
        for (int i = 0; i < n; i++) {
            const scene_vtx *a = &poly[i], *b = &poly[(i + 1) % n];
            int64_t da = plane_dist(cam, a, k), db = plane_dist(cam, b, k);
            if (da >= 0) copy_vtx(&tmp[m++], a);
            if ((da >= 0) != (db >= 0)) {
                if (da >= 0) clip_point(a, b, da, db, &tmp[m]);
                else clip_point(b, a, db, da, &tmp[m]);
                m++;
            }
        }
        /* each plane adds at most one vertex to a convex polygon: m <= n + 1 <= 9 */
        for (int i = 0; i < m; i++) copy_vtx(&poly[i], &tmp[i]);
        n = m;
    }
    for (int i = 0; i < n; i++) {
        poly[i].out = 0;
        project(cam, &poly[i]);
    }
    return n;
}

/* ---- triangles --------------------------------------------------------------------------- */

static inline void to_vtx(const scene_vtx *s, qs_vtx *d, bool normals)
{
    d->p.x_q4 = s->x_q4;
    d->p.y_q4 = s->y_q4;
    d->depth_q8 = s->depth_q8;
    for (int k = 0; k < 3; k++) d->rgb_q16[k] = (uint32_t)s->rgb_q8[k] << 8;
    for (int k = 0; k < 3; k++) d->n_q29[k] = normals ? s->n_q29[k] : 0;
}

/* flat: lighting of the normalized mean of the normalized vertex normals, with the mean base
 * colour (held in rgb_q16 by the vertex pass) */
/* The band a draw writes: rows [y0, y1) of a w px wide frame. */
typedef struct { int32_t y0, y1, w; } band_rows;

/* true if the rasterizer would find nothing of (a, b, c) in the band, decided on the
 * projected vertices before any setup: rows exactly as qs_raster_setup (the first row whose
 * centre is at or below y is ceil((y - 8) / 16) = (y + 7) >> 4; a triangle covers rows
 * [row(y_min), row(y_max)) clipped to the band), columns conservatively (a covered pixel's
 * centre lies within [x_min, x_max]). |x_q4|, |y_q4| < 2^19 inside the guard band. */
static inline __attribute__((always_inline)) bool misses_band(const band_rows *bd, const scene_vtx *a,
                                                             const scene_vtx *b, const scene_vtx *c)
{
    int32_t y_lo = a->y_q4, y_hi = a->y_q4;
    if (b->y_q4 < y_lo) y_lo = b->y_q4;
    if (b->y_q4 > y_hi) y_hi = b->y_q4;
    if (c->y_q4 < y_lo) y_lo = c->y_q4;
    if (c->y_q4 > y_hi) y_hi = c->y_q4;
    int32_t r0 = (y_lo + 7) >> 4, r1 = (y_hi + 7) >> 4;
    if (r0 < bd->y0) r0 = bd->y0;
    if (r1 > bd->y1) r1 = bd->y1;
    if (r0 >= r1) return true;
    int32_t x_lo = a->x_q4, x_hi = a->x_q4;
    if (b->x_q4 < x_lo) x_lo = b->x_q4;
    if (b->x_q4 > x_hi) x_hi = b->x_q4;
    if (c->x_q4 < x_lo) x_lo = c->x_q4;
    if (c->x_q4 > x_hi) x_hi = c->x_q4;
    return x_hi < 8 || ((x_lo + 7) >> 4) >= bd->w; /* no pixel centre of [0, w) in range */
}

/* The passes of qs_scene_draw: every triangle (mesh order), or for a closed convex mesh
 * without a z-buffer (qs_scene_depth_free) the slivers (draw_slivers) and then the others. */
typedef enum { PASS_ALL = 0, PASS_SOLID = 1 } draw_pass;

/* (a, b, c) is a sliver: its determinant is within twice the change that rounding each
 * projected coordinate to 1/16 px can make (|d det| <= |e1x| + |e1y| + |e2x| + |e2y| + 2, the
 * edges e1 = b - a, e2 = c - a in 1/16 px; twice for the reciprocal's rounding), so its
 * winding on screen may differ from its facing in eye space (a back face seen edge-on drawn),
 * and rounding may fold it over a neighbour. |e| < 2^20 inside the guard band: the sum < 2^23. */
static inline bool is_sliver(int64_t det, const scene_vtx *a, const scene_vtx *b, const scene_vtx *c)
{
    const int32_t e1x = b->x_q4 - a->x_q4, e1y = b->y_q4 - a->y_q4;
    const int32_t e2x = c->x_q4 - a->x_q4, e2y = c->y_q4 - a->y_q4;
    const int64_t per = (int64_t)(e1x < 0 ? -e1x : e1x) + (e1y < 0 ? -e1y : e1y) + (e2x < 0 ? -e2x : e2x) +
                        (e2y < 0 ? -e2y : e2y);
    return (det < 0 ? -det : det) <= 2 * per + 4;
}

/* One triangle of projected vertices that has a row in the band (misses_band false): winding
 * and cull, then the draw; PASS_SOLID leaves the slivers to draw_slivers (which drew those
 * not culled). */
static void draw_one(const qs_draw_batch *bt, const qs_scene_params *sp, const scene_vtx *a,
                     const scene_vtx *b, const scene_vtx *c, draw_pass pass, qs_scene_stats *st)
{
    int64_t det = det_of(a, b, c);
    if (det == 0) return;
    if (culled(sp, det)) {
        st->tris_culled++;
        return;
    }
    if (pass == PASS_SOLID && is_sliver(det, a, b, c)) return;
    qs_vtx v[3];
    const bool base = bt->base; /* normals read only then */
    to_vtx(a, &v[0], base), to_vtx(b, &v[1], base), to_vtx(c, &v[2], base);
    if (bt->tri_colour) qs_method_tri_colour(sp->method, sp->light, sp->mat, v); /* one colour */
    /* the vertex pass proved every value in range (coordinates inside the guard band, colours
     * from the lighting, depth from the projection): nothing rechecked */
    if (qs_draw_batch_vtx(bt, v)) st->tris_drawn++;
}

/* A triangle crossing a clip plane: clipped into a fan, each piece band-tested and drawn. Out
 * of line: its polygons (2 x 9 vertices) stay off the per-triangle loop's stack frame. */
static __attribute__((noinline)) void draw_clipped(const qs_draw_batch *bt, const qs_scene_params *sp,
                                                  const band_rows *bd, const scene_vtx *a,
                                                  const scene_vtx *b, const scene_vtx *c,
                                                  uint32_t any, qs_scene_stats *st)
{
    st->tris_clipped++;
    scene_vtx poly[QS_CLIP_MAX_VERTS];
    copy_vtx(&poly[0], a), copy_vtx(&poly[1], b), copy_vtx(&poly[2], c);
    int n = clip_poly(sp->cam, any, poly, 3);
    for (int i = 1; i + 1 < n; i++) {
        if (misses_band(bd, &poly[0], &poly[i], &poly[i + 1])) st->tris_outside++;
        else draw_one(bt, sp, &poly[0], &poly[i], &poly[i + 1], PASS_ALL, st); /* pieces: mesh order */
    }
}

/* One pass of qs_scene_draw over every triangle of m (see there), counting into st. */
static qs_err draw_pass_tris(const qs_draw_batch *bt, const qs_scene_params *sp, const band_rows *bd,
                             const qs_mesh *m, const scene_vtx *vc, draw_pass pass, qs_scene_stats *st)
{
    const uint16_t *idx = m->idx;
    const uint32_t nv = m->n_vert, nt = m->n_tri;
    /* the loop every triangle takes in every band, kept short: the visited and outside counts
     * in locals (added to st at the end), the band test inline, the rest out of line */
    uint32_t n_in = 0, n_out = 0;
    qs_err e2 = QS_OK;
    for (uint32_t t = 0; t < nt; t++, idx += 3) {
        uint32_t ia = idx[0], ib = idx[1], ic = idx[2];
        /* a mesh changed since qs_scene_prepare (a contract breach): refused, never read
         * outside the scratch; triangles before it may have been drawn */
        if (ia >= nv || ib >= nv || ic >= nv) {
            e2 = QS_ERANGE;
            break;
        }
        const scene_vtx *a = &vc[ia], *b = &vc[ib], *c = &vc[ic];
        n_in++;
        uint32_t any = a->out | b->out | c->out;
        if (!any) {
            if (misses_band(bd, a, b, c)) n_out++;
            else draw_one(bt, sp, a, b, c, pass, st);
            continue;
        }
        if (a->out & b->out & c->out) { /* all outside one plane */
            n_out++;
            continue;
        }
        draw_clipped(bt, sp, bd, a, b, c, any, st);
    }
    st->tris_in += n_in;
    st->tris_outside += n_out;
    return e2;
}

#if QS_CFG_SCENE_DEPTH_FREE
/* ---- the slivers of a mesh drawn without a z-buffer ------------------------------------- */

/* Where rounding folds drawn triangles over each other (only slivers do: a back face turned to
 * the front on screen, or a front face near the silhouette), the z-buffer keeps the nearer.
 * On a convex surface that is the front face over the back one, and of two front faces the one
 * seen less edge-on (near the silhouette the surface recedes towards it). So the slivers are
 * drawn first, back faces (in eye space) before front faces, these by increasing cosine of the
 * view angle, and the solid triangles over them. The order is a function of the triangles
 * alone (key, then index), so every band split draws the same. */
typedef struct { uint32_t key; uint32_t tri; } sliver_ref;

#define SLIVER_BATCH 16 /* slivers ordered per pass over the mesh: 128 B of stack */

/* v >> s with the least s that makes every |v[k]| < 2^bits (|v[k] >> s| then <= 2^bits) */
static void shift_below(int64_t v[3], int bits)
{
    int64_t m = 0;
    for (int k = 0; k < 3; k++) m |= v[k] < 0 ? -v[k] : v[k];
    int sh = 0;
    while ((m >> sh) >= ((int64_t)1 << bits)) sh++;
    for (int k = 0; k < 3; k++) v[k] >>= sh;
}

/* 0 for a back face (eye space, exact sign) or edge-on; else 1 + the cosine between the face
 * normal and the direction to its centroid, Q1.30 (<= 2^30): larger = seen more face-on. */
static uint32_t sliver_key(const scene_vtx *a, const scene_vtx *b, const scene_vtx *c)
{
    if (qs_vec3_triple_sign_i32(a->eye, b->eye, c->eye) >= 0) return 0;
    int64_t u[3], v[3], n[3], g[3];
    for (int k = 0; k < 3; k++) {
        u[k] = (int64_t)b->eye[k] - a->eye[k], v[k] = (int64_t)c->eye[k] - a->eye[k]; /* < 2^32 */
        g[k] = (int64_t)a->eye[k] + b->eye[k] + c->eye[k];                               /* < 2^33 */
    }
    /* the edges to < 2^20 by one shift (it keeps their ratio): the cross product < 2^41 */
    int64_t m = 0;
    for (int k = 0; k < 3; k++) m |= (u[k] < 0 ? -u[k] : u[k]) | (v[k] < 0 ? -v[k] : v[k]);
    int sh = 0;
    while ((m >> sh) >= ((int64_t)1 << 20)) sh++;
    for (int k = 0; k < 3; k++) u[k] >>= sh, v[k] >>= sh; /* arithmetic (gcc, clang) */
    n[0] = u[1] * v[2] - u[2] * v[1], n[1] = u[2] * v[0] - u[0] * v[2], n[2] = u[0] * v[1] - u[1] * v[0];
    shift_below(n, 30), shift_below(g, 30);
    qs_vec3_q30 nn, gg;
    if (qs_vec3_normalize_q30((int32_t)n[0], (int32_t)n[1], (int32_t)n[2], &nn) != QS_OK ||
        qs_vec3_normalize_q30((int32_t)g[0], (int32_t)g[1], (int32_t)g[2], &gg) != QS_OK)
        return 1;
    const int64_t cs = -(int64_t)qs_vec3_dot_q30(&nn, &gg); /* front: n . g < 0; |.| <= 2^30 + 2^3 */
    return 1u + (uint32_t)(cs < 0 ? 0 : cs > QS_Q30_ONE ? QS_Q30_ONE : cs);
}

/* The sliver map of a draw qs_scene_depth_free accepts, in the vertices' spare byte (8 bits
 * per vertex, one per triangle: a closed convex mesh has at most 2 V - 4 triangles): the
 * unclipped triangles not culled that are slivers, found once per frame, so that each band
 * visits only them for the first pass. Left as it was for any other draw (never read). A
 * z-buffered draw of such a mesh pays this pass too (prepare does not know the target). */
static void map_slivers(const qs_scene_params *sp, const qs_mesh *m, scene_vtx *vc)
{
    if (qs_scene_depth_free(sp, m) != QS_OK) return; /* never read then */
    for (uint32_t i = 0; 8u * i < m->n_tri; i++) vc[i].sliver_map = 0; /* i < n_vert: depth_free */
    const uint16_t *idx = m->idx; /* qs_mesh_check: every index < n_vert */
    for (uint32_t t = 0; t < m->n_tri; t++, idx += 3) {
        const scene_vtx *a = &vc[idx[0]], *b = &vc[idx[1]], *c = &vc[idx[2]];
        if (a->out | b->out | c->out) continue; /* clipped: drawn with the others */
        const int64_t det = det_of(a, b, c);
        if (det != 0 && !culled(sp, det) && is_sliver(det, a, b, c)) vc[t >> 3].sliver_map |= (uint8_t)(1u << (t & 7u));
    }
}

static inline bool ref_less(uint32_t ka, uint32_t ta, uint32_t kb, uint32_t tb)
{
    return ka < kb || (ka == kb && ta < tb);
}

/* Draws the slivers of the map (map_slivers) that have a row in the band, in the order above:
 * SLIVER_BATCH of them per pass over the map (the next ones after the last drawn). A sliver crossing a clip plane is drawn with the solid triangles (its pieces in mesh
 * order). Counts its draws into st. Out of line: its batch stays off the stack of a draw with
 * a z-buffer. */
static __attribute__((noinline)) qs_err draw_slivers(const qs_draw_batch *bt, const qs_scene_params *sp,
                                                    const band_rows *bd, const qs_mesh *m,
                                                    const scene_vtx *vc, qs_scene_stats *st)
{
    uint32_t after_key = 0, after_tri = 0;
    bool first = true;
    for (;;) {
        sliver_ref batch[SLIVER_BATCH];
        int n = 0;
        bool more = false;
        for (uint32_t t8 = 0; t8 < m->n_tri; t8 += 8) {
            for (uint32_t bits = vc[t8 >> 3].sliver_map; bits; bits &= bits - 1u) {
                uint32_t t = t8;
                while (!((bits >> (t - t8)) & 1u)) t++;
                const uint16_t *q = m->idx + 3 * (size_t)t;
                /* map_slivers read these indices, in range then; a mesh changed since is refused */
                if (q[0] >= m->n_vert || q[1] >= m->n_vert || q[2] >= m->n_vert) return QS_ERANGE;
                const scene_vtx *a = &vc[q[0]], *b = &vc[q[1]], *c = &vc[q[2]];
                if (misses_band(bd, a, b, c)) continue;
                const uint32_t key = sliver_key(a, b, c);
                if (!first && !ref_less(after_key, after_tri, key, t)) continue; /* drawn already */
                if (n == SLIVER_BATCH) {
                    more = true;
                    if (!ref_less(key, t, batch[n - 1].key, batch[n - 1].tri)) continue;
                    n--; /* the last makes room; a later pass draws it */
                }
                int i = n++;
                for (; i > 0 && ref_less(key, t, batch[i - 1].key, batch[i - 1].tri); i--) batch[i] = batch[i - 1];
                batch[i].key = key, batch[i].tri = t;
            }
        }
        for (int i = 0; i < n; i++) {
            const uint16_t *q = m->idx + 3 * (size_t)batch[i].tri;
            draw_one(bt, sp, &vc[q[0]], &vc[q[1]], &vc[q[2]], PASS_ALL, st);
        }
        if (!more) return QS_OK;
        after_key = batch[n - 1].key, after_tri = batch[n - 1].tri, first = false;
    }
}

#endif

qs_err qs_scene_depth_free(const qs_scene_params *sp, const qs_mesh *m)
{
    if (!sp || !sp->cam || !m) return QS_EINVAL;
    const uint16_t need = QS_MESH_F_ANALYSED | QS_MESH_F_CLOSED | QS_MESH_F_CONVEX;
    if (!QS_CFG_SCENE_DEPTH_FREE || (m->flags & need) != need || sp->cull != QS_CULL_BACK) return QS_ENOTSUP;
    if (m->n_tri > 8u * m->n_vert) return QS_ENOTSUP; /* the sliver map's room (flags not true) */
    /* every drawn depth >= 1: a vertex's >= 65535 near / far >= 16 (4096 in Q16.8), and a
     * covered pixel's plane value lies within 2049 Q16.8 units of the vertices' range
     * (qs_plane) */
    if ((int64_t)sp->cam->far_q16 > 4096 * (int64_t)sp->cam->near_q16) return QS_ENOTSUP;
    return QS_OK;
}

qs_err qs_scene_draw(const qs_target *tg, const qs_scene_params *sp, const qs_mesh *m,
                     const void *scratch, size_t scratch_bytes, qs_scene_stats *stats)
{
    /* qs_scene_prepare checked the whole mesh; here only what the draw itself reads: the
     * index array (each index is bounds-checked as it is read, below), never pos or nrm */
    qs_err e = check_common(sp, m, scratch, scratch_bytes);
    if (e != QS_OK) return e;
    if ((m->n_tri != 0u && !m->idx) || ((uintptr_t)m->idx & 1u)) return QS_EINVAL;
    if (!tg || !tg->fb || !tg->fb->pixels) return QS_EINVAL;
    if (tg->fb->width_px != sp->cam->width_px || tg->fb->height_px != sp->cam->height_px)
        return QS_EINVAL;
    qs_draw_batch batch;
    e = qs_draw_batch_begin(&batch, tg, sp->method, sp->light, sp->mat);
    if (e != QS_OK) return e;
    const qs_draw_batch *bt = &batch;
    qs_scene_stats local;
    local.tris_in = local.tris_culled = local.tris_clipped = local.tris_outside = local.tris_drawn = 0;
    qs_scene_stats *st = stats ? stats : &local;
    band_rows bd;
    bd.y0 = tg->fb->band_y0;
    bd.y1 = (int32_t)tg->fb->band_y0 + tg->fb->band_rows;
    bd.w = tg->fb->width_px;
    const scene_vtx *vc = (const scene_vtx *)scratch;
    if (tg->zbuf || qs_scene_depth_free(sp, m) != QS_OK) return draw_pass_tris(bt, sp, &bd, m, vc, PASS_ALL, st);
#if QS_CFG_SCENE_DEPTH_FREE
    /* no z-buffer for a closed convex mesh: the slivers, then the others over them (draw_slivers) */
    qs_scene_stats slivers; /* field by field: an initializer may become a memset call */
    slivers.tris_in = slivers.tris_culled = slivers.tris_clipped = slivers.tris_outside = slivers.tris_drawn = 0;
    qs_err e2 = draw_slivers(bt, sp, &bd, m, vc, &slivers);
    if (e2 != QS_OK) return e2;
    e2 = draw_pass_tris(bt, sp, &bd, m, vc, PASS_SOLID, st);
    st->tris_drawn += slivers.tris_drawn;
    return e2;
#else
    return QS_ENOTSUP; /* not reached: qs_scene_depth_free refuses every draw */
#endif
}
