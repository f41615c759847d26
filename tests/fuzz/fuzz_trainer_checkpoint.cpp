// Fuzz target: the trainer's checkpoint, through the public Trainer::resume()
// (romrl/learn/trainer_impl.hpp), on a scratch run folder.
//
// An input is a run folder packed as sections separated by the line "--8<--":
//   0 checkpoint/state.bin           1 checkpoint/optimizer_<g0>.bin
//   2 generations.csv                3 rollouts.csv               4 validation.csv
//   5 checkpoint/state_<g5>.bin      6 checkpoint/optimizer_<g5>.bin
// (<gN> = the generation recorded in section N's state payload; an empty section, or one
// past the last separator, is an absent file). The folder is resumed as it is and, when a
// state or optimizer file has a whole header that does not fit its payload, once more with
// the payload lengths and checksums set to fit, so mutations reach the readers behind the
// checksum. make_seeds.cpp packs real run folders in this form.
// Promises checked: resume() either continues a run (returns true) or refuses with a
// std::runtime_error (CheckpointError included) that says why; nothing else escapes; a
// resumed run is consistent (the optimizer of the trainer's dimension, an active task; a
// generation and a rollout count not negative: known issues, see knownIssue()).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_common.hpp"
#include "trainer_setup.hpp"

using namespace romrl;
namespace fs = std::filesystem;

namespace {
constexpr std::string_view kSeparator = "\n--8<--\n";
constexpr std::size_t kHeader = sizeof(optim::checkpoint::Header);

const std::string& folder() {
  static const std::string p = fuzz::scratchPath("trainer_run");
  static fuzz::ScratchCleanup cleanup{p};
  return p;
}

std::vector<std::string> split(std::string_view in) {
  std::vector<std::string> out;
  while (true) {
    const std::size_t k = in.find(kSeparator);
    out.emplace_back(in.substr(0, k));
    if (k == std::string_view::npos) break;
    in.remove_prefix(k + kSeparator.size());
  }
  return out;
}

// The generation a state file's payload starts with (0 when it is too short to say).
std::int64_t generationOf(const std::string& state) {
  std::int64_t g = 0;
  if (state.size() >= kHeader + sizeof g) std::memcpy(&g, state.data() + kHeader, sizeof g);
  return g;
}

// Sets a checkpoint file's payload length and checksum to fit its payload; true if it changed.
bool fitHeader(std::string& file) {
  if (file.size() < kHeader) return false;
  optim::checkpoint::Header h{};
  std::memcpy(&h, file.data(), kHeader);
  const std::size_t n = file.size() - kHeader;
  const std::uint64_t sum = optim::checkpoint::fnv1a(file.data() + kHeader, n);
  if (h.payloadBytes == n && h.checksum == sum) return false;
  h.payloadBytes = n;
  h.checksum = sum;
  std::memcpy(file.data(), &h, kHeader);
  return true;
}

void writeFolder(const std::vector<std::string>& s) {
  const std::string& d = folder();
  std::error_code ec;
  fs::remove_all(d, ec);
  fs::create_directories(d + "/checkpoint");
  auto put = [&](std::size_t i, const std::string& rel) {
    if (i < s.size() && !s[i].empty())
      fuzz::writeBytes(d + "/" + rel, reinterpret_cast<const std::uint8_t*>(s[i].data()), s[i].size());
  };
  put(0, "checkpoint/state.bin");
  if (s.size() > 1) put(1, "checkpoint/optimizer_" + std::to_string(generationOf(s[0])) + ".bin");
  put(2, "generations.csv");
  put(3, "rollouts.csv");
  put(4, "validation.csv");
  if (s.size() > 5) {
    const std::int64_t g = generationOf(s[5]);
    // resume() only looks at state_<digits>.bin, under 18 digits.
    const std::string name = g >= 0 && g < 100000000000000000LL ? std::to_string(g) : "0";
    put(5, "checkpoint/state_" + name + ".bin");
    if (s.size() > 6) put(6, "checkpoint/optimizer_" + name + ".bin");
  }
}

// Promises resume() does not keep yet (README.md, "Not fixed here"; the inputs are in
// known/trainer_checkpoint/): said once per process and fuzzing goes on, or, with
// ROMRL_FUZZ_STRICT=1 in the environment, a broken invariant like any other.
void knownIssue(bool ok, const char* what) {
  static const bool strict = std::getenv("ROMRL_FUZZ_STRICT") != nullptr;
  static std::set<std::string> said;
  if (strict) fuzz::require(ok, what);
  else if (!ok && said.insert(what).second) std::fprintf(stderr, "fuzz: known trainer issue, not kept: %s\n", what);
}

void resumeFolder() {
  auto trainer = fuzz::makeTrainer(folder(), 1000);
  bool resumed = false;
  try {
    resumed = trainer.resume();
  } catch (const learn::RunLockedError&) {
    fuzz::require(false, "the scratch folder is never locked");
  } catch (const std::runtime_error& e) {
    fuzz::require(std::strlen(e.what()) > 0, "a refusal says why");
    fuzz::note(std::string("refused: ") + e.what());
    return;
  }
  fuzz::note(resumed ? "resumed at generation " + std::to_string(trainer.generation()) : "a new run");
  if (!resumed) return;
  knownIssue(trainer.generation() >= 0, "a resumed run has a generation >= 0");
  knownIssue(trainer.rollouts() >= 0, "a resumed run has a rollout count >= 0");
  fuzz::require(trainer.optimizer().dimension() == fuzz::kTrainerDimension, "the optimizer has the run's dimension");
  fuzz::require(trainer.curriculum().activeCount() > 0, "a resumed curriculum has an active task");
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> sections = split(std::string_view(reinterpret_cast<const char*>(data), size));
  writeFolder(sections);
  resumeFolder();
  bool changed = false;
  for (std::size_t i : {0u, 1u, 5u, 6u})
    if (i < sections.size()) changed = fitHeader(sections[i]) || changed;
  if (changed) {
    writeFolder(sections);
    resumeFolder();
  }
  return 0;
}
