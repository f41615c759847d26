// Writes the seed inputs of the checkpoint fuzz targets from real files: CMA-ES states
// (corpus/cmaes_checkpoint/seed_*) and short trainer runs packed as the trainer target
// reads them (corpus/trainer_checkpoint/seed_*; see fuzz_trainer_checkpoint.cpp).
// Usage: fuzz_make_seeds <corpus root>   (e.g. tests/fuzz/corpus)
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "fuzz_common.hpp"
#include "romrl/optim/cmaes.hpp"
#include "trainer_setup.hpp"

using namespace romrl;
namespace fs = std::filesystem;

namespace {
std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void writeAll(const fs::path& p, const std::string& s) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << s;
  std::printf("wrote %s (%zu bytes)\n", p.string().c_str(), s.size());
}

template <class Es>
void run(Es& es, int generations, bool leavePending) {
  for (int g = 0; g < generations; ++g) {
    const auto& b = es.ask();
    typename Es::FitnessVector f(b.x.cols());
    for (Eigen::Index k = 0; k < b.x.cols(); ++k) f[k] = b.x.col(k).squaredNorm();
    es.tell(b, f);
  }
  if (leavePending) es.ask();
}

template <class Es>
void cmaesSeed(const fs::path& dir, const std::string& name, Es es, int generations, bool pending) {
  run(es, generations, pending);
  const fs::path p = dir / name;
  es.save(p.string());
  std::printf("wrote %s\n", p.string().c_str());
}

// A trainer run of `generations` generations, packed: the newest checkpoint, the logs, the
// one before.
void trainerSeed(const fs::path& dir, const std::string& name, long generations) {
  const std::string run = fuzz::scratchPath("seed_run");
  fs::remove_all(run);
  auto trainer = fuzz::makeTrainer(run, generations);
  trainer.resume();
  fuzz::SerialEvaluator ev;
  trainer.train(ev);
  const std::string sep = "\n--8<--\n";
  const std::string g = std::to_string(generations), g1 = std::to_string(generations - 1);
  const std::string ck = run + "/checkpoint/";
  std::string packed = readAll(ck + "state.bin") + sep + readAll(ck + "optimizer_" + g + ".bin") + sep +
                       readAll(run + "/generations.csv") + sep + readAll(run + "/rollouts.csv") + sep +
                       readAll(run + "/validation.csv");
  if (generations > 1 && fs::exists(ck + "state_" + g1 + ".bin"))
    packed += sep + readAll(ck + "state_" + g1 + ".bin") + sep + readAll(ck + "optimizer_" + g1 + ".bin");
  writeAll(dir / name, packed);
  fs::remove_all(run);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <corpus root>\n", argv[0]);
    return 2;
  }
  const fs::path root(argv[1]);
  const fs::path cm = root / "cmaes_checkpoint", tr = root / "trainer_checkpoint";
  fs::create_directories(cm);
  fs::create_directories(tr);

  optim::CmaEsOptions o;
  o.seed = 11;
  cmaesSeed(cm, "seed_dynamic_fresh.ckpt", optim::CmaEs<>(Eigen::VectorXd::Ones(2), 0.5, o), 0, false);
  cmaesSeed(cm, "seed_dynamic_gen3_pending.ckpt", optim::CmaEs<>(Eigen::VectorXd::Ones(2), 0.5, o), 3, true);
  cmaesSeed(cm, "seed_fixed2_gen2.ckpt", optim::CmaEs<2>(Eigen::Vector2d(1.0, -1.0), 0.3, o), 2, false);
  cmaesSeed(cm, "seed_float_gen2.ckpt", optim::BasicCmaEs<float>(Eigen::VectorXf::Ones(2), 0.5f, o), 2, false);
  optim::CmaEsOptions nb = o;
  nb.normalizeToBox = true;
  nb.termination.tolStagnation = 5;
  cmaesSeed(cm, "seed_box_normalized_gen4.ckpt",
            optim::CmaEs<>(Eigen::Vector3d(0.5, 0.0, -0.5), 0.2, nb, optim::Box<>::uniform(3, -1.0, 1.0)), 4, true);

  trainerSeed(tr, "seed_run_gen1", 1);
  trainerSeed(tr, "seed_run_gen3", 3);
  return 0;
}
