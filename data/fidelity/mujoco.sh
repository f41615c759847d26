#!/usr/bin/env bash
# docs/sim.md, "MuJoCo": the eight acceptance walks of docs/control.md, 4 s each at the
# reference's CoM height, LIP θ0, on the project's simulator (its defaults: friction viscous
# below 1 mm/s) and on MuJoCo (MujocoOptions defaults, or the --mujoco settings given as
# arguments after the bin folder), with the wall time of each walk.
# Usage: [DURATION=s SETTLE=s] bash data/fidelity/mujoco.sh [BUILD_BIN_DIR] [NAME --mujoco KEY=VALUE ...]
#   writes mujoco_<sim>_<n><suffix>.csv (step tables) and mujoco_<NAME><suffix>.md (the steps
#   after SETTLE, default 2 s of DURATION 4 s; suffix _<DURATION>s when DURATION is given); with
#   a NAME only the MuJoCo side runs (a physics variant against the same project rows).
set -euo pipefail
B=${1:-build/bin}
shift || true
name=${1:-default}
shift || true
out=$(dirname "$0")
dur=${DURATION:-4}
settle=${SETTLE:-2}
sfx=""
[ -n "${DURATION:-}" ] && sfx="_${dur}s"
tasks=("--stride -0.1" "--stride 0" "--stride 0.1" "--stride 0.2" "--stride 0.2 --turn 0.45"
       "--stride 0.2 --turn -0.45" "--stride 0.2 --incline 0.1" "--stride 0.2 --incline -0.1")
sims=(project mujoco)
[ "$name" = default ] || sims=(mujoco)
{
  echo "| task | simulator | strides after $settle s (m) | side steps (m) | torque cost after 2 s (N²m²/s) | outcome | wall time (s) |"
  echo "|---|---|---|---|---|---|---|"
  for n in "${!tasks[@]}"; do
    for sim in "${sims[@]}"; do
      tag=$sim
      [ "$sim" = mujoco ] && tag="mujoco-$name"
      csv="$out/mujoco_${tag}_$n$sfx.csv"
      extra=()
      [ "$sim" = mujoco ] && extra=("$@")
      t0=$(date +%s.%N)
      report=$(nice "$B/walk_lab" ${tasks[$n]} --duration "$dur" --quiet --simulator $sim "${extra[@]}" --steps "$csv" || true)
      t1=$(date +%s.%N)
      printf "| %s | %s | %s | %s | %s | %s | %.2f |\n" "${tasks[$n]}" "$tag" \
        "$(awk -F, -v t0="$settle" 'NR>1 && $2>=t0-0.01 {printf "%.3f ", $4}' "$csv")" \
        "$(awk -F, -v t0="$settle" 'NR>1 && $2>=t0-0.01 {printf "%.3f ", $7}' "$csv")" \
        "$(echo "$report" | grep -o 'torque cost [0-9]*' | awk '{print $3}')" \
        "$(echo "$report" | grep -o '^outcome: [a-z]*' | awk '{print $2}')" "$(echo "$t1 - $t0" | bc)"
    done
  done
  echo
  echo "| task | largest per-step stride difference (cm) | side step (cm) | torque cost, MuJoCo vs project |"
  echo "|---|---|---|---|"
  for n in "${!tasks[@]}"; do
    # steps after SETTLE, matched by index; torque cost: the mean of the step tables' torque_cost
    awk -F, -v task="${tasks[$n]}" -v t0="$settle" '
      FNR == 1 { f++ ; next }
      $2 >= t0 - 0.01 { if (f == 1) { s[$1] = $4; y[$1] = $7; ta += $11; na++ } else if ($1 in s) {
                     d = $4 - s[$1]; if (d < 0) d = -d; if (d > ds) ds = d
                     e = $7 - y[$1]; if (e < 0) e = -e; if (e > dy) dy = e; tb += $11; nb++ } }
      END { if (na && nb) printf "| %s | %.1f | %.1f | %+.1f %% |\n", task, 100 * ds, 100 * dy, 100 * (tb / nb / (ta / na) - 1)
            else printf "| %s | – | – | – |\n", task }' \
      "$out/mujoco_project_$n$sfx.csv" "$out/mujoco_mujoco-${name}_$n$sfx.csv"
  done
} > "$out/mujoco_$name$sfx.md"
cat "$out/mujoco_$name$sfx.md"
