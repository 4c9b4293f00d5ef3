# gnuplot -c plot_example10_sphere.gp <datadir> <out.png>
# The second rows of x(t) for Example 10 on the unit sphere (the blue curve of Figure 3),
# with the labelled points t = 0, 1, ..., 10.
datadir = ARGC >= 1 ? ARG1 : "."
out = ARGC >= 2 ? ARG2 : "example10_sphere.png"
set terminal pngcairo size 900,800 enhanced font "DejaVu Sans,11"
set output out
set datafile separator ","
set title "Example 10 ({/Symbol d} = 0.05): second rows of x(t) on S^2, t in [0, 10] (CVODE)"
set parametric
set isosamples 19, 10
set urange [0:2*pi]
set vrange [-pi/2:pi/2]
set view 60, 140, 1.3
set view equal xyz
unset border
unset tics

set key bottom right
file = datadir."/example10_second_rows.csv"
splot cos(u)*cos(v), sin(u)*cos(v), sin(v) with lines lc rgb "#d0d0d0" notitle, \
      file using 2:3:4 every ::1 with lines lw 2.5 lc rgb "#1f4fd0" title "x_{/Symbol d}(t) row 2", \
      file using 2:3:4 every 100::1 with points pt 7 ps 1.2 lc rgb "#1f4fd0" notitle, \
      file using 2:3:4:(sprintf("%d", int($1 + 0.5))) every 100::1 with labels offset 1.2,0.8 tc rgb "#1f4fd0" notitle
