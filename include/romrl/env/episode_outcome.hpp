#pragma once
// How an episode of an Environment ended. It belongs to the environment layer: an
// environment says how its episodes end (episodeOutcome()), and the learning layer above
// counts and logs them without knowing the simulator behind it.
namespace romrl {

// The numbers are the rollouts.csv codes and the MPI wire's.
enum class EpisodeOutcome : int {
  Success = 0,    // reached its time limit (the paper's truncated)
  Fallen = 1,     // the robot fell (pelvis below 0.2 m over a toe)
  Diverged = 2,   // the simulation failed or the setup was refused
  Cancelled = 3,  // stopped from outside (a signal) before its end
};
inline constexpr int kEpisodeOutcomeCount = 4;

inline const char* toString(EpisodeOutcome o) {
  switch (o) {
    case EpisodeOutcome::Success: return "success";
    case EpisodeOutcome::Fallen: return "fallen";
    case EpisodeOutcome::Diverged: return "diverged";
    case EpisodeOutcome::Cancelled: return "cancelled";
  }
  return "?";
}

}  // namespace romrl
