#pragma once
// The driver: minimises or maximises f with an ask/tell optimizer, evaluating each
// generation's candidates in parallel on a WorkerPool, with callbacks found by detection
// (ensmallen style). Random draws happen only in ask()/resample() on the calling thread and
// every value lands in the slot of its candidate, so a seed gives the same run for any
// number of threads.
//
// f is called as f(x) or f(x, worker) with x a const Vector& (a per-worker copy of the
// candidate, so f may keep references only during the call) and worker < pool.size(), which
// lets f use per-thread workspace. It must be safe to call concurrently for different workers.
//
// Failed evaluations: a candidate whose f is NaN is resampled within its generation (as
// Optuna re-runs failed trials), at most options().maxResamplesPerCandidate times; a value
// still NaN after that is ranked worst by tell(). +inf and -inf are ordinary values
// (worst and best finite-or-not numbers); they are never resampled.
#include <cmath>
#include <concepts>
#include <cstdint>
#include <cstdio>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "romrl/core/worker_pool.hpp"
#include "romrl/optim/cmaes.hpp"

namespace romrl::optim {

// What the driver hands to onGeneration/onCheckpoint after each tell(). Fitness values are
// in the user's sense (maximised values when maximize() runs).
template <typename Scalar>
struct GenerationReport {
  std::uint64_t generation = 0;   // generations completed, this one included
  std::uint64_t evaluations = 0;  // evaluations so far, resamples included
  Scalar best = 0;                // best of this generation
  Scalar median = 0;              // median of this generation
  Scalar bestEver = 0;
  Scalar sigma = 0;
  Scalar axisRatio = 0;           // sqrt of the condition number of C
  Scalar minStd = 0, maxStd = 0;  // sigma * sqrt(min / max C_ii)
  int resampled = 0;              // NaN evaluations replaced by resampling in this generation
  int failed = 0;                 // values still NaN when told (ranked worst)
};

template <typename Vector, typename Scalar>
struct OptimizationResult {
  Vector x;                       // best candidate evaluated (user coordinates)
  Scalar f = 0;                   // its value, in the user's sense
  bool found = false;             // false when no finite value was ever seen
  std::uint64_t evaluations = 0, generations = 0;
  StopFlags stop;
  std::string stopNames() const { return stop.toString(); }
};

// --- callback detection ----------------------------------------------------------------
// A callback is any object with one or more of these members (all optional):
//   void onBegin(const Opt&)
//   void onGeneration(const Opt&, const GenerationReport<S>&)   or   bool ...   (true = stop now)
//   void onCheckpoint(const Opt&, const GenerationReport<S>&)   (the state is consistent: save here)
//   void onEnd(const Opt&, const OptimizationResult<V, S>&)
namespace detail {
template <class C, class O>
concept HasOnBegin = requires(C& c, const O& o) { c.onBegin(o); };
template <class C, class O, class R>
concept HasOnGeneration = requires(C& c, const O& o, const R& r) { c.onGeneration(o, r); };
template <class C, class O, class R>
concept HasOnCheckpoint = requires(C& c, const O& o, const R& r) { c.onCheckpoint(o, r); };
template <class C, class O, class Res>
concept HasOnEnd = requires(C& c, const O& o, const Res& r) { c.onEnd(o, r); };

template <class C, class O, class R, class Res>
constexpr bool isCallback = HasOnBegin<C, O> || HasOnGeneration<C, O, R> || HasOnCheckpoint<C, O, R> || HasOnEnd<C, O, Res>;

template <class F, class V>
concept EvaluatesWithWorker = requires(F& f, const V& x, std::size_t w) {
  { f(x, w) } -> std::convertible_to<double>;
};
template <class F, class V>
concept Evaluates = requires(F& f, const V& x) {
  { f(x) } -> std::convertible_to<double>;
};
}  // namespace detail

// --- callbacks shipped with the library -----------------------------------------------

// One line per generation: generation, evaluations, best, median, sigma, axis ratio.
struct PrintProgress {
  std::FILE* out = stdout;
  std::uint64_t every = 1;
  template <class O, class S>
  void onGeneration(const O&, const GenerationReport<S>& r) const {
    if (every == 0 || r.generation % every != 0) return;
    std::fprintf(out, "gen %6llu  evals %8llu  best % .6e  median % .6e  best-ever % .6e  sigma %.3e  axis-ratio %.3e\n",
                 static_cast<unsigned long long>(r.generation), static_cast<unsigned long long>(r.evaluations),
                 static_cast<double>(r.best), static_cast<double>(r.median), static_cast<double>(r.bestEver),
                 static_cast<double>(r.sigma), static_cast<double>(r.axisRatio));
    std::fflush(out);
  }
  template <class O, class R>
  void onEnd(const O&, const R& result) const {
    std::fprintf(out, "stop: %s after %llu evaluations, best f = %.10e\n", result.stopNames().c_str(),
                 static_cast<unsigned long long>(result.evaluations), static_cast<double>(result.f));
  }
};

// Saves the whole optimizer state every `every` generations, atomically (a run killed while
// saving keeps the previous file). Resume with Opt::fromFile(path) and minimize() again.
struct Checkpoint {
  std::string path;
  std::uint64_t every = 1;
  template <class O, class S>
  void onCheckpoint(const O& opt, const GenerationReport<S>& r) const {
    if (every != 0 && r.generation % every == 0) opt.save(path);
  }
};

// Early stop from any predicate over the report: StopWhen{[](const auto& r) { return r.best < 1; }}.
template <class Pred>
struct StopWhen {
  Pred pred;
  template <class O, class S>
  bool onGeneration(const O&, const GenerationReport<S>& r) { return static_cast<bool>(pred(r)); }
};
template <class Pred>
StopWhen(Pred) -> StopWhen<Pred>;

// --- the driver ------------------------------------------------------------------------

namespace detail {

// The report of the generation just told, in the caller's sense (minimise or maximise).
template <class Opt>
GenerationReport<typename Opt::Scalar> generationReport(const Opt& opt, typename Opt::Scalar sense, int resampled,
                                                       int failed) {
  GenerationReport<typename Opt::Scalar> r;
  r.generation = opt.generation();
  r.evaluations = opt.evaluations();
  r.best = sense * opt.lastBestFitness();
  r.median = sense * opt.lastMedianFitness();
  r.bestEver = sense * opt.bestFitness();
  r.sigma = opt.sigma();
  r.axisRatio = opt.axisRatio();
  r.minStd = opt.minStd();
  r.maxStd = opt.maxStd();
  r.resampled = resampled;
  r.failed = failed;
  return r;
}

// Every callback's onGeneration, then every onCheckpoint (before a stop is applied, so a run
// stopped early, or killed, resumes from a state not marked as stopped); true if one asked
// to stop.
template <class Opt, class Report, class... Callbacks>
bool notifyGeneration(const Opt& opt, const Report& r, Callbacks&... callbacks) {
  bool stopRequested = false;
  (
      [&] {
        if constexpr (HasOnGeneration<Callbacks, Opt, Report>) {
          using Ret = decltype(callbacks.onGeneration(opt, r));
          if constexpr (std::is_convertible_v<Ret, bool>) {
            if (callbacks.onGeneration(opt, r)) stopRequested = true;
          } else {
            callbacks.onGeneration(opt, r);
          }
        }
      }(),
      ...);
  (
      [&] {
        if constexpr (HasOnCheckpoint<Callbacks, Opt, Report>) callbacks.onCheckpoint(opt, r);
      }(),
      ...);
  return stopRequested;
}

template <class Opt>
OptimizationResult<typename Opt::Vector, typename Opt::Scalar> optimizationResult(const Opt& opt,
                                                                                 typename Opt::Scalar sense) {
  OptimizationResult<typename Opt::Vector, typename Opt::Scalar> result;
  result.found = opt.hasBest();
  result.x = opt.bestX();
  result.f = sense * opt.bestFitness();
  result.evaluations = opt.evaluations();
  result.generations = opt.generation();
  result.stop = opt.stopFlags();
  return result;
}

template <class Opt, class F, class... Callbacks>
auto drive(Opt& opt, F&& f, typename Opt::Scalar sense, WorkerPool& pool, Callbacks&... callbacks) {
  using Scalar = typename Opt::Scalar;
  using Vector = typename Opt::Vector;
  using Report = GenerationReport<Scalar>;
  using Result = OptimizationResult<Vector, Scalar>;
  static_assert(EvaluatesWithWorker<F, Vector> || Evaluates<F, Vector>,
                "romrl::optim::minimize: f must be callable as f(const Vector&) or f(const Vector&, std::size_t worker) "
                "and return a value convertible to the scalar");
  static_assert((isCallback<Callbacks, Opt, Report, Result> && ...),
                "romrl::optim::minimize: every callback needs at least one of onBegin(opt), onGeneration(opt, report), "
                "onCheckpoint(opt, report) or onEnd(opt, result)");

  const int n = opt.dimension(), lambda = opt.populationSize();
  std::vector<Vector> scratch(pool.size(), Vector::Zero(n));
  typename Opt::FitnessVector fitness(lambda);
  std::vector<int> retry;
  retry.reserve(static_cast<std::size_t>(lambda));

  auto evaluate = [&](const auto& batch, int k, std::size_t worker) {
    Vector& x = scratch[worker];
    x = batch.x.col(k);
    Scalar v;
    if constexpr (EvaluatesWithWorker<F, Vector>)
      v = static_cast<Scalar>(f(std::as_const(x), worker));
    else
      v = static_cast<Scalar>(f(std::as_const(x)));
    fitness[k] = sense * v;
  };

  (
      [&] {
        if constexpr (HasOnBegin<Callbacks, Opt>) callbacks.onBegin(std::as_const(opt));
      }(),
      ...);

  while (!opt.done()) {
    const auto& batch = opt.ask();
    pool.parallelFor(static_cast<std::size_t>(lambda),
                     [&](std::size_t k, std::size_t w) { evaluate(batch, static_cast<int>(k), w); });
    int resampled = 0;
    for (int round = 0; round < opt.options().maxResamplesPerCandidate; ++round) {
      retry.clear();
      for (int k = 0; k < lambda; ++k)
        if (std::isnan(fitness[k])) retry.push_back(k);
      if (retry.empty()) break;
      for (int k : retry) opt.resample(k);  // draws on this thread, in index order
      resampled += static_cast<int>(retry.size());
      pool.parallelFor(retry.size(), [&](std::size_t j, std::size_t w) { evaluate(batch, retry[j], w); });
    }
    int failed = 0;
    for (int k = 0; k < lambda; ++k) failed += std::isnan(fitness[k]) ? 1 : 0;
    opt.tell(batch, fitness);
    const Report r = generationReport(opt, sense, resampled, failed);
    if (notifyGeneration(std::as_const(opt), r, callbacks...)) opt.requestStop(StopReason::Callback);
  }

  const Result result = optimizationResult(opt, sense);
  (
      [&] {
        if constexpr (HasOnEnd<Callbacks, Opt, Result>) callbacks.onEnd(std::as_const(opt), std::as_const(result));
      }(),
      ...);
  return result;
}

}  // namespace detail

// Runs opt until one of its stop criteria fires (or a callback stops it) and returns the
// best candidate. opt may be fresh, resumed from a checkpoint, or in the middle of a run;
// a pending (asked, not told) batch is an error.
template <Optimizer Opt, class F, class... Callbacks>
auto minimize(Opt& opt, F&& f, WorkerPool& pool, Callbacks&&... callbacks) {
  return detail::drive(opt, std::forward<F>(f), typename Opt::Scalar(1), pool, callbacks...);
}

// As minimize, for the largest f. The optimizer minimises -f internally, so its own records
// (bestFitness(), fTarget) are in minimised units; the report and the result are not.
template <Optimizer Opt, class F, class... Callbacks>
auto maximize(Opt& opt, F&& f, WorkerPool& pool, Callbacks&&... callbacks) {
  return detail::drive(opt, std::forward<F>(f), typename Opt::Scalar(-1), pool, callbacks...);
}

}  // namespace romrl::optim
