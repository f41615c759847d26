# romrl figure; render with: cd data/training/learner_study/sep_viablecost_sigma3e-2_seed1/milestones/gen_157 && gnuplot compare_stride-turning.gp
set terminal pngcairo size 900,650 font 'sans,11'
set output 'compare_stride-turning.png'
set datafile separator ','
set title "cost ratio mean@157 / LIP, stride-turning (region -38.1 %)" noenhanced
set xlabel 'stride length (m)'
set ylabel 'turning rate (rad/s)'
set xrange [-0.15:0.65]
set yrange [-2.025:2.025]
set style fill solid 1.0 noborder
set key outside bottom center horizontal
set tics out
set palette defined (0 'blue', 1 'red')
set cbrange [0.8:1]
set cblabel 'H_A / H_B'
plot 'compare_stride-turning.csv' using 1:($5==0 && $6<=1 ? $2 : NaN):3:4:6 with boxxyerror lc palette notitle, \
  'compare_stride-turning.csv' using 1:($5==0 && $6>1 ? $2 : NaN):3:4 with boxxyerror lc rgb '#7f0000' title 'A costs more', \
  'compare_stride-turning.csv' using 1:($5==1 ? $2 : NaN):3:4 with boxxyerror lc rgb '#2ca02c' title 'gained by A', \
  'compare_stride-turning.csv' using 1:($5==2 ? $2 : NaN):3:4 with boxxyerror lc rgb '#ff8c00' title 'lost by A', \
  'compare_stride-turning.csv' using 1:($5==3 ? $2 : NaN):3:4 with boxxyerror lc rgb '#b0b0b0' title 'neither'
unset output
