# SPDX-License-Identifier: MIT
set terminal pngcairo size 1100,560 font ",11"
set output 'slerp_curve.png'  # cd docs/phong && gnuplot slerp_curve.gp
set logscale xy
set format y "10^{%L}"
set xlabel "span L (px)"
set ylabel "max |error| of N.L, N.H"
set key outside right top
set grid
set title "slerp recurrence: error vs span (40 random circles per point)"
set yrange [1e-10:1]
plot 'slerp_curve.dat' u (($1>0.0009 && $1<0.0011)?$2:1/0):3 w lp t 'q14-2cos, theta 1e-3', \
     '' u (($1>0.0009 && $1<0.0011)?$2:1/0):4 w lp t 'q22-2cos, theta 1e-3', \
     '' u (($1>0.0009 && $1<0.0011)?$2:1/0):5 w lp t 'q30-2cos, theta 1e-3', \
     '' u (($1>0.00009 && $1<0.00011)?$2:1/0):5 w lp dt 2 t 'q30-2cos, theta 1e-4', \
     '' u (($1>0.00009 && $1<0.00011)?$2:1/0):6 w lp lw 2 t 'fw Q3.61, theta 1e-4', \
     '' u (($1>0.0009 && $1<0.0011)?$2:1/0):6 w lp lw 2 t 'fw Q3.61, theta 1e-3', \
     '' u (($1>0.009 && $1<0.011)?$2:1/0):6 w lp lw 2 t 'fw Q3.61, theta 1e-2', \
     '' u (($1>0.39)?$2:1/0):6 w lp lw 2 t 'fw Q3.61, theta pi/8', \
     1.0/255 w l dt 3 lc rgb "black" t '1/255', 7.8e-6 w l dt 4 lc rgb "red" t '1/255 of spec at n=1000 (ks 1/2)'
