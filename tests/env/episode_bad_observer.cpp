// Must not compile: an observer whose onStep does not fit the event. The test
// episode_rejects_a_malformed_observer (CMakeLists.txt) expects the driver's message.
#include "romrl/env/episode.hpp"

namespace {
struct Env {
  using Task = int;
  using Observation = int;
  using Action = int;
  int o = 0;
  const int& reset(const int&) { return o; }
  romrl::StepResult step(const int&) { return {}; }
  const int& observation() const { return o; }
  const int& task() const { return o; }
  bool done() const { return true; }
  double time() const { return 0.0; }
};
struct Pol {
  int a = 0;
  const int& act(const int&, const int&) { return a; }
  void reset() {}
};
struct BadObserver {
  void onStep(int) {}  // should be onStep(const Env&, const StepResult&)
};
}  // namespace

int main() {
  Env env;
  Pol pol;
  BadObserver bad;
  romrl::runEpisode(env, pol, 0, bad);
}
