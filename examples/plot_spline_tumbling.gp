# gnuplot -c plot_spline_tumbling.gp <datadir> <out.png>
# The natural Riemannian cubic spline through 8 keyframes of a tumbling body and the C^2
# rotation-vector spline through the same keyframes: |V| and |V'| against t (left) and the
# body z-axis x(t) e3 on the unit sphere (right). Data from examples/spline_tumbling.cpp.
datadir = ARGC >= 1 ? ARG1 : "."
out = ARGC >= 2 ? ARG2 : "spline_tumbling.png"
set terminal pngcairo size 1400,700 enhanced font "DejaVu Sans,11"
set output out
set datafile separator ","
f = datadir."/spline_tumbling.csv"
k = datadir."/spline_tumbling_keys.csv"
blue = "#1f4fd0"
red = "#d02020"

set multiplot title "Natural splines through 8 keyframes of a tumbling body (I = 1, 2, 3)"
set size 0.5, 0.46
set origin 0.0, 0.48
set key top left
set grid
set xrange [0:7]
set xtics 1
set ylabel "|V| (rad/s)"
set format x ""
plot f using 1:2 with lines lw 2.5 lc rgb blue title "Riemannian cubic spline", \
     f using 1:4 with lines lw 1.5 dt 2 lc rgb red title "rotation-vector spline", \
     k using 1:(0) with points pt 7 ps 0.8 lc rgb "black" title "keyframe times"
set origin 0.0, 0.02
set ylabel "|V'| (rad/s^2)"
set xlabel "t (s)"
set format x "%g"
plot f using 1:3 with lines lw 2.5 lc rgb blue title "Riemannian cubic spline", \
     f using 1:5 with lines lw 1.5 dt 2 lc rgb red title "rotation-vector spline"

unset grid
unset xlabel
unset ylabel
unset xrange
set size 0.5, 0.95
set origin 0.5, 0.0
set parametric
set isosamples 19, 10
set urange [0:2*pi]
set vrange [-pi/2:pi/2]
set view 65, 120, 1.35
set view equal xyz
unset border
unset tics
set key bottom right
set title "body z-axis x(t) e_3 on S^2"
splot cos(u)*cos(v), sin(u)*cos(v), sin(v) with lines lc rgb "#d8d8d8" notitle, \
      f using 6:7:8 with lines lw 2.5 lc rgb blue title "Riemannian cubic spline", \
      f using 9:10:11 with lines lw 1.5 dt 2 lc rgb red title "rotation-vector spline", \
      k using 2:3:4 with points pt 7 ps 1.2 lc rgb "black" title "keyframes", \
      k using 2:3:4:(sprintf("%d", int($1 + 0.5))) with labels offset 1.2,0.8 notitle
unset multiplot
