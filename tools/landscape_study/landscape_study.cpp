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
// --terms: reward against cost. Every θ walked also gets its return split into the torque
// term, the tracking terms (of the tasks it walked) and the returns of the tasks it fell on,
// and a 10 s walk of each task (the periodic window after 5 s, the cost study's). Per scale,
// over the 2·directions points: the share of Var(J) that each part carries (Cov(J, part) /
// Var(J), summing to 1), and the Spearman correlation of J with the torque cost (the mean
// ratio to θ's own over the tasks both walk periodically): −1 when a higher return always
// means a cheaper gait.
//
//   landscape_study --terms --scales 4e-2,3e-1 --out terms.csv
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
#include "romrl/core/worker_pool.hpp"
#include "romrl/core/workers.hpp"
#include "romrl/env.hpp"
#include "romrl/learn/rollout_evaluator.hpp"
#include "romrl/learn/rollout_workers.hpp"
#include "romrl/learn/selection_signal.hpp"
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
  bool terms = false;
};

// One (θ, task) of --terms: the training episode's return in its parts, and the 10 s walk.
struct TermRow {
  double ret = 0.0, torque = 0.0, tracking = 0.0;  // Σ over the scored steps, weighted as in the return
  bool fell = false;
  bool periodic = false;  // the 10 s walk: viable, periodic window after 5 s
  double cost = 0.0;      // its H, N²m²/s
};

// Sums the weighted reward terms of the scored steps (CassieWalkingEnv::lastReward).
struct RewardTermSum {
  double torque = 0.0, tracking = 0.0;
  template <class Env>
  void onReset(const Env&) noexcept {
    torque = tracking = 0.0;
  }
  template <class Env>
  void onStep(const Env& env, const StepResult& r) noexcept {
    if (!r.scored) return;
    const RewardTerms& t = env.lastReward();
    const RewardWeights& w = env.options().reward;
    torque += w.torque * t.torque;
    tracking += w.task * (0.5 * t.velocity + 0.5 * t.height);
  }
};

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// --out's table with its header (nothing without --out); false, said on stderr, if it cannot be written.
bool openTable(const std::string& path, const char* header, std::ofstream& csv) {
  if (path.empty()) return true;
  csv.open(path);
  if (!csv) {
    std::fprintf(stderr, "landscape_study: cannot write %s\n", path.c_str());
    return false;
  }
  csv << header << '\n';
  csv.precision(10);
  return true;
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
  if (!openTable(a.out, "direction,scale,J_plus,J_minus,J_center,trend,curvature,falls_plus,falls_minus", csv)) return 1;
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

// Cov(a, b) / Var(a) over the points, NaN when a does not vary.
double shareOf(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) ma += a[i] / n, mb += b[i] / n;
  double c = 0, v = 0;
  for (std::size_t i = 0; i < a.size(); ++i) c += (a[i] - ma) * (b[i] - mb), v += (a[i] - ma) * (a[i] - ma);
  return v > 0 ? c / v : NAN;
}

// --terms: per θ (column of th) and task, the episode's parts and the 10 s walk, θ-major.
template <class A>
std::vector<TermRow> termRows(const Eigen::MatrixXd& th, const std::vector<WalkingTask>& tasks, const WalkOptions& wo,
                              const Cassie& model, const CassieFixedSpring& qpModel, int nWorkers) {
  using Env = CassieWalkingEnv<>;
  using Pol = RomPolicy<A>;
  WalkOptions longWalk = wo;
  longWalk.duration = 10.0;
  ViabilityCriteria late;
  late.settleTime = 5.0;
  std::vector<std::unique_ptr<Env>> envs, longEnvs;
  std::vector<std::unique_ptr<Pol>> pols;
  for (int w = 0; w < nWorkers; ++w) {
    envs.push_back(std::make_unique<Env>(model, qpModel, wo));
    longEnvs.push_back(std::make_unique<Env>(model, qpModel, longWalk));
    pols.push_back(std::make_unique<Pol>(walkingPlannerOptions(wo.controller)));
  }
  const std::size_t nt = tasks.size(), points = static_cast<std::size_t>(th.cols());
  std::vector<TermRow> rows(points * nt);
  std::vector<Eigen::VectorXd> thetas(points);
  for (std::size_t k = 0; k < points; ++k) thetas[k] = th.col(static_cast<Eigen::Index>(k));
  WorkerPool pool(static_cast<std::size_t>(nWorkers));
  pool.parallelFor(rows.size(), [&](std::size_t j, std::size_t w) {
    Pol& pol = *pols[w];
    pol.setParameters(thetas[j / nt]);
    const WalkingTask& task = tasks[j % nt];
    RewardTermSum sum;
    const EpisodeResult e = runEpisode(*envs[w], pol, task, sum);
    GaitJudge judge(late);
    runEpisode(*longEnvs[w], pol, task, judge);
    TermRow& r = rows[j];
    r.ret = std::isfinite(e.ret) ? e.ret : 0.0;
    r.fell = e.outcome != EpisodeOutcome::Success;
    r.torque = sum.torque;
    r.tracking = sum.tracking;
    r.periodic = judge.viable();
    r.cost = judge.verdict().gait.cost;
  });
  return rows;
}

// --terms: the parts of J and J against the cost, per scale (see the header).
template <class A>
int termsStudy(const Args& a, const Eigen::MatrixXd& th, const std::vector<WalkingTask>& tasks, const WalkOptions& wo,
               const Cassie& model, const CassieFixedSpring& qpModel, int nWorkers) {
  const std::vector<TermRow> rows = termRows<A>(th, tasks, wo, model, qpModel, nWorkers);
  const std::size_t nt = tasks.size(), points = static_cast<std::size_t>(th.cols());
  std::ofstream csv;
  if (!openTable(a.out, "point,direction,scale,sign,task,return,torque_term,tracking_term,fell,periodic_10s,cost_10s", csv)) return 1;
  const auto S = static_cast<Eigen::Index>(a.scaleValues.size());
  for (std::size_t k = 0; k < points; ++k)
    for (std::size_t i = 0; i < nt; ++i) {
      const TermRow& r = rows[k * nt + i];
      const long d = k == 0 ? -1 : static_cast<long>((k - 1) / 2 / static_cast<std::size_t>(S));
      const double sc = k == 0 ? 0.0 : a.scaleValues[((k - 1) / 2) % static_cast<std::size_t>(S)];
      if (csv)
        csv << k << ',' << d << ',' << sc << ',' << (k == 0 ? 0 : k % 2 ? 1 : -1) << ',' << i << ',' << r.ret << ','
            << r.torque << ',' << r.tracking << ',' << r.fell << ',' << r.periodic << ',' << r.cost << '\n';
    }
  std::printf("reward against cost: the parts of J across the %d points of each scale, and J against the 10 s cost\n",
              2 * a.directions);
  std::printf("%10s %12s %12s %12s %10s %16s %14s\n", "scale", "torque share", "track share", "fall share", "sd(J)",
              "Spearman(J,cost)", "cost ratio");
  for (Eigen::Index s = 0; s < S; ++s) {
    std::vector<double> J, T, K, F, cost, jWithCost;
    double ratioSum = 0.0;
    int ratioN = 0;
    for (int d = 0; d < a.directions; ++d)
      for (int sign = 0; sign < 2; ++sign) {
        const std::size_t k = 1 + 2 * static_cast<std::size_t>(d * S + s) + static_cast<std::size_t>(sign);
        double j = 0, t = 0, kk = 0, f = 0, ratio = 0;
        int both = 0;
        for (std::size_t i = 0; i < nt; ++i) {
          const TermRow& r = rows[k * nt + i];
          const TermRow& c = rows[i];
          j += r.ret / static_cast<double>(nt);
          if (r.fell) f += r.ret / static_cast<double>(nt);
          else t += r.torque / static_cast<double>(nt), kk += r.tracking / static_cast<double>(nt);
          if (r.periodic && c.periodic && c.cost > 0) ratio += r.cost / c.cost, ++both;
        }
        J.push_back(j), T.push_back(t), K.push_back(kk), F.push_back(f);
        if (both) {
          cost.push_back(ratio / both), jWithCost.push_back(j);
          ratioSum += ratio / both, ++ratioN;
        }
      }
    double sd = 0.0, mj = 0.0;
    for (double x : J) mj += x / static_cast<double>(J.size());
    for (double x : J) sd += (x - mj) * (x - mj) / static_cast<double>(J.size() > 1 ? J.size() - 1 : 1);
    std::printf("%10.0e %12.3f %12.3f %12.3f %10.4f %16.3f %14.4f\n", a.scaleValues[static_cast<std::size_t>(s)],
                shareOf(J, T), shareOf(J, K), shareOf(J, F), std::sqrt(sd), learn::spearman(jWithCost, cost),
                ratioN ? ratioSum / ratioN : NAN);
  }
  if (csv) std::printf("per point and task: %s\n", a.out.c_str());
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

  Eigen::VectorXd c = ReducedOrderModel<A>::lipTheta();
  if (!a.theta.empty()) c = readThetaCsv(a.theta, {ReducedOrderModel<A>::kParameters}).values;  // checked
  std::vector<WalkingTask> tasks;
  for (const auto& v : cfg.validationTasks) tasks.push_back(withCoordinates(taskTemplate, v[0], v[1], v[2]));
  const Eigen::MatrixXd th = pointsAround(c, a);
  std::printf("landscape study: θ %s, %d directions × %zu scales × ±, %zu tasks (T = %d), %lld rollouts, %d workers\n",
              a.theta.empty() ? "= the LIP" : a.theta.c_str(), a.directions, a.scaleValues.size(), tasks.size(),
              cfg.episodeSteps, static_cast<long long>(th.cols()) * static_cast<long long>(tasks.size()), nWorkers);
  std::fflush(stdout);
  if (a.terms) return termsStudy<A>(a, th, tasks, wo, model, qpModel, nWorkers);
  learn::RolloutWorkers<Env, Pol> workers(
      nWorkers, [&] { return std::make_unique<Env>(model, qpModel, wo); },
      [&] { return std::make_unique<Pol>(walkingPlannerOptions(wo.controller)); });
  learn::ThreadedEvaluator evaluator(std::ref(workers));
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
  app.add_option("--out", a.out, "write the per-direction table (CSV) here (with --terms: per point and task)");
  app.add_flag("--terms", a.terms,
               "reward against cost: the parts of J (torque, tracking, falls) and a 10 s walk of every point");
  if (const int rc = examples::parse(app, argc, argv); rc >= 0) return rc;
  if (const int rc = resolve(app, a); rc >= 0) return rc;
  return examples::guardedMain("landscape_study", [&] {
    return withRom(
        a.cfg.rom, [&]<class A>() { return study<A>(a); },
        [&] { return examples::usageError(app, "rom '" + a.cfg.rom + "' is not one of landscape_study's"); });
  });
}
