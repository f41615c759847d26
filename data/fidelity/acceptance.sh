#!/usr/bin/env bash
# docs/sim.md: the eight acceptance walks of docs/control.md, 4 s each at the reference's
# CoM height, LIP θ0, on the project's simulator and on Simbody's like-for-like simulator.
# Both take friction viscous below 5 cm/s (not 1 mm/s), the same physics on both sides,
# which keeps Simbody's error-controlled steps at about a minute per walk.
# Usage: bash data/fidelity/acceptance.sh [BUILD_BIN_DIR]; writes acceptance_<sim>_<n>.csv
# (step tables) and acceptance.md (strides and side steps after 2 s, side by side).
set -euo pipefail
B=${1:-build/bin}
out=$(dirname "$0")
tasks=("--stride -0.1" "--stride 0" "--stride 0.1" "--stride 0.2" "--stride 0.2 --turn 0.45"
       "--stride 0.2 --turn -0.45" "--stride 0.2 --incline 0.1" "--stride 0.2 --incline -0.1")
{
  echo "| task | simulator | strides after 2 s (m) | side steps (m) | torque cost (N²m²/s) | wall time (s) |"
  echo "|---|---|---|---|---|---|"
  for n in "${!tasks[@]}"; do
    for sim in project simbody-like; do
      csv="$out/acceptance_${sim}_$n.csv"
      t0=$(date +%s.%N)
      report=$(nice "$B/walk_lab" ${tasks[$n]} --duration 4 --quiet --friction-transition 0.05 --simulator $sim --steps "$csv" || true)
      t1=$(date +%s.%N)
      printf "| %s | %s | %s | %s | %s | %.1f |\n" "${tasks[$n]}" "$sim" \
        "$(awk -F, 'NR>1 && $2>=1.99 {printf "%.3f ", $4}' "$csv")" \
        "$(awk -F, 'NR>1 && $2>=1.99 {printf "%.3f ", $7}' "$csv")" \
        "$(echo "$report" | grep -o 'torque cost [0-9]*' | awk '{print $3}')" "$(echo "$t1 - $t0" | bc)"
    done
  done
} > "$out/acceptance.md"
cat "$out/acceptance.md"
