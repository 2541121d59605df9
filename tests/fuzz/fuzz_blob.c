/* SPDX-License-Identifier: MIT */
/* tests/fuzz/fuzz_blob.c - libFuzzer target for the mesh blob decoder (qs_mesh_from_blob,
 * firmware/src/mesh/mesh.c; docs/mesh-blob.md) and what an accepted blob is used for: the
 * vertex pass and one band of the scene pipeline (qs_scene_prepare, qs_scene_draw).
 * Build: make fuzz (FUZZ_CC, linked with build/fuzz/libqshade_fuzz.a).
 * Seeds (tests/fuzz/corpus_blob): `make fuzz-seeds`: blobs of `qshade-mesh cube|sphere|torus
 * --blob` (with and without rgb), each behind a control header written by
 * tests/fuzz/gen_seeds.c; regress_* are minimized crashes (kept: each must pass).
 *
 * Input: a 24-byte control header, then the blob.
 *   ctl[0]      bit 0: replace the blob's last 4 bytes by its CRC-32 (so that mutations get
 *               past the CRC to the structural checks); bit 1: hand the blob over at an odd
 *               address (must be refused); bits 2-3: cull; bit 4: z-buffer
 *   ctl[1]      method (any value: a bad or compiled-out one must be refused)
 *   ctl[2..3]   band: first row (of a 64 x 48 frame), rows 1..16
 *   ctl[4]      format
 *   ctl[5..16]  rotation angles about x, y, z (u32 binary angles)
 *   ctl[17..19] distance in front of the camera, 22 bits (units / 256)
 *   ctl[20..23] fovy (binary angle)
 * The blob sits in an exact-size heap copy (ASan sees any read past its end). Checked:
 *   - an accepted blob passes qs_mesh_check and points into the copy, an index < n_vert
 *   - a refused one leaves the qs_mesh untouched
 *   - qs_mesh_analyze of an accepted one succeeds with the exact scratch (an exact-size heap
 *     block) and no byte less, its counts add up, and its flags pass qs_mesh_check
 *   - prepare + draw of an accepted blob write only the band, the z-buffer and scratch of the
 *     exact sizes the API asks for (exact-size heap buffers, guard bytes around the band), and
 *     a draw after a successful prepare succeeds and visits every triangle. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/mesh.h"
#include "qshade/scene.h"
#include "fuzz_util.h"


#define CTL_BYTES 24u
enum { W = 64, H = 48, GUARD = 64 };

static uint32_t le32(const uint8_t *p) { return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24; }

static void draw(const qs_mesh *m, const uint8_t *ctl)
{
    qs_light light;
    const int32_t l[3] = {-1, -1, 2}, v[3] = {0, 0, 1};
    check(qs_light_set(&light, l, v) == QS_OK);
    qs_material mat;
    const uint8_t rgb[3] = {200, 120, 60};
    check(qs_material_set(&mat, 13107, 52428, 32768, 32, rgb) == QS_OK);
    qs_camera cam;
    qs_bangle_t fovy = (qs_bangle_t)le32(ctl + 20);
    if (qs_camera_perspective(&cam, fovy, 1 << 12, 200 << 16, W, H) != QS_OK)
        check(qs_camera_perspective(&cam, 0x20000000u, 1 << 12, 200 << 16, W, H) == QS_OK);
    qs_xform mv;
    qs_xform_identity(&mv);
    for (int a = 0; a < 3; a++) check(qs_xform_rotate(&mv, a, (qs_bangle_t)le32(ctl + 5 + 4 * a)) == QS_OK);
    /* 0 .. 64 units in front of the camera (the seeds' meshes have radius 1) */
    const uint32_t dist = (uint32_t)ctl[17] | (uint32_t)ctl[18] << 8 | (uint32_t)(ctl[19] & 0x3F) << 16;
    const q16_16_t t[3] = {0, 0, -(q16_16_t)(dist << 8)};
    check(qs_xform_translate(&mv, t) == QS_OK);
    qs_scene_params sp = {&cam, &mv, &light, &mat, (qs_method)ctl[1], (qs_cull)((ctl[0] >> 2) & 3)};

    const size_t scratch_bytes = (size_t)m->n_vert * QS_SCENE_VTX_BYTES;
    void *scratch = malloc(scratch_bytes);
    check(scratch != NULL);
    qs_err e = qs_scene_prepare(&sp, m, scratch, scratch_bytes);
    if (e != QS_OK) {
        /* the mesh passed qs_mesh_check: only the method, cull, or the eye range can fail */
        check(e == QS_EINVAL || e == QS_ENOTSUP || e == QS_ERANGE);
        free(scratch);
        return;
    }
    const qs_format fmt = (qs_format)(ctl[4] % QS_FMT_COUNT);
    const uint16_t y0 = (uint16_t)(ctl[2] % H), rows = (uint16_t)(1 + ctl[3] % 16 < H - y0 ? 1 + ctl[3] % 16 : H - y0);
    const size_t bytes = (size_t)W * qs_fb_bytes_per_px(fmt) * rows;
    uint8_t *mem = malloc(bytes + 2 * GUARD);
    uint16_t *zbuf = malloc((size_t)W * rows * sizeof *zbuf);
    check(mem && zbuf);
    memset(mem, 0xA5, bytes + 2 * GUARD);
    qs_zbuf_clear(zbuf, (size_t)W * rows);
    qs_fb fb;
    check(qs_fb_init(&fb, mem + GUARD, bytes, fmt, W, H, y0, rows, 0) == QS_OK);
    qs_target tg = {&fb, (ctl[0] & 16) ? zbuf : NULL, NULL};
    qs_scene_stats st;
    memset(&st, 0, sizeof st);
    e = qs_scene_draw(&tg, &sp, m, scratch, scratch_bytes, &st);
    check(e == QS_OK);
    check(st.tris_in == m->n_tri);
    for (size_t i = 0; i < GUARD; i++) check(mem[i] == 0xA5 && mem[GUARD + bytes + i] == 0xA5);
    free(zbuf);
    free(mem);
    free(scratch);
}

static void analyse(const qs_mesh *m)
{
    const size_t n = QS_MESH_ANALYZE_SCRATCH_BYTES(m->n_vert, m->n_tri);
    void *scratch = malloc(n);
    check(scratch != NULL);
    qs_mesh_info a;
    check(qs_mesh_analyze(m, scratch, n - 1, &a) == QS_ENOSPC);
    check(qs_mesh_analyze(m, scratch, n, &a) == QS_OK);
    free(scratch);
    unsigned size = 0, spread = 0;
    for (unsigned k = 0; k < QS_MESH_SIZE_BINS; k++) size += a.size_hist[k];
    for (unsigned k = 0; k < QS_MESH_SPREAD_BINS; k++) spread += a.spread_hist[k];
    check(a.n_degenerate == a.n_repeated_index + a.n_zero_area && size == m->n_tri - a.n_degenerate);
    check(spread == m->n_tri && a.n_flat <= m->n_tri && a.n_edges == 3u * size);
    check(a.n_points >= 1 && a.n_points <= m->n_vert);
    check(a.closed == (m->n_tri > 0 && a.n_degenerate == 0 && a.n_open_edges == 0 && a.n_repeated_edges == 0));
    check(!a.convex || a.closed);
    qs_mesh c = *m;
    c.flags = a.flags;
    check((a.flags & QS_MESH_F_ANALYSED) && qs_mesh_check(&c) == QS_OK);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < CTL_BYTES) return 0;
    const uint8_t *ctl = data;
    const size_t len = size - CTL_BYTES;
    const bool odd = (ctl[0] & 2) != 0;
    /* exact size: ASan reports a read past the blob's end (the odd copy starts one byte in) */
    uint8_t *mem = malloc(len + odd > 0 ? len + odd : 1);
    check(mem != NULL);
    uint8_t *blob = mem + odd;
    memcpy(blob, data + CTL_BYTES, len);
    if ((ctl[0] & 1) && len >= 4) {
        uint32_t crc = qs_crc32(blob, len - 4);
        for (int i = 0; i < 4; i++) blob[len - 4 + (size_t)i] = (uint8_t)(crc >> (8 * i));
    }
    qs_mesh m, untouched;
    memset(&m, 0x5C, sizeof m);
    memcpy(&untouched, &m, sizeof m);
    qs_err e = qs_mesh_from_blob(&m, blob, len);
    if (odd) check(e != QS_OK);
    if (e != QS_OK) {
        check(e == QS_EPROTO || e == QS_ERANGE || e == QS_EINVAL || e == QS_ENOTSUP);
        check(memcmp(&m, &untouched, sizeof m) == 0);
        free(mem);
        return 0;
    }
    /* accepted: the header's counts, arrays inside the blob, and a mesh qs_mesh_check takes */
    check(len == qs_mesh_blob_bytes(m.n_vert, m.n_tri, m.rgb != NULL));
    const uint8_t *end = blob + len;
    check((const uint8_t *)m.pos >= blob + QS_MESH_BLOB_HEADER_BYTES && (const uint8_t *)(m.pos + 3u * m.n_vert) <= end);
    check((const uint8_t *)(m.nrm + 3u * m.n_vert) <= end);
    if (m.rgb) check(m.rgb + 3u * m.n_vert <= end);
    if (m.n_tri) check((const uint8_t *)(m.idx + 3u * m.n_tri) <= end - 4);
    else check(m.idx == NULL);
    uint32_t pos_max = 0;
    check(qs_mesh_check_max(&m, &pos_max) == QS_OK && pos_max <= 32768u);
    bool hit = false; /* the largest: at most every |pos|, equal to one */
    for (uint32_t i = 0; i < 3u * m.n_vert; i++) {
        check((uint32_t)abs(m.pos[i]) <= pos_max);
        hit |= (uint32_t)abs(m.pos[i]) == pos_max;
    }
    check(hit);
    check(pos_max * (uint64_t)m.scale < (1ull << 31));
    check(qs_mesh_check(&m) == QS_OK);
    for (uint32_t i = 0; i < 3u * m.n_tri; i++) check(m.idx[i] < m.n_vert);
    analyse(&m);
    draw(&m, ctl);
    free(mem);
    return 0;
}
