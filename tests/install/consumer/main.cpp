// A downstream program built against the installed package: runs a short CMA-ES
// minimisation of a sphere on two threads and checks that it converged.
#include <romrl.hpp>

#include <cstdio>

int main() {
  std::printf("romrl %s\n", romrl::kVersionString);
  if (romrl::kVersionMajor != ROMRL_VERSION_MAJOR) return 1;

  romrl::optim::CmaEsOptions options;
  options.seed = 3;
  options.termination.fTarget = 1e-10;
  romrl::optim::CmaEs<> es(Eigen::VectorXd::Constant(6, 2.0), 1.0, options);
  romrl::WorkerPool pool(2);
  const auto result = romrl::optim::minimize(es, [](const Eigen::VectorXd& x) { return x.squaredNorm(); }, pool);
  std::printf("CMA-ES sphere 6-D: f = %.3e after %llu evaluations (%s)\n", result.f,
              static_cast<unsigned long long>(result.evaluations), result.stopNames().c_str());
  return result.stop.has(romrl::optim::StopReason::FTarget) && result.f < 1e-10 ? 0 : 1;
}
