#!/usr/bin/env bash
# docs/sim.md, "MuJoCo": the closed loop's real-time factor on the project's simulator and
# on MuJoCo in one run: walk 20 s at stride 0.2 m (LIP θ0), the two simulators alternating,
# three times each, with the load average before each walk. Writes mujoco_rtf.md.
# Usage: bash data/fidelity/mujoco_rtf.sh [BUILD_BIN_DIR]
set -euo pipefail
B=${1:-build/bin}
out=$(dirname "$0")
{
  echo "| run | simulator | load average (1 min) | real-time factor (wall) | simulation share | outcome |"
  echo "|---|---|---|---|---|---|"
  for run in 1 2 3; do
    for sim in project mujoco; do
      load=$(cut -d' ' -f1 /proc/loadavg)
      r=$(nice "$B/walk" --stride 0.2 --duration 20 --quiet --simulator $sim || true)
      printf "| %s | %s | %s | %s | %s | %s |\n" "$run" "$sim" "$load" \
        "$(echo "$r" | grep -o 'real-time factor [0-9.]*' | awk '{print $3}')" \
        "$(echo "$r" | grep -o 'simulation [0-9.]*%' | awk '{print $2}')" \
        "$(echo "$r" | grep -o '^outcome: [a-z]*' | awk '{print $2}')"
    done
  done
} > "$out/mujoco_rtf.md"
cat "$out/mujoco_rtf.md"
