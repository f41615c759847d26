// walk: Cassie walks with a ROM planner in the closed loop (simulator ↔ OSC at 1 kHz,
// planner at 20 Hz) on one task, and reports every step.
//
//   walk [--theta FILE] [--stride M] [--turn RAD_S] [--incline RAD] [--yaw-offset RAD]
//        [--height M] [--duration S] [--delay S] [--simulator project|simbody|simbody-like]
//        [--log FILE.csv] [--steps FILE.csv] [--replay FILE.html] [--quiet]
//
// --theta: a CSV of the 90 parameters of LIP ⊕ monomials ≤ 2 (default θ0 = the LIP).
// Prints per step the achieved vs desired stride, the side step, pelvis height, pelvis
// yaw vs desired, and the torque cost; then a summary and the time per stage.
// Tuning, tracing and simulator numerics are the developers' tool: tools/walk_lab.
// Exit status: 0 walked the whole duration, 1 fell or diverged, 2 bad arguments or model file, 3 an
// output file could not be written.
#include "common/walk_run.hpp"

static int run(int argc, char** argv) {
  using namespace romrl::examples;
  CLI::App app{"Cassie walks one task with the ROM planner in the closed loop (simulator <-> OSC at 1 kHz, planner at "
               "20 Hz) and reports every step.\nExit status: 0 walked the whole duration, 1 fell or diverged, 2 bad "
               "arguments or model file, 3 an output file could not be written.",
               "walk"};
  WalkArgs a;
  addWalkOptions(app, a);
  boundWalkTaskFlags(app);  // --stride, --turn, --yaw-offset in the task ranges (common/cli.hpp)
  if (const int rc = parse(app, argc, argv); rc >= 0) return rc;
  const romrl::Cassie model;               // simulated: the springed Cassie
  const romrl::CassieFixedSpring qpModel;  // the controller's QP model (springs welded)
  NoTracer none;
  return runWalk("walk", a, WalkSettings::defaults(), model, qpModel, none);
}

int main(int argc, char** argv) {
  return romrl::examples::guardedMain("walk", [&] { return run(argc, argv); });
}
