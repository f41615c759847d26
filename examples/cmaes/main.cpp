// cmaes_example: minimises a classic test function with romrl's CMA-ES, printing one line
// per generation. Defaults (10-D ellipsoid, condition 1e6, x0 = 1, sigma0 = 1) finish in
// well under a second.
//
//   cmaes_example [--function sphere|elli|rosen|cigar|tablet|diffpow|rastrigin] [--dim N]
//                 [--seed S] [--threads T] [--sigma0 s] [--lambda L] [--ftarget f]
//                 [--maxfevals N] [--box LO,HI] [--normalize] [--ipop] [--every K]
//                 [--checkpoint FILE] [--resume]
//
// With --checkpoint the whole state is saved (atomically) every generation; --resume
// continues from that file bit-identically, as if the run had never stopped.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "common/cli.hpp"
#include "romrl/optim.hpp"

namespace {

struct Args {
  std::string function = "elli";
  int dim = 10;
  std::uint64_t seed = 1;
  std::size_t threads = 1;
  double sigma0 = 1.0;
  int lambda = 0;
  double ftarget = 1e-8;
  long long maxfevals = 0;
  std::optional<std::pair<double, double>> box;
  bool normalize = false, ipop = false, resume = false;
  std::uint64_t every = 1;
  std::string checkpoint;
};

// Returns −1 to go on, else the exit code.
int parse(int argc, char** argv, Args& a) {
  CLI::App app{"Minimises a classic test function with romrl's CMA-ES, one line per generation.\n"
               "Exit status: 0 reached --ftarget, 1 stopped before it, 2 bad arguments or checkpoint.",
               "cmaes_example"};
  romrl::examples::useDefaults(app);
  app.add_option("--function", a.function, "test function")
      ->check(CLI::IsMember({"sphere", "elli", "rosen", "cigar", "tablet", "diffpow", "rastrigin"}));
  app.add_option("--dim", a.dim, "dimension n")->check(romrl::examples::integer(1, 100000));
  app.add_option("--seed", a.seed, "random seed")->check(romrl::examples::nonNegative<std::uint64_t>());
  app.add_option("--threads", a.threads, "threads evaluating each generation's candidates (0 = all cores)")
      ->check(romrl::examples::integer(0, 1024));
  app.add_option("--sigma0", a.sigma0, "initial step size (relative to the box with --normalize)")
      ->check(romrl::examples::above(0.0, 1e6));
  app.add_option("--lambda", a.lambda, "population size (0 = 4 + floor(3 ln n))")->check(romrl::examples::integer(0, 1000000));
  app.add_option("--ftarget", a.ftarget, "stop when f <= this")->check(romrl::examples::range(-1e30, 1e30));
  app.add_option("--maxfevals", a.maxfevals, "evaluation budget (0 = none)")->check(romrl::examples::nonNegative<long long>());
  std::vector<double> box;
  app.add_option("--box", box, "lower and upper bound of every coordinate (default: unbounded)")
      ->type_name("LO,HI")
      ->delimiter(',')
      ->expected(2)
      ->check(romrl::examples::range(-1e30, 1e30))
      ->default_str("unbounded");
  app.add_flag("--normalize", a.normalize, "run in the box mapped to [0,1]^n, as Optuna does (needs --box)");
  app.add_flag("--ipop", a.ipop, "IPOP restarts with growing population");
  app.add_option("--every", a.every, "print every K-th generation (0 = none)")
      ->type_name("K")
      ->check(romrl::examples::nonNegative<std::uint64_t>());
  auto* ckpt = app.add_option("--checkpoint", a.checkpoint, "save the whole state here (atomically) every generation")
                   ->type_name("FILE");
  app.add_flag("--resume", a.resume, "continue bit-identically from --checkpoint FILE if it exists")->needs(ckpt);
  if (const int rc = romrl::examples::parse(app, argc, argv); rc >= 0) return rc;
  if (!box.empty()) {
    if (!(box[0] < box[1])) return romrl::examples::usageError(app, "--box: LO must be below HI");
    a.box = std::pair{box[0], box[1]};
  }
  if (a.normalize && !a.box) return romrl::examples::usageError(app, "--normalize needs --box LO,HI");
  return -1;
}

// The test functions of Hansen & Ostermeier; all have their minimum 0.
double evaluate(const std::string& name, const Eigen::VectorXd& x) {
  const auto n = x.size();
  double s = 0;
  if (name == "sphere") return x.squaredNorm();
  if (name == "elli") {
    for (Eigen::Index i = 0; i < n; ++i) s += std::pow(1e6, n > 1 ? double(i) / double(n - 1) : 0.0) * x[i] * x[i];
    return s;
  }
  if (name == "rosen") {
    for (Eigen::Index i = 0; i + 1 < n; ++i) s += 100 * std::pow(x[i] * x[i] - x[i + 1], 2) + std::pow(x[i] - 1, 2);
    return s;
  }
  if (name == "cigar") return x[0] * x[0] + 1e6 * x.tail(n - 1).squaredNorm();
  if (name == "tablet") return 1e6 * x[0] * x[0] + x.tail(n - 1).squaredNorm();
  if (name == "diffpow") {
    for (Eigen::Index i = 0; i < n; ++i) s += std::pow(std::abs(x[i]), 2.0 + 10.0 * (n > 1 ? double(i) / double(n - 1) : 0.0));
    return s;
  }
  if (name == "rastrigin") {
    for (Eigen::Index i = 0; i < n; ++i) s += x[i] * x[i] - 10 * std::cos(2 * std::numbers::pi * x[i]);
    return 10.0 * double(n) + s;
  }
  throw std::invalid_argument("unknown function " + name);
}

}  // namespace

int run(const Args& args);

int main(int argc, char** argv) {
  Args args;
  if (const int rc = parse(argc, argv, args); rc >= 0) return rc;
  try {
    return run(args);
  } catch (const std::exception& e) {  // e.g. CheckpointError for a bad --resume file
    std::fprintf(stderr, "cmaes_example: %s\n", e.what());
    return 2;
  }
}

int run(const Args& args) {
  using romrl::optim::CmaEs;
  namespace ro = romrl::optim;

  // [docs-example-begin]
  ro::CmaEsOptions options;
  options.seed = args.seed;
  options.populationSize = args.lambda;  // 0: 4 + floor(3 ln n)
  options.termination.fTarget = args.ftarget;
  options.termination.maxFevals = args.maxfevals;
  options.normalizeToBox = args.normalize;  // sigma0 relative to the box, as Optuna does
  std::optional<ro::Box<>> box;
  if (args.box) box = ro::Box<>::uniform(args.dim, args.box->first, args.box->second);

  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(args.dim, args.function == "rosen" ? 0.0 : 1.0);
  auto f = [&](const Eigen::VectorXd& x) { return evaluate(args.function, x); };
  romrl::WorkerPool pool(args.threads);  // evaluates each generation's candidates in parallel

  if (args.ipop) {
    const auto result = ro::minimizeWithRestarts(x0, args.sigma0, options, box, ro::RestartOptions{}, f, pool,
                                                 ro::PrintProgress{stdout, args.every});
    std::printf("IPOP: %zu runs, %llu evaluations, best f = %.6e\n", result.runs.size(),
                static_cast<unsigned long long>(result.evaluations), result.f);
    return result.f <= args.ftarget ? 0 : 1;
  }

  CmaEs<> es = args.resume && std::filesystem::exists(args.checkpoint)
                   ? CmaEs<>::fromFile(args.checkpoint)  // throws CheckpointError with the reason
                   : CmaEs<>(x0, args.sigma0, options, box);
  const auto progress = ro::PrintProgress{stdout, args.every};
  const auto result = args.checkpoint.empty() ? ro::minimize(es, f, pool, progress)
                                              : ro::minimize(es, f, pool, progress, ro::Checkpoint{args.checkpoint, 1});
  // [docs-example-end]
  std::printf("x[0..%d] =", std::min(args.dim, 5) - 1);
  for (int i = 0; i < std::min(args.dim, 5); ++i) std::printf(" % .6f", result.x[i]);
  std::printf("\n");
  return result.stop.has(ro::StopReason::FTarget) ? 0 : 1;
}
