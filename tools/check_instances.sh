#!/usr/bin/env bash
# Checks the explicit-instantiation list (include/romrl/core/explicit_instantiation.hpp):
# each group there is declared by exactly one header (ROMRL_DECLARE_INSTANCES) and defined
# by exactly one part of include/romrl/instances/ (ROMRL_DEFINE_INSTANCES), and nothing
# names a group that is not in the list. Prints each problem and exits 1 if there is one.
# Usage: tools/check_instances.sh [repository root]
set -euo pipefail
cd "${1:-$(dirname "$0")/..}"
list=include/romrl/core/explicit_instantiation.hpp
status=0
mapfile -t groups < <(sed -n 's/^#define \(ROMRL_INSTANCES_[A-Z0-9_]*\)(X).*/\1/p' "$list")
((${#groups[@]} > 0)) || { echo "$list lists no group"; exit 1; }
uses() {  # uses MACRO GROUP [folder]: the files that expand MACRO(GROUP)
  grep -rl --include='*.hpp' "$1($2)" "${3:-include/romrl}" 2>/dev/null || true
}
for g in "${groups[@]}"; do
  declared=$(uses ROMRL_DECLARE_INSTANCES "$g" | { grep -v '/instances/' || true; } | wc -l)
  defined=$(uses ROMRL_DEFINE_INSTANCES "$g" include/romrl/instances | wc -l)
  ((declared == 1)) || { echo "$g: declared by $declared headers (one expected)"; status=1; }
  ((defined == 1)) || { echo "$g: defined by $defined instances parts (one expected)"; status=1; }
done
while IFS= read -r named; do
  printf '%s\n' "${groups[@]}" | grep -qx "$named" || { echo "$named is used but not in $list"; status=1; }
done < <(grep -rhoE --include='*.hpp' 'ROMRL_(DECLARE|DEFINE)_INSTANCES\(ROMRL_INSTANCES_[A-Z0-9_]*\)' include/romrl |
         sed 's/.*(\(.*\))/\1/' | sort -u)
exit $status
