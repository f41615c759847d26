#!/bin/bash
# Eight acceptance walks (docs/control.md), 20 s each, with two walk binaries.
# usage: run.sh OLD_WALK NEW_WALK OUTDIR
old=$1; new=$2; out=$3; mkdir -p $out
i=0
while read name args; do
  for w in old new; do
    bin=$old; [ $w = new ] && bin=$new
    $bin $args --duration 20 --quiet --steps $out/${name}_$w.csv > $out/${name}_$w.txt 2>&1; echo "$name $w rc=$?" >> $out/rc.txt
  done
done <<LIST
s-0.1 --stride -0.1
s0.0 --stride 0.0
s0.1 --stride 0.1
s0.2 --stride 0.2
t+0.45 --stride 0.2 --turn 0.45
t-0.45 --stride 0.2 --turn -0.45
i+0.1 --stride 0.2 --incline 0.1
i-0.1 --stride 0.2 --incline -0.1
LIST
