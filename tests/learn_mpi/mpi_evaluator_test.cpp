// Run as `mpiexec -n 2 test_mpi_evaluator` (ctest does). Rank 0 drives generations through
// MpiEvaluator and compares them with a local ThreadedEvaluator bit for bit; rank 1 serves.
// Both ranks go through the same sequence of evaluators (1 thread per rank, then 2).
#include <mpi.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "learn_mpi/synthetic_rollout.hpp"
#include "romrl/learn/mpi/mpi_evaluator.hpp"

#if defined(__SANITIZE_ADDRESS__)
#include <dlfcn.h>
// Under AddressSanitizer, OpenMPI's plugins stay mapped at exit (dlclose does nothing here),
// so that LeakSanitizer can name their frames: OpenMPI keeps its plugins' allocations until
// exit, and unloaded, their frames are "<unknown module>", which no suppression can tell
// from a leak of ours. Named, tests/support/lsan.supp's OpenMPI entries apply.
extern "C" int dlclose(void* handle) noexcept {
  (void)handle;
  return 0;
}
#endif

using romrl::WalkingTask;
using romrl::learn::MpiEvaluator;
using romrl::learn::MpiSession;
using romrl::learn::RolloutResult;
using romrl::learn::ThreadedEvaluator;
using namespace romrl::learn::testing;

namespace {

int failures = 0;

void check(bool ok, const std::string& what) {
  if (!ok) {
    ++failures;
    std::fprintf(stderr, "FAILED: %s\n", what.c_str());
  }
}

constexpr double kThrowOnRank1 = 0.123;  // a task comHeight that makes f throw on rank 1
constexpr double kThrowOnRank0 = 0.789;  // … and on rank 0, as a std::domain_error
constexpr double kSleep = 0.456;         // a task comHeight that makes f sleep 10 ms (a slow rollout)

double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// One generation on both evaluators; true when they agree bit for bit.
template <class E, class R>
void compareGeneration(E& eval, R& reference, int generation, const std::string& label) {
  const Eigen::MatrixXd thetas = syntheticThetas(5, 4 + generation, generation);
  const auto tasks = syntheticTasks(3 + generation, generation);
  const std::size_t jobs = static_cast<std::size_t>(thetas.cols()) * tasks.size();
  std::vector<RolloutResult> out, expected;
  std::size_t lastDone = 0;
  bool rising = true, otherThread = false;
  const auto caller = std::this_thread::get_id();
  eval.evaluate(thetas, tasks, out, [&](std::size_t done, std::size_t total) {
    rising &= done > lastDone && total == jobs;
    otherThread |= std::this_thread::get_id() != caller;
    lastDone = done;
  });
  reference.evaluate(thetas, tasks, expected);
  check(out.size() == jobs && expected.size() == jobs, label + ": result count");
  int differ = 0;
  for (std::size_t j = 0; j < std::min(out.size(), expected.size()); ++j) differ += !sameResult(out[j], expected[j]);
  check(differ == 0, label + ": " + std::to_string(differ) + " results differ from the threaded evaluator");
  check(rising && lastDone == jobs && !otherThread, label + ": progress rises to the total on the calling thread");
  const auto& perRank = eval.jobsPerRank();
  int sum = 0;
  for (int n : perRank) sum += n;
  check(sum == static_cast<int>(jobs), label + ": jobs per rank add up");
  check(perRank.size() >= 2 && perRank[1] > 0, label + ": rank 1 ran rollouts");
  std::printf("%s: %zu rollouts, rank 0 ran %d, rank 1 ran %d, %s\n", label.c_str(), jobs, perRank[0],
              perRank.size() > 1 ? perRank[1] : 0, differ == 0 ? "identical to the threaded evaluator" : "DIFFERENT");
}

}  // namespace

int main(int argc, char** argv) {
  MpiSession mpi(argc, argv);
  const int rank = mpi.rank();
  if (mpi.size() < 2) {
    std::fprintf(stderr, "test_mpi_evaluator: run it with at least 2 ranks (mpiexec -n 2 ...)\n");
    return 1;
  }
  auto f = [rank](int worker, const Eigen::VectorXd& theta, const WalkingTask& task) {
    if (rank == 1 && task.comHeight == kThrowOnRank1)
      throw std::runtime_error("synthetic failure on rank 1, worker " + std::to_string(worker));
    if (rank == 0 && task.comHeight == kThrowOnRank0) throw std::domain_error("synthetic failure on rank 0");
    if (task.comHeight == kSleep) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return syntheticRollout(theta, task);
  };

  for (int threads : {1, 2}) {
    MpiEvaluator eval(threads, f);
    if (rank != 0) {
      // Waiting for work must not burn a core: rank 0 idles for 1 s below.
      const double cpu0 = cpuSeconds();
      const auto wall0 = std::chrono::steady_clock::now();
      eval.serve();
      const double cpu = cpuSeconds() - cpu0;
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      std::printf("rank 1 (%d threads): serve() took %.2f s wall, %.3f s CPU\n", threads, wall, cpu);
      check(wall > 1.0 && cpu < 0.3 * wall, "rank 1 serve(): waiting costs little CPU");
      continue;
    }
    const std::string setup = std::to_string(eval.size()) + " ranks x " + std::to_string(threads) + " threads";
    check(eval.workers() == threads && eval.totalWorkers() == eval.size() * threads, setup + ": worker counts");
    ThreadedEvaluator reference(2, f);
    for (int generation = 0; generation < 3; ++generation)
      compareGeneration(eval, reference, generation, setup + ", generation " + std::to_string(generation));

    // f throws on rank 1: rank 0 gets a clear error after the generation, and nobody hangs.
    const Eigen::MatrixXd thetas = syntheticThetas(5, 4, 7);
    auto tasks = syntheticTasks(3, 7);
    for (auto& t : tasks) t.comHeight = kThrowOnRank1;
    std::vector<RolloutResult> out;
    std::string message;
    const auto start = std::chrono::steady_clock::now();
    try {
      eval.evaluate(thetas, tasks, out);
    } catch (const std::runtime_error& e) {
      message = e.what();
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("%s, rank 1 throws: \"%s\" after %.3f s\n", setup.c_str(), message.c_str(), seconds);
    check(message.find("failed on rank 1") != std::string::npos &&
              message.find("synthetic failure on rank 1") != std::string::npos,
          setup + ": the error names rank 1 and carries what() (got \"" + message + "\")");
    // The jobs rank 0 ran are still there.
    int filled = 0;
    for (const auto& r : out) filled += r.steps > 0;
    check(filled == eval.jobsPerRank()[0], setup + ": rank 0's results of the failed generation are kept");
    // And the next generation works again.
    compareGeneration(eval, reference, 1, setup + ", after the failure");

    // f throws on rank 0: its own exception comes back unchanged.
    for (auto& t : tasks) t.comHeight = kThrowOnRank0;
    bool domainError = false;
    try {
      eval.evaluate(thetas, tasks, out);
    } catch (const std::domain_error& e) {
      domainError = std::string(e.what()) == "synthetic failure on rank 0";
    } catch (...) {
    }
    check(domainError, setup + ": an exception thrown on rank 0 is rethrown as it was");

    // Slow rollouts (10 ms) are shared about evenly between the ranks.
    for (auto& t : tasks) t.comHeight = kSleep;
    Eigen::MatrixXd many = syntheticThetas(5, 10, 3);  // 40 rollouts
    tasks.push_back(tasks.front());
    eval.evaluate(many, tasks, out);
    std::vector<RolloutResult> expected;
    reference.evaluate(many, tasks, expected);
    int differ = 0;
    for (std::size_t j = 0; j < out.size(); ++j) differ += !sameResult(out[j], expected[j]);
    std::printf("%s, 40 slow rollouts: rank 0 ran %d, rank 1 ran %d\n", setup.c_str(), eval.jobsPerRank()[0],
                eval.jobsPerRank()[1]);
    check(differ == 0 && out.size() == 40, setup + ": slow rollouts identical to the threaded evaluator");
    check(eval.jobsPerRank()[1] >= 8, setup + ": rank 1 takes a fair share of slow rollouts (ideal 20)");

    std::this_thread::sleep_for(std::chrono::seconds(1));  // rank 1 idles in serve()
    eval.shutdown();
  }
  // A task type of another environment (not a walk): it travels as its bytes (TaskWire's
  // default), and rank 1 computes with what rank 0 sent.
  {
    struct CountTask {
      std::int32_t repeat;
      double scale;
    };
    auto g = [](int, const Eigen::VectorXd& theta, const CountTask& t) {
      // viable and cost travel too: −1 (not judged), 0 and 1 by task; a cost of its own.
      return RolloutResult{t.scale * t.repeat * theta.sum(), romrl::EpisodeOutcome::Success, t.repeat, 0.0, 0.0,
                           t.repeat % 3 - 1, 1000.0 + t.repeat};
    };
    MpiEvaluator other(1, g);
    static_assert(std::is_same_v<decltype(other)::Task, CountTask>);
    if (rank != 0) {
      other.serve();
    } else {
      std::vector<CountTask> tasks;
      for (int i = 0; i < 6; ++i) tasks.push_back({i + 1, 0.5 * i});
      const Eigen::MatrixXd th = syntheticThetas(3, 4, 5);
      std::vector<RolloutResult> out;
      other.evaluate(th, tasks, out);
      ThreadedEvaluator local(1, g);  // the same rollouts in this process
      std::vector<RolloutResult> expected;
      local.evaluate(th, tasks, expected);
      int wrong = 0;
      for (int k = 0; k < 4; ++k)
        for (int i = 0; i < 6; ++i) {
          const std::size_t j = static_cast<std::size_t>(k * 6 + i);
          wrong += out[j].ret != expected[j].ret || out[j].steps != i + 1 || out[j].viable != (i + 1) % 3 - 1 ||
                   out[j].cost != 1001.0 + i;
        }
      check(out.size() == 24 && wrong == 0, "a non-walking task type: every rollout got its task");
      check(other.jobsPerRank().size() >= 2 && other.jobsPerRank()[1] > 0, "a non-walking task type: rank 1 ran rollouts");
      other.shutdown();
    }
  }
  if (rank == 0 && failures == 0) std::printf("all MPI evaluator checks passed\n");
  if (rank == 0 && failures > 0) std::printf("%d MPI evaluator checks FAILED\n", failures);
  return failures == 0 ? 0 : 1;
}
