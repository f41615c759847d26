// Checkpoints: a resumed run continues bit-identically; bad files give clear errors.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "optim/functions.hpp"
#include "romrl/optim.hpp"

using namespace romrl::optim;
using romrl::test::Fn;
using romrl::test::TestFunction;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

fs::path tempPath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "romrl_optim_checkpoint_test";
  fs::create_directories(dir);
  return dir / name;
}

std::vector<char> readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void writeAll(const fs::path& p, const std::vector<char>& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

template <class Es>
void step(Es& es, const TestFunction& f, int generations) {
  Eigen::VectorXd fit(es.populationSize());
  for (int g = 0; g < generations; ++g) {
    const auto& b = es.ask();
    for (int k = 0; k < b.x.cols(); ++k) fit[k] = f(b.x.col(k));
    es.tell(b, fit);
  }
}

template <class A, class B>
void requireSameState(const A& a, const B& b) {
  REQUIRE(a.generation() == b.generation());
  REQUIRE(a.evaluations() == b.evaluations());
  REQUIRE(a.internalMean() == b.internalMean());
  REQUIRE(a.sigma() == b.sigma());
  REQUIRE(a.covariance() == b.covariance());
  REQUIRE(a.eigenvectors() == b.eigenvectors());
  REQUIRE(a.evolutionPath() == b.evolutionPath());
  REQUIRE(a.sigmaPath() == b.sigmaPath());
  REQUIRE(a.bestFitness() == b.bestFitness());
  REQUIRE(a.bestX() == b.bestX());
  REQUIRE(a.rng() == b.rng());
  REQUIRE(a.stopFlags() == b.stopFlags());
}

}  // namespace

TEST_CASE("save, load and continue is bit-identical to the uninterrupted run", "[optim][checkpoint]") {
  const TestFunction f(Fn::Rosenbrock, 12);
  const auto path = tempPath("resume.ckpt").string();
  Box<> box = Box<>::uniform(12, -3.0, 3.0);
  CmaEsOptions o;
  o.seed = 11;
  o.normalizeToBox = true;
  CmaEs<> reference(Eigen::VectorXd::Zero(12), 0.2, o, box);
  CmaEs<> interrupted = reference;
  step(reference, f, 80);
  step(interrupted, f, 80);
  interrupted.save(path);
  auto resumed = CmaEs<>::fromFile(path);
  requireSameState(resumed, reference);
  REQUIRE(resumed.box().has_value());
  REQUIRE(resumed.options().normalizeToBox);
  step(reference, f, 150);
  step(resumed, f, 150);
  requireSameState(resumed, reference);

  // Saved between ask() and tell(): the pending batch is part of the state.
  const auto& pendingBatch = reference.ask();
  reference.save(path);
  CmaEs<> other(Eigen::VectorXd::Zero(3), 1.0);
  other.load(path);  // the Optimizer-concept form: replaces the whole state
  REQUIRE(other.pending());
  REQUIRE(other.dimension() == 12);
  REQUIRE(other.currentBatch().x == pendingBatch.x);
  REQUIRE(other.currentBatch().generation == pendingBatch.generation);
  Eigen::VectorXd fit(reference.populationSize());
  for (int k = 0; k < fit.size(); ++k) fit[k] = f(pendingBatch.x.col(k));
  reference.tell(pendingBatch, fit);
  other.tell(other.currentBatch(), fit);
  requireSameState(other, reference);
  step(reference, f, 20);
  step(other, f, 20);
  requireSameState(other, reference);

  // A file of a Dynamic-size optimizer loads into the matching fixed size.
  reference.save(path);
  const auto fixed = CmaEs<12>::fromFile(path);
  REQUIRE(fixed.internalMean() == Eigen::Matrix<double, 12, 1>(reference.internalMean()));
  REQUIRE(fixed.covariance() == Eigen::Matrix<double, 12, 12>(reference.covariance()));
  REQUIRE(fixed.rng() == reference.rng());
}

TEST_CASE("the driver's Checkpoint callback resumes a stopped run identically", "[optim][checkpoint]") {
  const TestFunction f(Fn::Ellipsoid, 8);
  const auto path = tempPath("driver.ckpt").string();
  romrl::WorkerPool pool(2);
  CmaEsOptions o;
  o.seed = 21;
  o.termination.maxIter = 120;
  CmaEs<> full(Eigen::VectorXd::Ones(8), 1.0, o);
  const auto fullResult = minimize(full, f, pool);
  REQUIRE(fullResult.stop.only(StopReason::MaxIter));

  // "Killed" after generation 50: the checkpoint of generation 50 is on disk.
  CmaEs<> first(Eigen::VectorXd::Ones(8), 1.0, o);
  minimize(first, f, pool, Checkpoint{path, 10},
           StopWhen{[](const GenerationReport<double>& r) { return r.generation == 50; }});
  auto resumed = CmaEs<>::fromFile(path);
  REQUIRE(resumed.generation() == 50);
  REQUIRE(!resumed.done());
  const auto resumedResult = minimize(resumed, f, pool);
  requireSameState(resumed, full);
  REQUIRE(resumedResult.x == fullResult.x);
  REQUIRE(resumedResult.f == fullResult.f);
}

TEST_CASE("corrupt, truncated, foreign and incompatible files give clear errors", "[optim][checkpoint]") {
  const TestFunction f(Fn::Sphere, 5);
  const auto good = tempPath("good.ckpt");
  const auto bad = tempPath("bad.ckpt");
  CmaEs<> es(Eigen::VectorXd::Ones(5), 1.0);
  step(es, f, 10);
  es.save(good.string());
  const auto bytes = readAll(good);
  REQUIRE(bytes.size() > 100);
  REQUIRE(CmaEs<>::fromFile(good.string()).generation() == 10);

  auto loadBad = [&] { return CmaEs<>::fromFile(bad.string()); };
  REQUIRE_THROWS_WITH(CmaEs<>::fromFile(tempPath("missing.ckpt").string()), Contains("cannot open"));

  auto flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;
  writeAll(bad, flipped);
  REQUIRE_THROWS_WITH(loadBad(), Contains("corrupt (checksum mismatch)"));

  writeAll(bad, std::vector<char>(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(bytes.size() - 40)));
  REQUIRE_THROWS_WITH(loadBad(), Contains("truncated"));
  writeAll(bad, std::vector<char>(bytes.begin(), bytes.begin() + 20));
  REQUIRE_THROWS_WITH(loadBad(), Contains("truncated header"));

  const std::string text = "# some other program's file\n1 2 3\n";
  writeAll(bad, std::vector<char>(text.begin(), text.end()));
  REQUIRE_THROWS_WITH(loadBad(), Contains("not a romrl CMA-ES checkpoint"));
  writeAll(bad, {});
  REQUIRE_THROWS_WITH(loadBad(), Contains("not a romrl CMA-ES checkpoint"));

  auto versioned = bytes;
  versioned[8] = 99;  // formatVersion follows the 8-byte magic
  writeAll(bad, versioned);
  REQUIRE_THROWS_WITH(loadBad(), Contains("format version 99 is not supported"));

  auto extra = bytes;
  extra.push_back('x');
  writeAll(bad, extra);
  REQUIRE_THROWS_WITH(loadBad(), Contains("trailing bytes"));

  REQUIRE_THROWS_WITH(CmaEs<4>::fromFile(good.string()), Contains("dimension 5 does not match"));
  REQUIRE_THROWS_WITH(BasicCmaEs<float>::fromFile(good.string()), Contains("8-byte scalar"));
  REQUIRE_THROWS_AS(loadBad(), CheckpointError);
}

TEST_CASE("a failed save leaves the previous checkpoint intact", "[optim][checkpoint]") {
  const TestFunction f(Fn::Sphere, 5);
  const auto path = tempPath("atomic.ckpt");
  CmaEs<> es(Eigen::VectorXd::Ones(5), 1.0);
  step(es, f, 5);
  es.save(path.string());
  const auto before = readAll(path);
  // The temporary file cannot be created (a folder has its name): saving fails cleanly.
  fs::create_directories(path.string() + ".tmp");
  step(es, f, 5);
  REQUIRE_THROWS_AS(es.save(path.string()), CheckpointError);
  REQUIRE(readAll(path) == before);
  REQUIRE(CmaEs<>::fromFile(path.string()).generation() == 5);
  fs::remove_all(path.string() + ".tmp");
  es.save(path.string());
  REQUIRE(CmaEs<>::fromFile(path.string()).generation() == 10);
  REQUIRE(!fs::exists(path.string() + ".tmp"));
}
