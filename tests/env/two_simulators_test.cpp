// One short walk on both simulators, like for like (docs/sim.md, "The two simulators, like
// for like"): the same controller, planner and standing start on romrl::Simulator and on
// SimbodyNativeSimulator with the project's physics land the same first steps.
#include <catch2/catch.hpp>

#include <cmath>

#include "romrl/env.hpp"
#include "romrl/rom.hpp"
#include "romrl/sim/simulator_kind.hpp"
#include "support/cassie_models.hpp"
#include "support/short_walk.hpp"

using namespace romrl;

namespace {

// The short walk of support/short_walk.hpp. Both sides take friction viscous below 5 cm/s
// instead of 1 mm/s, which keeps Simbody's error-controlled steps affordable (about 20 s
// here instead of 10 min); the 1 mm/s walks are docs/sim.md's table.
using romrl::testing::shortWalk;

}  // namespace

TEST_CASE("like for like: the first three steps on romrl::Simulator and on Simbody agree within 2 cm",
          "[like][walk][rollout]") {
  SimulatorOptions project;
  project.contact.transitionVelocity = 0.05;
  const WalkResult a = shortWalk<Simulator<Springed>>(project);
  const WalkResult b = shortWalk<SimbodyNativeSimulator<Springed>>(SimbodyNativeOptions::likeForLike(project));
  REQUIRE(a.walked());
  REQUIRE(b.walked());
  REQUIRE(a.steps.size() == 3);
  REQUIRE(b.steps.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    INFO("step " << i << ": stride " << a.steps[i].stride << " vs " << b.steps[i].stride << ", side step "
                 << a.steps[i].sideStep << " vs " << b.steps[i].sideStep);
    CHECK(a.steps[i].stance == b.steps[i].stance);
    CHECK(std::abs(a.steps[i].time - b.steps[i].time) < 1e-9);  // the time-based FSM
    CHECK(std::abs(a.steps[i].stride - b.steps[i].stride) < 0.02);
    CHECK(std::abs(a.steps[i].sideStep - b.steps[i].sideStep) < 0.02);
    CHECK(std::abs(a.steps[i].pelvisHeight - b.steps[i].pelvisHeight) < 0.01);
    CHECK(a.steps[i].meanTorqueSq == Approx(b.steps[i].meanTorqueSq).epsilon(0.03));
  }
  // The walk moved forward: the first full step carries the stride (not a walk in place).
  CHECK(b.steps[1].stride > 0.1);
}
