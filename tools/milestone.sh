#!/usr/bin/env bash
# A milestone of a training run: its learned estimate (the CMA-ES mean after generation G,
# RUN/theta/mean_G.csv) against the LIP on the coarse grid (the 176 training tasks, both
# planes, 6 s rollouts, cost after 2 s), into RUN/milestones/gen_G/, and one row appended to
# RUN/milestones/milestones.csv:
#   generation, ‖θ − θ_LIP‖, then per plane (stride-turning, stride-incline) the mean and
#   min cost ratio on the cells both walk, the viable cells of each and the region change
#   (%), and the largest viable stride at incline −0.2 rad (learned, LIP).
# Usage: tools/milestone.sh RUN_DIR GENERATION [--long] [evaluate flags, e.g. --workers 1]
#   --long: the authors' cost-study length, 10 s rollouts with the periodic window after 5 s
#   (a gait that settles slowly is still judged on whether it is periodic, not on how fast
#   it got there), into RUN/milestones/gen_G_10s/ and RUN/milestones/milestones_10s.csv.
set -euo pipefail
cd "$(dirname "$0")/.."
run=${1:?usage: tools/milestone.sh RUN_DIR GENERATION [evaluate flags]}
gen=${2:?usage: tools/milestone.sh RUN_DIR GENERATION [evaluate flags]}
shift 2
duration=6 settle=2 suffix=""
if [ "${1:-}" = "--long" ]; then
  duration=10 settle=5 suffix="_10s"
  shift
fi
exe=${ROMRL_BUILD_DIR:-build}/bin/evaluate
theta=$run/theta/mean_$gen.csv
lip=data/theta/theta0_lip_monomial2.csv
out=$run/milestones/gen_$gen$suffix
[ -f "$theta" ] || { echo "milestone: no $theta (is generation $gen finished?)" >&2; exit 2; }
mkdir -p "$out"
"$exe" --theta "$theta" --against "$lip" --grid coarse --plane both --duration "$duration" --settle "$settle" \
       --name-a "mean@$gen" --name-b LIP --out "$out" "$@" > "$out/evaluate.log" 2>&1 ||
  { echo "milestone: evaluate failed, see $out/evaluate.log" >&2; exit 1; }
# ‖θ − θ_LIP‖ from the two one-value-per-line files.
dist=$(paste -d' ' "$theta" "$lip" | awk '{d = $1 - $2; s += d * d} END {printf "%.6g", sqrt(s)}')
row() {  # plane → mean_ratio,min_ratio,viable_a,viable_b,region_change_pct
  awk -F, -v p="$1" 'NR == 1 {for (i = 1; i <= NF; i++) c[$i] = i; next}
    $1 == p {printf "%s,%s,%s,%s,%s", $c["mean_ratio"], $c["min_ratio"], $c["viable_a"], $c["viable_b"], $c["region_change_pct"]}' \
    "$out/comparison.csv"
}
# The largest viable stride at −0.2 rad from summary.md's table (incline | A | B).
stride=$(awk -F'|' '/Largest viable stride per incline/ {t = 1} t && $2 + 0 > -0.2001 && $2 + 0 < -0.1999 {
  gsub(/ /, "", $3); gsub(/ /, "", $4); print $3 "," $4; exit}' "$out/summary.md")
[ -n "$stride" ] || stride="-,-"
csv=$run/milestones/milestones$suffix.csv
[ -f "$csv" ] || echo "generation,distance_to_lip,st_mean_ratio,st_min_ratio,st_viable_learned,st_viable_lip,st_region_change_pct,si_mean_ratio,si_min_ratio,si_viable_learned,si_viable_lip,si_region_change_pct,stride_at_-0.2_learned,stride_at_-0.2_lip" > "$csv"
line="$gen,$dist,$(row stride-turning),$(row stride-incline),$stride"
grep -q "^$gen," "$csv" && sed -i "/^$gen,/d" "$csv"
echo "$line" >> "$csv"
echo "$line"
