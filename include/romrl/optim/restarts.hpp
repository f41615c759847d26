#pragma once
// Restart strategies as an outer driver around minimize(): IPOP (Auger & Hansen 2005: after
// each local stop, restart with the population doubled) and BIPOP (Hansen 2009: interleave
// those large-population runs with small-population runs of a random lambda and a smaller
// sigma, giving each regime about the same evaluation budget).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <type_traits>
#include <vector>

#include "romrl/core/rng.hpp"
#include "romrl/optim/driver.hpp"

namespace romrl::optim {

enum class RestartStrategy { IPOP, BIPOP };

struct RestartOptions {
  RestartStrategy strategy = RestartStrategy::IPOP;
  int maxRestarts = 9;                // runs after the first (pycma's restarts=9)
  double populationFactor = 2;        // IPOP increase per large-population restart (pycma incpopsize)
  std::int64_t maxTotalEvaluations = 0;  // over all runs; 0 = only the per-run budgets apply
};

struct RunSummary {
  int run = 0;
  int lambda = 0;
  double sigma0 = 0;
  bool largePopulation = true;        // BIPOP regime (always true for IPOP)
  std::uint64_t evaluations = 0;
  double best = 0;
  StopFlags stop;
};

template <typename Vector, typename Scalar>
struct RestartResult : OptimizationResult<Vector, Scalar> {
  std::vector<RunSummary> runs;
};

// Minimises f from x0 with restarts. Each run gets its own seed, derived from options.seed
// and the run index, so the sequence is reproducible. The restarts end when a run reaches
// fTarget, a callback stops a run, the total budget is spent, or maxRestarts is reached.
// Callbacks see every run (onBegin/onEnd once per run).
template <typename Scalar, int Dim, class F, class... Callbacks>
auto minimizeWithRestarts(const Eigen::Matrix<Scalar, Dim, 1>& x0, std::type_identity_t<Scalar> sigma0,
                          const CmaEsOptions& options, const std::optional<Box<Scalar, Dim>>& box,
                          const RestartOptions& restarts, F&& f, WorkerPool& pool, Callbacks&&... callbacks) {
  using Es = BasicCmaEs<Scalar, Dim>;
  using Result = RestartResult<typename Es::Vector, Scalar>;
  const int n = static_cast<int>(x0.size());
  const int lambda0 = options.populationSize > 0 ? options.populationSize : CmaEsParameters<Scalar>::defaultPopulation(n);
  Rng regimeRng(options.seed, 0xB1B0B1B0ULL);  // BIPOP's draws, apart from every run's stream

  Result result;
  result.f = std::numeric_limits<Scalar>::infinity();
  std::uint64_t total = 0, largeBudget = 0, smallBudget = 0;
  int largeRuns = 0;  // large-population runs after the first
  for (int run = 0; run <= restarts.maxRestarts; ++run) {
    CmaEsOptions o = options;
    o.seed = deriveSeed(options.seed, static_cast<std::uint64_t>(run) + 1);
    Scalar sigma = sigma0;
    bool large = true;
    if (run > 0) {
      if (restarts.strategy == RestartStrategy::BIPOP && smallBudget < largeBudget) {
        large = false;
        const double u = regimeRng.uniform();
        const double lambdaLarge = lambda0 * std::pow(restarts.populationFactor, largeRuns);
        o.populationSize = std::max(2, static_cast<int>(std::floor(lambda0 * std::pow(0.5 * lambdaLarge / lambda0, u * u))));
        sigma = static_cast<Scalar>(sigma0 * std::pow(10.0, -2.0 * u));
      } else {
        ++largeRuns;
        o.populationSize = static_cast<int>(std::lround(lambda0 * std::pow(restarts.populationFactor, largeRuns)));
      }
    } else {
      o.populationSize = lambda0;
    }
    if (restarts.maxTotalEvaluations > 0) {
      const auto left = restarts.maxTotalEvaluations - static_cast<std::int64_t>(total);
      if (left <= 0) break;
      o.termination.maxFevals = o.termination.maxFevals > 0 ? std::min(o.termination.maxFevals, left) : left;
    }
    Es es(x0, sigma, o, box);
    auto r = minimize(es, f, pool, callbacks...);
    total += r.evaluations;
    (large ? largeBudget : smallBudget) += r.evaluations;
    result.runs.push_back({run, o.populationSize, static_cast<double>(sigma), large, r.evaluations,
                           static_cast<double>(r.f), r.stop});
    if (r.found && (!result.found || r.f < result.f)) {
      result.found = true;
      result.f = r.f;
      result.x = r.x;
    }
    result.stop = r.stop;
    result.generations += r.generations;
    if (r.stop.has(StopReason::FTarget) || r.stop.has(StopReason::Callback)) break;
    if (restarts.maxTotalEvaluations > 0 && total >= static_cast<std::uint64_t>(restarts.maxTotalEvaluations)) break;
  }
  result.evaluations = total;
  return result;
}

}  // namespace romrl::optim
