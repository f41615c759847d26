#pragma once
// TrainConfig as JSON (nlohmann-json): to_json/from_json, and parseTrainConfig, which reads
// a config.json's text and checks it. Missing keys take their defaults, so a config written
// by an older build reads, except the learner's (fitness, optimizer): a config without them
// was written before they existed, by a run of the paper's learner, and reads as that run
// (TrainConfig::kFitnessBefore03, kOptimizerBefore03), whatever today's default. A wrong
// type, a null (what an older build wrote for NaN) or a value out of range is refused with
// one line.
#include <nlohmann/json.hpp>

#include <string>

#include "romrl/learn/train_config.hpp"

namespace romrl::learn {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(TrainConfig, rom, generations, seed, episodeSteps, warmup, sigma0,
                                                sigmaNormalized, population, bound, comHeight, density, minTasks,
                                                growEvery, theta0, validateEvery, validationTasks, fitness, maxRollouts, optimizer,
                                                guardEvery, guardShrink)

struct TrainConfigParse {
  TrainConfig config;
  std::string error;  // "" when config is valid
  bool ok() const noexcept { return error.empty(); }
};

// Keys the text leaves out take TrainConfig{}'s values.
inline TrainConfigParse parseTrainConfig(const std::string& text) {
  TrainConfigParse r;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    if (!j.is_object()) {
      r.error = "not a JSON object";
      return r;
    }
    // nlohmann converts -3 to a huge unsigned and 1.5 to 1: integers must be written as such.
    for (const char* k : {"generations", "maxRollouts", "episodeSteps", "population", "minTasks", "growEvery", "validateEvery",
                          "guardEvery"})
      if (j.contains(k) && !j[k].is_number_integer()) {
        r.error = std::string(k) + " must be an integer, not " + j[k].dump();
        return r;
      }
    if (j.contains("seed") && !j["seed"].is_number_unsigned()) {
      r.error = "seed must be an integer >= 0, not " + j["seed"].dump();
      return r;
    }
    for (const char* k : {"generations", "episodeSteps", "population", "minTasks", "growEvery", "validateEvery"})
      if (j.contains(k) && (j[k].get<long long>() < -2147483647LL || j[k].get<long long>() > 2147483647LL)) {
        r.error = std::string(k) + " = " + j[k].dump() + " is out of range";
        return r;
      }
    from_json(j, r.config);
    if (!j.contains("fitness")) r.config.fitness = TrainConfig::kFitnessBefore03;
    if (!j.contains("optimizer")) r.config.optimizer = TrainConfig::kOptimizerBefore03;
  } catch (const nlohmann::json::exception& e) {
    r.error = e.what();
    return r;
  }
  r.error = checkTrainConfig(r.config);
  return r;
}

inline std::string trainConfigJson(const TrainConfig& c) { return nlohmann::json(c).dump(2) + '\n'; }

}  // namespace romrl::learn
