/* The 3-D pipeline (see qshade/scene.h): vertex pass into caller scratch, then per band:
 * reject, clip, project, cull and draw each triangle through qs_draw_vtx. */
#include "qshade/scene.h"

#include "qshade/config.h"
#include "qshade/vec.h"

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
    if (focal <= 0 || focal > INT32_MAX) return QS_ERANGE;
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
    r.inv = (uint32_t)((((uint64_t)1 << 63) - 1) / wn); /* in (2^31 - 1, 2^32): the division */
    return r;
}

/* rn(m / (w * 2^e)) for |m| < 2^63, e >= 0: m is cut to 31 significant bits first, so the
 * product with inv stays below 2^63. */
static int64_t div_w(int64_t m, recip_w r, int e)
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

static qs_err check_params(const qs_scene_params *sp, const qs_mesh *m, const void *scratch,
                           size_t scratch_bytes)
{
    if (!sp || !sp->cam || !sp->mv || !sp->light || !sp->mat || !m || !scratch) return QS_EINVAL;
    if (((uintptr_t)scratch & 3u) != 0) return QS_EINVAL;
    if ((unsigned)sp->method >= QS_METHOD_COUNT || (unsigned)sp->cull > QS_CULL_FRONT) return QS_EINVAL;
    if (!qs_method_available(sp->method)) return QS_ENOTSUP;
    if ((size_t)m->n_vert * QS_SCENE_VTX_BYTES > scratch_bytes) return QS_ENOSPC;
    return qs_mesh_check(m);
}

qs_err qs_scene_prepare(const qs_scene_params *sp, const qs_mesh *m, void *scratch,
                        size_t scratch_bytes)
{
    qs_err e = check_params(sp, m, scratch, scratch_bytes);
    if (e != QS_OK) return e;
    const qs_xform *x = sp->mv;
    /* a lit colour per vertex, or the base colour (with the normal, always kept) for flat and
     * the methods that light the triangle themselves (Phong family, G4, G5) */
    bool base = qs_method_needs_normals(sp->method) || sp->method == QS_METHOD_FLAT;
    scene_vtx *out = (scene_vtx *)scratch;
    /* first pass only checks the eye range, so an error leaves the scratch untouched */
    for (int pass = 0; pass < 2; pass++) {
        for (uint32_t i = 0; i < m->n_vert; i++) {
            const int16_t *p = &m->pos[3 * i];
            int64_t pm[3];
            for (int k = 0; k < 3; k++) pm[k] = (int64_t)p[k] * m->scale; /* < 2^31: mesh_check */
            int32_t eye[3];
            for (int r = 0; r < 3; r++) {
                /* Q30 * Q16 products < 2^61, sum of three < 2^63 */
                int64_t s = (int64_t)x->r[r][0] * pm[0] + (int64_t)x->r[r][1] * pm[1] +
                            (int64_t)x->r[r][2] * pm[2];
                int64_t v = ((s + ((int64_t)1 << 29)) >> 30) + x->t[r];
                if (v > INT32_MAX || v < INT32_MIN) return QS_ERANGE;
                eye[r] = (int32_t)v;
            }
            if (pass == 0) continue;
            scene_vtx *o = &out[i];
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
            qs_material mv;
            material_with(&mv, sp->mat, m->rgb ? &m->rgb[3 * i] : 0);
            if (base) { /* base colour: flat lights per triangle, the others as they need */
                for (int k = 0; k < 3; k++) o->rgb_q8[k] = (uint16_t)(mv.rgb[k] << 8);
            } else {
                uint32_t lit[3]; /* <= 255 << 16: rn to Q8.8 stays <= 255 << 8 */
                qs_light_normal(sp->light, &mv, o->n_q29[0], o->n_q29[1], o->n_q29[2], lit);
                for (int k = 0; k < 3; k++) o->rgb_q8[k] = (uint16_t)((lit[k] + 128u) >> 8);
            }
        }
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

static void to_vtx(const scene_vtx *s, qs_vtx *d)
{
    d->p.x_q4 = s->x_q4;
    d->p.y_q4 = s->y_q4;
    d->depth_q8 = s->depth_q8;
    for (int k = 0; k < 3; k++) d->rgb_q16[k] = (uint32_t)s->rgb_q8[k] << 8, d->n_q29[k] = s->n_q29[k];
}

/* flat: lighting of the normalized mean of the normalized vertex normals, with the mean base
 * colour (held in rgb_q16 by the vertex pass) */
static void flat_colour(const qs_scene_params *sp, qs_vtx v[3])
{
    int32_t s[3] = {0, 0, 0};
    uint32_t base[3] = {0, 0, 0};
    for (int i = 0; i < 3; i++) {
        qs_vec3_q30 u;
        for (int k = 0; k < 3; k++) base[k] += v[i].rgb_q16[k] >> 16;
        if (qs_vec3_normalize_q30(v[i].n_q29[0], v[i].n_q29[1], v[i].n_q29[2], &u) != QS_OK) continue;
        s[0] += u.x / 4, s[1] += u.y / 4, s[2] += u.z / 4; /* quarters: the sum fits int32 */
    }
    uint8_t rgb[3];
    for (int k = 0; k < 3; k++) rgb[k] = (uint8_t)((base[k] + 1u) / 3u);
    qs_material mv;
    material_with(&mv, sp->mat, rgb);
    uint32_t c[3];
    qs_light_normal(sp->light, &mv, s[0], s[1], s[2], c);
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) v[i].rgb_q16[k] = c[k];
}

static void draw_one(const qs_target *tg, const qs_scene_params *sp, const scene_vtx *a,
                     const scene_vtx *b, const scene_vtx *c, qs_scene_stats *st)
{
    qs_vtx v[3];
    to_vtx(a, &v[0]), to_vtx(b, &v[1]), to_vtx(c, &v[2]);
    int64_t det = qs_edge_q8(&v[0].p, &v[1].p, &v[2].p);
    if (det == 0) return;
    /* front faces (counter-clockwise in eye space) are clockwise on the y-down screen: det < 0 */
    bool back = det > 0;
    if ((sp->cull == QS_CULL_BACK && back) || (sp->cull == QS_CULL_FRONT && !back)) {
        st->tris_culled++;
        return;
    }
    if (sp->method == QS_METHOD_FLAT) flat_colour(sp, v);
    if (qs_draw_vtx(tg, sp->method, sp->light, sp->mat, v) == QS_OK) st->tris_drawn++;
}

qs_err qs_scene_draw(const qs_target *tg, const qs_scene_params *sp, const qs_mesh *m,
                     const void *scratch, size_t scratch_bytes, qs_scene_stats *stats)
{
    qs_err e = check_params(sp, m, scratch, scratch_bytes);
    if (e != QS_OK) return e;
    if (!tg || !tg->fb || !tg->fb->pixels) return QS_EINVAL;
    if (tg->fb->width_px != sp->cam->width_px || tg->fb->height_px != sp->cam->height_px)
        return QS_EINVAL;
    qs_scene_stats local;
    local.tris_in = local.tris_culled = local.tris_clipped = local.tris_outside = local.tris_drawn = 0;
    qs_scene_stats *st = stats ? stats : &local;
    const scene_vtx *vc = (const scene_vtx *)scratch;
    for (uint32_t t = 0; t < m->n_tri; t++) {
        const scene_vtx *a = &vc[m->idx[3 * t]], *b = &vc[m->idx[3 * t + 1]], *c = &vc[m->idx[3 * t + 2]];
        st->tris_in++;
        if (a->out & b->out & c->out) { /* all outside one plane */
            st->tris_outside++;
            continue;
        }
        uint32_t any = a->out | b->out | c->out;
        if (!any) {
            draw_one(tg, sp, a, b, c, st);
            continue;
        }
        st->tris_clipped++;
        scene_vtx poly[QS_CLIP_MAX_VERTS];
        copy_vtx(&poly[0], a), copy_vtx(&poly[1], b), copy_vtx(&poly[2], c);
        int n = clip_poly(sp->cam, any, poly, 3);
        for (int i = 1; i + 1 < n; i++) draw_one(tg, sp, &poly[0], &poly[i], &poly[i + 1], st);
    }
    return QS_OK;
}

QS_NO_LIBC_IDIOMS void qs_zbuf_clear(uint16_t *zbuf, size_t n_px)
{
    if (!zbuf) return;
    for (size_t i = 0; i < n_px; i++) zbuf[i] = 0;
}
