// The learning loop with real rollouts (springed Cassie, NLopt planner, OSC), shortened:
// 0.5 s warm-up + 10 scored steps per episode, small populations, 2 generations.
#include <catch2/catch.hpp>

#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <limits>
#include <sstream>
#include <thread>

#include "romrl/env.hpp"
#include "romrl/eval/periodic.hpp"
#include "romrl/learn/rollout_evaluator.hpp"
#include "romrl/learn/rollout_workers.hpp"
#include "romrl/learn/trainer.hpp"
#include "romrl/optim.hpp"
#include "romrl/rom.hpp"
#include "support/cassie_models.hpp"

using namespace romrl;
namespace fs = std::filesystem;

namespace {

using romrl::testing::springed;
using romrl::testing::fixedSpring;

using Env = CassieWalkingEnv<>;
using Pol = RomPolicy<LipMonomial2>;
using Rom = ReducedOrderModel<LipMonomial2>;

WalkOptions shortEpisode() {
  WalkOptions o;
  o.warmup = 0.5;
  o.duration = 0.5 + 10 * o.plannerPeriod;
  return o;
}

learn::RolloutWorkers<Env, Pol> makeWorkers(int n, WalkOptions o = shortEpisode()) {
  return learn::RolloutWorkers<Env, Pol>(
      n, [o] { return std::make_unique<Env>(springed(), fixedSpring(), o); },
      [o] { return std::make_unique<Pol>(walkingPlannerOptions(o.controller)); });
}

std::string readFile(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// generations.csv without its columns that are not a function of the seed (the last four:
// seconds, rss_mb, peak_rss_mb, commit).
std::string withoutSeconds(const std::string& csv) {
  std::stringstream in(csv), out;
  std::string line;
  while (std::getline(in, line)) {
    std::size_t cut = line.size();
    for (int k = 0; k < 4 && cut != std::string::npos; ++k) cut = line.rfind(',', cut - 1);
    out << line.substr(0, cut) << '\n';
  }
  return out.str();
}

struct RunSpec {
  std::string dir;
  int workers = 1;
  long generations = 2;
  int population = 6;
};

learn::Trainer<optim::CmaEs<>, Env, Pol> makeTrainer(const RunSpec& s) {
  optim::CmaEsOptions eo;
  eo.populationSize = s.population;
  eo.seed = 7;
  eo.termination = optim::TerminationOptions::none();
  optim::CmaEs<> es(Rom::lipTheta(), 1e-3, eo, optim::Box<>::uniform(Rom::kParameters, -2.0, 2.0));
  learn::TrainerSettings<WalkingTask> ts;
  ts.outDir = s.dir;
  ts.generations = s.generations;
  ts.seed = 7;
  ts.taskTemplate.comHeight = 0.8;
  // The learned estimate on two fixed tasks every other generation (validation.csv).
  ts.validationEvery = 2;
  ts.validationTasks = {{0.1, 0.0, 0.0}, {0.2, 0.45, 0.0}};  // stride, turning, incline
  return learn::Trainer<optim::CmaEs<>, Env, Pol>(std::move(es), learn::Curriculum(learn::TaskGrid{}, {}), ts);
}

void runTraining(const RunSpec& s) {
  auto trainer = makeTrainer(s);
  trainer.resume();
  auto workers = makeWorkers(s.workers);
  learn::ThreadedEvaluator evaluator(s.workers, std::ref(workers));
  trainer.train(evaluator);
}

std::string tempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("romrl_train_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  return p.string();
}

void requireSameRun(const std::string& a, const std::string& b, long generations) {
  CHECK(readFile(a + "/rollouts.csv") == readFile(b + "/rollouts.csv"));
  CHECK(withoutSeconds(readFile(a + "/generations.csv")) == withoutSeconds(readFile(b + "/generations.csv")));
  CHECK(readFile(a + "/validation.csv") == readFile(b + "/validation.csv"));
  for (long g = 1; g <= generations; ++g) {
    for (const std::string kind : {"gen_", "mean_"}) {
      const std::string f = "/theta/" + kind + std::to_string(g) + ".csv";
      INFO(f);
      CHECK(!readFile(a + f).empty());
      CHECK(readFile(a + f) == readFile(b + f));
    }
  }
  CHECK(readFile(a + "/theta/best.csv") == readFile(b + "/theta/best.csv"));
  CHECK(readFile(a + "/theta/mean.csv") == readFile(b + "/theta/mean.csv"));
}

// Copies a run folder file by file, in a random order with random pauses, while the run
// may still be writing it: the kind of copy a `git add` or `cp -r` of a live folder makes.
void copyLive(const std::string& from, const std::string& to, Rng& rng) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(from, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec))
    if (it->is_regular_file(ec)) files.push_back(it->path());
  for (std::size_t i = files.size(); i > 1; --i) std::swap(files[i - 1], files[rng.below(i)]);
  for (const fs::path& f : files) {
    const fs::path dst = fs::path(to) / fs::relative(f, from, ec);
    fs::create_directories(dst.parent_path(), ec);
    fs::copy_file(f, dst, fs::copy_options::overwrite_existing, ec);  // gone meanwhile: left out
    std::this_thread::sleep_for(std::chrono::milliseconds(rng.below(120)));
  }
}

// Resumes a folder and trains it to `generations`; "" or the error's message.
std::string resumeAndTrain(const std::string& dir, long generations) {
  try {
    runTraining({dir, 1, generations, 6});
    return {};
  } catch (const std::exception& e) {
    return e.what();
  }
}

}  // namespace

TEST_CASE("RolloutWorkers with a GaitJudge: each rollout carries the verdict eval gives the same walk",
          "[train][gait]") {
  // A training episode (1 s warm-up, 100 scored steps: 6 s) of the LIP on stride 0.2 m, flat.
  WalkOptions o;
  o.warmup = 1.0;
  o.duration = 1.0 + 100 * o.plannerPeriod;
  WalkingTask task;
  task.strideLength = 0.2;
  ViabilityCriteria c;
  c.settleTime = 2.0;
  learn::RolloutWorkers<Env, Pol, GaitJudge> judged(
      1, [o] { return std::make_unique<Env>(springed(), fixedSpring(), o); },
      [o] { return std::make_unique<Pol>(walkingPlannerOptions(o.controller)); }, GaitJudge(c));
  const learn::RolloutResult r = judged(0, Rom::lipTheta(), task);
  RomPlanner<LipMonomial2> planner(Rom{}, walkingPlannerOptions(o.controller));
  WalkingLoop<RomPlanner<LipMonomial2>> loop(springed(), fixedSpring(), planner, o);
  const CellVerdict v = eval::judgeRollout(loop.run(task, Rom::lipTheta()), task, c);
  CHECK(r.outcome == EpisodeOutcome::Success);
  CHECK(v.viable());
  CHECK(r.viable == 1);
  CHECK(r.cost == v.gait.cost);  // the periodic stretch's H, as eval measures it
  CHECK(r.cost > 0.0);
  CHECK(judged.environment(0).task().strideLength == 0.2);
  // Windows after 5.5 s leave too few steps: the same walk is not judged viable.
  ViabilityCriteria late = c;
  late.settleTime = 5.5;
  learn::RolloutWorkers<Env, Pol, GaitJudge> strict(
      1, [o] { return std::make_unique<Env>(springed(), fixedSpring(), o); },
      [o] { return std::make_unique<Pol>(walkingPlannerOptions(o.controller)); }, GaitJudge(late));
  const learn::RolloutResult s = strict(0, Rom::lipTheta(), task);
  CHECK(s.ret == r.ret);  // the judge only watches
  CHECK(s.viable == 0);
  CHECK(std::isnan(s.cost));
  // Without a judge nothing is judged.
  auto plain = makeWorkers(1, o);
  const learn::RolloutResult p = plain(0, Rom::lipTheta(), task);
  CHECK(p.ret == r.ret);
  CHECK(p.viable == -1);
  CHECK(std::isnan(p.cost));
}

TEST_CASE("reward: the reference's form against hand-computed values", "[train]") {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(10);
  // Perfect tracking and no torque: 1 + 0.5.
  CHECK(walkingReward(zero, 0.25, 0.8, 0.1, 0.4, 0.8).total == Approx(1.5).epsilon(1e-15));
  // ‖u‖² = 8000 → e^-1; Δv = 0.1 → e^-0.1; Δz = 0.01 → e^-0.1.
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(10, std::sqrt(800.0));
  const RewardTerms r = walkingReward(u, 0.35, 0.81, 0.1, 0.4, 0.8);
  CHECK(r.torque == Approx(std::exp(-1.0)).epsilon(1e-14));
  CHECK(r.velocity == Approx(std::exp(-0.1)).epsilon(1e-14));
  CHECK(r.height == Approx(std::exp(-0.1)).epsilon(1e-14));
  CHECK(r.total == Approx(std::exp(-1.0) + 0.5 * std::exp(-0.1)).epsilon(1e-14));
  // The desired velocity uses the stride clamped to 0.5 m per step.
  CHECK(walkingReward(zero, 0.5 / 0.4, 0.8, 0.9, 0.4, 0.8).velocity == Approx(1.0));
  // A non-finite state earns nothing.
  CHECK(walkingReward(zero, std::numeric_limits<double>::quiet_NaN(), 0.8, 0.1, 0.4, 0.8).total == 0.0);
}

TEST_CASE("concepts: the walking environment and its policies", "[train]") {
  STATIC_REQUIRE(Environment<Env>);
  STATIC_REQUIRE(ParametricPolicy<Pol, Env>);
  STATIC_REQUIRE(Policy<HeuristicLipPolicy<>, Env>);
  STATIC_REQUIRE_FALSE(ParametricPolicy<HeuristicLipPolicy<>, Env>);
  STATIC_REQUIRE_FALSE(Environment<int>);
  STATIC_REQUIRE_FALSE(Policy<Env, Env>);
}

TEST_CASE("environment: a scored episode, the observation and a policy that is not a planner", "[train][sim]") {
  Env env(springed(), fixedSpring(), shortEpisode());
  WalkingTask task;
  task.strideLength = 0.1;
  task.comHeight = 0.8;
  SECTION("RomPolicy with θ0") {
    Pol pol(walkingPlannerOptions());
    const learn::EpisodeResult e = learn::runEpisode(env, pol, task);
    CHECK(e.outcome == learn::EpisodeOutcome::Success);
    CHECK(e.steps == 20);
    CHECK(e.scoredSteps == 10);
    CHECK(e.ret > 5.0);   // each step's reward ∈ [0, 1.5]
    CHECK(e.ret <= 15.0);
    CHECK(e.simulated == Approx(1.0));
    const WalkingObservation& o = env.observation();
    CHECK(o.q.size() == Cassie::kNq);
    CHECK(o.v.size() == Cassie::kNv);
    CHECK(o.u.size() == Cassie::kNu);
    CHECK(o.vector().size() == Cassie::kNq + Cassie::kNv + Cassie::kNu + 4);
    CHECK(o.desiredVelocity == Approx(0.1 / 0.4));
    CHECK(o.u.cwiseAbs().maxCoeff() > 1.0);  // the robot is held up by its motors
  }
  SECTION("HeuristicLipPolicy plugs into the same episode") {
    HeuristicLipPolicy<> pol;
    const learn::EpisodeResult e = learn::runEpisode(env, pol, task);
    CHECK(e.steps >= 1);
    CHECK(std::isfinite(e.ret));
    CHECK(e.outcome != learn::EpisodeOutcome::Diverged);
  }
  SECTION("an invalid task ends the episode at reset with a message") {
    WalkingTask bad = task;
    bad.groundIncline = 0.9;
    env.reset(bad);
    CHECK(env.done());
    CHECK(env.outcome() == Outcome::Diverged);
    CHECK(env.message().find("incline") != std::string::npos);
  }
  SECTION("every grid incline is accepted (±0.6 rad)") {
    WalkingTask steep = task;
    steep.groundIncline = -0.6;
    env.reset(steep);
    CHECK_FALSE(env.done());
  }
}

TEST_CASE("one driver: a training rollout and a walk of the same θ and task are the same episode", "[train][sim][episode]") {
  // What train --replay-generation shows is what trained: WalkingLoop (walk, evaluate,
  // replay) and RolloutWorkers (training) both run runEpisode on CassieWalkingEnv.
  auto workers = makeWorkers(1);
  WalkingTask task;
  task.strideLength = 0.15;
  task.turningRate = 0.2;
  task.comHeight = 0.8;
  Eigen::VectorXd theta = Rom::lipTheta();
  theta.tail(10).array() += 0.01;
  const learn::RolloutResult trained = workers(0, theta, task);
  REQUIRE(trained.outcome == EpisodeOutcome::Success);

  struct Return {
    double ret = 0.0;
    int scored = 0;
    void onStep(const Env&, const StepResult& r) {
      if (!r.scored) return;
      ret += r.reward;
      ++scored;
    }
  } walked;
  RomPlanner<LipMonomial2> planner(Rom{}, walkingPlannerOptions(shortEpisode().controller));
  WalkingLoop<RomPlanner<LipMonomial2>> loop(springed(), fixedSpring(), planner, shortEpisode());
  const WalkResult w = loop.run(task, theta, nullptr, walked);
  REQUIRE(w.walked());
  CHECK(walked.ret == trained.ret);  // bit for bit
  CHECK(walked.scored == trained.steps);
  CHECK(w.time == trained.simulated);
}

TEST_CASE("rollout evaluators: as many threads as the rollout function has workers, one stop flag", "[train]") {
  auto workers = makeWorkers(2);
  CHECK_THROWS_AS(learn::ThreadedEvaluator(3, std::ref(workers)), std::invalid_argument);  // worker 2 has no environment
  learn::ThreadedEvaluator fewer(1, std::ref(workers));
  CHECK(fewer.workers() == 1);
  learn::ThreadedEvaluator matched(std::ref(workers));
  CHECK(matched.workers() == workers.size());
  // The stop flag set on the evaluator reaches the rollouts: a set flag cancels them.
  std::atomic<bool> stop{true};
  matched.setStopFlag(&stop);
  CHECK(matched.stopFlag() == &stop);
  WalkingTask task;
  task.comHeight = 0.8;
  std::vector<learn::RolloutResult> out;
  const Eigen::MatrixXd thetas = Rom::lipTheta();
  matched.evaluate(thetas, std::vector<WalkingTask>{task, task}, out);
  REQUIRE(out.size() == 2);
  for (const learn::RolloutResult& r : out) CHECK(r.outcome == EpisodeOutcome::Cancelled);
}

TEST_CASE("rollouts: 1000 random, NaN, infinite, huge and box-edge θ end in a defined outcome", "[train][sim]") {
  WalkOptions o;
  o.warmup = 0.0;
  o.duration = 1.5;  // long enough for a bad plan to topple the robot
  auto workers = makeWorkers(2, o);
  learn::ThreadedEvaluator evaluator(2, std::ref(workers));
  Rng rng(11);
  const int n = Rom::kParameters;
  constexpr int kCount = 1000;
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd th(n, kCount);
  for (int k = 0; k < kCount; ++k) {
    Eigen::VectorXd t = Rom::lipTheta();
    // σ from 1e-3 to 10 around the LIP, log-uniformly.
    const double sigma = std::pow(10.0, rng.uniform(-3.0, 1.0));
    switch (k % 8) {
      case 0: for (int i = 0; i < n; ++i) t[i] = rng.uniform(-2.0, 2.0); break;
      case 1: t[static_cast<int>(rng.below(n))] = nan; break;
      case 2: for (int i = 0; i < n; ++i) t[i] = rng.uniform() < 0.5 ? 1e6 : -1e6; break;
      case 3: t[static_cast<int>(rng.below(n))] = rng.uniform() < 0.5 ? inf : -inf; break;
      case 4: for (int i = 0; i < n; ++i) t[i] = rng.uniform() < 0.5 ? 2.0 : -2.0; break;  // the box's corners
      case 5: t[static_cast<int>(rng.below(n))] = rng.uniform() < 0.5 ? 2.0 : -2.0; break;  // one entry on an edge
      case 6: t.setConstant(rng.uniform() < 0.5 ? nan : inf); break;
      default: t += sigma * Eigen::VectorXd::NullaryExpr(n, [&] { return rng.normal(); });
    }
    th.col(k) = t;
  }
  std::vector<WalkingTask> tasks(1);
  tasks[0].strideLength = 0.2;
  tasks[0].comHeight = 0.8;
  std::vector<learn::RolloutResult> res(kCount);
  const auto t0 = std::chrono::steady_clock::now();
  evaluator.evaluate(th, tasks, res);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  int counts[3] = {0, 0, 0};
  for (const auto& r : res) {
    CHECK(std::isfinite(r.ret));
    const int code = static_cast<int>(r.outcome);
    CHECK(code >= 0);
    CHECK(code <= 2);
    CHECK(r.simulated <= 1.5 + 1e-9);
    if (code >= 0 && code <= 2) ++counts[code];
  }
  CHECK(secs < 900.0);  // bounded: no rollout can stall (a generous ceiling, not a speed target)
  INFO("success " << counts[0] << ", fallen " << counts[1] << ", diverged " << counts[2] << " in " << secs << " s");
  CHECK(counts[0] + counts[1] + counts[2] == kCount);
  CHECK(counts[0] > 0);
  CHECK(counts[1] > 0);  // falls are seen and end the episode
}

TEST_CASE("training: the same seed gives the same run for 1 and 2 workers", "[train][sim]") {
  const std::string a = tempDir("w1"), b = tempDir("w2");
  runTraining({a, 1, 2, 6});
  runTraining({b, 2, 2, 6});
  requireSameRun(a, b, 2);
  // All candidates of a generation saw the same tasks, N_γ = max(3, ⌊0.1·4⌋) = 3 of them.
  std::ifstream in(a + "/rollouts.csv");
  std::string line;
  std::getline(in, line);
  std::map<std::pair<int, int>, std::vector<int>> tasksOf;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string g, k, t;
    std::getline(s, g, ',');
    std::getline(s, k, ',');
    std::getline(s, t, ',');
    tasksOf[{std::stoi(g), std::stoi(k)}].push_back(std::stoi(t));
  }
  REQUIRE(tasksOf.size() == 12);
  for (const auto& [key, ids] : tasksOf) {
    CHECK(ids.size() == 3);
    CHECK(ids == tasksOf[{key.first, 0}]);
  }
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST_CASE("training: a run killed with SIGKILL and resumed equals an uninterrupted run", "[train][sim]") {
  const std::string ref = tempDir("ref");
  runTraining({ref, 1, 3, 6});
  Rng rng(2024);
  for (int attempt = 0; attempt < 2; ++attempt) {
    const std::string dir = tempDir("killed" + std::to_string(attempt));
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      runTraining({dir, 1, 3, 6});
      ::_exit(0);
    }
    // Somewhere in the first two generations (a generation is a few seconds here).
    const double delay = rng.uniform(0.5, 6.0);
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    INFO("killed after " << delay << " s");
    runTraining({dir, 1, 3, 6});  // resume (or start, if it died before its first checkpoint)
    requireSameRun(ref, dir, 3);
    fs::remove_all(dir);
  }
  fs::remove_all(ref);
}

TEST_CASE("training: copies of a live run folder taken at random moments resume to the same run", "[train][sim]") {
  const std::string ref = tempDir("copyref");
  runTraining({ref, 1, 3, 6});
  const std::string live = tempDir("live");
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    runTraining({live, 1, 3, 6});
    ::_exit(0);
  }
  Rng rng(77);
  std::vector<std::string> copies;
  for (int k = 0; k < 4; ++k) {
    std::this_thread::sleep_for(std::chrono::duration<double>(rng.uniform(0.3, 2.5)));
    copies.push_back(tempDir("copy" + std::to_string(k)));
    copyLive(live, copies.back(), rng);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  REQUIRE(WIFEXITED(status));
  for (const std::string& c : copies) {
    INFO("copy " << c);
    const std::string why = resumeAndTrain(c, 3);
    INFO(why);
    REQUIRE(why.empty());
    requireSameRun(ref, c, 3);
    fs::remove_all(c);
  }
  fs::remove_all(live);
  fs::remove_all(ref);
}

TEST_CASE("training: truncated logs and flipped checkpoint bytes resume identically or are refused", "[train][sim]") {
  const std::string ref = tempDir("damref");
  runTraining({ref, 1, 3, 6});
  Rng rng(5);
  int resumed = 0, refused = 0;
  for (int k = 0; k < 6; ++k) {
    const std::string d = tempDir("dam" + std::to_string(k));
    fs::copy(ref, d, fs::copy_options::recursive);
    fs::remove(d + "/.lock");
    const char* log = k % 3 == 0 ? "/generations.csv" : k % 3 == 1 ? "/rollouts.csv" : "/validation.csv";
    const auto size = fs::file_size(d + log);
    fs::resize_file(d + log, rng.below(size + 1));
    if (k % 2 == 0) {  // and a flipped byte in the newest checkpoint
      std::fstream f(d + "/checkpoint/state.bin", std::ios::in | std::ios::out | std::ios::binary);
      const auto n = static_cast<std::streamoff>(fs::file_size(d + "/checkpoint/state.bin"));
      const std::streamoff at = static_cast<std::streamoff>(rng.below(static_cast<std::uint64_t>(n)));
      f.seekg(at);
      char c = 0;
      f.get(c);
      f.seekp(at);
      f.put(static_cast<char>(c ^ 0x5a));
    }
    const std::string why = resumeAndTrain(d, 3);
    INFO(log << ": " << why);
    if (why.empty()) {
      requireSameRun(ref, d, 3);
      ++resumed;
    } else {
      CHECK(why.find("no usable checkpoint") != std::string::npos);  // says what is wrong
      CHECK(why.find("shorter") != std::string::npos);
      ++refused;
    }
    fs::remove_all(d);
  }
  INFO("resumed " << resumed << ", refused " << refused);
  CHECK(resumed + refused == 6);
  fs::remove_all(ref);
}

TEST_CASE("training: check() reads a folder as resume() would and changes nothing", "[train][sim]") {
  const std::string dir = tempDir("check");
  runTraining({dir, 1, 2, 6});
  auto busy = makeTrainer({dir, 1, 3, 6});
  busy.resume();  // holds the lock: check() does not need it
  {
    std::ofstream f(dir + "/generations.csv", std::ios::app);
    f << "3,partial";  // a generation being written
  }
  const std::string before = readFile(dir + "/generations.csv");
  auto t = makeTrainer({dir, 1, 3, 6});
  REQUIRE(t.check());
  CHECK(t.generation() == 2);
  CHECK(readFile(dir + "/generations.csv") == before);
  fs::remove_all(dir);
  auto none = makeTrainer({tempDir("check_none"), 1, 1, 6});
  CHECK_FALSE(none.check());
}

TEST_CASE("training: one process at a time writes a run folder", "[train]") {
  const std::string dir = tempDir("locked");
  auto first = makeTrainer({dir, 1, 1, 6});
  first.resume();
  auto second = makeTrainer({dir, 1, 1, 6});
  CHECK_THROWS_AS(second.resume(), learn::RunLockedError);
  CHECK_THROWS_WITH(second.resume(), Catch::Contains("PID " + std::to_string(::getpid())));
  fs::remove_all(dir);
}

TEST_CASE("training: logs of several generations without a checkpoint are refused, never overwritten", "[train]") {
  const std::string dir = tempDir("nockpt");
  fs::create_directories(dir);
  {
    std::ofstream f(dir + "/generations.csv");
    f << "generation,best_return\n1,70\n2,71\n3,72\n";
  }
  auto trainer = makeTrainer({dir, 1, 1, 6});
  CHECK_THROWS_WITH(trainer.resume(), Catch::Contains("no checkpoint"));
  CHECK(readFile(dir + "/generations.csv").find("3,72") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("training: a write that fails (a full disk) keeps the last checkpoint and says why", "[train][sim]") {
  const std::string ref = tempDir("fullref");
  runTraining({ref, 1, 3, 6});
  const std::string dir = tempDir("full");
  runTraining({dir, 1, 2, 6});
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    // The file-size limit stands in for a full disk: the next append to rollouts.csv fails.
    std::signal(SIGXFSZ, SIG_IGN);
    rlimit lim{};
    lim.rlim_cur = lim.rlim_max = static_cast<rlim_t>(fs::file_size(dir + "/rollouts.csv") + 64);
    ::setrlimit(RLIMIT_FSIZE, &lim);
    const std::string why = resumeAndTrain(dir, 3);
    ::_exit(why.find("cannot write") != std::string::npos ? 7 : 1);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 7);  // the write failed with a message naming the file
  const std::string why = resumeAndTrain(dir, 3);
  INFO(why);
  REQUIRE(why.empty());
  requireSameRun(ref, dir, 3);
  fs::remove_all(dir);
  fs::remove_all(ref);
}

TEST_CASE("training: a damaged checkpoint is a clear error, not a crash", "[train]") {
  const std::string dir = tempDir("bad");
  fs::create_directories(dir + "/checkpoint");
  {
    std::ofstream f(dir + "/checkpoint/state.bin");
    f << "not a checkpoint";
  }
  auto trainer = makeTrainer({dir, 1, 1, 6});
  CHECK_THROWS_WITH(trainer.resume(), Catch::Contains("not a romrl trainer checkpoint"));
  CHECK_THROWS_WITH(trainer.resume(), Catch::Contains("no usable checkpoint"));
  fs::remove_all(dir);
}
