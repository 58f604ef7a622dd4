# partial_coefficients.gp: partial friction coefficients of the contact classes (Estrada et al. 2008, Fig. 9)
# Written by rollcd sweep. Draws partial_coefficients.dat (beside this script) into partial_coefficients.png and partial_coefficients.svg;
# edit and redraw with 'gnuplot partial_coefficients.gp' in this folder.
set encoding utf8
datafile = 'partial_coefficients.dat'
width = 640; height = 520
font_spec = 'Sans,12'
set linetype 1 lc rgb '#000000' lw 1.5 pt 7 ps 0.7
set linetype 2 lc rgb '#d62728' lw 1.5 pt 7 ps 0.7
set linetype 3 lc rgb '#1f77b4' lw 1.5 pt 7 ps 0.7
set linetype 4 lc rgb '#2ca02c' lw 1.5 pt 7 ps 0.7
set linetype 5 lc rgb '#ff7f0e' lw 1.5 pt 7 ps 0.7
set linetype 6 lc rgb '#9467bd' lw 1.5 pt 7 ps 0.7
set linetype 7 lc rgb '#8c564b' lw 1.5 pt 7 ps 0.7
set linetype 8 lc rgb '#7f7f7f' lw 1.5 pt 7 ps 0.7
set linetype cycle 8
do for [format in 'png svg'] {
if (format eq 'png') {
    set terminal pngcairo size width,height enhanced font font_spec
} else {
    set terminal svg size width,height dynamic enhanced font font_spec background rgb 'white'
}
set output 'partial_coefficients.'.format
reset
set grid
set key top left
set offsets graph 0.04, graph 0.04, 0, 0
set ylabel 'μ^* and its parts'
set xlabel 'μ_r'
set title 'μ_s = 0.4'
plot datafile index 0 using 1:2:3 with yerrorlines lt 2 title 'sliding, not rolling', \
     datafile index 0 using 1:4:5 with yerrorlines lt 3 title 'rolling, not sliding', \
     datafile index 0 using 1:6:7 with yerrorlines lt 4 title 'sliding and rolling', \
     datafile index 0 using 1:8:9 with yerrorlines lt 5 title 'neither', \
     datafile index 0 using 1:10:11 with yerrorlines lt 1 lw 2.5 title 'μ^*'
set output
}
