#pragma once
// Shared pieces of the CMA-ES benchmarks.
#include <Eigen/Core>
#include <cstdint>

#include "optim/functions.hpp"  // tests/optim: the test functions with precomputed coefficients
#include "romrl/optim.hpp"

namespace romrl::bench {

// Runs romrl's CMA-ES from start A until the best f of a generation < target.
// Returns the evaluations, or 0 if the run stopped before.
inline std::uint64_t romrlEvalsToTarget(const test::TestFunction& f, std::uint64_t seed, double target = 1e-8) {
  optim::CmaEsOptions o;
  o.seed = seed;
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(f.n(), f.fn() == test::Fn::Rosenbrock ? 0.0 : 1.0);
  optim::CmaEs<> es(x0, 1.0, o);
  Eigen::VectorXd fit(es.populationSize());
  while (!es.done()) {
    const auto& b = es.ask();
    for (int k = 0; k < b.x.cols(); ++k) fit[k] = f(b.x.col(k));
    es.tell(b, fit);
    if (es.lastBestFitness() < target) return es.evaluations();
  }
  return 0;
}

}  // namespace romrl::bench
