# gnuplot -c plot_figure2.gp <datadir> <out.png>: the paper's Figure 2 from rcubic's output.
datadir = ARGC >= 1 ? ARG1 : "."
out = ARGC >= 2 ? ARG2 : "figure2.png"
set terminal pngcairo size 900,750 enhanced font "DejaVu Sans,11"
set output out
set datafile separator ","
set title "Figure 2: Example 9, t in [0, 25]: V_{/Symbol d} (CVODE), V̂_1 and V̂_2"
set xlabel "V_1"
set ylabel "V_2"
set zlabel "V_3" rotate
set view 60, 35
set ticslevel 0
set key top left
f = datadir."/figure2.csv"
# rows: 1000 samples on [0, 25]; t = 2 is row 80, t = 22.5 is row 900
splot f using 2:3:4 with lines lw 3 lc rgb "#1f4fd0" title "V_{/Symbol d}", \
      f using 5:6:7 with lines lw 1.5 lc rgb "#20a040" title "V̂_1 (Theorem 2)", \
      f using 8:9:10 with lines lw 1.5 dt 2 lc rgb "#d02020" title "V̂_2 (Theorem 3)", \
      f using 2:3:4 every 80::0::80 with points pt 7 ps 1.3 lc rgb "#1f4fd0" title "t = 0, 2", \
      f using 2:3:4 every ::900::900 with points pt 9 ps 1.6 lc rgb "#1f4fd0" title "t = 22.5", \
      f using 5:6:7 every ::900::900 with points pt 9 ps 1.6 lc rgb "#20a040" notitle, \
      f using 8:9:10 every ::900::900 with points pt 9 ps 1.6 lc rgb "#d02020" notitle
