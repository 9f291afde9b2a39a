set terminal pngcairo noenhanced size 900,560 font 'Sans,11'
set output 'beige-fabric_published_in_plane.png'
set xlabel 'theta_o (deg; positive: the mirror side)'
set ylabel 'f (1/sr)'
set key outside right
set grid
set logscale y
plot 'beige-fabric_published_in_plane.dat' index 0 using 1:2 with points pt 7 ps 0.5 title 'data (network on the MERL grid)', \
     'beige-fabric_published_in_plane.dat' index 1 using 1:2 with lines lw 2 title 'brdfkit CT (log)', \
     'beige-fabric_published_in_plane.dat' index 2 using 1:2 with lines lw 2 title 'brdfkit CT, 2 lobes (log)', \
     'beige-fabric_published_in_plane.dat' index 3 using 1:2 with lines lw 2 title 'Ngan 2005', \
     'beige-fabric_published_in_plane.dat' index 4 using 1:2 with lines lw 2 title 'Loew 2012 E2'
