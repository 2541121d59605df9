/* phong: the per-pixel baseline, the Phong family's base kernel as it stands (phong_base.h):
 * per pixel the interpolated normal normalized (rsqrt, no division), N.L and N.H, exact t^n,
 * the lighting formula with the interpolated base colour. Everything the faster Phong
 * methods are measured against. */
#include "qshade/config.h"
#include "../kernel/span.h"
#include "../method.h"
#include "../needs.h"
#include "phong_base.h"
#if QS_NEED_PHONG

/* The exact kernel over the fused walker's run (span.h qs_tri_walk): planes 0..2 the normal,
 * 3..5 the base colour, k the lighting. */
typedef struct {
    const qs_light *light;
    const qs_material *mat;
} phong_k;

QS_INLINE void phong_colour_w(void *run, uint32_t c[3])
{
    const qs_prun *u = run;
    const phong_k *k = u->k;
    uint32_t out[3];
    int32_t diff, spec;
    qs_light_normal_terms(k->light, k->mat, qs_u2s(u->v[0]), qs_u2s(u->v[1]), qs_u2s(u->v[2]), &diff, &spec);
    qs_light_combine(&u->v[3], diff, spec, out);
    for (int i = 0; i < 3; i++) c[i] = ((out[i] + 128u) >> 8) + QS_PACK_BIAS_Q8; /* out <= 255 << 16 */
}

QS_INLINE void phong_advance_w(void *run)
{
    qs_prun *u = run;
    for (int i = 0; i < 6; i++) u->v[i] += u->d[i];
}

void qs_shade_phong(const qs_tri_job *job, const qs_tri_in *in)
{
    qs_plane pl[6]; /* normal, base colour: as qs_phong_planes fits them */
    qs_phong_planes(pl, pl + 3, &job->basis, in->n_q29, in->rgb_q16, 0);
    const phong_k k = {in->light, in->mat};
    qs_tri_walk(job, pl, 6, &k, phong_colour_w, phong_advance_w);
}
#endif
