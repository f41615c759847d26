#!/usr/bin/env bash
# Checks docs/architecture.md's layering rules over include/:
#   - a folder's headers include only their own folder's and the lower layers' (the table's
#     order). An umbrella include "romrl/<layer>.hpp" counts as an include of <layer>, and
#     "romrl.hpp" as one of the highest (no header under include/romrl/ may include it); the
#     umbrellas include/romrl/<layer>.hpp are held to their own layer's rule too;
#   - every folder under include/romrl/ is a layer of the list below;
#   - the "never" rules (docs/architecture.md, Layers): only robot/detail/simbody.hpp
#     includes Simbody's headers; romrl.hpp never reaches robot/detail/simbody.hpp;
#     romrl/sim.hpp never reaches sim/mujoco.hpp or sim/simbody_native.hpp; learn/ never
#     reaches robot/, sim/, planner/ or control/, directly or through another header.
# Prints each break and exits 1 if there is one. Usage: tools/check_layers.sh [repository root]
set -euo pipefail
shopt -s extglob
cd "${1:-$(dirname "$0")/..}"
layers=(core optim robot rom sim planner control env learn eval viz instances)
declare -A rank
for i in "${!layers[@]}"; do rank[${layers[$i]}]=$i; done
status=0

# The romrl headers each header includes ("romrl/…" or "romrl.hpp", quoted or in <>), as
# paths under include/, space-separated.
declare -A includes
headers=()
while IFS= read -r file; do
  headers+=("$file")
  includes[$file]=$(sed -n 's|^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]\(romrl[a-z0-9_/.]*\)[>"].*|\1|p' "$file" |
    tr '\n' ' ')
done < <(find include -name '*.hpp' | sort)

# The layer an include names: the folder of "romrl/<layer>/…", the umbrella "romrl/<layer>.hpp",
# or "top" for "romrl.hpp". Sets $layer (empty for anything else).
layerOf() {
  layer=
  case $1 in
    romrl.hpp) layer=top ;;
    romrl/*/*) layer=${1#romrl/} layer=${layer%%/*} ;;
    romrl/*.hpp) layer=${1#romrl/} layer=${layer%.hpp} ;;
  esac
}

# 1. The layer order.
for file in "${headers[@]}"; do
  [[ $file == include/romrl/* ]] || continue
  layerOf "${file#include/}"
  own=$layer
  if [[ -z ${rank[$own]:-} ]]; then
    echo "$file is in no layer (romrl/$own is not in tools/check_layers.sh's list)"
    status=1
    continue
  fi
  for inc in ${includes[$file]}; do
    layerOf "$inc"
    if [[ $layer == top ]]; then
      echo "$file includes $inc (the umbrella of every layer, above $own/)"
      status=1
    elif [[ -n ${rank[$layer]:-} ]] && ((rank[$layer] > rank[$own])); then
      if [[ $inc == */*/* ]]; then
        echo "$file includes romrl/$layer/ (a higher layer than $own/)"
      else
        echo "$file includes $inc (the umbrella of $layer/, a higher layer than $own/)"
      fi
      status=1
    fi
  done
done

# 2. Only robot/detail/simbody.hpp includes Simbody.
simbody=include/romrl/robot/detail/simbody.hpp
for file in "${headers[@]}"; do
  [[ $file == "$simbody" ]] && continue
  if grep -Eq '^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"](Simbody\.h|SimTK|simbody/)' "$file"; then
    echo "$file includes Simbody's headers (only ${simbody#include/} may)"
    status=1
  fi
done

# 3. What a header must never reach through its includes. reach <header>: sets `order`, the
# headers it includes directly or through others (paths under include/) nearest first, and
# `parent`, the header that includes each of them on a shortest chain.
declare -A parent
order=()
reach() {
  parent=([$1]=)
  order=()
  local i=0 file inc queue=("$1")
  while ((i < ${#queue[@]})); do
    file=${queue[i++]}
    for inc in ${includes[$file]:-}; do
      inc=include/$inc
      [[ -n ${parent[$inc]+set} ]] && continue
      parent[$inc]=$file
      order+=("$inc")
      queue+=("$inc")
    done
  done
}
# never <header> <pattern> <why>: a break if <header> reaches a header matching the pattern
# (a bash glob over paths under include/); prints the nearest with the chain to it.
never() {
  local file=$1 pattern=$2 why=$3 hit chain
  [[ -f $file ]] || return 0
  reach "$file"
  for hit in "${order[@]}"; do
    # shellcheck disable=SC2053  # the pattern is a glob
    [[ $hit == $pattern ]] || continue
    chain=${hit#include/}
    while [[ ${parent[$hit]} != "$file" ]]; do
      hit=${parent[$hit]}
      chain="${hit#include/} -> $chain"
    done
    echo "$file reaches $chain ($why)"
    status=1
    return 0
  done
}
never include/romrl.hpp "$simbody" "romrl.hpp is the part that does not need Simbody"
never include/romrl/sim.hpp "include/romrl/sim/mujoco.hpp" "MuJoCo is optional: sim/simulator_kind.hpp includes it"
never include/romrl/sim.hpp "include/romrl/sim/simbody_native.hpp" "sim/simulator_kind.hpp includes it"
for file in "${headers[@]}"; do
  [[ $file == include/romrl/learn/* ]] || continue
  never "$file" "include/romrl/@(robot|sim|planner|control)/*" "learn/ sees the robot only through Environment"
done
exit $status
