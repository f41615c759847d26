#pragma once
// What the walking environment shows its policy at each decision: the paper's state s
// (q, v, the 10 measured torques, the task, the stance and the phase of the state machine)
// and, derived from it, the planner's input (the ROM state in the planner's frame).
#include <Eigen/Core>

#include "romrl/planner/types.hpp"

namespace romrl {

struct WalkingObservation {
  double time = 0.0;                 // s
  Eigen::VectorXd q, v;              // the simulated robot's coordinates
  Eigen::VectorXd u;                 // motor torques applied over the last control tick (joint side)
  PlannerTask plannerTask{};         // the task as the planner is given it (plannerTaskFor)
  Side stance = Side::Left;          // stance of the current planner mode
  double phase = 0.0;                // elapsed fraction of that mode ∈ [0, 1)
  bool doubleSupport = false;
  double desiredVelocity = 0.0;      // m/s: vₓ* of the reward (stride / step period)
  PlannerState planner{};            // the ROM planner's input, computed from this state

  // The paper's s as one vector: [q; v; u; vₓ*; z*; left stance (0/1); phase] (59 entries
  // for the springed Cassie).
  Eigen::VectorXd vector() const {
    Eigen::VectorXd s(q.size() + v.size() + u.size() + 4);
    s << q, v, u, desiredVelocity, plannerTask.comHeight, stance == Side::Left ? 1.0 : 0.0, phase;
    return s;
  }
};

}  // namespace romrl
