$d0_0 << EOD
0 0
0.005 0
0.01 0.05
0.02 0.7
0.03 1
0.05 1
EOD
$d0_1 << EOD
0 0
0.005 0
0.01 0
0.02 0
0.03 0.25
0.05 1
EOD
set terminal pngcairo noenhanced size 900,560 font 'Sans,10'
set output 'power_chi2.png'
reset
set grid
set key top left
set title ''
set xlabel 'defect d'
set ylabel 'rejection rate'
set key outside right
set yrange [0:1.05]
set logscale x 10
set xrange [0.002:0.06]
plot $d0_0 using 1:2 with linespoints title 'sampler at alpha (1 + d)', $d0_1 using 1:2 with linespoints title 'pdf x (1 +- d) across the plane of incidence'
