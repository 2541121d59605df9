/* phong: the per-pixel baseline. The vertex normals (Q1.14 << 15 = Q2.29, so any int16 normal fits) are interpolated as exact planes,
 * then per pixel: normalize (rsqrt, no division), N.L and N.H, exact t^n, the lighting
 * formula with the base colour interpolated (per-vertex colours). Everything the faster Phong
 * methods are measured against. */
#include "qshade/config.h"
#include "span.h"
#if QS_NEED_PHONG
#include "qshade/light.h"

typedef struct {
    const qs_tri_job *job;
    const qs_light *light;
    const qs_material *mat;
    qs_plane pl[3];  /* normal components */
    qs_plane col[3]; /* base colour per channel, Q16.16 */
} phong_st;

/* running normal, Q2.29 modulo 2^32 (its scale is irrelevant: normalized per pixel) */
typedef struct {
    const qs_light *light;
    const qs_material *mat;
    uint32_t nx, ny, nz, dnx, dny, dnz;
    uint32_t c[3], dc[3]; /* base colour, Q16.16 */
} phong_run;

QS_INLINE void phong_colour(void *run, uint32_t c[3])
{
    const phong_run *u = run;
    uint32_t out[3];
    int32_t diff, spec;
    qs_light_normal_terms(u->light, u->mat, qs_u2s(u->nx), qs_u2s(u->ny), qs_u2s(u->nz), &diff, &spec);
    qs_light_combine(u->c, diff, spec, out);
    for (int k = 0; k < 3; k++) c[k] = ((out[k] + 128u) >> 8) + QS_PACK_BIAS_Q8; /* out <= 255 << 16 */
}
QS_INLINE void phong_advance(void *run)
{
    phong_run *u = run;
    u->nx += u->dnx, u->ny += u->dny, u->nz += u->dnz;
    u->c[0] += u->dc[0], u->c[1] += u->dc[1], u->c[2] += u->dc[2];
}

static void phong_span(void *user, const qs_span *s)
{
    const phong_st *p = user;
    phong_run run = {p->light, p->mat, qs_plane_at(&p->pl[0], s->x0, s->y),
                     qs_plane_at(&p->pl[1], s->x0, s->y), qs_plane_at(&p->pl[2], s->x0, s->y),
                     p->pl[0].dx, p->pl[1].dx, p->pl[2].dx,
                     {qs_plane_at(&p->col[0], s->x0, s->y), qs_plane_at(&p->col[1], s->x0, s->y),
                      qs_plane_at(&p->col[2], s->x0, s->y)},
                     {p->col[0].dx, p->col[1].dx, p->col[2].dx}};
    qs_span_emit(p->job, s, &run, phong_colour, phong_advance);
}

void qs_shade_phong(const qs_tri_job *job, const qs_light *light, const qs_material *mat,
                    const int32_t n_q29[3][3], const uint32_t rgb_q16[3][3])
{
    phong_st p;
    p.job = job;
    p.light = light;
    p.mat = mat;
    for (int k = 0; k < 3; k++) {
        int32_t val[3] = {n_q29[0][k], n_q29[1][k], n_q29[2][k]};
        qs_plane_setup(&p.pl[k], job->t, val);
        int32_t col[3] = {(int32_t)rgb_q16[0][k], (int32_t)rgb_q16[1][k], (int32_t)rgb_q16[2][k]};
        qs_plane_setup(&p.col[k], job->t, col);
    }
    qs_raster_walk(job->t, phong_span, &p);
}
#endif
