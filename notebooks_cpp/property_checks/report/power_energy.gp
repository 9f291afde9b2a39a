$d0_0 << EOD
-4 0
-3 0
-2 0
-1 0
0 0.005
1 0.305
2 0.935
3 0.995
4 1
EOD
$d0_1 << EOD
-4 1
-3 1
-2 0.975
-1 0.34
0 0
1 0
2 0
3 0
4 0
EOD
$d0_2 << EOD
-4 0
-3 0
-2 0.025
-1 0.66
0 0.995
1 0.695
2 0.065
3 0.005
4 0
EOD
set terminal pngcairo noenhanced size 900,560 font 'Sans,10'
set output 'power_energy.png'
reset
set grid
set key top left
set title ''
set xlabel '(E - bound) / sigma_target'
set ylabel 'share of runs'
set key outside right
set yrange [0:1.05]
plot $d0_0 using 1:2 with linespoints title 'FAIL', $d0_1 using 1:2 with linespoints title 'pass', $d0_2 using 1:2 with linespoints title 'inconclusive'
