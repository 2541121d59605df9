/* phong: the per-pixel baseline. The vertex normals (Q1.14 << 15 = Q2.29, so any int16 normal fits) are interpolated as exact planes,
 * then per pixel: normalize (rsqrt, no division), N.L and N.H, exact t^n, the lighting
 * formula. Everything the faster Phong methods are measured against. */
#include "qshade/config.h"
#if QS_CFG_METHOD_PHONG
#include "span.h"
#include "qshade/light.h"

typedef struct {
    const qs_fb *fb;
    const qs_light *light;
    const qs_material *mat;
    qs_plane pl[3];
    uint32_t n[3]; /* running normal, Q2.29 modulo 2^32 (scale is irrelevant: normalized) */
} phong_st;

QS_INLINE void phong_start(void *st, const qs_span *s)
{
    phong_st *p = st;
    for (int k = 0; k < 3; k++) p->n[k] = qs_plane_at(&p->pl[k], s->x0, s->y);
}

QS_INLINE void phong_next(void *st, uint32_t c[3])
{
    phong_st *p = st;
    uint32_t out[3];
    qs_light_normal(p->light, p->mat, qs_u2s(p->n[0]), qs_u2s(p->n[1]), qs_u2s(p->n[2]), out);
    for (int k = 0; k < 3; k++) {
        c[k] = ((out[k] + 128u) >> 8) + QS_PACK_BIAS_Q8; /* <= 255 << 16: within the packer's range */
        p->n[k] += p->pl[k].dx;
    }
}

static void phong_span(void *user, const qs_span *s)
{
    phong_st *p = user;
    qs_span_emit(p->fb, s, p, phong_start, phong_next);
}

void qs_shade_phong(const qs_tri_job *job, const qs_light *light, const qs_material *mat,
                    const int32_t n_q29[3][3])
{
    phong_st p;
    p.fb = job->fb;
    p.light = light;
    p.mat = mat;
    for (int k = 0; k < 3; k++) {
        int32_t val[3] = {n_q29[0][k], n_q29[1][k], n_q29[2][k]};
        qs_plane_setup(&p.pl[k], job->t, val);
    }
    qs_raster_walk(job->t, phong_span, &p);
}
#endif
