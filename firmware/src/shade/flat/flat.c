/* SPDX-License-Identifier: MIT */
/* flat: one colour per triangle - the mean of its lit vertex colours, or (flat's own step
 * for base colours and normals, qs_flat_light_tri) the lighting of the mean unit normal. */
#include "qshade/config.h"
#include "qshade/vec.h"
#include "../kernel/span.h"
#include "../kernel/fill.h"
#include "../method.h"
#include "flat.h"
#if QS_CFG_METHOD_FLAT

void qs_shade_flat(const qs_tri_job *job, const qs_tri_in *in)
{
    const uint32_t(*c)[3] = in->rgb_q16;
    uint32_t f[3];
    /* centroid colour: sum < 2^26, one division per triangle */
    for (int k = 0; k < 3; k++) f[k] = (c[0][k] + c[1][k] + c[2][k] + 1u) / 3u;
    qs_fill_q16(job, f); /* no plane: the biased Q8.8 channels are the walker's constants */
}

void qs_flat_light_tri(const qs_light *light, const qs_material *mat, qs_vtx v[3])
{
    int32_t s[3] = {0, 0, 0};
    uint32_t base[3] = {0, 0, 0};
    for (int i = 0; i < 3; i++) {
        qs_vec3_q30 u;
        for (int k = 0; k < 3; k++) base[k] += v[i].rgb_q16[k] >> 16;
        if (qs_vec3_normalize_q30(v[i].n_q29[0], v[i].n_q29[1], v[i].n_q29[2], &u) != QS_OK) continue;
        s[0] += u.x / 4, s[1] += u.y / 4, s[2] += u.z / 4; /* quarters: the sum fits int32 */
    }
    qs_material mv; /* field by field: a struct copy may become a memcpy call at -Os */
    mv.ka = mat->ka, mv.kd = mat->kd, mv.ks = mat->ks, mv.n = mat->n, mv.spec = mat->spec;
    for (int k = 0; k < 3; k++) mv.rgb[k] = (uint8_t)((base[k] + 1u) / 3u); /* <= 255 */
    uint32_t c[3];
    qs_light_normal(light, &mv, s[0], s[1], s[2], c);
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) v[i].rgb_q16[k] = c[k];
}
#endif
