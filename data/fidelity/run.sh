#!/usr/bin/env bash
# docs/sim.md, "The two simulators, like for like": the project's simulator on the
# stride-0.1 task at CoM height 0.80 m (LIP θ0, 4 s) under every integration setting of the
# table, one walk each; writes NAME.txt (walk_lab's report) per walk and table.md.
# Usage: bash data/fidelity/run.sh [BUILD_BIN_DIR]   (about 8 min on one core; RK4 is most of it)
set -euo pipefail
B=${1:-build/bin}
out=$(dirname "$0")
urdf=data/cassie/cassie.urdf
run() { local name=$1; shift; nice "$B/walk_lab" --stride 0.1 --height 0.8 --duration 4 "$@" > "$out/$name.txt" || true; }
# A copy of the URDF with the knee springs' damping (and optionally the heel springs') changed.
damped() {  # damped OUT KNEE [HEEL]
  python3 - "$urdf" "$@" <<'PY'
import re, sys
src, dst, knee = sys.argv[1], sys.argv[2], sys.argv[3]
heel = sys.argv[4] if len(sys.argv) > 4 else None
u = open(src).read()
def setd(u, joint, val):
    i = u.index('<joint name="%s"' % joint); j = u.index('</joint>', i)
    return u[:i] + re.sub(r'damping="[^"]*"', 'damping="%s"' % val, u[i:j]) + u[j:]
for s in ("left", "right"):
    u = setd(u, "knee_joint_" + s, knee)
    if heel: u = setd(u, "ankle_spring_joint_" + s, heel)
open(dst, "w").write(u)
PY
}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
damped "$tmp/knee1.6.urdf" 1.6
damped "$tmp/knee1.6_heel11.25.urdf" 1.6 11.25
for st in 1e-3 5e-4 2.5e-4 1e-4 5e-5 2e-5; do run "theta1_step$st" --spring-implicitness 1 --sim-step $st; done
for st in 5e-6 2e-6; do run "rk4_step$st" --sim-integrator rk4 --sim-step $st; done
run theta1_step2e-5_knee1.6 --spring-implicitness 1 --sim-step 2e-5 --sim-urdf "$tmp/knee1.6.urdf"
run theta1_step2e-5_knee1.6_heel11.25 --spring-implicitness 1 --sim-step 2e-5 --sim-urdf "$tmp/knee1.6_heel11.25.urdf"
for vt in 0.01 0.05; do for st in 1e-3 2e-5; do run "theta1_vt${vt}_step$st" --spring-implicitness 1 --sim-step $st --friction-transition $vt; done; done
run theta0.5_step1e-3 --spring-implicitness 0.5
for st in 1e-3 5e-4 2.5e-4 1e-4 2e-5; do run "theta0_step$st" --spring-implicitness 0 --sim-step $st; done
{
  echo "| walk | strides, t = 2.0 … 3.6 s (m) | side steps (m) | torque cost (N²m²/s) |"
  echo "|---|---|---|---|"
  for f in "$out"/*.txt; do
    printf "| %s | %s | %s | %s |\n" "$(basename "$f" .txt)" \
      "$(awk '$1>=4 && $1<=8 && $2>=1.9 && $2<3.7 {printf "%.3f ", $4}' "$f")" \
      "$(awk '$1>=4 && $1<=8 && $2>=1.9 && $2<3.7 {printf "%.3f ", $7}' "$f")" \
      "$(grep -o 'torque cost [0-9]*' "$f" | awk '{print $3}')"
  done
} > "$out/table.md"
cat "$out/table.md"
