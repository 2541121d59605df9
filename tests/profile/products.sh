# SPDX-License-Identifier: MIT
# The two example products of docs/scene-cost.md ("What a scene pays for: a minimal build per
# product"), as `qshade-sim profile` options; sourced by tests/profile/check.sh and
# sim/bench/profile_size.sh. PROFILE_ASSIMP=0: the demo's procedural stand-ins (as `qshade-sim
# demo` takes them when assimp or assimp-testmodels are missing).
#   logo: a ring logo (the torus of sim/mesh.c, 2304 triangles) turning about its Y axis at a
#         20-degree tilt, 32 views 11.25 degrees apart (a full turn), on a 240x240 GC9A01 in
#         RGB565 (the panel's byte order), one material, one light fixed in eye space
#   demo: the four meshes of `qshade-sim demo` (Suzanne, Wuson, the torus, the spider) in its
#         160x120 viewports, every mesh with each of the demo's four materials and tilts and 16
#         turns of 5.625 degrees (Suzanne's panel does not turn), on the ILI9341 in RGB565
product_logo=(--mesh torus --panel gc9a01:240x240 --format rgb565be --spin 20:11.25:32
              --material .2,.8,.5,32,40,120,220 --light=-0.4,0.5,1)
models=/usr/share/assimp/models
demo_mesh() { # demo_mesh FILE FALLBACK
  if [ "${PROFILE_ASSIMP:-1}" = 1 ] && [ -f "$1" ]; then echo "$1"; else echo "$2"; fi
}
product_demo=(--mesh "$(demo_mesh $models/BLEND/Suzanne_248.blend sphere:24:24)"
              --mesh "$(demo_mesh $models/OBJ/WusonOBJ.obj torus)" --mesh torus
              --mesh "$(demo_mesh $models/OBJ/spider.obj cube)"
              --material .2,.8,.5,24,240,150,60 --material .2,.8,.5,64,120,170,255
              --material .2,.8,.5,16,90,210,110 --material .2,.8,.5,8,200,120,230
              --spin=-90:0:1 --spin 15:5.625:16 --spin 35:5.625:16 --spin 25:5.625:16
              --size 160x120 --fit 0.8 --format rgb565be --panel ili9341:240x320)
products=(logo demo)
