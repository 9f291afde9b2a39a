$d0_0 << EOD
6.65096 0.0776811069
5.80993 0.0538341297
7.374309 0.0384412429
11.515255 0.0296826987
25.768774 0.0217125221
EOD
$d0_1 << EOD
5.337175 0.0838830865
10.478298 0.0595322349
7.841151 0.0424958567
10.021286 0.0297997779
19.221504 0.0215164577
EOD
$d0_2 << EOD
5.205464 0.103976599
5.456012 0.0739370028
6.245249 0.0525771342
12.014289 0.0369974451
21.703135 0.0262769002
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
set format x '%g'
set format y '%g'
set logscale y
plot $d0_0 using 1:2 with linespoints title 'PCF 1x1', $d0_1 using 1:2 with linespoints title 'PCF 3x3', $d0_2 using 1:2 with linespoints title 'PCF 5x5'
