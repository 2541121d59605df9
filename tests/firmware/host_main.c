/* SPDX-License-Identifier: MIT */
/* qshade-fwt-host: the firmware test set compiled for the host from the same sources as the
 * images (tests/firmware/fwt.c + the host build of the library); prints the expected list.
 *
 *   qshade-fwt-host [--small]    print the list (--small: the micro:bit set, no sphere-bench)
 *   qshade-fwt-host --check      also check, against sim/, that the images' sphere-bench is
 *                                the host's (camera, light, material, model-view of frames 0
 *                                and 100, the mesh arrays) and that its 16-row band rendering
 *                                equals the full-frame one, whose qs_crc32 is the streamed CRC.
 * Exit status: 0 when the list has no failure (and the checks pass), 1 otherwise. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fwt.h"
#include "scene_defs.h"

void fwt_out(const char *s) { puts(s); }

static int fails;

static void check(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, "qshade-fwt-host: check failed: %s\n", what);
        fails++;
    }
}

static void check_sphere_bench(void)
{
    char err[256];
    qsim_scene s;
    qsim_mesh qm;
    if (qsim_scene_sphere_bench(&s, err, sizeof err) != 0 || qsim_scene_sphere_bench_mesh(&qm) != 0) {
        check(0, "sim sphere-bench setup");
        return;
    }
    const qs_mesh *m = fwt_sb_mesh();
    check(m != NULL, "image mesh present");
    if (!m) return;
    check(m->n_vert == qm.m.n_vert && m->n_tri == qm.m.n_tri && m->scale == qm.m.scale,
          "mesh counts and scale");
    if (m->n_vert == qm.m.n_vert && m->n_tri == qm.m.n_tri) {
        size_t nv = m->n_vert, nt = m->n_tri;
        check(memcmp(m->pos, qm.m.pos, 6 * nv) == 0, "mesh positions");
        check(memcmp(m->nrm, qm.m.nrm, 6 * nv) == 0, "mesh normals");
        check(m->rgb && qm.m.rgb && memcmp(m->rgb, qm.m.rgb, 3 * nv) == 0, "mesh colours");
        check(memcmp(m->idx, qm.m.idx, 6 * nt) == 0, "mesh indices");
    }
    static const uint32_t frames[] = {0, 1, 100, 199};
    for (size_t k = 0; k < sizeof frames / sizeof frames[0]; k++) {
        fwt_scene3d f;
        qs_xform mv;
        qs_scene_params sp;
        check(fwt_sb_setup(&f, FWT_SB_W, FWT_SB_H, frames[k], QS_METHOD_PHONG) == QS_OK, "fwt setup");
        check(qsim_scene_xform(&s, frames[k], &mv) == 0, "sim xform");
        qsim_scene_params(&s, &mv, QS_METHOD_PHONG, &sp);
        check(memcmp(&f.cam, &s.cam, sizeof f.cam) == 0, "camera");
        check(memcmp(&f.light, &s.light, sizeof f.light) == 0, "light");
        check(f.mat.ka == s.mat.ka && f.mat.kd == s.mat.kd && f.mat.ks == s.mat.ks &&
                  f.mat.n == s.mat.n && memcmp(f.mat.rgb, s.mat.rgb, 3) == 0,
              "material"); /* field by field: the struct has padding */
        check(memcmp(&f.mv, &mv, sizeof mv) == 0, "model-view");
        check(f.sp.cull == sp.cull && s.zbuf, "cull and z-buffer");
    }
    /* banded (16 rows) == full frame (one 240-row band); streamed CRC == qs_crc32 */
    size_t full_bytes = (size_t)FWT_SB_W * FWT_SB_H * 2;
    uint8_t *band = malloc(full_bytes);
    uint16_t *zbuf = malloc((size_t)FWT_SB_W * FWT_SB_H * 2);
    void *scratch = malloc((size_t)m->n_vert * QS_SCENE_VTX_BYTES);
    if (!band || !zbuf || !scratch) {
        check(0, "malloc");
        return;
    }
    for (int mi = 0; mi < QS_METHOD_COUNT; mi++) {
        if (!qs_method_available((qs_method)mi)) continue;
        fwt_scene3d f;
        uint32_t c16, p16, t16, cf, pf, tf;
        (void)fwt_sb_setup(&f, FWT_SB_W, FWT_SB_H, 0, (qs_method)mi);
        qs_err e1 = fwt_render_banded(&f, m, QS_FMT_RGB565_BE, false, 16, band, full_bytes, zbuf,
                                      scratch, (size_t)m->n_vert * QS_SCENE_VTX_BYTES, NULL, &c16,
                                      &p16, &t16);
        qs_err e2 = fwt_render_banded(&f, m, QS_FMT_RGB565_BE, false, FWT_SB_H, band, full_bytes,
                                      zbuf, scratch, (size_t)m->n_vert * QS_SCENE_VTX_BYTES, NULL,
                                      &cf, &pf, &tf);
        check(e1 == QS_OK && e2 == QS_OK, "sphere-bench render");
        check(c16 == cf && p16 == pf, "16-row bands equal the full frame");
        check(qs_crc32(band, full_bytes) == cf, "streamed CRC equals qs_crc32 of the frame");
    }
    free(band);
    free(zbuf);
    free(scratch);
    qsim_mesh_free(&qm);
}

int main(int argc, char **argv)
{
    unsigned flags = 0;
    int do_check = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--small") == 0)
            flags |= FWT_SET_SMALL;
        else if (strcmp(argv[i], "--check") == 0)
            do_check = 1;
        else {
            fprintf(stderr, "usage: qshade-fwt-host [--small] [--check]\n");
            return 2;
        }
    }
    unsigned f = fwt_run(flags);
    if (do_check) check_sphere_bench();
    fflush(stdout);
    return f || fails ? 1 : 0;
}
