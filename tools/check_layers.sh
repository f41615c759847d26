#!/usr/bin/env bash
# Checks docs/architecture.md's layering rule over include/romrl/: a folder's headers include
# only their own folder's and the lower layers' (the table's order). Prints each break and
# exits 1 if there is one. Usage: tools/check_layers.sh [repository root]
set -euo pipefail
cd "${1:-$(dirname "$0")/..}"
layers=(core optim robot rom sim planner control env learn eval viz instances)
declare -A rank
for i in "${!layers[@]}"; do rank[${layers[$i]}]=$i; done
status=0
while IFS= read -r file; do
  own=${file#include/romrl/}
  own=${own%%/*}
  [[ -n ${rank[$own]:-} ]] || continue
  while IFS= read -r inc; do
    [[ -n ${rank[$inc]:-} ]] || continue
    if (( rank[$inc] > rank[$own] )); then
      echo "$file includes romrl/$inc/ (a higher layer than $own/)"
      status=1
    fi
  done < <(sed -n 's|^[[:space:]]*#[[:space:]]*include[[:space:]]*"romrl/\([a-z_]*\)/.*|\1|p' "$file")
done < <(find include/romrl -mindepth 2 -name '*.hpp' | sort)
exit $status
