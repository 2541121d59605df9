/* flat: one colour per triangle. */
#include "qshade/config.h"
#if QS_CFG_METHOD_FLAT
#include "span.h"

typedef struct { const qs_fb *fb; uint32_t c[3]; } flat_st;

QS_INLINE void flat_start(void *st, const qs_span *s) { (void)st; (void)s; }
QS_INLINE void flat_next(void *st, uint32_t c[3])
{
    const flat_st *f = st;
    c[0] = f->c[0];
    c[1] = f->c[1];
    c[2] = f->c[2];
}

static void flat_span(void *user, const qs_span *s)
{
    flat_st *f = user;
    qs_span_emit(f->fb, s, f, flat_start, flat_next);
}

void qs_shade_flat(const qs_tri_job *job, const uint32_t rgb_q16[3])
{
    flat_st f = {job->fb, {0, 0, 0}};
    for (int k = 0; k < 3; k++) f.c[k] = (rgb_q16[k] + QS_PLANE_BIAS_Q16) >> 8;
    qs_raster_walk(job->t, flat_span, &f);
}
#endif
