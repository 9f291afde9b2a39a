$d0_0 << EOD
7.763445 0.0776811069
7.674226 0.0538341297
8.111425 0.0384412429
10.94075 0.0296826987
19.694695 0.0217125221
EOD
$d0_1 << EOD
8.80506 0.0838830865
5.670715 0.0595322349
6.40096 0.0424958567
11.714708 0.0297997779
23.578631 0.0215164577
EOD
$d0_2 << EOD
10.262926 0.103976599
10.718641 0.0739370028
10.125516 0.0525771342
11.807825 0.0369974451
20.827673 0.0262769002
EOD
set terminal pngcairo noenhanced size 900,560 font 'Sans,10'
set output 'shadow_error_vs_time.png'
reset
set grid
set key top left
set title ''
set xlabel 'frame time (ms)'
set ylabel 'rel RMS incl. shadow edges'
set key outside right
set logscale y
plot $d0_0 using 1:2 with linespoints title 'PCF 1x1', $d0_1 using 1:2 with linespoints title 'PCF 3x3', $d0_2 using 1:2 with linespoints title 'PCF 5x5'
