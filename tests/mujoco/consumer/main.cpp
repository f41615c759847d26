// Builds against the installed romrl::mujoco: the Cassie in MuJoCo, generated from the
// package's URDF, stands 0.5 s under the stand controller.
#include <romrl/control.hpp>  // StandController
#include <romrl/sim.hpp>
#include <romrl/sim/mujoco.hpp>
#include <romrl/sim/simulator_kind.hpp>

#include <cstdio>

int main() {
  try {
    static_assert(romrl::simulatorAvailable(romrl::SimulatorKind::Mujoco), "ROMRL_HAVE_MUJOCO comes with romrl::mujoco");
    const romrl::Cassie cassie;
    romrl::MujocoSimulator<> sim(cassie);
    const romrl::StandingPose pose = romrl::standingPose(cassie, 0.0);
    romrl::StandController<> ctrl(cassie, pose.q, pose.u);
    sim.setState(pose.q, pose.v);
    const romrl::Outcome o = sim.stepTo(0.5, ctrl);
    std::printf("romrl::mujoco consumer: %s after %.3f s, pelvis at %.3f m, %ld MuJoCo steps\n", romrl::toString(o),
                sim.time(), sim.q()[cassie.positionIndex("base_z")], sim.steps());
    return o == romrl::Outcome::Running ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "romrl_consumer (mujoco): %s\n", e.what());
    return 1;
  }
}
