set terminal pngcairo noenhanced size 900,560 font 'Sans,11'
set output 'albedo_by_theta_o.png'
set xlabel 'theta_o (deg)'
set ylabel 'E'
set key outside right
set grid
set yrange [0:1.05]
plot 'albedo_by_theta_o.dat' index 0 using 1:2:3 with yerrorlines title 'Beckmann a=0.1', \
     'albedo_by_theta_o.dat' index 1 using 1:2:3 with yerrorlines title 'GGX a=0.1', \
     'albedo_by_theta_o.dat' index 2 using 1:2:3 with yerrorlines title 'Beckmann a=0.3', \
     'albedo_by_theta_o.dat' index 3 using 1:2:3 with yerrorlines title 'GGX a=0.3', \
     'albedo_by_theta_o.dat' index 4 using 1:2:3 with yerrorlines title 'Beckmann a=0.6', \
     'albedo_by_theta_o.dat' index 5 using 1:2:3 with yerrorlines title 'GGX a=0.6', \
     'albedo_by_theta_o.dat' index 6 using 1:2:3 with yerrorlines title 'Beckmann a=1', \
     'albedo_by_theta_o.dat' index 7 using 1:2:3 with yerrorlines title 'GGX a=1'
