$d0_0 << EOD
4.645434 0.0776811069
4.361004 0.0538341297
6.112462 0.0384412429
8.143997 0.0296826987
22.435878 0.0217125221
EOD
$d0_1 << EOD
5.315253 0.0838830865
8.164327 0.0595322349
6.206681 0.0424958567
8.46177 0.0297997779
20.7549 0.0215164577
EOD
$d0_2 << EOD
5.570638 0.103976599
5.901892 0.0739370028
6.480476 0.0525771342
9.300607 0.0369974451
21.546777 0.0262769002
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
