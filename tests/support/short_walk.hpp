#pragma once
// The short walk that compares two simulators (test_two_simulators, test_mujoco_walk): the
// stride-0.1 task at CoM height 0.80 m for 1.3 s, i.e. the standing start and three
// touchdowns (0.4, 0.8, 1.2 s), with the LIP, on any RobotSimulator with its options.
#include "romrl/env.hpp"
#include "romrl/rom.hpp"
#include "support/cassie_models.hpp"

namespace romrl::testing {

template <class Sim>
WalkResult shortWalk(const typename Sim::Options& simOptions) {
  WalkOptions w;
  w.duration = 1.3;
  w.settleTime = 0.0;
  RomPlanner<LipMonomial2> planner(ReducedOrderModel<LipMonomial2>{}, walkingPlannerOptions(w.controller));
  WalkingLoop<RomPlanner<LipMonomial2>, Springed, FixedSpring, Sim> loop(springed(), fixedSpring(), planner,
                                                                         withSimulatorOptions(w, simOptions));
  WalkingTask task;
  task.strideLength = 0.1;
  task.comHeight = 0.8;
  return loop.run(task, ReducedOrderModel<LipMonomial2>::lipTheta());
}

}  // namespace romrl::testing
