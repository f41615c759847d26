// Fuzz target: the CMA-ES checkpoint (romrl/optim/cmaes_impl.hpp fromFile/load, and the
// file format of romrl/optim/checkpoint.hpp: readFile and Reader).
//
// Each input is a checkpoint file. It is loaded as it is (the header checks: magic,
// version, scalar size, lengths, checksum) and, when it has a whole header, once more with
// the header's payload length and checksum set to fit its payload, so mutations reach the
// payload's reader and the state's validation instead of stopping at the checksum. It is
// loaded as CmaEs<> (double, any dimension), CmaEs<2> (fixed dimension) and
// BasicCmaEs<float>.
// Promises checked: every bad file is a CheckpointError (nothing else is thrown); a state
// that loads runs one more generation (ask, tell) and saves to a file that loads again.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "romrl/optim/cmaes.hpp"

using namespace romrl::optim;
namespace fuzz = romrl::fuzz;

namespace {
const std::string& scratch(int i) {
  static const std::string p[3] = {fuzz::scratchPath("cmaes.ckpt"), fuzz::scratchPath("cmaes_fixed.ckpt"),
                                   fuzz::scratchPath("cmaes_back.ckpt")};
  static fuzz::ScratchCleanup c0{p[0]}, c1{p[1]}, c2{p[2]}, c3{p[2] + ".tmp"};
  return p[i];
}

template <class Es>
void tryLoad(const std::string& path) {
  try {
    Es es = Es::fromFile(path);
    // A loaded state is a working optimizer: one generation on the sphere, then save/load.
    if (!es.pending()) es.ask();
    const auto& batch = es.currentBatch();
    typename Es::FitnessVector f(batch.x.cols());
    for (Eigen::Index k = 0; k < batch.x.cols(); ++k) f[k] = batch.x.col(k).squaredNorm();
    es.tell(batch, f);
    es.save(scratch(2));
    const Es back = Es::fromFile(scratch(2));
    fuzz::require(back.generation() == es.generation() && back.dimension() == es.dimension(),
                  "a saved state loads back");
    fuzz::note("loaded generation " + std::to_string(es.generation()) + ", dimension " + std::to_string(es.dimension()));
  } catch (const CheckpointError& e) {
    fuzz::note(e.what());  // the promised outcome for a bad file
  }
}

void loadAll(const std::string& path) {
  tryLoad<CmaEs<>>(path);
  tryLoad<CmaEs<2>>(path);
  tryLoad<BasicCmaEs<float>>(path);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::writeBytes(scratch(0), data, size);
  loadAll(scratch(0));
  checkpoint::Header h{};
  if (size >= sizeof h) {
    std::vector<char> bytes(reinterpret_cast<const char*>(data), reinterpret_cast<const char*>(data) + size);
    std::memcpy(&h, bytes.data(), sizeof h);
    const char* payload = bytes.data() + sizeof h;
    const std::size_t n = size - sizeof h;
    const std::uint64_t sum = checkpoint::fnv1a(payload, n);
    if (h.payloadBytes != n || h.checksum != sum) {
      h.payloadBytes = n;
      h.checksum = sum;
      std::memcpy(bytes.data(), &h, sizeof h);
      fuzz::writeBytes(scratch(1), reinterpret_cast<const std::uint8_t*>(bytes.data()), size);
      loadAll(scratch(1));
    }
  }
  return 0;
}
