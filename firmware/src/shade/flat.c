/* flat: one colour per triangle. */
#include "qshade/config.h"
#if QS_CFG_METHOD_FLAT
#include "span.h"

typedef struct { const qs_tri_job *job; uint32_t c[3]; } flat_st;

typedef struct { uint32_t r, g, b; } flat_run;

QS_INLINE void flat_colour(void *run, uint32_t c[3])
{
    const flat_run *f = run;
    c[0] = f->r;
    c[1] = f->g;
    c[2] = f->b;
}
QS_INLINE void flat_advance(void *run) { (void)run; }

static void flat_span(void *user, const qs_span *s)
{
    const flat_st *f = user;
    flat_run run = {f->c[0], f->c[1], f->c[2]};
    qs_span_emit(f->job, s, &run, flat_colour, flat_advance);
}

void qs_shade_flat(const qs_tri_job *job, const uint32_t rgb_q16[3])
{
    flat_st f;
    f.job = job;
    for (int k = 0; k < 3; k++) f.c[k] = (rgb_q16[k] + QS_PLANE_BIAS_Q16) >> 8;
    qs_raster_walk(job->t, flat_span, &f);
}
#endif
