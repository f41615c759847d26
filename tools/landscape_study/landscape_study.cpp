// landscape_study: how the training fitness J (the mean return over fixed tasks, training's
// own rollouts) changes along random directions through a θ, at several scales: does the
// trend in θ show above the rollouts' jitter at the scale a learner steps?
//
// For every unit direction d (random, of the run's dimension) and scale s, θ = c ± s·d is
// walked on the tasks. Per (d, s):
//   trend     |J(c + s d) − J(c − s d)| / 2     (the odd part: what a slope gives, ∝ s)
//   curvature |J(c + s d) + J(c − s d) − 2 J(c)| / 2  (the even part: ∝ s² where J is smooth,
//             the same size as the trend where jitter dominates)
// and the falls. The summary prints, per scale, the medians over the directions.
//
//   landscape_study                                     through the LIP, 8 directions, the validation tasks
//   landscape_study --theta RUN/theta/mean_900.csv --directions 8 --out landscape.csv
//
// Exit status: 0 done, 1 a run-time failure, 2 bad arguments, θ, config or model file.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "common/cli.hpp"
#include "romrl/core/rng.hpp"
#include "romrl/core/workers.hpp"
#include "romrl/env.hpp"
#include "romrl/learn/rollout_evaluator.hpp"
#include "romrl/learn/rollout_workers.hpp"
#include "romrl/learn/train_config_json.hpp"
#include "romrl/learn/train_setup.hpp"
#include "romrl/rom.hpp"
#include "romrl/rom/registry.hpp"

using namespace romrl;

namespace {

struct Args {
  learn::TrainConfig cfg = learn::TrainConfig::paper();
  std::string configFile, theta, scales = "1e-3,3e-3,1e-2,3e-2,1e-1,3e-1", out;
  std::vector<double> scaleValues;
  int directions = 8, workers = 0;
  std::uint64_t seed = 1;
};

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Random unit directions of dimension n, and the θ walked: c, then for each direction and
// each scale, c + s·d and c − s·d.
Eigen::MatrixXd pointsAround(const Eigen::VectorXd& c, const Args& a) {
  const auto n = c.size();
  const auto S = static_cast<Eigen::Index>(a.scaleValues.size());
  Rng rng(a.seed, /*stream=*/0x6c616e64ULL);
  Eigen::MatrixXd th(n, 1 + 2 * a.directions * S);
  th.col(0) = c;
  for (int d = 0; d < a.directions; ++d) {
    Eigen::VectorXd u(n);
    for (Eigen::Index i = 0; i < n; ++i) u[i] = rng.normal();
    u.normalize();
    for (Eigen::Index s = 0; s < S; ++s) {
      const Eigen::Index k = 1 + 2 * (d * S + s);
      th.col(k) = c + a.scaleValues[static_cast<std::size_t>(s)] * u;
      th.col(k + 1) = c - a.scaleValues[static_cast<std::size_t>(s)] * u;
    }
  }
  return th;
}

// The summary per scale (and the per-direction table); the exit status.
int report(const Args& a, const std::vector<learn::RolloutResult>& res, std::size_t nt) {
  const auto S = static_cast<Eigen::Index>(a.scaleValues.size());
  auto J = [&](Eigen::Index k, int& falls) {
    double s = 0.0;
    for (std::size_t i = 0; i < nt; ++i) {
      const auto& r = res[static_cast<std::size_t>(k) * nt + i];
      s += std::isfinite(r.ret) ? r.ret : 0.0;
      falls += r.outcome != EpisodeOutcome::Success;
    }
    return s / static_cast<double>(nt);
  };
  int f0 = 0;
  const double j0 = J(0, f0);
  std::ofstream csv;
  if (!a.out.empty()) {
    csv.open(a.out);
    if (!csv) {
      std::fprintf(stderr, "landscape_study: cannot write %s\n", a.out.c_str());
      return 1;
    }
    csv << "direction,scale,J_plus,J_minus,J_center,trend,curvature,falls_plus,falls_minus\n";
    csv.precision(10);
  }
  std::printf("J(θ) = %.4f (%d of %zu tasks fell)\n", j0, f0, nt);
  std::printf("%10s %14s %14s %16s %12s\n", "scale", "median trend", "median curv.", "trend/curvature", "falls ±");
  for (Eigen::Index s = 0; s < S; ++s) {
    std::vector<double> trend, curv;
    int falls = 0;
    for (int d = 0; d < a.directions; ++d) {
      const Eigen::Index k = 1 + 2 * (d * S + s);
      int fp = 0, fm = 0;
      const double jp = J(k, fp), jm = J(k + 1, fm);
      trend.push_back(0.5 * std::abs(jp - jm));
      curv.push_back(0.5 * std::abs(jp + jm - 2 * j0));
      falls += fp + fm;
      if (csv)
        csv << d << ',' << a.scaleValues[static_cast<std::size_t>(s)] << ',' << jp << ',' << jm << ',' << j0 << ','
            << trend.back() << ',' << curv.back() << ',' << fp << ',' << fm << '\n';
    }
    const double mt = median(trend), mc = median(curv);
    std::printf("%10.0e %14.5f %14.5f %16.2f %12d\n", a.scaleValues[static_cast<std::size_t>(s)], mt, mc,
                mc > 0 ? mt / mc : INFINITY, falls);
  }
  if (csv) std::printf("per direction: %s\n", a.out.c_str());
  return 0;
}

template <class A>
int study(const Args& a) {
  using Env = CassieWalkingEnv<>;
  using Pol = RomPolicy<A>;
  const learn::TrainConfig& cfg = a.cfg;
  const Cassie model;
  const CassieFixedSpring qpModel;
  WalkingTask taskTemplate;
  taskTemplate.comHeight = cfg.comHeight;
  WalkOptions wo;
  wo.warmup = cfg.warmup;
  wo.duration = learn::episodeDuration(cfg, wo.plannerPeriod);
  const int nWorkers = resolveWorkers(a.workers, "landscape_study");
  learn::RolloutWorkers<Env, Pol> workers(
      nWorkers, [&] { return std::make_unique<Env>(model, qpModel, wo); },
      [&] { return std::make_unique<Pol>(walkingPlannerOptions(wo.controller)); });
  learn::ThreadedEvaluator evaluator(std::ref(workers));

  Eigen::VectorXd c = ReducedOrderModel<A>::lipTheta();
  if (!a.theta.empty()) c = readThetaCsv(a.theta, {ReducedOrderModel<A>::kParameters}).values;  // checked
  std::vector<WalkingTask> tasks;
  for (const auto& v : cfg.validationTasks) tasks.push_back(withCoordinates(taskTemplate, v[0], v[1], v[2]));
  const Eigen::MatrixXd th = pointsAround(c, a);
  std::printf("landscape study: θ %s, %d directions × %zu scales × ±, %zu tasks (T = %d), %lld rollouts, %d workers\n",
              a.theta.empty() ? "= the LIP" : a.theta.c_str(), a.directions, a.scaleValues.size(), tasks.size(),
              cfg.episodeSteps, static_cast<long long>(th.cols()) * static_cast<long long>(tasks.size()), nWorkers);
  std::fflush(stdout);
  std::vector<learn::RolloutResult> res(static_cast<std::size_t>(th.cols()) * tasks.size());
  evaluator.evaluate(th, tasks, res);
  return report(a, res, tasks.size());
}

int resolve(CLI::App& app, Args& a) {
  if (!a.configFile.empty()) {
    std::ifstream in(a.configFile, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    if (!in) return examples::usageError(app, "--config: " + a.configFile + ": cannot read");
    const learn::TrainConfigParse parsed = learn::parseTrainConfig(text.str());
    if (!parsed.ok()) return examples::usageError(app, "--config: " + a.configFile + ": " + parsed.error);
    a.cfg = parsed.config;
  }
  examples::parseNumberList(a.scales, a.scaleValues);  // checked by the flag's validator
  if (a.scaleValues.empty()) return examples::usageError(app, "--scales: give at least one scale");
  if (!a.theta.empty()) {
    const ThetaFile tf = readThetaCsv(a.theta, {romParameterCount(a.cfg.rom)});
    if (!tf.ok()) return examples::usageError(app, "--theta: " + tf.message);
  }
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  CLI::App app{"landscape_study: J along random directions through θ, at several scales (trend against jitter)\n"
               "Exit status: 0 done, 1 a run-time failure, 2 bad arguments, θ, config or model file.",
               "landscape_study"};
  examples::useDefaults(app);
  app.add_option("--config", a.configFile, "a run's config.json: its episode and validation tasks (default: the paper's)");
  app.add_option("--theta", a.theta, "CSV of the θ to go through (default: the LIP)");
  app.add_option("--scales", a.scales, "distances from θ in θ norm")
      ->check(examples::numberList(examples::Interval{0.0, 10.0, true, false}));
  app.add_option("--directions", a.directions, "random unit directions")->check(examples::integer(1, 1000));
  app.add_option("--seed", a.seed, "seed of the directions")->check(examples::integer(0, 1ULL << 62));
  app.add_option("--workers", a.workers, "rollout threads (0 = all cores)")->check(examples::integer(0, 1024));
  app.add_option("--out", a.out, "write the per-direction table (CSV) here");
  if (const int rc = examples::parse(app, argc, argv); rc >= 0) return rc;
  if (const int rc = resolve(app, a); rc >= 0) return rc;
  return examples::guardedMain("landscape_study", [&] {
    return withRom(
        a.cfg.rom, [&]<class A>() { return study<A>(a); },
        [&] { return examples::usageError(app, "rom '" + a.cfg.rom + "' is not one of landscape_study's"); });
  });
}
