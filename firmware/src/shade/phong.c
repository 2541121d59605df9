/* phong: the per-pixel baseline. The vertex normals (Q1.14 << 15 = Q2.29, so any int16 normal fits) are interpolated as exact planes,
 * then per pixel: normalize (rsqrt, no division), N.L and N.H, exact t^n, the lighting
 * formula. Everything the faster Phong methods are measured against. */
#include "qshade/config.h"
#if QS_CFG_METHOD_PHONG
#include "span.h"
#include "qshade/light.h"

typedef struct {
    const qs_tri_job *job;
    const qs_light *light;
    const qs_material *mat;
    qs_plane pl[3];
} phong_st;

/* running normal, Q2.29 modulo 2^32 (its scale is irrelevant: normalized per pixel) */
typedef struct {
    const qs_light *light;
    const qs_material *mat;
    uint32_t nx, ny, nz, dnx, dny, dnz;
} phong_run;

QS_INLINE void phong_colour(void *run, uint32_t c[3])
{
    const phong_run *u = run;
    uint32_t out[3];
    qs_light_normal(u->light, u->mat, qs_u2s(u->nx), qs_u2s(u->ny), qs_u2s(u->nz), out);
    for (int k = 0; k < 3; k++) c[k] = ((out[k] + 128u) >> 8) + QS_PACK_BIAS_Q8; /* out <= 255 << 16 */
}
QS_INLINE void phong_advance(void *run)
{
    phong_run *u = run;
    u->nx += u->dnx, u->ny += u->dny, u->nz += u->dnz;
}

static void phong_span(void *user, const qs_span *s)
{
    const phong_st *p = user;
    phong_run run = {p->light, p->mat, qs_plane_at(&p->pl[0], s->x0, s->y),
                     qs_plane_at(&p->pl[1], s->x0, s->y), qs_plane_at(&p->pl[2], s->x0, s->y),
                     p->pl[0].dx, p->pl[1].dx, p->pl[2].dx};
    qs_span_emit(p->job, s, &run, phong_colour, phong_advance);
}

void qs_shade_phong(const qs_tri_job *job, const qs_light *light, const qs_material *mat,
                    const int32_t n_q29[3][3])
{
    phong_st p;
    p.job = job;
    p.light = light;
    p.mat = mat;
    for (int k = 0; k < 3; k++) {
        int32_t val[3] = {n_q29[0][k], n_q29[1][k], n_q29[2][k]};
        qs_plane_setup(&p.pl[k], job->t, val);
    }
    qs_raster_walk(job->t, phong_span, &p);
}
#endif
