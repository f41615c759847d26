#pragma once
// Definitions of Trainer (included by trainer.hpp).
#include <algorithm>
#include <array>
#include <iterator>
#include <string_view>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "romrl/core/file_lock.hpp"
#include "romrl/core/memory.hpp"
#include "romrl/core/timer.hpp"
#include "romrl/optim/checkpoint.hpp"
#include "romrl/rom/theta_io.hpp"

namespace romrl::learn {

namespace detail {
inline constexpr char kTrainerMagic[8] = {'R', 'O', 'M', 'R', 'L', 'T', 'R', 'N'};
// guard.csv: the viable cells of the learned estimate per plane (generation 0: θ0's, the
// region), the region's cells it lost and the cells it gained, and what the guard did.
// Every id of the grid, in order; and how many of `ids` lie on each plane (0: stride ×
// turning, 1: stride × incline).
inline std::vector<int> allTaskIds(const TaskGrid& grid) {
  std::vector<int> all(static_cast<std::size_t>(grid.size()));
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  return all;
}
inline std::array<int, 2> planeCounts(const TaskGrid& grid, const std::vector<int>& ids) {
  std::array<int, 2> n{0, 0};
  for (int id : ids) ++n[grid.at(id).plane == TaskPlane::StrideTurning ? 0 : 1];
  return n;
}
inline constexpr std::string_view kGuardHeader =
    "generation,viable_stride_turning,viable_stride_incline,lost,gained,action,sigma,lost_tasks\n";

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

// Appends `text` and syncs it to the disk before anything records its length (the
// checkpoint records how much of each log belongs to finished generations).
inline void appendFile(const std::string& path, const std::string& text) { files::appendDurably(path, text); }

// A θ file's text, as writeThetaCsv writes it (one %.17g value per line).
inline std::string thetaText(const Eigen::Ref<const Eigen::VectorXd>& theta) {
  std::ostringstream o;
  o.precision(17);
  for (Eigen::Index i = 0; i < theta.size(); ++i) o << theta[i] << '\n';
  return o.str();
}

// The number of data rows (complete lines after the header) of a log; 0 if it is absent.
inline long dataRows(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  long lines = 0;
  char c;
  while (in.get(c)) lines += c == '\n';
  return lines > 0 ? lines - 1 : 0;
}

inline constexpr const char* kGenerationsHeader =
    "generation,best_return,mean_return,median_return,sigma,active_tasks,sampled_tasks,success_rate,rollouts,"
    "mean_distance,validation_return,signal,seconds,rss_mb,peak_rss_mb,commit\n";


template <class O>
Eigen::VectorXd optimizerMean(const O& opt, const Eigen::VectorXd& fallback) {
  if constexpr (requires { opt.mean(); }) return opt.mean().template cast<double>();
  else return fallback;
}

// A build id as one CSV cell.
inline std::string csvCell(std::string s) {
  for (char& c : s)
    if (c == ',' || c == '\n' || c == '\r' || c == '"') c = '_';
  return s;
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
Trainer<O, Env, Pol>::Trainer(O optimizer, Curriculum curriculum, Settings settings)
    : opt_(std::move(optimizer)), curriculum_(std::move(curriculum)), settings_(std::move(settings)),
      taskRng_(settings_.seed, /*stream=*/0x7461736bULL) {
  if (settings_.outDir.empty()) throw std::invalid_argument("Trainer: settings.outDir is empty");
  if (settings_.generations < 0) throw std::invalid_argument("Trainer: settings.generations must be ≥ 0");
  if (settings_.keepCheckpoints < 1) throw std::invalid_argument("Trainer: settings.keepCheckpoints must be ≥ 1");
  if (settings_.validationEvery < 0) throw std::invalid_argument("Trainer: settings.validationEvery must be ≥ 0");
  if (settings_.guardEvery < 0) throw std::invalid_argument("Trainer: settings.guardEvery must be ≥ 0");
  if (!(settings_.guardShrink > 0.0 && settings_.guardShrink <= 1.0))
    throw std::invalid_argument("Trainer: settings.guardShrink must be in (0, 1]");
  if constexpr (!(std::is_copy_constructible_v<O> && std::is_copy_assignable_v<O>))
    if (settings_.guardEvery > 0)
      throw std::invalid_argument("Trainer: the region guard (settings.guardEvery) needs an optimizer that can be copied");
  theta0_ = detail::optimizerMean(opt_, Eigen::VectorXd());
}

template <optim::Optimizer O, class Env, class Pol>
Eigen::VectorXd Trainer<O, Env, Pol>::learnedTheta() const {
  return detail::optimizerMean(opt_, bestTheta_);
}

// Version 1 ends with the curriculum. Version 2 adds θ0, the validation log's length, the
// last validation return and whether the logs keep version 1's columns; version 3 the
// layout of the logs the run started with (kLogLayout: 3 with the signal column, 4 with
// rollouts.csv's viable too, 5 and its cost).
template <optim::Optimizer O, class Env, class Pol>
template <class Archive>
void Trainer<O, Env, Pol>::serializeState(Archive& ar, std::uint32_t version) {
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
  if (version >= 2) {
    ar(theta0_);
    ar(validationBytes_);
    ar(lastValidation_);
    bool legacy = logColumns_ == 1;
    ar(legacy);
    if (version >= 3) {
      ar(logColumns_);
      if constexpr (Archive::kLoading)
        if (logColumns_ < 1 || logColumns_ > kLogLayout || legacy != (logColumns_ == 1))
          ar.fail("the log layout " + std::to_string(logColumns_) + " is not one this build writes");
    } else if constexpr (Archive::kLoading) {
      logColumns_ = legacy ? 1 : 2;  // a version-2 run keeps its columns (no signal)
    }
    if (version >= 4) {
      ar(guardReady_);
      ar(guardRegion_);
      ar(guardPassed_);
      ar(guardRollbacks_);
      ar(guardBytes_);
      bool snapshot = guardSnapshot_.has_value();
      ar(snapshot);
      if constexpr (Archive::kLoading) {
        for (int id : guardRegion_)
          if (id < 0 || id >= curriculum_.grid().size()) ar.fail("a guard task id out of the grid");
        if (guardPassed_ < 0 || guardPassed_ > generation_ || guardRollbacks_ < 0 || guardBytes_ > (1ULL << 50))
          ar.fail("a guard count out of range");
        guardSnapshotLoad_ = snapshot;  // the state file itself is read by loadCheckpoint
      }
    } else if constexpr (Archive::kLoading) {
      guardReady_ = false, guardRegion_.clear(), guardPassed_ = 0, guardRollbacks_ = 0, guardBytes_ = 0;
      guardSnapshotLoad_ = false;
    }
  } else if constexpr (Archive::kLoading) {
    logColumns_ = 1;  // a version-1 run: its generations.csv has the old columns and no validation
    validationBytes_ = 0;
    lastValidation_ = std::numeric_limits<double>::quiet_NaN();
  }
}

template <optim::Optimizer O, class Env, class Pol>
auto Trainer<O, Env, Pol>::tasksOf(const std::vector<int>& ids) const -> std::vector<Task> {
  std::vector<Task> tasks;
  tasks.reserve(ids.size());
  for (int id : ids) tasks.push_back(curriculum_.grid().task(id, settings_.taskTemplate));
  return tasks;
}

template <optim::Optimizer O, class Env, class Pol>
bool Trainer<O, Env, Pol>::validating() const noexcept {
  return logColumns_ >= 2 && settings_.validationEvery > 0 && !settings_.validationTasks.empty();
}

template <optim::Optimizer O, class Env, class Pol>
void Trainer<O, Env, Pol>::openLogs(bool fresh) {
  namespace fs = std::filesystem;
  const RunFolder f = folder();
  const std::string gens = f.generations(), rolls = f.rollouts(), vals = f.validation();
  if (fresh) {
    for (const std::string& p : {gens, rolls, vals, f.guard()}) fs::remove(p);
    guardBytes_ = 0;
    if (settings_.guardEvery > 0) {
      detail::appendFile(f.guard(), std::string(detail::kGuardHeader));
      guardBytes_ = detail::fileSize(f.guard());
    }
    logColumns_ = kLogLayout;
    detail::appendFile(gens, detail::kGenerationsHeader);
    detail::appendFile(rolls, "generation,candidate,task,stride,turning,incline,return,outcome,steps,viable,cost\n");
    generationsBytes_ = detail::fileSize(gens);
    rolloutsBytes_ = detail::fileSize(rolls);
    validationBytes_ = 0;
    if (validating()) {
      std::string h = "generation,validation_return,success_rate";
      for (std::size_t i = 0; i < settings_.validationTasks.size(); ++i) h += ",return_" + std::to_string(i);
      detail::appendFile(vals, h + '\n');
      validationBytes_ = detail::fileSize(vals);
    }
    if (theta0_.size()) files::writeDurably(f.meanTheta(0), detail::thetaText(theta0_));
    return;
  }
  // Resuming: drop whatever was written after the checkpoint (loadCheckpoint checked the sizes).
  for (auto [path, bytes] : {std::pair{gens, generationsBytes_}, std::pair{rolls, rolloutsBytes_},
                             std::pair{vals, validationBytes_}, std::pair{f.guard(), guardBytes_}}) {
    if (bytes == 0 && !fs::exists(path)) continue;
    if (detail::fileSize(path) > bytes) fs::resize_file(path, bytes);
  }
}

// Loads one checkpoint (a state file and the optimizer state it names) and checks that the
// logs cover it; false with the reason if not. The members are overwritten either way.
template <optim::Optimizer O, class Env, class Pol>
bool Trainer<O, Env, Pol>::loadCheckpoint(const std::string& path, std::string& why) {
  try {
    std::vector<char> payload;
    const optim::checkpoint::Header h = optim::checkpoint::readFile(path, kStateVersion, sizeof(double), payload,
                                                                    detail::kTrainerMagic, "trainer", 1);
    optim::checkpoint::Reader r(payload.data(), payload.size(), path);
    serializeState(r, h.formatVersion);
    if (r.remaining() != 0) r.fail("unread bytes at the end");
    // Counts a run can reach (found by fuzzing: negative ones, or ones that overflow later).
    constexpr long kMaxCount = 1L << 40;
    if (generation_ < 0 || generation_ > kMaxCount || rollouts_ < 0 || rollouts_ > kMaxCount ||
        !(elapsed_ >= 0.0) || generationsBytes_ > (1ULL << 50) || rolloutsBytes_ > (1ULL << 50) ||
        validationBytes_ > (1ULL << 50))
      r.fail("a count out of range (generation " + std::to_string(generation_) + ", rollouts " +
             std::to_string(rollouts_) + ")");
    if (h.dimension != static_cast<std::uint64_t>(opt_.dimension()))
      throw std::runtime_error("it is of a " + std::to_string(h.dimension) + "-parameter run, this one has " +
                               std::to_string(opt_.dimension()));
    const RunFolder f = folder();
    for (auto [name, bytes] : {std::pair{RunFolder::kGenerations, generationsBytes_}, std::pair{RunFolder::kRollouts, rolloutsBytes_},
                               std::pair{RunFolder::kValidation, validationBytes_}}) {
      const std::uint64_t have = detail::fileSize(f.file(name));
      if (have < bytes)
        throw std::runtime_error(std::string(name) + " is shorter (" + std::to_string(have) +
                                 " bytes) than the checkpoint says (" + std::to_string(bytes) + ")");
    }
    const std::string optPath = f.optimizer(generation_);
    if (!std::filesystem::exists(optPath)) throw std::runtime_error("optimizer_" + std::to_string(generation_) + ".bin is missing");
    opt_.load(optPath);
    guardSnapshot_.reset();
    if constexpr (std::is_copy_constructible_v<O> && std::is_copy_assignable_v<O>) {
      if (guardSnapshotLoad_) {
        const std::string guardPath = f.guardOptimizer(generation_);
        if (!std::filesystem::exists(guardPath))
          throw std::runtime_error("guard_" + std::to_string(generation_) + ".bin is missing");
        guardSnapshot_.emplace(opt_);
        guardSnapshot_->load(guardPath);
      }
    }
    if (guardBytes_ > 0 && detail::fileSize(f.guard()) < guardBytes_)
      throw std::runtime_error("guard.csv is shorter than the checkpoint says (" + std::to_string(guardBytes_) + " bytes)");
    return true;
  } catch (const std::exception& e) {
    why = e.what();
    return false;
  }
}

template <optim::Optimizer O, class Env, class Pol>
bool Trainer<O, Env, Pol>::resume() { return loadNewest(true); }

template <optim::Optimizer O, class Env, class Pol>
bool Trainer<O, Env, Pol>::check() { return loadNewest(false); }

template <optim::Optimizer O, class Env, class Pol>
bool Trainer<O, Env, Pol>::loadNewest(bool writable) {
  namespace fs = std::filesystem;
  const RunFolder f = folder();
  const std::string& d = f.dir;
  if (writable) {
    fs::create_directories(f.thetaDir());
    fs::create_directories(f.checkpointDir());
  }
  if (writable && !lock_) {
    auto lock = std::make_shared<FileLock>(f.lock());
    if (!lock->held())
      throw RunLockedError(d + " is in use by another process (PID " + lock->holder() +
                           "): one run writes a folder at a time; stop that one first or choose another folder");
    lock_ = std::move(lock);
  }
  resumeNote_.clear();
  // Every checkpoint in the folder, newest first: state.bin, then state_<g>.bin by g.
  struct Candidate {
    long generation;  // from the name; state.bin is tried first
    std::string path;
  };
  std::vector<Candidate> found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(f.checkpointDir(), ec)) {
    const std::string n = e.path().filename().string();
    if (n == "state.bin") {
      found.push_back({std::numeric_limits<long>::max(), e.path().string()});
    } else if (n.size() > 10 && n.rfind("state_", 0) == 0 && n.substr(n.size() - 4) == ".bin") {
      const std::string g = n.substr(6, n.size() - 10);
      if (!g.empty() && g.size() < 18 && g.find_first_not_of("0123456789") == std::string::npos)
        found.push_back({std::stol(g), e.path().string()});
    }
  }
  if (found.empty()) {
    // A run killed before its first checkpoint starts again; logs of more than that, without
    // any checkpoint, are a damaged copy, never overwritten.
    const long rows = detail::dataRows(f.generations());
    if (rows > 1)
      throw std::runtime_error(f.generations() + " holds " + std::to_string(rows) +
                               " generations but there is no checkpoint (checkpoint/state*.bin): restore checkpoint/ "
                               "from the copy the logs came from, or start anew in another folder");
    if (writable) openLogs(true);
    return false;
  }
  std::sort(found.begin(), found.end(), [](const Candidate& a, const Candidate& b) { return a.generation > b.generation; });
  std::string reasons;
  for (const Candidate& c : found) {
    std::string why;
    const std::string name = fs::path(c.path).filename().string();
    if (loadCheckpoint(c.path, why)) {
      if (!reasons.empty())
        resumeNote_ = "resumed from " + name + " (generation " + std::to_string(generation_) +
                      "): newer checkpoints were not usable:" + reasons;
      if (writable) openLogs(false);
      return true;
    }
    reasons += "\n  " + name + ": " + why;
  }
  throw std::runtime_error("no usable checkpoint in " + f.checkpointDir() + ":" + reasons +
                           "\nrestore the folder (its logs and checkpoint/ together) from one copy, e.g. git checkout -- " + d);
}

template <optim::Optimizer O, class Env, class Pol>
void Trainer<O, Env, Pol>::saveCheckpoint() {
  namespace fs = std::filesystem;
  const RunFolder f = folder();
  opt_.save(f.optimizer(generation_));  // atomic on its own; the state files below make it current
  if (guardSnapshot_) guardSnapshot_->save(f.guardOptimizer(generation_));
  optim::checkpoint::Writer w;
  serializeState(w, kStateVersion);
  optim::checkpoint::Header h{};
  h.formatVersion = kStateVersion;
  h.scalarBytes = sizeof(double);
  h.compiledDimension = -1;
  h.dimension = static_cast<std::uint64_t>(opt_.dimension());
  optim::checkpoint::writeFile(f.state(generation_), h, w.bytes(), detail::kTrainerMagic);
  optim::checkpoint::writeFile(statePath(), h, w.bytes(), detail::kTrainerMagic);
  files::syncDirectory(f.checkpointDir());
  // Keep the last keepCheckpoints generations: a copy of the folder whose logs were read
  // before the newest checkpoint was written resumes from an older one.
  const long oldest = generation_ - settings_.keepCheckpoints + 1;
  std::error_code ec;
  std::vector<fs::path> stale;
  for (const auto& e : fs::directory_iterator(f.checkpointDir(), ec)) {
    const std::string n = e.path().filename().string();
    for (const char* prefix : {"optimizer_", "state_", "guard_"}) {
      const std::size_t k = std::strlen(prefix);
      if (n.size() > k + 4 && n.rfind(prefix, 0) == 0 && n.substr(n.size() - 4) == ".bin") {
        const std::string num = n.substr(k, n.size() - k - 4);
        if (!num.empty() && num.size() < 18 && num.find_first_not_of("0123456789") == std::string::npos &&
            std::stol(num) < oldest)
          stale.push_back(e.path());
      }
    }
  }
  for (const auto& p : stale) fs::remove(p, ec);
}

// Runs the learned estimate on the validation tasks; false if it was stopped. `row` is its
// line of validation.csv.
template <optim::Optimizer O, class Env, class Pol>
template <class Evaluator>
bool Trainer<O, Env, Pol>::validate(Evaluator& evaluator, const Eigen::VectorXd& theta, long generation,
                                    std::string& row) {
  std::vector<Task> tasks;
  for (const TaskCoordinates& c : settings_.validationTasks) tasks.push_back(withCoordinates(settings_.taskTemplate, c));
  Eigen::MatrixXd th(theta.size(), 1);
  th.col(0) = theta;
  std::vector<RolloutResult> res(tasks.size());
  evaluator.evaluate(th, tasks, res);
  if (stop_ && stop_->load()) return false;
  double sum = 0.0;
  int ok = 0;
  std::string returns;
  for (const RolloutResult& r : res) {
    sum += std::isfinite(r.ret) ? r.ret : 0.0;
    ok += r.outcome == EpisodeOutcome::Success;
    returns += ',' + detail::g17(r.ret);
  }
  lastValidation_ = sum / static_cast<double>(tasks.size());
  row = std::to_string(generation) + ',' + detail::g17(lastValidation_) + ',' +
        detail::g17(static_cast<double>(ok) / static_cast<double>(tasks.size())) + returns + '\n';
  return true;
}

template <optim::Optimizer O, class Env, class Pol>
void Trainer<O, Env, Pol>::writeGeneration(const GenerationRecord& rec, const Eigen::MatrixXd& thetas,
                                           const std::vector<double>& J, const std::vector<RolloutResult>& results,
                                           const std::vector<int>& ids, const std::string& validationRow) {
  using detail::g17;
  const RunFolder f = folder();
  std::string rows;
  // The coordinates are the grid's, exactly the values the tasks were given.
  std::vector<TaskCoordinates> at;
  for (int id : ids) at.push_back(curriculum_.grid().coordinates(id));
  const std::size_t nt = ids.size();
  for (std::size_t k = 0; k < static_cast<std::size_t>(thetas.cols()); ++k)
    for (std::size_t i = 0; i < nt; ++i) {
      const RolloutResult& r = results[k * nt + i];
      rows += std::to_string(rec.generation) + ',' + std::to_string(k) + ',' + std::to_string(rec.tasks[i]) + ',' +
              g17(at[i].stride) + ',' + g17(at[i].turning) + ',' + g17(at[i].incline) +
              ',' + g17(r.ret) + ',' + toString(r.outcome) + ',' + std::to_string(r.steps) +
              (logColumns_ >= 4 ? (r.viable < 0 ? std::string(",") : ',' + std::to_string(r.viable)) : std::string()) +
              (logColumns_ >= 5 ? ',' + (std::isfinite(r.cost) ? g17(r.cost) : std::string()) : std::string()) + '\n';
    }
  detail::appendFile(f.rollouts(), rows);
  char line[768];
  if (logColumns_ == 1) {
    std::snprintf(line, sizeof line, "%ld,%.17g,%.17g,%.17g,%.17g,%d,%d,%.17g,%ld,%.3f\n", rec.generation, rec.best,
                  rec.mean, rec.median, rec.sigma, rec.activeTasks, rec.sampledTasks, rec.successRate, rec.rollouts,
                  rec.seconds);
  } else {
    const std::string val = std::isfinite(rec.validationReturn) ? g17(rec.validationReturn) : std::string();
    // Version 3 adds the signal column (empty when it is NaN) after the validation return.
    const std::string signal = logColumns_ >= 3 ? (std::isfinite(rec.signal) ? g17(rec.signal) : std::string()) + ',' : "";
    std::snprintf(line, sizeof line, "%ld,%.17g,%.17g,%.17g,%.17g,%d,%d,%.17g,%ld,%.17g,%s,%s%.3f,%.1f,%.1f,%s\n",
                  rec.generation, rec.best, rec.mean, rec.median, rec.sigma, rec.activeTasks, rec.sampledTasks,
                  rec.successRate, rec.rollouts, rec.meanDistance, val.c_str(), signal.c_str(), rec.seconds, rec.rssMb,
                  rec.peakRssMb, detail::csvCell(settings_.buildId).substr(0, 200).c_str());
  }
  detail::appendFile(f.generations(), line);
  if (!validationRow.empty()) detail::appendFile(f.validation(), validationRow);
  if (!guardRow_.empty()) detail::appendFile(f.guard(), guardRow_);
  if (settings_.thetaPerGeneration) {
    const auto kBest = static_cast<Eigen::Index>(std::max_element(J.begin(), J.end()) - J.begin());
    files::writeDurably(f.bestTheta(rec.generation), detail::thetaText(thetas.col(kBest)));
    files::writeDurably(f.meanTheta(rec.generation), detail::thetaText(learnedTheta()));
  }
  files::writeDurably(f.bestThetaSoFar(), detail::thetaText(bestTheta_));
  files::writeDurably(f.newestMeanTheta(), detail::thetaText(learnedTheta()));
  generationsBytes_ = detail::fileSize(f.generations());
  rolloutsBytes_ = detail::fileSize(f.rollouts());
  validationBytes_ = detail::fileSize(f.validation());
  if (settings_.guardEvery > 0) guardBytes_ = detail::fileSize(f.guard());
}

// J(θ_k) = Σ_i R_ki / N_γ over a generation's rollouts (candidate-major; a non-finite return
// counts 0), the fitness the optimizer ranks (learn/fitness.hpp) and its selection signal,
// and each rollout's (task id, success) for the curriculum.
namespace detail {
struct GenerationScores {
  std::vector<double> J;
  std::vector<double> fitness;  // higher is better
  double signal = std::numeric_limits<double>::quiet_NaN();
  int scoredTasks = 0;
  int successes = 0;
  std::vector<std::pair<int, bool>> outcomes;
};
inline GenerationScores scoreRollouts(const std::vector<RolloutResult>& results, const std::vector<int>& ids,
                                      std::size_t lambda, FitnessKind kind, std::uint64_t signalSeed) {
  const std::size_t nt = ids.size();
  GenerationScores s;
  GenerationFitness f = generationFitness(kind, results, lambda, nt);
  s.J = std::move(f.J);
  s.fitness = std::move(f.fitness);
  s.scoredTasks = f.scoredTasks;
  s.signal = splitHalfSignal(f.utility, signalSeed);
  s.outcomes.reserve(lambda * nt);
  for (std::size_t k = 0; k < lambda; ++k)
    for (std::size_t i = 0; i < nt; ++i) {
      const bool ok = results[k * nt + i].outcome == EpisodeOutcome::Success;
      s.successes += ok;
      s.outcomes.emplace_back(ids[i], ok);
    }
  return s;
}
}  // namespace detail

// The starting point's validation (generation 0), once, before the first generation; false
// if it was stopped.
template <optim::Optimizer O, class Env, class Pol>
template <class Evaluator>
bool Trainer<O, Env, Pol>::validateStart(Evaluator& evaluator) {
  if (!(validating() && generation_ == 0 && validationBytes_ > 0 &&
        detail::dataRows(folder().validation()) == 0 && settings_.generations > 0))
    return true;
  std::string row;
  if (!validate(evaluator, learnedTheta(), 0, row)) return false;
  detail::appendFile(folder().validation(), row);
  return true;
}

// Whether θ walks a viable gait on each of the grid tasks `ids`: the ids it does not, in
// notViable; false if it was stopped.
template <optim::Optimizer O, class Env, class Pol>
template <class Evaluator>
bool Trainer<O, Env, Pol>::viableOn(Evaluator& evaluator, const Eigen::VectorXd& theta, const std::vector<int>& ids,
                                    std::vector<int>& notViable) {
  notViable.clear();
  if (ids.empty()) return true;
  const std::vector<Task> tasks = tasksOf(ids);
  Eigen::MatrixXd th(theta.size(), 1);
  th.col(0) = theta;
  std::vector<RolloutResult> res(tasks.size());
  evaluator.evaluate(th, tasks, res);
  if (stop_ && stop_->load()) return false;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (res[i].outcome == EpisodeOutcome::Success && res[i].viable < 0)
      throw std::invalid_argument(
          "Trainer: the region guard needs rollouts judged for their gait (RolloutWorkers<Env, Pol, GaitJudge>)");
    if (res[i].viable != 1) notViable.push_back(ids[i]);
  }
  return true;
}

// The region guard's start, once, before the first generation: the grid tasks on which θ0
// walks a viable gait are the region it keeps; false if it was stopped.
template <optim::Optimizer O, class Env, class Pol>
template <class Evaluator>
bool Trainer<O, Env, Pol>::guardStart(Evaluator& evaluator) {
  if constexpr (std::is_copy_constructible_v<O> && std::is_copy_assignable_v<O>) {
    if (settings_.guardEvery <= 0 || guardReady_) return true;
    const std::vector<int> all = detail::allTaskIds(curriculum_.grid());
    std::vector<int> notViable;
    // θ0's region, also when a run that had no guard turns it on later.
    if (!viableOn(evaluator, theta0_.size() ? theta0_ : learnedTheta(), all, notViable)) return false;
    guardRegion_.clear();
    std::set_difference(all.begin(), all.end(), notViable.begin(), notViable.end(), std::back_inserter(guardRegion_));
    guardSnapshot_.emplace(opt_);
    guardPassed_ = generation_;
    guardReady_ = true;
    char sigma[32] = "";
    if constexpr (requires { opt_.sigma(); }) std::snprintf(sigma, sizeof sigma, "%.17g", static_cast<double>(opt_.sigma()));
    // Written now: the region is a function of θ0 and the seed, and the next checkpoint keeps it.
    if (!std::filesystem::exists(folder().guard()))
      detail::appendFile(folder().guard(), std::string(detail::kGuardHeader));
    const std::array<int, 2> have = detail::planeCounts(curriculum_.grid(), guardRegion_);
    detail::appendFile(folder().guard(), std::to_string(generation_) + ',' + std::to_string(have[0]) + ',' +
                                             std::to_string(have[1]) + ",0,0,region," + sigma + ",\n");
  }
  return true;
}

// The region guard's check after generation g: the learned estimate on every grid task; if a
// plane has fewer viable cells than θ0's region there, the optimizer goes back to the last
// state that passed, σ shrunk. Counted per plane, not cell by cell: near the LIP small steps
// flip marginal cells both ways (a mean 0.09 from the LIP lost 10 of its 59 cells and gained
// others), so a rule that no single cell may flip halves σ to nothing. Fills guardRow_;
// false if it was stopped (the caller drops the generation).
template <optim::Optimizer O, class Env, class Pol>
template <class Evaluator>
bool Trainer<O, Env, Pol>::guardCheck(Evaluator& evaluator, long g, int& lost, bool& rolledBack) {
  lost = -1;
  rolledBack = false;
  if constexpr (std::is_copy_constructible_v<O> && std::is_copy_assignable_v<O>) {
    if (settings_.guardEvery <= 0 || !guardReady_ || g % settings_.guardEvery != 0) return true;
    const TaskGrid& grid = curriculum_.grid();
    const std::vector<int> all = detail::allTaskIds(grid);
    std::vector<int> notViable, viable, lostIds;
    if (!viableOn(evaluator, learnedTheta(), all, notViable)) return false;
    // Per plane: θ0's viable cells, the mean's, and the region's cells the mean lost.
    std::set_difference(all.begin(), all.end(), notViable.begin(), notViable.end(), std::back_inserter(viable));
    const std::array<int, 2> have = detail::planeCounts(grid, guardRegion_), now = detail::planeCounts(grid, viable);
    std::set_intersection(guardRegion_.begin(), guardRegion_.end(), notViable.begin(), notViable.end(),
                          std::back_inserter(lostIds));
    lost = static_cast<int>(lostIds.size());
    const int gained = now[0] + now[1] - (have[0] + have[1]) + lost;
    std::string action;
    if (now[0] >= have[0] && now[1] >= have[1]) {
      guardSnapshot_.emplace(opt_);
      guardPassed_ = g;
      action = "kept";
    } else {
      opt_ = *guardSnapshot_;
      if constexpr (requires { opt_.scaleSigma(1.0); }) opt_.scaleSigma(static_cast<typename O::Scalar>(settings_.guardShrink));
      guardSnapshot_.emplace(opt_);  // a second loss from here shrinks further: no cycle
      ++guardRollbacks_;
      rolledBack = true;
      action = "rolled back to " + std::to_string(guardPassed_);
    }
    std::string ids;
    for (int id : lostIds) ids += (ids.empty() ? "" : " ") + std::to_string(id);
    char sigma[32] = "";
    if constexpr (requires { opt_.sigma(); }) std::snprintf(sigma, sizeof sigma, "%.17g", static_cast<double>(opt_.sigma()));
    guardRow_ = std::to_string(g) + ',' + std::to_string(now[0]) + ',' + std::to_string(now[1]) + ',' +
                std::to_string(lost) + ',' + std::to_string(gained) + ',' + action + ',' + sigma + ',' + ids + '\n';
  }
  return true;
}

// tell(), then the validation of generation g when it is due. The validation runs the mean
// after tell(); if it is stopped (false), the generation is dropped as a whole, so the
// optimizer goes back to its state before tell().
template <optim::Optimizer O, class Env, class Pol>
template <class Evaluator, class Batch>
bool Trainer<O, Env, Pol>::tellAndValidate(Evaluator& evaluator, const Batch& batch,
                                           const typename O::FitnessVector& fitness, long g, bool validateNow,
                                           std::string& validationRow, int& guardLost, bool& rolledBack) {
  const bool guardNow = settings_.guardEvery > 0 && guardReady_ && g % settings_.guardEvery == 0;
  std::optional<O> before, snapshotBefore;
  if constexpr (std::is_copy_constructible_v<O> && std::is_copy_assignable_v<O>) {
    if (validateNow || guardNow) before.emplace(opt_);
    if (guardNow) snapshotBefore = guardSnapshot_;
  }
  const long passedBefore = guardPassed_, rollbacksBefore = guardRollbacks_;
  guardRow_.clear();
  opt_.tell(batch, fitness);
  const double validationBefore = lastValidation_;
  // The guard runs after the validation: validation.csv shows the mean that was told, the
  // guard may then take it back.
  if ((validateNow && !validate(evaluator, learnedTheta(), g, validationRow)) ||
      !guardCheck(evaluator, g, guardLost, rolledBack)) {
    if constexpr (std::is_copy_constructible_v<O> && std::is_copy_assignable_v<O>) {
      opt_ = std::move(*before);
      if (guardNow) guardSnapshot_ = std::move(snapshotBefore);
    }
    lastValidation_ = validationBefore;
    guardPassed_ = passedBefore, guardRollbacks_ = rollbacksBefore;
    guardRow_.clear();
    return false;
  }
  return true;
}

// Keeps generation g: the task sampler's state, the curriculum's record and growth, the best
// candidate, the totals; returns its row of generations.csv.
template <optim::Optimizer O, class Env, class Pol>
GenerationRecord Trainer<O, Env, Pol>::keepGeneration(long g, const Rng& taskRng, const Eigen::MatrixXd& thetas,
                                                      const detail::GenerationScores& sc, const std::vector<int>& ids,
                                                      bool validated, const Stopwatch& sw) {
  const std::vector<double>& J = sc.J;
  const std::size_t lambda = J.size(), nt = ids.size();
  taskRng_ = taskRng;
  for (const auto& [id, ok] : sc.outcomes) curriculum_.record(id, ok);
  generation_ = g;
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
  rec.successRate = lambda * nt > 0 ? static_cast<double>(sc.successes) / static_cast<double>(lambda * nt) : 0.0;
  rec.tasks = ids;
  const Eigen::VectorXd m = learnedTheta();
  rec.meanDistance = theta0_.size() == m.size() ? (m - theta0_).norm() : std::numeric_limits<double>::quiet_NaN();
  if (validated) rec.validationReturn = lastValidation_;
  rec.signal = sc.signal;
  rec.scoredTasks = sc.scoredTasks;
  curriculum_.endGeneration();  // may grow the active set (Algorithm 2)
  rec.activeTasks = static_cast<int>(curriculum_.activeCount());
  rollouts_ += rec.rollouts;
  rec.seconds = sw.seconds();
  rec.rssMb = static_cast<double>(currentRssBytes()) / (1024.0 * 1024.0);
  rec.peakRssMb = static_cast<double>(peakRssBytes()) / (1024.0 * 1024.0);
  elapsed_ += rec.seconds;
  return rec;
}

template <optim::Optimizer O, class Env, class Pol>
template <class Evaluator, class... Callbacks>
TrainResult Trainer<O, Env, Pol>::train(Evaluator& evaluator, Callbacks&&... callbacks) {
  static_assert(RolloutEvaluator<Evaluator, typename Env::Task>,
                "Trainer::train(evaluator): the evaluator must model romrl::learn::RolloutEvaluator");
  // A run's stop flag is wired once, on the evaluator (which hands it to its rollouts).
  if constexpr (requires { { evaluator.stopFlag() } -> std::convertible_to<const std::atomic<bool>*>; })
    if (!stop_) stop_ = evaluator.stopFlag();
  auto stopped = [&] { return stop_ && stop_->load(); };
  TrainResult res;
  res.interrupted = !validateStart(evaluator) || !guardStart(evaluator);
  std::vector<RolloutResult> results;
  const auto budgetLeft = [&] { return settings_.maxRollouts <= 0 || rollouts_ < settings_.maxRollouts; };
  while (!res.interrupted && generation_ < settings_.generations && budgetLeft() && !opt_.done()) {
    if (stopped()) {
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
    const std::vector<Task> tasks = tasksOf(ids);
    const std::size_t lambda = static_cast<std::size_t>(thetas.cols());
    results.assign(lambda * tasks.size(), RolloutResult{});
    evaluator.evaluate(thetas, tasks, results, [&](std::size_t done, std::size_t total) {
      (void)done, (void)total;  // unused without callbacks
      (detail::callOnRollout(callbacks, done, total), ...);
    });
    if (stopped()) {
      res.interrupted = true;  // the generation is incomplete (cancelled rollouts): drop it
      break;
    }
    const long g = generation_ + 1;
    const detail::GenerationScores sc = detail::scoreRollouts(results, ids, lambda, settings_.fitness,
                                                              deriveSeed(settings_.seed, static_cast<std::uint64_t>(g)));
    typename O::FitnessVector fitness(static_cast<Eigen::Index>(lambda));  // the optimizer minimises −fitness
    for (std::size_t k = 0; k < lambda; ++k)
      fitness[static_cast<Eigen::Index>(k)] = static_cast<typename O::Scalar>(-sc.fitness[k]);
    const bool validateNow = validating() && g % settings_.validationEvery == 0;
    std::string validationRow;
    int guardLost = -1;
    bool rolledBack = false;
    if (!tellAndValidate(evaluator, batch, fitness, g, validateNow, validationRow, guardLost, rolledBack)) {
      res.interrupted = true;
      break;
    }
    // From here on the generation is kept.
    GenerationRecord rec = keepGeneration(g, rng, thetas, sc, ids, validateNow, sw);
    rec.guardLost = guardLost;
    rec.rolledBack = rolledBack;
    writeGeneration(rec, thetas, sc.J, results, ids, validationRow);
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
  res.learnedTheta = learnedTheta();
  return res;
}

}  // namespace romrl::learn
