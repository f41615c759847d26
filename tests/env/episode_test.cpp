// The episode driver (env/episode.hpp) on a toy environment: the same trajectory with and
// without observers, the events each observer sees, the stop flag, no allocation in the
// loop. The Cassie walk through the same driver is in walk_test.cpp.
#include <catch2/catch.hpp>

#include <atomic>
#include <vector>

#include "romrl/env/episode.hpp"
#include "support/alloc_counter.hpp"

using namespace romrl;

namespace {

// A point that moves by the action each step; the reward is −|x − 1|; it "falls" past
// x = 5 and truncates after `limit` steps. One inner tick per step, forwarded to observers.
struct ToyEnv {
  using Task = double;  // the start position
  using Observation = double;
  using Action = double;

  int limit = 10;
  double x = 0.0;
  int n = 0;
  bool over = true;
  Task task_ = 0.0;

  const Observation& reset(const Task& t) {
    task_ = t;
    x = t;
    n = 0;
    over = false;
    return x;
  }
  template <class... Os>
  StepResult step(const Action& a, ObserverSet<Os...>& observers) {
    StepResult r;
    x += a;
    ++n;
    observers.forEach([&](auto& o) {
      if constexpr (requires { o.onTick(x); }) o.onTick(x);
    });
    r.reward = -(x > 1.0 ? x - 1.0 : 1.0 - x);
    r.scored = n > 2;
    r.terminated = x > 5.0;
    r.truncated = !r.terminated && n >= limit;
    over = r.done();
    return r;
  }
  StepResult step(const Action& a) {
    ObserverSet<> none;
    return step(a, none);
  }
  const Observation& observation() const { return x; }
  const Task& task() const { return task_; }
  bool done() const { return over; }
  double time() const { return 0.1 * n; }
};
static_assert(Environment<ToyEnv>);

// Steps by a fixed amount; remembers nothing.
struct ConstantPolicy {
  double a = 0.3;
  const double& act(const double&, const double&) { return a; }
  void reset() {}
};

// Counts every event; keeps the positions it saw (reserved: no allocation in the loop).
struct Counter {
  int resets = 0, plans = 0, steps = 0, ticks = 0, ends = 0;
  std::vector<double> xs;
  Counter() { xs.reserve(64); }
  void onReset(const ToyEnv&) { ++resets; }
  void onPlan(const ToyEnv&, const double&) { ++plans; }
  void onStep(const ToyEnv& e, const StepResult&) {
    ++steps;
    xs.push_back(e.x);
  }
  void onTick(double) { ++ticks; }
  void onEnd(const ToyEnv&, const EpisodeResult&) { ++ends; }
};

// Asks to stop once it has seen `after` plans.
struct StopAfter {
  int after = 3, seen = 0;
  void onPlan(const ToyEnv&, const double&) { ++seen; }
  bool stopRequested() const { return seen >= after; }
};

}  // namespace

TEST_CASE("episode driver: observers change nothing and see every event", "[env][episode]") {
  ToyEnv plain, observed;
  ConstantPolicy pol;
  const EpisodeResult a = runEpisode(plain, pol, 0.0);
  Counter c;
  const EpisodeResult b = runEpisode(observed, pol, 0.0, c);
  CHECK(a.outcome == EpisodeOutcome::Success);
  CHECK(a.steps == 10);
  CHECK(a.scoredSteps == 8);
  CHECK(b.outcome == a.outcome);
  CHECK(b.steps == a.steps);
  CHECK(b.scoredSteps == a.scoredSteps);
  CHECK(b.ret == a.ret);  // bit for bit
  CHECK(b.simulated == a.simulated);
  CHECK(observed.x == plain.x);
  CHECK(c.resets == 1);
  CHECK(c.plans == 10);
  CHECK(c.steps == 10);
  CHECK(c.ticks == 10);  // the environment's own event, forwarded through step(action, observers)
  CHECK(c.ends == 1);
  REQUIRE(c.xs.size() == 10);
  CHECK(c.xs.back() == plain.x);
}

TEST_CASE("episode driver: a fall ends it (Fallen), a stop request cancels it", "[env][episode]") {
  ToyEnv env;
  ConstantPolicy fast{1.0};
  Counter c;
  const EpisodeResult f = runEpisode(env, fast, 0.0, c);
  CHECK(f.outcome == EpisodeOutcome::Fallen);  // ToyEnv has no episodeOutcome(): a termination is a fall
  CHECK(f.steps == 6);
  CHECK(c.ends == 1);

  ConstantPolicy pol;
  StopAfter stop{3};
  const EpisodeResult s = runEpisode(env, pol, 0.0, stop);
  CHECK(s.outcome == EpisodeOutcome::Cancelled);
  CHECK(s.steps == 3);

  std::atomic<bool> flag{true};
  StopFlag sf{&flag};
  CHECK(runEpisode(env, pol, 0.0, sf).outcome == EpisodeOutcome::Cancelled);
  StopFlag none{};
  CHECK(runEpisode(env, pol, 0.0, none).outcome == EpisodeOutcome::Success);
}

TEST_CASE("episode driver: no heap allocation, with or without observers", "[env][episode]") {
  ToyEnv env;
  env.limit = 40;
  ConstantPolicy pol{0.01};
  Counter c;
  runEpisode(env, pol, 0.0, c);  // warm: the counter's vector is reserved already
  {
    test::AllocationScope scope;
    const EpisodeResult e = runEpisode(env, pol, 0.0);
    CHECK(e.steps == 40);
    CHECK(scope.count() == 0);
  }
  {
    c.xs.clear();
    test::AllocationScope scope;
    const EpisodeResult e = runEpisode(env, pol, 0.0, c);
    CHECK(e.steps == 40);
    CHECK(scope.count() == 0);
  }
}
