#!/usr/bin/env bash
# docs/results.md, "Sim-to-sim": the learned θ (data/theta/learned_gen116_former_simulator.csv) against
# the LIP θ0 on the coarse grid (both planes, 10 s rollouts, cost after 6 s), on the
# project's simulator and on MuJoCo, one folder each (project/, mujoco/), then the cells
# side by side (flips.md). Usage: bash data/eval/sim2sim_coarse/run.sh [BUILD_BIN_DIR] [WORKERS]
set -euo pipefail
B=${1:-build/bin}
W=${2:-1}
out=$(dirname "$0")
for sim in project mujoco; do
  nice "$B/evaluate" --theta data/theta/learned_gen116_former_simulator.csv --against data/theta/theta0_lip_monomial2.csv \
    --grid coarse --plane both --workers "$W" --simulator "$sim" --name-a "learned (gen 116)" --name-b LIP \
    --out "$out/$sim" > "$out/$sim.log" 2>&1
done
bash "$out/flips.sh"
