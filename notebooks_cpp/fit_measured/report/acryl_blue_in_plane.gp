set terminal pngcairo noenhanced size 900,560 font 'Sans,11'
set output 'acryl_blue_in_plane.png'
set xlabel 'theta_o (deg), on the mirror side'
set ylabel 'f (1/sr)'
set key outside right
set grid
set logscale y
plot 'acryl_blue_in_plane.dat' index 0 using 1:2 with points pt 7 ps 0.6 title 'data theta_i 20', \
     'acryl_blue_in_plane.dat' index 1 using 1:2 with lines title 'fit theta_i 20', \
     'acryl_blue_in_plane.dat' index 2 using 1:2 with points pt 7 ps 0.6 title 'data theta_i 40', \
     'acryl_blue_in_plane.dat' index 3 using 1:2 with lines title 'fit theta_i 40', \
     'acryl_blue_in_plane.dat' index 4 using 1:2 with points pt 7 ps 0.6 title 'data theta_i 60', \
     'acryl_blue_in_plane.dat' index 5 using 1:2 with lines title 'fit theta_i 60', \
     'acryl_blue_in_plane.dat' index 6 using 1:2 with points pt 7 ps 0.6 title 'data theta_i 80', \
     'acryl_blue_in_plane.dat' index 7 using 1:2 with lines title 'fit theta_i 80'
