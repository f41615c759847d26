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
#include <optional>
#include <string>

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

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "cmaes_example: %s\n"
               "usage: cmaes_example [--function sphere|elli|rosen|cigar|tablet|diffpow|rastrigin] [--dim N]\n"
               "       [--seed S] [--threads T] [--sigma0 s] [--lambda L] [--ftarget f] [--maxfevals N]\n"
               "       [--box LO,HI] [--normalize] [--ipop] [--every K] [--checkpoint FILE] [--resume]\n",
               why);
  std::exit(2);
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(("missing value after " + k).c_str());
      return argv[++i];
    };
    try {
      if (k == "--function") a.function = value();
      else if (k == "--dim") a.dim = std::stoi(value());
      else if (k == "--seed") a.seed = std::stoull(value());
      else if (k == "--threads") a.threads = std::stoul(value());
      else if (k == "--sigma0") a.sigma0 = std::stod(value());
      else if (k == "--lambda") a.lambda = std::stoi(value());
      else if (k == "--ftarget") a.ftarget = std::stod(value());
      else if (k == "--maxfevals") a.maxfevals = std::stoll(value());
      else if (k == "--every") a.every = std::stoull(value());
      else if (k == "--checkpoint") a.checkpoint = value();
      else if (k == "--normalize") a.normalize = true;
      else if (k == "--ipop") a.ipop = true;
      else if (k == "--resume") a.resume = true;
      else if (k == "--box") {
        const std::string v = value();
        const auto comma = v.find(',');
        if (comma == std::string::npos) usage("--box needs LO,HI");
        a.box = std::pair{std::stod(v.substr(0, comma)), std::stod(v.substr(comma + 1))};
      } else if (k == "--help" || k == "-h") usage("help");
      else usage(("unknown option " + k).c_str());
    } catch (const std::logic_error&) {
      usage(("bad value for " + k).c_str());
    }
  }
  if (a.dim < 1) usage("--dim must be >= 1");
  if (a.resume && a.checkpoint.empty()) usage("--resume needs --checkpoint FILE");
  return a;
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
  usage(("unknown function " + name).c_str());
}

}  // namespace

int run(const Args& args);

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  try {
    return run(args);
  } catch (const std::exception& e) {  // e.g. CheckpointError for a bad --resume file
    std::fprintf(stderr, "cmaes_example: %s\n", e.what());
    return 2;
  }
}

int run(const Args& args) {
  evaluate(args.function, Eigen::VectorXd::Zero(1));  // rejects an unknown name before any work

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
  romrl::ThreadPool pool(args.threads);  // evaluates each generation's candidates in parallel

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
