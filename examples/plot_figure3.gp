# gnuplot -c plot_figure3.gp <datadir> <out.png>: the paper's Figure 3 from rcubic's output:
# second rows of x (CVODE, blue, points t = 0..10) and of x^ (Theorem 4, red, points t = 3..10).
datadir = ARGC >= 1 ? ARG1 : "."
out = ARGC >= 2 ? ARG2 : "figure3.png"
set terminal pngcairo size 900,800 enhanced font "DejaVu Sans,11"
set output out
set datafile separator ","
set title "Figure 3: Example 10 ({/Symbol d} = 0.05), second rows of x_{/Symbol d} and x̂ on S^2"
set parametric
set isosamples 19, 10
set urange [0:2*pi]
set vrange [-pi/2:pi/2]
set view 60, 140, 1.3
set view equal xyz
unset border
unset tics
set key bottom right
f = datadir."/figure3.csv"
splot cos(u)*cos(v), sin(u)*cos(v), sin(v) with lines lc rgb "#d8d8d8" notitle, \
      f using 2:3:4 with lines lw 2.5 lc rgb "#1f4fd0" title "x_{/Symbol d} (CVODE)", \
      f using 5:6:7 with lines lw 1.5 lc rgb "#d02020" title "x̂ (Theorem 4)", \
      f using 2:3:4 every 100 with points pt 7 ps 1.1 lc rgb "#1f4fd0" notitle, \
      f using 2:3:4:(sprintf("%d", int($1 + 0.5))) every 100 with labels offset 1.2,0.8 tc rgb "#1f4fd0" notitle, \
      f using 5:6:7 every 100::300 with points pt 7 ps 1.1 lc rgb "#d02020" notitle, \
      f using 5:6:7:(sprintf("%d", int($1 + 0.5))) every 100::300 with labels offset -1.5,-0.8 tc rgb "#d02020" notitle
