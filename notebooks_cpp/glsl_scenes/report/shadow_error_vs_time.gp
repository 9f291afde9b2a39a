$d0_0 << EOD
6.470052 0.0776811069
5.534027 0.0538341297
6.383357 0.0384412429
13.080252 0.0296826987
23.386913 0.0217125221
EOD
$d0_1 << EOD
8.375618 0.0838830865
8.450781 0.0595322349
7.008349 0.0424958567
13.811687 0.0297997779
21.630614 0.0215164577
EOD
$d0_2 << EOD
6.916665 0.103976599
7.149609 0.0739370028
7.922333 0.0525771342
11.884952 0.0369974451
23.007369 0.0262769002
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
