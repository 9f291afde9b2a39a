$d0_0 << EOD
0 0
0.005 0
0.01 0
0.02 0.5
0.03 1
0.05 1
EOD
$d0_1 << EOD
0 0
0.005 0
0.01 0
0.02 0.1
0.03 0.2
0.05 1
EOD
$d0_2 << EOD
0 0
0.005 0
0.01 0.05
0.02 0.7
0.03 1
0.05 1
EOD
$d0_3 << EOD
0 0
0.005 0
0.01 0
0.02 0
0.03 0.25
0.05 1
EOD
$d0_4 << EOD
0 0
0.005 0
0.01 0
0.02 0
0.03 0.1
0.05 1
EOD
$d0_5 << EOD
0 0
0.005 0
0.01 0
0.02 0
0.03 0.15
0.05 1
EOD
$d0_6 << EOD
0 0
0.005 0
0.01 0
0.02 0
0.03 0.3
0.05 1
EOD
$d0_7 << EOD
0 0
0.005 0
0.01 0
0.02 0
0.03 0.3
0.05 0.95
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
set key inside top left font ',9'
plot $d0_0 using 1:2 with linespoints title 'Beckmann, D: alpha (1 + d)', $d0_1 using 1:2 with linespoints title 'Beckmann, D: skew +- d', $d0_2 using 1:2 with linespoints title 'Beckmann, visible: alpha (1 + d)', $d0_3 using 1:2 with linespoints title 'Beckmann, visible: skew +- d', $d0_4 using 1:2 with linespoints title 'GGX, D: alpha (1 + d)', $d0_5 using 1:2 with linespoints title 'GGX, D: skew +- d', $d0_6 using 1:2 with linespoints title 'GGX, visible: alpha (1 + d)', $d0_7 using 1:2 with linespoints title 'GGX, visible: skew +- d'
