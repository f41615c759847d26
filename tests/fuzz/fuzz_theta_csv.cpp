// Fuzz target: the θ CSV reader (romrl/rom/theta_io.hpp, readThetaCsv).
// Promises checked: a status and a message for every input, never a throw; Ok means at
// least one value, all finite, and a file written back by writeThetaCsv reads back to the
// same numbers; a Malformed message names the line.
#include <cmath>
#include <cstdint>
#include <string>

#include "fuzz_common.hpp"
#include "romrl/rom/theta_io.hpp"

using namespace romrl;

namespace {
const std::string& inputPath() {
  static const std::string p = fuzz::scratchPath("theta.csv");
  static fuzz::ScratchCleanup cleanup{p};
  return p;
}
const std::string& backPath() {
  static const std::string p = fuzz::scratchPath("theta_back.csv");
  static fuzz::ScratchCleanup cleanup{p};
  return p;
}

void checkResult(const ThetaFile& t, const std::string& path) {
  fuzz::require(t.ok() == (t.status == ThetaFileStatus::Ok), "ok() is the Ok status");
  if (!t.ok()) {
    fuzz::require(!t.message.empty(), "an error has a message");
    if (t.status == ThetaFileStatus::Malformed) fuzz::require(t.message.find(path + ":") == 0, "Malformed names the line");
    return;
  }
  fuzz::require(t.values.size() > 0, "Ok holds values");
  fuzz::require(t.values.allFinite(), "Ok values are finite");
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = inputPath();
  fuzz::writeBytes(path, data, size);
  const ThetaFile any = readThetaCsv(path);
  checkResult(any, path);
  fuzz::note(any.ok() ? std::to_string(any.values.size()) + " values" : any.message);
  const ThetaFile sized = readThetaCsv(path, {90, 27});
  checkResult(sized, path);
  fuzz::require(!sized.ok() || (sized.values.size() == 90 || sized.values.size() == 27), "the counts asked for");
  fuzz::require(!sized.ok() || any.ok(), "a count filter only rejects more");
  if (any.ok()) {
    fuzz::require(writeThetaCsv(backPath(), any.values), "writeThetaCsv writes the scratch file");
    const ThetaFile back = readThetaCsv(backPath());
    fuzz::require(back.ok() && back.values.size() == any.values.size(), "a written θ reads back");
    for (Eigen::Index i = 0; i < any.values.size(); ++i)
      fuzz::require(back.values[i] == any.values[i], "a written θ reads back to the same numbers");
  }
  return 0;
}
