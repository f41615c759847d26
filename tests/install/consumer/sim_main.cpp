// A downstream program against the installed (and moved) package that needs its data: the
// Cassie model reads the URDF the package ships, found relative to the package's config.
#include <romrl/sim.hpp>

#include <cstdio>

int main() {
  try {
    const romrl::Cassie cassie;  // the default URDF, from the package's data directory
    std::printf("Cassie: %d positions, %d velocities, %.2f kg (%s)\n", cassie.nq(), cassie.nv(), cassie.totalMass(),
                romrl::Cassie::defaultUrdfPath().c_str());
    return cassie.nq() == 23 && cassie.totalMass() > 30.0 && cassie.totalMass() < 35.0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "romrl_sim_consumer: %s\n", e.what());
    return 1;
  }
}
