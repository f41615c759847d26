#pragma once
// CMA-ES (Hansen, "The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772) with the
// tutorial's default parameters (Table 1, eqs. 44-58): log weights with negative (active)
// weights scaled by eq. 53, cumulative step-size adaptation, h_sigma stall, rank-one plus
// rank-mu update with the n/||C^-1/2 y||^2 rescaling of eq. 46, and the lazy
// eigendecomposition of App. B.2. Optionally separable (sep-CMA-ES, Ros & Hansen 2008): a
// diagonal covariance with learning rates (n+2)/3 times larger, which adapts the scale of
// every coordinate in O(1/c) ≈ 35 generations at n = 90 where the full matrix needs ≈ 1000.
//
// Usage (ask/tell):
//   romrl::optim::CmaEs<> es(x0, sigma0, options);
//   while (!es.done()) {
//     const auto& batch = es.ask();            // batch.x: one candidate per column
//     for (int k = 0; k < batch.x.cols(); ++k) fitness[k] = f(batch.x.col(k));
//     es.tell(batch, fitness);                 // minimises
//   }
// or the parallel driver in driver.hpp. All random draws happen in ask()/resample() on the
// calling thread, so the run does not depend on how candidates are evaluated.
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "romrl/core/preallocated.hpp"
#include "romrl/core/rng.hpp"
#include "romrl/optim/bounds.hpp"
#include "romrl/optim/checkpoint.hpp"
#include "romrl/optim/optimizer.hpp"
#include "romrl/optim/termination.hpp"

namespace romrl::optim {

// Box bounds, in the user's coordinates.
template <typename Scalar = double, int Dim = Eigen::Dynamic>
struct Box {
  Eigen::Matrix<Scalar, Dim, 1> lower, upper;
  static Box uniform(int n, Scalar lo, Scalar hi) {
    Box b;
    b.lower = Eigen::Matrix<Scalar, Dim, 1>::Constant(n, lo);
    b.upper = Eigen::Matrix<Scalar, Dim, 1>::Constant(n, hi);
    return b;
  }
};

struct CmaEsOptions {
  int populationSize = 0;            // lambda; 0 = 4 + floor(3 ln n)
  std::uint64_t seed = 1;            // the whole run is a function of this seed
  TerminationOptions termination;
  // Search in [0,1]^n (x = lower + (upper - lower) u, as Optuna does), so sigma0 and the
  // mean's scale are relative to the box; needs a box.
  bool normalizeToBox = false;
  // How often the driver resamples a candidate whose f is NaN before ranking it worst.
  int maxResamplesPerCandidate = 10;
  // sep-CMA-ES (Ros & Hansen, PPSN 2008): C stays diagonal, c1 and cμ are multiplied by
  // (n+2)/3, no eigendecomposition. Rotation-variant: for problems whose coordinates carry
  // their own scales (θ of a ROM: LIP terms beside monomials) rather than correlations.
  bool separable = false;
};

// The strategy parameters of the tutorial, Table 1, for dimension n and population lambda.
template <typename Scalar = double>
struct CmaEsParameters {
  int n = 0, lambda = 0, mu = 0;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> weights;  // all lambda final weights (eq. 53)
  Scalar muEff = 0, muEffMinus = 0;
  Scalar cSigma = 0, dSigma = 0, cc = 0, c1 = 0, cMu = 0, cm = 1;
  Scalar alphaMuMinus = 0, alphaMuEffMinus = 0, alphaPosDefMinus = 0;
  Scalar weightSum = 0;   // sum of all lambda weights
  Scalar chiN = 0;        // E||N(0,I)||
  Scalar eigenGap = 0;    // generations between eigendecompositions, 1/((c1+cmu) n 10)

  static int defaultPopulation(int n);
  // separable: sep-CMA-ES's rates, c1 and cμ times (n+2)/3 (cμ capped at 1 − c1), and the
  // negative-weight limits of eqs. 50–52 with them.
  static CmaEsParameters compute(int n, int lambda = 0, bool separable = false);
};

template <typename Scalar_ = double, int Dim_ = Eigen::Dynamic>
class BasicCmaEs {
  static_assert(std::is_floating_point_v<Scalar_>, "BasicCmaEs: Scalar must be float, double or long double");
  static_assert(Dim_ == Eigen::Dynamic || Dim_ >= 1, "BasicCmaEs: Dim must be positive or Eigen::Dynamic");

 public:
  using Scalar = Scalar_;
  static constexpr int Dim = Dim_;
  using Vector = Eigen::Matrix<Scalar, Dim, 1>;
  using Matrix = Eigen::Matrix<Scalar, Dim, Dim>;
  using Population = Eigen::Matrix<Scalar, Dim, Eigen::Dynamic>;
  using FitnessVector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using BoxType = Box<Scalar, Dim>;
  using Parameters = CmaEsParameters<Scalar>;
  // Version 2 adds the separable flag; a full CMA-ES still writes version 1 (the files of
  // every run so far), and both are read.
  static constexpr std::uint32_t kCheckpointVersion = 2;

  // One generation's candidates (columns of x, in the user's coordinates, inside the box if
  // there is one) and the id tell() checks, so a stale or foreign batch is rejected.
  struct Candidates {
    std::uint64_t generation = 0;
    Population x;
  };

  BasicCmaEs(const Vector& x0, Scalar sigma0, const CmaEsOptions& options = {}, std::optional<BoxType> box = {});

  // Reads a whole state saved by save(); throws CheckpointError with a message otherwise.
  static BasicCmaEs fromFile(const std::string& path);

  // --- ask / tell --------------------------------------------------------------------
  // Samples lambda candidates. Throws std::logic_error if the previous batch was not told.
  const Candidates& ask();
  // Replaces candidate k of the pending batch by a fresh sample (e.g. after a failed
  // evaluation); counts one extra evaluation.
  const Candidates& resample(int k);
  // fitness[k] belongs to batch.x.col(k); smaller is better. NaN ranks after +inf (worst),
  // -inf ranks best, ties are broken by index. Throws std::invalid_argument for a stale
  // or modified batch or a wrong number of values, std::logic_error without a pending ask().
  void tell(const Candidates& batch, std::span<const Scalar> fitness);
  void tell(const Candidates& batch, const FitnessVector& fitness) {
    tell(batch, std::span<const Scalar>(fitness.data(), static_cast<std::size_t>(fitness.size())));
  }

  bool done() const noexcept { return stop_.any(); }
  StopFlags stopFlags() const noexcept { return stop_; }
  void requestStop(StopReason reason) noexcept { stop_.set(reason); }
  // Forgets the stop reasons so a run can go on (e.g. after a callback's early stop); the
  // criteria are checked again after the next tell().
  void clearStop() noexcept { stop_.clear(); }
  bool pending() const noexcept { return pending_; }
  // The batch of the last ask() (to evaluate after loading a checkpoint saved mid-generation).
  const Candidates& currentBatch() const noexcept { return batch_; }

  // --- state, in the user's coordinates unless marked internal -------------------------
  int dimension() const noexcept { return params_.n; }
  int populationSize() const noexcept { return params_.lambda; }
  const Parameters& parameters() const noexcept { return params_; }
  const CmaEsOptions& options() const noexcept { return options_; }
  const std::optional<BoxType>& box() const noexcept { return box_; }
  std::uint64_t generation() const noexcept { return generation_; }  // completed tell()s
  std::uint64_t evaluations() const noexcept { return fevals_; }
  Vector mean() const;                                            // mapped into the box
  const Vector& internalMean() const noexcept { return mean_; }   // search coordinates
  Scalar sigma() const noexcept { return sigma_; }
  // σ ← factor·σ (factor > 0 and finite, else std::invalid_argument): a caller that rolls the
  // search back to an earlier state takes smaller steps from there (learn::Trainer's guard).
  void scaleSigma(Scalar factor) {
    if (!(factor > 0) || !std::isfinite(factor))
      throw std::invalid_argument("romrl::optim::CmaEs::scaleSigma: the factor must be > 0 and finite");
    sigma_ *= factor;
  }
  Scalar sigma0() const noexcept { return sigma0_; }
  const Matrix& covariance() const noexcept { return C_; }
  const Vector& eigenvalueRoots() const noexcept { return D_; }   // D: sqrt of eigenvalues of C
  const Matrix& eigenvectors() const noexcept { return B_; }
  const Vector& evolutionPath() const noexcept { return pc_; }
  const Vector& sigmaPath() const noexcept { return ps_; }
  Scalar axisRatio() const noexcept { return D_.maxCoeff() / D_.minCoeff(); }
  Scalar minStd() const noexcept { return sigma_ * std::sqrt(C_.diagonal().minCoeff()); }
  Scalar maxStd() const noexcept { return sigma_ * std::sqrt(C_.diagonal().maxCoeff()); }
  std::uint64_t eigendecompositions() const noexcept { return eigenCount_; }
  // Best finite value told so far and its candidate (user coordinates).
  Scalar bestFitness() const noexcept { return bestF_; }
  const Vector& bestX() const noexcept { return bestX_; }
  bool hasBest() const noexcept { return hasBest_; }
  // Of the last told generation (finite values only; NaN when there were none).
  Scalar lastBestFitness() const noexcept { return lastBest_; }
  Scalar lastMedianFitness() const noexcept { return lastMedian_; }
  const Rng& rng() const noexcept { return rng_; }
  // Maps a point of the search space into the user's coordinates (the box transform).
  Vector toUser(const Vector& internal) const;
  Scalar toUserCoordinate(int i, Scalar internal) const noexcept;

  // --- checkpoints ---------------------------------------------------------------------
  // Complete state (RNG, pending batch and histories included) to `path`, atomically.
  void save(const std::string& path) const;
  // Replaces *this by the state in `path`. For a fixed Dim the file's dimension must match.
  void load(const std::string& path) { *this = fromFile(path); }

  template <class Archive>
  void serialize(Archive& ar, std::uint32_t version = kCheckpointVersion);

 private:
  BasicCmaEs() = default;
  void allocateScratch();
  void buildSegments();
  void validateLoaded(const std::string& path) const;
  void updateEigen();
  Scalar rankedWeight(int i) const noexcept;
  Scalar covarianceDecay(bool hsig) const noexcept;
  void updateCovariance(bool hsig);
  void updateDiagonal(bool hsig);
  void checkTermination(std::span<const Scalar> fitness);
  bool ranksBefore(std::span<const Scalar> f, int a, int b) const noexcept;
  void sampleColumn(int k);
  template <class Ring>
  static void push(Ring& ring, std::int64_t& head, std::int64_t& count, Scalar v);

  CmaEsOptions options_;
  std::optional<BoxType> box_;
  std::vector<BoundSegment<Scalar>> segments_;  // per coordinate, in search coordinates
  Parameters params_;

  // Distribution.
  Vector mean_;
  Scalar sigma_ = 1, sigma0_ = 1;
  Vector ps_, pc_;
  Matrix C_, B_;
  Vector D_;
  std::uint64_t lastEigenGeneration_ = 0, eigenCount_ = 0;

  // Current batch: z ~ N(0,I), y = B (D o z), internal x = m + sigma y, user x = T(internal x).
  Population Z_, Y_, Xin_;
  Candidates batch_;
  bool pending_ = false;

  // Counters and records.
  std::uint64_t generation_ = 0, fevals_ = 0;
  Scalar bestF_ = 0, lastBest_ = 0, lastMedian_ = 0;
  Vector bestX_;
  bool hasBest_ = false;
  StopFlags stop_;
  std::int64_t maxIter_ = 0, tolStagnation_ = 0, funHistoryLength_ = 0;
  FitnessVector funHistory_;             // best f of the last funHistoryLength_ generations (ring)
  std::int64_t funHead_ = 0, funCount_ = 0;
  FitnessVector stagBest_, stagMedian_;  // best and median f of the last tolStagnation_ generations
  std::int64_t stagHead_ = 0, stagCount_ = 0;
  Rng rng_;

  // Scratch (never serialised; sized in allocate()).
  Eigen::SelfAdjointEigenSolver<Matrix> eigenSolver_;
  std::vector<int> order_;
  Population scaledSorted_, sorted_;
  Vector yw_, zw_, tmp_;
  FitnessVector weightsCirc_, scratchA_, scratchB_;
};

template <int Dim = Eigen::Dynamic>
using CmaEs = BasicCmaEs<double, Dim>;

static_assert(Optimizer<CmaEs<>>, "CmaEs must model romrl::optim::Optimizer");

}  // namespace romrl::optim

#include "romrl/optim/cmaes_impl.hpp"
