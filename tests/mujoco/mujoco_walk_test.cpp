// One short walk on MuJoCo beside the project's simulator (docs/sim.md, "MuJoCo"): the
// same controller, planner and standing start; MuJoCo keeps its own physics (soft contact,
// soft rods, constraint joint limits), so the first steps agree only to what that changes:
// strides within 2 cm, the start's wide side steps within 5 cm.
#include <catch2/catch.hpp>

#include <cmath>

#include "romrl/env.hpp"
#include "romrl/rom.hpp"
#include "romrl/sim/mujoco.hpp"
#include "romrl/sim/simulator_kind.hpp"
#include "support/cassie_models.hpp"
#include "support/short_walk.hpp"

using namespace romrl;

namespace {

using romrl::testing::shortWalk;

}  // namespace

TEST_CASE("MuJoCo: the first three steps beside romrl::Simulator", "[mujoco][walk][rollout]") {
  const SimulatorOptions project;
  const WalkResult a = shortWalk<Simulator<Springed>>(project);
  const WalkResult b = shortWalk<MujocoSimulator<Springed>>(mujocoOptionsFor(project));
  INFO("MuJoCo: " << b.message);
  REQUIRE(a.walked());
  REQUIRE(b.walked());
  REQUIRE(a.steps.size() == 3);
  REQUIRE(b.steps.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    INFO("step " << i << ": stride " << a.steps[i].stride << " vs " << b.steps[i].stride << ", side step "
                 << a.steps[i].sideStep << " vs " << b.steps[i].sideStep << ", pelvis " << a.steps[i].pelvisHeight
                 << " vs " << b.steps[i].pelvisHeight << ", torque " << a.steps[i].meanTorqueSq << " vs "
                 << b.steps[i].meanTorqueSq);
    CHECK(a.steps[i].stance == b.steps[i].stance);
    CHECK(std::abs(a.steps[i].time - b.steps[i].time) < 1e-9);  // the time-based FSM
    CHECK(std::abs(a.steps[i].stride - b.steps[i].stride) < 0.02);
    // The start's side steps are 0.35–0.5 m wide; there the two contact laws part most
    // (3.8 cm at the second step, measured), afterwards within 1 cm.
    CHECK(std::abs(a.steps[i].sideStep - b.steps[i].sideStep) < (i == 2 ? 0.02 : 0.05));
    CHECK(std::abs(a.steps[i].pelvisHeight - b.steps[i].pelvisHeight) < 0.01);
    CHECK(a.steps[i].meanTorqueSq == Approx(b.steps[i].meanTorqueSq).epsilon(0.05));
  }
  CHECK(b.steps[1].stride > 0.1);  // MuJoCo's walk moves forward too
}
