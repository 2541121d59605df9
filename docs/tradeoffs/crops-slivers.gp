# SPDX-License-Identifier: MIT
set terminal pngcairo size 820,496 font ',8'
set output 'docs/tradeoffs/crops-slivers.png'
set lmargin at screen 0; set rmargin at screen 1; set tmargin at screen 1; set bmargin at screen 0
unset border; unset tics; unset key
set xrange [0:820]; set yrange [496:0]
set style textbox opaque fillcolor rgb '#000000' noborder
plot 'build/bench/trade/crops/slivers.png' binary filetype=png flipy with rgbimage, '-' using 1:2:3 with labels left boxed textcolor rgb 'white'
3 10 flat
167 10 gouraud
331 10 gouraud-incr
495 10 phong
659 10 gouraud-sierpinski
3 134 gouraud-evenodd
167 134 gouraud-packed565
331 134 gouraud-highlight
495 134 adaptive
659 134 phong-segments
3 258 phong-bisect
167 258 phong-slerp
331 258 phong-pair
495 258 quadratic
659 258 phong-fd
3 382 auto-e1
167 382 auto-e2
331 382 auto-e4
495 382 auto-e8
659 382 reference
e
