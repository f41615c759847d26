// Fuzz target: a training run's config.json (romrl/learn/train_config_json.hpp,
// parseTrainConfig), what `train --config` and `train --resume` read.
// Promises checked: never a throw; an error has a message; an accepted config passes
// checkTrainConfig, and written back by trainConfigJson it reads back to the same JSON.
#include <cstdint>
#include <string>

#include "fuzz_common.hpp"
#include "romrl/learn/train_config_json.hpp"

using namespace romrl;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const learn::TrainConfigParse p = learn::parseTrainConfig(text);
  if (!p.ok()) {
    fuzz::require(!p.error.empty(), "an error has a message");
    return 0;
  }
  fuzz::require(learn::checkTrainConfig(p.config).empty(), "an accepted config passes its checks");
  const std::string back = learn::trainConfigJson(p.config);
  const learn::TrainConfigParse q = learn::parseTrainConfig(back);
  fuzz::require(q.ok(), "a written config reads back");
  fuzz::require(learn::trainConfigJson(q.config) == back, "and gives the same JSON");
  return 0;
}
