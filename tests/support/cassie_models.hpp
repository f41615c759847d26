#pragma once
// The Cassie models a test or benchmark program shares: built once on first use (reading
// the URDF and building the Simbody system), read-only afterwards, so every test case and
// every worker thread of the program uses the same two models.
#include "romrl/sim.hpp"

namespace romrl::testing {

// The simulated robot: springed Cassie (knee and heel leaf springs, achilles rods).
inline const Cassie& springed() {
  static const Cassie m;
  return m;
}

// The walking controller's QP model: the springs welded.
inline const CassieFixedSpring& fixedSpring() {
  static const CassieFixedSpring m;
  return m;
}

// The CoM-height task of the reference (referenceComHeight of the springed model).
inline double referenceHeight() {
  static const double h = referenceComHeight(springed());
  return h;
}

}  // namespace romrl::testing
