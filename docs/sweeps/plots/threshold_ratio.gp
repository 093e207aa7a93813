# graspsim sweep: gnuplot -c figure.gp OUTPUT.png figure.dat BLOCKS XLABEL YLABEL
set terminal pngcairo size 900,600
set output ARG1
set grid
set key top left noenhanced box opaque
set xlabel ARG4 noenhanced
set ylabel ARG5 noenhanced
set title ARG5 . ' against ' . ARG4 noenhanced
set datafile missing 'nan'
n = int(ARG3)
plot for [i=0:n-1] ARG2 index i using 1:2 with linespoints title columnheader(2)
