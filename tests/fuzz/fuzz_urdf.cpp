// Fuzz target: the model loader on URDF text (CassieModel's constructor:
// romrl/robot/cassie_model_impl.hpp and detail::buildUrdfTree in
// romrl/robot/detail/urdf_simbody.hpp).
//
// Each input is a URDF file; inputs of even length are loaded as the springed model, of
// odd length as the fixed-spring one (so one seed and the same seed with a newline more
// cover both). Building a Simbody system takes milliseconds: run with -max_len and
// -timeout (README.md).
// Promises checked: a file that is not a Cassie, or not a valid model at all, is a
// UrdfError naming the file (never another exception, a crash or an abort); a model that
// loads is a working one: its data, state and mass matrix are finite, the mass matrix's
// diagonal positive, the total mass positive.
#include <cmath>
#include <cstdint>
#include <string>

#include "fuzz_common.hpp"
#include "romrl/robot/cassie_model_impl.hpp"

using namespace romrl;

namespace {
const std::string& scratch() {
  static const std::string p = fuzz::scratchPath("model.urdf");
  static fuzz::ScratchCleanup cleanup{p};
  return p;
}

template <class V>
void load(const std::string& path) {
  const CassieModel<V> m(path);
  fuzz::require(std::isfinite(m.totalMass()) && m.totalMass() > 0.0, "a model has a positive total mass");
  auto d = m.makeData();
  const Eigen::VectorXd q = m.neutralConfiguration();
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(m.nv());
  m.setState(d, q, v);
  const Eigen::MatrixXd& M = m.massMatrix(d);
  fuzz::require(M.allFinite(), "a model's mass matrix is finite");
  fuzz::require((M.diagonal().array() > 0.0).all(), "a model's mass matrix has a positive diagonal");
  Eigen::VectorXd h(m.nv());
  m.biasForces(d, h);
  fuzz::require(h.allFinite(), "a model's bias forces are finite");
  fuzz::require(m.comPosition(d).allFinite(), "a model's CoM is finite");
  fuzz::note("loaded: total mass " + std::to_string(m.totalMass()) + " kg");
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = scratch();
  fuzz::writeBytes(path, data, size);
  try {
    if (size % 2 == 0) load<Springed>(path);
    else load<FixedSpring>(path);
  } catch (const UrdfError& e) {
    fuzz::require(e.file() == path, "a UrdfError names the file");
    fuzz::note(e.what());
  }
  return 0;
}
