#pragma once
// Definitions of Trainer (included by trainer.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "romrl/core/timer.hpp"
#include "romrl/optim/checkpoint.hpp"
#include "romrl/rom/theta_io.hpp"

namespace romrl::learn {

namespace detail {
inline constexpr char kTrainerMagic[8] = {'R', 'O', 'M', 'R', 'L', 'T', 'R', 'N'};

inline std::string g17(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

inline std::uint64_t fileSize(const std::string& path) {
  std::error_code ec;
  const auto n = std::filesystem::file_size(path, ec);
  return ec ? 0 : static_cast<std::uint64_t>(n);
}

// Appends `text` and flushes it to the OS (a SIGKILL after this keeps it; the checkpoint
// records how much of it belongs to finished generations).
inline void appendFile(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "ab");
  if (!f) throw std::runtime_error("cannot append to " + path);
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size() && std::fflush(f) == 0;
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("cannot write " + path);
}

template <class Cb, class Tr, class Rec>
bool callOnGeneration(Cb& cb, const Tr& tr, const Rec& rec) {
  if constexpr (requires { { cb.onGeneration(tr, rec) } -> std::convertible_to<bool>; }) return cb.onGeneration(tr, rec);
  else if constexpr (requires { cb.onGeneration(tr, rec); }) {
    cb.onGeneration(tr, rec);
    return false;
  } else
    return false;
}
template <class Cb>
void callOnRollout(Cb& cb, std::size_t done, std::size_t total) {
  if constexpr (requires { cb.onRollout(done, total); }) cb.onRollout(done, total);
}
template <class Cb, class Tr>
void callOnCheckpoint(Cb& cb, const Tr& tr, const std::string& path) {
  if constexpr (requires { cb.onCheckpoint(tr, path); }) cb.onCheckpoint(tr, path);
}
}  // namespace detail

template <optim::Optimizer O, class Env, class Pol>
Trainer<O, Env, Pol>::Trainer(O optimizer, Curriculum curriculum, TrainerSettings settings)
    : opt_(std::move(optimizer)), curriculum_(std::move(curriculum)), settings_(std::move(settings)),
      taskRng_(settings_.seed, /*stream=*/0x7461736bULL) {
  if (settings_.outDir.empty()) throw std::invalid_argument("Trainer: settings.outDir is empty");
  if (settings_.generations < 0) throw std::invalid_argument("Trainer: settings.generations must be ≥ 0");
}

template <optim::Optimizer O, class Env, class Pol>
template <class Archive>
void Trainer<O, Env, Pol>::serializeState(Archive& ar) {
  ar(generation_);
  ar(rollouts_);
  ar(elapsed_);
  ar(bestReturn_);
  ar(haveBest_);
  ar(bestTheta_);
  ar(generationsBytes_);
  ar(rolloutsBytes_);
  RngState rs = taskRng_.state();
  ar(rs);
  if constexpr (Archive::kLoading) taskRng_.setState(rs);
  curriculum_.serialize(ar);
}

template <optim::Optimizer O, class Env, class Pol>
std::vector<PlannerTask> Trainer<O, Env, Pol>::tasksOf(const std::vector<int>& ids) const {
  std::vector<PlannerTask> tasks;
  tasks.reserve(ids.size());
  for (int id : ids) {
    PlannerTask t = settings_.taskTemplate;
    const PlannerTask g = curriculum_.grid().task(id);
    t.strideLength = g.strideLength;
    t.turningRate = g.turningRate;
    t.groundIncline = g.groundIncline;
    tasks.push_back(t);
  }
  return tasks;
}

template <optim::Optimizer O, class Env, class Pol>
void Trainer<O, Env, Pol>::openLogs(bool fresh) {
  namespace fs = std::filesystem;
  const std::string& d = settings_.outDir;
  fs::create_directories(d + "/theta");
  fs::create_directories(d + "/checkpoint");
  const std::string gens = d + "/generations.csv", rolls = d + "/rollouts.csv";
  if (fresh) {
    for (const std::string& p : {gens, rolls}) fs::remove(p);
    detail::appendFile(gens,
                       "generation,best_return,mean_return,median_return,sigma,active_tasks,sampled_tasks,"
                       "success_rate,rollouts,seconds\n");
    detail::appendFile(rolls, "generation,candidate,task,stride,turning,incline,return,outcome,steps\n");
    generationsBytes_ = detail::fileSize(gens);
    rolloutsBytes_ = detail::fileSize(rolls);
    return;
  }
  // Resuming: drop whatever a killed run wrote after its last checkpoint.
  for (auto [path, bytes] : {std::pair{gens, generationsBytes_}, std::pair{rolls, rolloutsBytes_}}) {
    const std::uint64_t have = detail::fileSize(path);
    if (have < bytes)
      throw std::runtime_error(path + " is shorter (" + std::to_string(have) + " bytes) than its checkpoint says (" +
                               std::to_string(bytes) + "): the folder was changed after the run");
    if (have > bytes) fs::resize_file(path, bytes);
  }
}

template <optim::Optimizer O, class Env, class Pol>
bool Trainer<O, Env, Pol>::resume() {
  namespace fs = std::filesystem;
  const std::string path = statePath();
  if (!fs::exists(path)) {
    openLogs(true);
    return false;
  }
  std::vector<char> payload;
  optim::checkpoint::readFile(path, kStateVersion, sizeof(double), payload, detail::kTrainerMagic, "trainer");
  optim::checkpoint::Reader r(payload.data(), payload.size(), path);
  serializeState(r);
  if (r.remaining() != 0) r.fail("unread bytes at the end");
  const std::string optPath = settings_.outDir + "/checkpoint/optimizer_" + std::to_string(generation_) + ".bin";
  opt_.load(optPath);
  openLogs(false);
  return true;
}

template <optim::Optimizer O, class Env, class Pol>
void Trainer<O, Env, Pol>::saveCheckpoint() {
  namespace fs = std::filesystem;
  const std::string dir = settings_.outDir + "/checkpoint";
  const std::string optPath = dir + "/optimizer_" + std::to_string(generation_) + ".bin";
  opt_.save(optPath);  // atomic on its own; the state file below makes it current
  optim::checkpoint::Writer w;
  serializeState(w);
  optim::checkpoint::Header h{};
  h.formatVersion = kStateVersion;
  h.scalarBytes = sizeof(double);
  h.compiledDimension = -1;
  h.dimension = static_cast<std::uint64_t>(opt_.dimension());
  optim::checkpoint::writeFile(statePath(), h, w.bytes(), detail::kTrainerMagic);
  // Older optimizer states are no longer referenced.
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("optimizer_", 0) == 0 && e.path().string() != optPath) fs::remove(e.path(), ec);
  }
}

template <optim::Optimizer O, class Env, class Pol>
void Trainer<O, Env, Pol>::writeGeneration(const GenerationRecord& rec, const Eigen::MatrixXd& thetas,
                                           const std::vector<double>& J, const std::vector<RolloutResult>& results,
                                           const std::vector<PlannerTask>& tasks) {
  using detail::g17;
  const std::string& d = settings_.outDir;
  std::string rows;
  const std::size_t nt = tasks.size();
  for (std::size_t k = 0; k < static_cast<std::size_t>(thetas.cols()); ++k)
    for (std::size_t i = 0; i < nt; ++i) {
      const RolloutResult& r = results[k * nt + i];
      rows += std::to_string(rec.generation) + ',' + std::to_string(k) + ',' + std::to_string(rec.tasks[i]) + ',' +
              g17(tasks[i].strideLength) + ',' + g17(tasks[i].turningRate) + ',' + g17(tasks[i].groundIncline) +
              ',' + g17(r.ret) + ',' + toString(static_cast<EpisodeOutcome>(r.outcome)) + ',' +
              std::to_string(r.steps) + '\n';
    }
  detail::appendFile(d + "/rollouts.csv", rows);
  char line[512];
  std::snprintf(line, sizeof line, "%ld,%.17g,%.17g,%.17g,%.17g,%d,%d,%.17g,%ld,%.3f\n", rec.generation, rec.best,
                rec.mean, rec.median, rec.sigma, rec.activeTasks, rec.sampledTasks, rec.successRate, rec.rollouts,
                rec.seconds);
  detail::appendFile(d + "/generations.csv", line);
  const auto kBest = static_cast<Eigen::Index>(std::max_element(J.begin(), J.end()) - J.begin());
  if (settings_.thetaPerGeneration &&
      !writeThetaCsv(d + "/theta/gen_" + std::to_string(rec.generation) + ".csv", thetas.col(kBest)))
    throw std::runtime_error("cannot write " + d + "/theta/gen_" + std::to_string(rec.generation) + ".csv");
  if (!writeThetaCsv(d + "/theta/best.csv.tmp", bestTheta_))
    throw std::runtime_error("cannot write " + d + "/theta/best.csv");
  std::filesystem::rename(d + "/theta/best.csv.tmp", d + "/theta/best.csv");
  generationsBytes_ = detail::fileSize(d + "/generations.csv");
  rolloutsBytes_ = detail::fileSize(d + "/rollouts.csv");
}

template <optim::Optimizer O, class Env, class Pol>
template <class Evaluator, class... Callbacks>
TrainResult Trainer<O, Env, Pol>::train(Evaluator& evaluator, Callbacks&&... callbacks) {
  static_assert(RolloutEvaluator<Evaluator>,
                "Trainer::train(evaluator): the evaluator must model romrl::learn::RolloutEvaluator");
  TrainResult res;
  std::vector<RolloutResult> results;
  while (generation_ < settings_.generations && !opt_.done()) {
    if (stop_ && stop_->load()) {
      res.interrupted = true;
      break;
    }
    Stopwatch sw;
    const auto& batch = opt_.ask();
    const Eigen::MatrixXd thetas = batch.x.template cast<double>();
    // The sampler's state is only committed with the generation: an abandoned generation
    // draws the same tasks again when it is rerun.
    Rng rng = taskRng_;
    const std::vector<int> ids = curriculum_.sample(rng);
    const std::vector<PlannerTask> tasks = tasksOf(ids);
    const std::size_t lambda = static_cast<std::size_t>(thetas.cols()), nt = tasks.size();
    results.assign(lambda * nt, RolloutResult{});
    evaluator.evaluate(thetas, tasks, results, [&](std::size_t done, std::size_t total) {
      (void)done, (void)total;  // unused without callbacks
      (detail::callOnRollout(callbacks, done, total), ...);
    });
    if (stop_ && stop_->load()) {
      res.interrupted = true;  // the generation is incomplete (cancelled rollouts): drop it
      break;
    }
    taskRng_ = rng;
    // J(θ_k) = Σ_i R_ki / N_γ; CMA-ES minimises −J.
    std::vector<double> J(lambda, 0.0);
    typename O::FitnessVector fitness(static_cast<Eigen::Index>(lambda));
    int successes = 0;
    for (std::size_t k = 0; k < lambda; ++k) {
      double sum = 0.0;
      for (std::size_t i = 0; i < nt; ++i) {
        const RolloutResult& r = results[k * nt + i];
        sum += std::isfinite(r.ret) ? r.ret : 0.0;
        const bool ok = r.outcome == static_cast<int>(EpisodeOutcome::Success);
        successes += ok;
        curriculum_.record(ids[i], ok);
      }
      J[k] = nt ? sum / static_cast<double>(nt) : 0.0;
      fitness[static_cast<Eigen::Index>(k)] = static_cast<typename O::Scalar>(-J[k]);
    }
    opt_.tell(batch, fitness);
    ++generation_;
    const std::size_t kBest = static_cast<std::size_t>(std::max_element(J.begin(), J.end()) - J.begin());
    if (!haveBest_ || J[kBest] > bestReturn_) {
      bestReturn_ = J[kBest];
      bestTheta_ = thetas.col(static_cast<Eigen::Index>(kBest));
      haveBest_ = true;
    }
    GenerationRecord rec;
    rec.generation = generation_;
    rec.best = J[kBest];
    double mean = 0.0;
    for (double j : J) mean += j;
    rec.mean = mean / static_cast<double>(lambda);
    std::vector<double> sorted = J;
    std::sort(sorted.begin(), sorted.end());
    rec.median = lambda % 2 ? sorted[lambda / 2] : 0.5 * (sorted[lambda / 2 - 1] + sorted[lambda / 2]);
    if constexpr (requires { opt_.sigma(); }) rec.sigma = static_cast<double>(opt_.sigma());
    else rec.sigma = std::numeric_limits<double>::quiet_NaN();
    rec.sampledTasks = static_cast<int>(nt);
    rec.rollouts = static_cast<long>(lambda * nt);
    rec.successRate = lambda * nt > 0 ? static_cast<double>(successes) / static_cast<double>(lambda * nt) : 0.0;
    rec.tasks = ids;
    curriculum_.endGeneration();  // may grow the active set (Algorithm 2)
    rec.activeTasks = static_cast<int>(curriculum_.activeCount());
    rollouts_ += rec.rollouts;
    rec.seconds = sw.seconds();
    elapsed_ += rec.seconds;
    writeGeneration(rec, thetas, J, results, tasks);
    if (settings_.checkpoints) {
      saveCheckpoint();
      (detail::callOnCheckpoint(callbacks, *this, statePath()), ...);
    }
    bool stop = false;
    ((stop = detail::callOnGeneration(callbacks, *this, rec) || stop), ...);
    if (stop) {
      res.stoppedByCallback = true;
      break;
    }
  }
  res.generations = generation_;
  res.bestReturn = bestReturn_;
  res.bestTheta = bestTheta_;
  return res;
}

}  // namespace romrl::learn
