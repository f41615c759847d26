#pragma once
// One episode of the learning loop (Algorithm 1's inner loop) is the environment layer's
// episode driver (env/episode.hpp): reset the environment on a task, let the policy act at
// every decision, sum the scored rewards. learn:: names it and its result too.
#include "romrl/env/episode.hpp"
#include "romrl/env/episode_outcome.hpp"

namespace romrl::learn {

using ::romrl::EpisodeOutcome;
using ::romrl::EpisodeResult;
using ::romrl::runEpisode;
using ::romrl::StopFlag;
using ::romrl::terminationOf;

}  // namespace romrl::learn
