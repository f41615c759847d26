#!/usr/bin/env bash
# Same minutes, one after the other: b90100d (old), 3afb3ab (base), dbd1cb2 (new); bench_walk_loop, one thread.
set -e
old=old/bench_walk_loop; base=base/bench_walk_loop; new=new/bench_walk_loop   # build/bench of each commit
uptime > uptime.txt
for i in $(seq 1 15); do
  $old --benchmark_filter='BM_WalkLoop/10/' --benchmark_format=json > old_$i.json
  $base --benchmark_filter='simbody_kinematics:0' --benchmark_format=json > base_$i.json
  $new --benchmark_filter='simbody_kinematics:0' --benchmark_format=json > new_$i.json
done
uptime >> uptime.txt
