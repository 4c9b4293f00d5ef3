# gnuplot -c plot_pose_trajectory.gp <datadir> <out.png>
# A pose trajectory through 10 keyframes retimed to |p'| <= 1.5 m/s, |p''| <= 0.8 m/s^2 and
# |V| <= 0.6 rad/s with one time law: the path in 3-D with the body axes at 24 times (left),
# and the four magnitudes against their limits over time (right). Data from
# examples/pose_trajectory.cpp.
datadir = ARGC >= 1 ? ARG1 : "."
out = ARGC >= 2 ? ARG2 : "pose_trajectory.png"
set terminal pngcairo size 1500,750 enhanced font "DejaVu Sans,11"
set output out
set datafile separator ","
f = datadir."/pose_trajectory.csv"
a = datadir."/pose_trajectory_axes.csv"
k = datadir."/pose_trajectory_keys.csv"
stats datadir."/pose_trajectory_limits.csv" using 1 name "RATE" nooutput
stats datadir."/pose_trajectory_limits.csv" using 2 name "SPEED" nooutput
stats datadir."/pose_trajectory_limits.csv" using 3 name "LIN" nooutput
stats f using 1 name "T" nooutput
blue = "#1f4fd0"
red = "#d02020"
green = "#209020"
L = 0.5  # length of the drawn body axes (m)

set multiplot title "Pose spline through 10 keyframes, retimed to speed, linear acceleration and angular rate limits"
set size 0.5, 0.95
set origin 0.0, 0.0
set view 60, 30
set xlabel "x (m)"
set ylabel "y (m)"
set zlabel "z (m)"
set view equal xyz
set key top left
splot f using 2:3:4 with lines lw 2 lc rgb "black" title "path p(t)", \
      k using 1:2:3 with points pt 7 ps 1.2 lc rgb "black" title "keyframes", \
      a using 1:2:3:(L*$4):(L*$5):(L*$6) with vectors nohead lw 2 lc rgb red title "body e1", \
      a using 1:2:3:(L*$7):(L*$8):(L*$9) with vectors nohead lw 2 lc rgb green title "body e2", \
      a using 1:2:3:(L*$10):(L*$11):(L*$12) with vectors nohead lw 2 lc rgb blue title "body e3"

unset xlabel
unset ylabel
unset zlabel
set size 0.5, 0.23
set grid
set key top right horizontal
set format x ""
set xrange [0:T_max]
set origin 0.5, 0.70
set ylabel "|p'| (m/s)"
set yrange [0:1.2 * SPEED_max]
plot f using 1:7 with lines lw 2 lc rgb blue title "speed", SPEED_max with lines dt 2 lc rgb red title "limit"
set origin 0.5, 0.47
set ylabel "|p''| (m/s^2)"
set yrange [0:1.2 * LIN_max]
plot f using 1:8 with lines lw 2 lc rgb blue title "linear acceleration", LIN_max with lines dt 2 lc rgb red title "limit"
set origin 0.5, 0.24
set ylabel "|V| (rad/s)"
set yrange [0:1.2 * RATE_max]
plot f using 1:5 with lines lw 2 lc rgb blue title "angular rate", RATE_max with lines dt 2 lc rgb red title "limit"
set origin 0.5, 0.01
set ylabel "|V'| (rad/s^2)"
set yrange [0:*]
set ytics auto
set xlabel "t (s)"
set format x "%g"
plot f using 1:6 with lines lw 2 lc rgb blue title "angular acceleration (not limited)"
unset multiplot
