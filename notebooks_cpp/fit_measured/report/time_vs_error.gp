$d0_0 << EOD
0.037108321 0.00110703515
0.140544801 0.000446833433
0.639630231 0.000118050065
EOD
$d0_1 << EOD
0.037108321 0.000589846724
0.140544801 0.000589733943
0.639630231 0.000589743904
EOD
set terminal pngcairo noenhanced size 900,560 font 'Sans,10'
set output 'time_vs_error.png'
reset
set grid
set key top left
set title ''
set xlabel 'seconds'
set ylabel 'error'
set key outside right
set logscale xy
plot $d0_0 using 1:2 with linespoints title 'parameter error', $d0_1 using 1:2 with linespoints title 'held-out log metric'
