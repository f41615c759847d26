// selection_signal: whether a training run's selection carries signal, read from its
// rollouts.csv (any run, also one started before generations.csv had a signal column).
// Per generation: the split-half rank correlation (learn/selection_signal.hpp) of the
// paper's fitness (the mean return), of the per-task ranks (learn/fitness.hpp), and of the
// mean return over only the tasks every candidate walked; how many tasks every candidate
// walked, some fell on, all fell on; and the spread of the returns across candidates on
// each kind of task. A run whose rollouts.csv has the viable column (log layout 4) also gets
// the signal of viable-ranks and the share of its walks that were viable gaits; with the cost
// column (layout 5) the signal of viable-cost too.
//
//   selection_signal data/training/paper_experiment                  summary over every generation
//   selection_signal RUN --from 300 --to 947 --out signal.csv        the per-generation table too
//
// Exit status: 0 done, 1 a run-time failure, 2 bad arguments or an unreadable log.
#include <CLI/CLI.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "common/cli.hpp"
#include "romrl/core/rng.hpp"
#include "romrl/learn/fitness.hpp"
#include "romrl/learn/run_folder.hpp"
#include "romrl/learn/selection_signal.hpp"

using namespace romrl;

namespace {

struct Rollout {
  int candidate = 0, task = 0;
  learn::RolloutResult r;
};

struct Generation {
  long g = 0;
  std::vector<Rollout> rows;
};

// The rollouts of generations [from, to], in file order; the error, or "".
std::string readRollouts(const std::string& path, long from, long to, std::vector<Generation>& out) {
  std::ifstream in(path);
  if (!in) return "cannot read " + path;
  std::string line;
  if (!std::getline(in, line) || line.rfind("generation,candidate,task,", 0) != 0)
    return path + ": not a rollouts.csv (its header is '" + line.substr(0, 80) + "')";
  long lineNo = 1;
  while (std::getline(in, line)) {
    ++lineNo;
    if (line.empty()) continue;
    // Split on every comma, empty cells kept (an unjudged rollout's viable and cost).
    std::string c[11];
    int n = 0;
    for (std::size_t at = 0; n < 11;) {
      const std::size_t comma = line.find(',', at);
      c[n++] = line.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
      if (comma == std::string::npos) break;
      at = comma + 1;
    }
    if (n < 9 || n > 11)
      return path + ":" + std::to_string(lineNo) + ": expected 9 to 11 columns";
    try {
      const long g = std::stol(c[0]);
      if (g < from || g > to) continue;
      Rollout r;
      r.candidate = std::stoi(c[1]);
      r.task = std::stoi(c[2]);
      r.r.ret = std::stod(c[6]);
      r.r.outcome = c[7] == "success" ? EpisodeOutcome::Success : EpisodeOutcome::Fallen;
      r.r.steps = std::stoi(c[8]);
      r.r.viable = n >= 10 && !c[9].empty() ? std::stoi(c[9]) : -1;
      r.r.cost = n >= 11 && !c[10].empty() ? std::stod(c[10]) : NAN;
      if (out.empty() || out.back().g != g) out.push_back({g, {}});
      out.back().rows.push_back(r);
    } catch (const std::exception&) {
      return path + ":" + std::to_string(lineNo) + ": not a number where one belongs";
    }
  }
  return {};
}

struct Row {
  long g = 0;
  int lambda = 0, tasks = 0, allWalk = 0, someFall = 0, allFall = 0;
  double signalReturn = NAN, signalRanks = NAN, signalWalked = NAN;
  double signalViable = NAN;  // of viable-ranks, when every walk was judged
  double signalViableCost = NAN;  // of viable-cost, when every viable walk has its cost
  int walks = 0, viableWalks = 0;
  double spreadWalked = NAN, spreadSomeFall = NAN;  // mean over such tasks of the std across candidates
  // Of the variance of J across candidates, the share that the tasks some candidates fell on
  // carry: Cov(J, J_fall) / Var(J), J_fall the part of J summed over those tasks.
  double fallShare = NAN;
};

double columnStd(const Eigen::VectorXd& x) {
  const double m = x.mean();
  return std::sqrt((x.array() - m).square().sum() / static_cast<double>(x.size() > 1 ? x.size() - 1 : 1));
}

// One generation's figures; false if its rollouts are not λ × N (a partial or damaged log).
bool analyse(const Generation& gen, std::uint64_t seed, Row& row) {
  int lambda = 0;
  std::vector<int> taskOrder;
  for (const Rollout& r : gen.rows) {
    lambda = std::max(lambda, r.candidate + 1);
    if (r.candidate == 0) taskOrder.push_back(r.task);
  }
  const std::size_t nt = taskOrder.size();
  if (lambda < 1 || nt == 0 || gen.rows.size() != static_cast<std::size_t>(lambda) * nt) return false;
  std::vector<learn::RolloutResult> res(gen.rows.size());
  for (std::size_t j = 0; j < gen.rows.size(); ++j) res[j] = gen.rows[j].r;  // candidate-major, as written
  row.g = gen.g;
  row.lambda = lambda;
  row.tasks = static_cast<int>(nt);
  const auto L = static_cast<std::size_t>(lambda);
  const learn::GenerationFitness mr = learn::generationFitness(learn::FitnessKind::MeanReturn, res, L, nt);
  const learn::GenerationFitness tr = learn::generationFitness(learn::FitnessKind::TaskRanks, res, L, nt);
  row.signalReturn = learn::splitHalfSignal(mr.utility, seed);
  row.signalRanks = learn::splitHalfSignal(tr.utility, seed);
  bool judged = true;
  for (const learn::RolloutResult& r : res)
    if (r.outcome == EpisodeOutcome::Success) {
      ++row.walks;
      row.viableWalks += r.viable == 1;
      judged = judged && r.viable >= 0;
    }
  if (judged) {
    row.signalViable =
        learn::splitHalfSignal(learn::generationFitness(learn::FitnessKind::ViableRanks, res, L, nt).utility, seed);
    bool costed = true;
    for (const learn::RolloutResult& r : res) costed = costed && (r.viable != 1 || std::isfinite(r.cost));
    if (costed)
      row.signalViableCost =
          learn::splitHalfSignal(learn::generationFitness(learn::FitnessKind::ViableCost, res, L, nt).utility, seed);
  }
  std::vector<Eigen::Index> walked;
  double sw = 0.0, sf = 0.0;
  for (std::size_t i = 0; i < nt; ++i) {
    int ok = 0;
    for (std::size_t k = 0; k < L; ++k) ok += res[k * nt + i].outcome == EpisodeOutcome::Success;
    const double sd = columnStd(mr.utility.col(static_cast<Eigen::Index>(i)));
    if (ok == lambda) {
      ++row.allWalk;
      walked.push_back(static_cast<Eigen::Index>(i));
      sw += sd;
    } else if (ok == 0) {
      ++row.allFall;
    } else {
      ++row.someFall;
      sf += sd;
    }
  }
  {
    Eigen::VectorXd J(lambda), Jf = Eigen::VectorXd::Zero(lambda);
    for (std::size_t k = 0; k < L; ++k) J[static_cast<Eigen::Index>(k)] = mr.J[k];
    for (std::size_t i = 0; i < nt; ++i) {
      int ok = 0;
      for (std::size_t k = 0; k < L; ++k) ok += res[k * nt + i].outcome == EpisodeOutcome::Success;
      if (ok > 0 && ok < lambda) Jf += mr.utility.col(static_cast<Eigen::Index>(i)) / static_cast<double>(nt);
    }
    const Eigen::VectorXd dj = J.array() - J.mean(), df = Jf.array() - Jf.mean();
    if (dj.squaredNorm() > 0) row.fallShare = dj.dot(df) / dj.squaredNorm();
  }
  if (row.allWalk) row.spreadWalked = sw / row.allWalk;
  if (row.someFall) row.spreadSomeFall = sf / row.someFall;
  Eigen::MatrixXd w(lambda, static_cast<Eigen::Index>(walked.size()));
  for (std::size_t c = 0; c < walked.size(); ++c) w.col(static_cast<Eigen::Index>(c)) = mr.utility.col(walked[c]);
  row.signalWalked = learn::splitHalfSignal(w, seed);
  return true;
}

// Mean of the finite values.
struct Mean {
  double sum = 0.0;
  long n = 0;
  void add(double x) {
    if (std::isfinite(x)) sum += x, ++n;
  }
  double value() const { return n ? sum / static_cast<double>(n) : NAN; }
};

std::string cell(double x) {
  if (!std::isfinite(x)) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"selection_signal: does a training run's selection carry signal? (from its rollouts.csv)",
               "selection_signal"};
  examples::useDefaults(app);
  std::string run, out;
  long from = 1, to = 100000000;
  app.add_option("run", run, "the run's folder (its rollouts.csv)")->required();
  app.add_option("--from", from, "first generation")->check(examples::integer(1, 100000000));
  app.add_option("--to", to, "last generation (default: the last)")->check(examples::integer(1, 100000000));
  app.add_option("--out", out, "write the per-generation table (CSV) here");
  if (const int status = examples::parse(app, argc, argv); status >= 0) return status;
  if (to < from) return examples::usageError(app, "--to must not be before --from");
  return examples::guardedMain("selection_signal", [&] {
    std::vector<Generation> gens;
    if (const std::string why = readRollouts(learn::RunFolder{run}.rollouts(), from, to, gens); !why.empty()) {
      std::fprintf(stderr, "selection_signal: %s\n", why.c_str());
      return 2;
    }
    if (gens.empty()) {
      std::fprintf(stderr, "selection_signal: no generation of %s lies in [%ld, %ld]\n", run.c_str(), from, to);
      return 2;
    }
    std::ofstream table;
    if (!out.empty()) {
      table.open(out);
      if (!table) {
        std::fprintf(stderr, "selection_signal: cannot write %s\n", out.c_str());
        return 1;
      }
      table << "generation,candidates,tasks,all_walk,some_fall,all_fall,signal_mean_return,signal_task_ranks,"
               "signal_walked_only,spread_walked,spread_some_fall,fall_share_of_var_j,signal_viable_ranks,"
               "viable_share_of_walks,signal_viable_cost\n";
    }
    Mean sR, sT, sW, aw, sf, af, spW, spF, fs, sV, vs, sC;
    long used = 0, skipped = 0;
    for (const Generation& g : gens) {
      Row r;
      // The same seed per generation as the trainer's column (deriveSeed(seed, g)) for seed 1.
      if (!analyse(g, deriveSeed(1, static_cast<std::uint64_t>(g.g)), r)) {
        ++skipped;
        continue;
      }
      ++used;
      sR.add(r.signalReturn), sT.add(r.signalRanks), sW.add(r.signalWalked);
      aw.add(r.allWalk), sf.add(r.someFall), af.add(r.allFall), spW.add(r.spreadWalked), spF.add(r.spreadSomeFall);
      if (r.someFall) fs.add(r.fallShare);
      const double viableShare = r.walks && std::isfinite(r.signalViable) ? double(r.viableWalks) / r.walks : NAN;
      sV.add(r.signalViable), vs.add(viableShare), sC.add(r.signalViableCost);
      if (table)
        table << r.g << ',' << r.lambda << ',' << r.tasks << ',' << r.allWalk << ',' << r.someFall << ',' << r.allFall
              << ',' << cell(r.signalReturn) << ',' << cell(r.signalRanks) << ',' << cell(r.signalWalked) << ','
              << cell(r.spreadWalked) << ',' << cell(r.spreadSomeFall) << ',' << cell(r.fallShare) << ','
              << cell(r.signalViable) << ',' << cell(viableShare) << ',' << cell(r.signalViableCost) << '\n';
    }
    std::printf("%s, generations %ld-%ld (%ld analysed%s)\n", run.c_str(), gens.front().g, gens.back().g, used,
                skipped ? (", " + std::to_string(skipped) + " incomplete left out").c_str() : "");
    std::printf("  split-half rank correlation, mean over generations:\n");
    std::printf("    of the mean return (the paper's fitness)   %+.4f\n", sR.value());
    std::printf("    of the per-task ranks (task-ranks)         %+.4f\n", sT.value());
    std::printf("    of the mean return, walked tasks only      %+.4f\n", sW.value());
    if (sV.n) std::printf("    of the gait first (viable-ranks)           %+.4f\n", sV.value());
    if (sC.n) std::printf("    of the gait, return and cost (viable-cost) %+.4f\n", sC.value());
    std::printf("  tasks per generation: all walk %.2f, some fall %.2f, all fall %.2f\n", aw.value(), sf.value(),
                af.value());
    std::printf("  std of the return across candidates: on tasks all walk %.4f, on tasks some fall %.4f\n",
                spW.value(), spF.value());
    std::printf("  share of Var(J) across candidates from the tasks some fell on (generations with any): %.3f\n",
                fs.value());
    if (vs.n) std::printf("  share of the walks that were viable gaits: %.3f\n", vs.value());
    if (table) std::printf("  per generation: %s\n", out.c_str());
    return 0;
  });
}
