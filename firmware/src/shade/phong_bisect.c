/* phong_bisect: PLACEHOLDER while the method is being written (this session): shades as phong. */
#include "qshade/config.h"
#include "span.h"
#if QS_CFG_METHOD_PHONG_BISECT
void qs_shade_phong_bisect(const qs_tri_job *job, const qs_light *light, const qs_material *mat,
                 const int32_t n_q29[3][3], const uint32_t rgb_q16[3][3])
{
    qs_shade_phong(job, light, mat, n_q29, rgb_q16);
}
#endif
