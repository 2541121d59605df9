# SPDX-License-Identifier: MIT
set terminal pngcairo size 1000,640 font ',9'
set output 'docs/tradeoffs/pareto-sphere-n10.png'
set title 'sphere-n10, RGB888: cost against max error (Pareto front of the fixed methods in red)'
set xlabel 'x86 instructions per covered pixel, whole frame (log)'
set ylabel 'max abs error (1/255, log; 0 drawn at 0.5)'
set logscale xy
set grid
set key off
set yrange [0.4:*]
plot '< grep -v "^#" docs/tradeoffs/pareto-sphere-n10.dat | awk "\$4==1" | sort -g' u 1:($2<0.5?0.5:$2) w lp lc rgb 'red' lw 2 pt 7, 'docs/tradeoffs/pareto-sphere-n10.dat' u 1:($2<0.5?0.5:$2) w p pt 6 lc rgb 'blue', '' u 1:($2<0.5?0.5:$2):3 w labels rotate by 40 left offset 0.4,0.4 font ',7'
