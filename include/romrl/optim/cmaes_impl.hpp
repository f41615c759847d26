#pragma once
// Definitions for cmaes.hpp (included at its bottom).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace romrl::optim {

// --- parameters (tutorial Table 1) -------------------------------------------------------

template <typename Scalar>
int CmaEsParameters<Scalar>::defaultPopulation(int n) {
  return 4 + static_cast<int>(std::floor(3.0 * std::log(static_cast<double>(n))));  // eq. 48
}

template <typename Scalar>
CmaEsParameters<Scalar> CmaEsParameters<Scalar>::compute(int n, int lambda, bool separable) {
  using std::log;
  using std::sqrt;
  if (n < 1) throw std::invalid_argument("romrl::optim::CmaEs: dimension must be >= 1");
  if (lambda == 0) lambda = defaultPopulation(n);
  if (lambda < 2) throw std::invalid_argument("romrl::optim::CmaEs: population size must be >= 2");
  CmaEsParameters p;
  p.n = n;
  p.lambda = lambda;
  p.mu = lambda / 2;
  const Scalar N = static_cast<Scalar>(n);

  // Raw weights w'_i = ln((lambda+1)/2) - ln i (eq. 49).
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> raw(lambda);
  for (int i = 0; i < lambda; ++i) raw[i] = log(Scalar(lambda + 1) / 2) - log(Scalar(i + 1));
  const auto pos = raw.head(p.mu), neg = raw.tail(lambda - p.mu);
  p.muEff = pos.sum() * pos.sum() / pos.squaredNorm();
  p.muEffMinus = neg.squaredNorm() > 0 ? neg.sum() * neg.sum() / neg.squaredNorm() : Scalar(0);

  const Scalar alphaCov = 2;
  p.c1 = alphaCov / ((N + Scalar(1.3)) * (N + Scalar(1.3)) + p.muEff);  // eq. 57
  p.cMu = std::min(Scalar(1) - p.c1, alphaCov * (p.muEff - 2 + 1 / p.muEff) /
                                         ((N + 2) * (N + 2) + alphaCov * p.muEff / 2));  // eq. 58
  if (separable) {  // Ros & Hansen 2008: the diagonal has n parameters, not n(n+1)/2
    p.c1 *= (N + 2) / 3;
    p.cMu = std::min(Scalar(1) - p.c1, p.cMu * (N + 2) / 3);
  }
  p.alphaMuMinus = 1 + p.c1 / p.cMu;                               // eq. 50
  p.alphaMuEffMinus = 1 + 2 * p.muEffMinus / (p.muEff + 2);        // eq. 51
  p.alphaPosDefMinus = (1 - p.c1 - p.cMu) / (N * p.cMu);           // eq. 52
  const Scalar negScale = std::min({p.alphaMuMinus, p.alphaMuEffMinus, p.alphaPosDefMinus});

  Scalar sumPos = 0, sumNegAbs = 0;
  for (int i = 0; i < lambda; ++i) (raw[i] >= 0 ? sumPos : sumNegAbs) += std::abs(raw[i]);
  p.weights.resize(lambda);
  for (int i = 0; i < lambda; ++i)  // eq. 53
    p.weights[i] = raw[i] >= 0 ? raw[i] / sumPos : negScale * raw[i] / sumNegAbs;
  p.weightSum = p.weights.sum();

  p.cm = 1;                                                                   // eq. 54
  p.cSigma = (p.muEff + 2) / (N + p.muEff + 5);                               // eq. 55
  p.dSigma = 1 + 2 * std::max(Scalar(0), sqrt((p.muEff - 1) / (N + 1)) - 1) + p.cSigma;
  p.cc = (4 + p.muEff / N) / (N + 4 + 2 * p.muEff / N);                       // eq. 56
  p.chiN = sqrt(N) * (1 - 1 / (4 * N) + 1 / (21 * N * N));
  p.eigenGap = 1 / ((p.c1 + p.cMu) * N * 10);
  return p;
}

// --- construction -------------------------------------------------------------------------

template <typename S, int D>
BasicCmaEs<S, D>::BasicCmaEs(const Vector& x0, Scalar sigma0, const CmaEsOptions& options, std::optional<BoxType> box)
    : options_(options), box_(std::move(box)) {
  const int n = static_cast<int>(x0.size());
  if (n < 1) throw std::invalid_argument("romrl::optim::CmaEs: x0 must not be empty");
  if (!x0.allFinite()) throw std::invalid_argument("romrl::optim::CmaEs: x0 must be finite");
  if (!(sigma0 > 0) || !std::isfinite(sigma0)) throw std::invalid_argument("romrl::optim::CmaEs: sigma0 must be positive and finite");
  if (options_.populationSize != 0 && options_.populationSize < 2)
    throw std::invalid_argument("romrl::optim::CmaEs: populationSize must be 0 (default) or >= 2");
  if (options_.maxResamplesPerCandidate < 0)
    throw std::invalid_argument("romrl::optim::CmaEs: maxResamplesPerCandidate must be >= 0");
  if (options_.normalizeToBox && !box_)
    throw std::invalid_argument("romrl::optim::CmaEs: normalizeToBox needs box bounds");
  if (box_ && (box_->lower.size() != n || box_->upper.size() != n))
    throw std::invalid_argument("romrl::optim::CmaEs: box bounds must have the dimension of x0");
  params_ = Parameters::compute(n, options_.populationSize, options_.separable);
  buildSegments();

  mean_.resize(n);
  for (int i = 0; i < n; ++i) {
    if (!box_) {
      mean_[i] = x0[i];
    } else if (options_.normalizeToBox) {
      const Scalar lo = box_->lower[i], hi = box_->upper[i];
      if (!(x0[i] >= lo && x0[i] <= hi)) throw std::invalid_argument("romrl::optim: x0 lies outside the box bounds");
      mean_[i] = segments_[i].inverse(std::clamp((x0[i] - lo) / (hi - lo), Scalar(0), Scalar(1)));
    } else {
      mean_[i] = segments_[i].inverse(x0[i]);
    }
  }
  sigma_ = sigma0_ = sigma0;
  ps_ = Vector::Zero(n);
  pc_ = Vector::Zero(n);
  C_ = Matrix::Identity(n, n);
  B_ = Matrix::Identity(n, n);
  D_ = Vector::Ones(n);

  const auto& t = options_.termination;
  const double N = n, L = params_.lambda;
  maxIter_ = t.maxIter == TerminationOptions::kAuto
                 ? static_cast<std::int64_t>(100 + 150 * (N + 3) * (N + 3) / std::sqrt(L))
                 : std::max<std::int64_t>(0, t.maxIter);
  tolStagnation_ = t.tolStagnation == TerminationOptions::kAuto
                       ? static_cast<std::int64_t>(100 + 100 * std::pow(N, 1.5) / L)
                       : std::max<std::int64_t>(0, t.tolStagnation);
  funHistoryLength_ = 10 + static_cast<std::int64_t>(std::ceil(30 * N / L));
  funHistory_ = FitnessVector::Zero(funHistoryLength_);
  stagBest_ = FitnessVector::Zero(tolStagnation_);
  stagMedian_ = FitnessVector::Zero(tolStagnation_);

  bestF_ = std::numeric_limits<Scalar>::infinity();
  lastBest_ = lastMedian_ = std::numeric_limits<Scalar>::quiet_NaN();
  bestX_ = Vector::Zero(n);
  Z_ = Population::Zero(n, params_.lambda);
  Y_ = Population::Zero(n, params_.lambda);
  Xin_ = Population::Zero(n, params_.lambda);
  batch_.x = Population::Zero(n, params_.lambda);
  rng_.reseed(options_.seed);
  allocateScratch();
}

template <typename S, int D>
void BasicCmaEs<S, D>::buildSegments() {
  segments_.clear();
  if (!box_) return;
  const int n = params_.n;
  segments_.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto seg = BoundSegment<Scalar>::make(box_->lower[i], box_->upper[i]);  // validates the box
    segments_.push_back(options_.normalizeToBox ? BoundSegment<Scalar>::make(0, 1) : seg);
  }
}

template <typename S, int D>
void BasicCmaEs<S, D>::allocateScratch() {
  const int n = params_.n, lambda = params_.lambda;
  if constexpr (Dim == Eigen::Dynamic) eigenSolver_ = preallocated<Eigen::SelfAdjointEigenSolver<Matrix>>(n);  // no allocation later
  order_.assign(static_cast<std::size_t>(lambda), 0);
  scaledSorted_.resize(n, lambda);
  sorted_.resize(n, lambda);
  yw_.resize(n);
  zw_.resize(n);
  tmp_.resize(n);
  weightsCirc_.resize(lambda);
  const auto scratch = std::max<std::int64_t>({tolStagnation_, funHistoryLength_, lambda});
  scratchA_.resize(scratch);
  scratchB_.resize(scratch);
}

// --- coordinates ------------------------------------------------------------------------

template <typename S, int D>
auto BasicCmaEs<S, D>::toUserCoordinate(int i, Scalar u) const noexcept -> Scalar {
  if (!box_) return u;
  const Scalar t = segments_[static_cast<std::size_t>(i)].apply(u);
  if (!options_.normalizeToBox) return t;
  const Scalar lo = box_->lower[i], hi = box_->upper[i];
  return std::clamp(lo + (hi - lo) * t, lo, hi);
}

template <typename S, int D>
auto BasicCmaEs<S, D>::toUser(const Vector& internal) const -> Vector {
  Vector out(internal.size());
  for (int i = 0; i < internal.size(); ++i) out[i] = toUserCoordinate(i, internal[i]);
  return out;
}

template <typename S, int D>
auto BasicCmaEs<S, D>::mean() const -> Vector {
  return toUser(mean_);
}

// --- ask / resample -----------------------------------------------------------------------

template <typename S, int D>
void BasicCmaEs<S, D>::sampleColumn(int k) {
  const int n = params_.n;
  for (int i = 0; i < n; ++i) Z_(i, k) = static_cast<Scalar>(rng_.normal());
  tmp_ = D_.cwiseProduct(Z_.col(k));
  Y_.col(k).noalias() = B_ * tmp_;
  Xin_.col(k) = mean_ + sigma_ * Y_.col(k);
  for (int i = 0; i < n; ++i) batch_.x(i, k) = toUserCoordinate(i, Xin_(i, k));
}

template <typename S, int D>
auto BasicCmaEs<S, D>::ask() -> const Candidates& {
  if (pending_)
    throw std::logic_error("romrl::optim::CmaEs::ask(): generation " + std::to_string(batch_.generation) +
                           " was asked but not told; call tell() first");
  const int n = params_.n, lambda = params_.lambda;
  // Draw all of Z first (column by column) so the random stream does not depend on the
  // linear algebra below; then sample the whole batch as one GEMM, B (D o Z).
  for (int k = 0; k < lambda; ++k)
    for (int i = 0; i < n; ++i) Z_(i, k) = static_cast<Scalar>(rng_.normal());
  sorted_ = D_.asDiagonal() * Z_;
  Y_.noalias() = B_ * sorted_;
  for (int k = 0; k < lambda; ++k) {
    Xin_.col(k) = mean_ + sigma_ * Y_.col(k);
    for (int i = 0; i < n; ++i) batch_.x(i, k) = toUserCoordinate(i, Xin_(i, k));
  }
  batch_.generation = generation_;
  pending_ = true;
  return batch_;
}

template <typename S, int D>
auto BasicCmaEs<S, D>::resample(int k) -> const Candidates& {
  if (!pending_) throw std::logic_error("romrl::optim::CmaEs::resample(): no pending ask()");
  if (k < 0 || k >= params_.lambda)
    throw std::out_of_range("romrl::optim::CmaEs::resample(): candidate index " + std::to_string(k) + " out of range");
  sampleColumn(k);
  ++fevals_;
  return batch_;
}

// --- tell --------------------------------------------------------------------------------

template <typename S, int D>
bool BasicCmaEs<S, D>::ranksBefore(std::span<const Scalar> f, int a, int b) const noexcept {
  const Scalar fa = f[static_cast<std::size_t>(a)], fb = f[static_cast<std::size_t>(b)];
  const bool na = std::isnan(fa), nb = std::isnan(fb);
  if (na != nb) return nb;  // every number (also +inf) ranks before NaN
  if (!na && fa != fb) return fa < fb;
  return a < b;  // equal values (and NaN vs NaN): by index, so the order is total and deterministic
}

template <typename S, int D>
void BasicCmaEs<S, D>::tell(const Candidates& batch, std::span<const Scalar> fitness) {
  if (!pending_) throw std::logic_error("romrl::optim::CmaEs::tell(): no pending ask() (told twice?)");
  if (batch.generation != batch_.generation)
    throw std::invalid_argument("romrl::optim::CmaEs::tell(): stale batch of generation " +
                                std::to_string(batch.generation) + ", the pending one is " +
                                std::to_string(batch_.generation));
  if (&batch != &batch_ && (batch.x.rows() != batch_.x.rows() || batch.x.cols() != batch_.x.cols() || batch.x != batch_.x))
    throw std::invalid_argument(
        "romrl::optim::CmaEs::tell(): the candidates differ from those returned by ask() (reordered or modified)");
  if (static_cast<int>(fitness.size()) != params_.lambda)
    throw std::invalid_argument("romrl::optim::CmaEs::tell(): expected " + std::to_string(params_.lambda) +
                                " fitness values, got " + std::to_string(fitness.size()));
  pending_ = false;
  const auto& p = params_;
  const int n = p.n, lambda = p.lambda;
  fevals_ += static_cast<std::uint64_t>(lambda);

  std::iota(order_.begin(), order_.end(), 0);
  std::sort(order_.begin(), order_.end(), [&](int a, int b) { return ranksBefore(fitness, a, b); });

  lastBest_ = fitness[static_cast<std::size_t>(order_[0])];
  lastMedian_ = fitness[static_cast<std::size_t>(order_[static_cast<std::size_t>(lambda / 2)])];
  if (!std::isnan(lastBest_) && lastBest_ < bestF_) {
    bestF_ = lastBest_;
    bestX_ = batch_.x.col(order_[0]);
    hasBest_ = true;
  }

  // Recombination: y_w and z_w over the mu best (positive weights only).
  yw_.setZero();
  zw_.setZero();
  for (int i = 0; i < p.mu; ++i) {
    yw_ += p.weights[i] * Y_.col(order_[static_cast<std::size_t>(i)]);
    zw_ += p.weights[i] * Z_.col(order_[static_cast<std::size_t>(i)]);
  }
  mean_ += (p.cm * sigma_) * yw_;

  // Step-size path with C^-1/2 y_w = B z_w (exact, since y = B D z with the same B, D).
  tmp_.noalias() = B_ * zw_;
  ps_ = (1 - p.cSigma) * ps_ + std::sqrt(p.cSigma * (2 - p.cSigma) * p.muEff) * tmp_;
  const Scalar psNorm = ps_.norm();
  const Scalar hsDenom = std::sqrt(1 - std::pow(1 - p.cSigma, Scalar(2) * Scalar(generation_ + 1)));
  const bool hsig = psNorm / hsDenom < (Scalar(1.4) + Scalar(2) / Scalar(n + 1)) * p.chiN;
  pc_ = (1 - p.cc) * pc_;
  if (hsig) pc_ += std::sqrt(p.cc * (2 - p.cc) * p.muEff) * yw_;

  sigma_ *= std::exp((p.cSigma / p.dSigma) * (psNorm / p.chiN - 1));  // eq. 44
  ++generation_;
  if (options_.separable) {
    updateDiagonal(hsig);
  } else {
    updateCovariance(hsig);
    if (static_cast<Scalar>(generation_ - lastEigenGeneration_) > p.eigenGap) updateEigen();
  }
  checkTermination(fitness);
}

// The weight of the i-th ranked candidate in the covariance update: a negative (active)
// weight rescaled by n/||C^-1/2 y||^2 = n/||z||^2 (eq. 46).
template <typename S, int D>
auto BasicCmaEs<S, D>::rankedWeight(int i) const noexcept -> Scalar {
  const Scalar w = params_.weights[i];
  if (w >= 0) return w;
  const Scalar zz = Z_.col(order_[static_cast<std::size_t>(i)]).squaredNorm();
  return zz > 0 ? w * Scalar(params_.n) / zz : Scalar(0);
}

// The factor C decays by before the new information is added (eq. 47).
template <typename S, int D>
auto BasicCmaEs<S, D>::covarianceDecay(bool hsig) const noexcept -> Scalar {
  const auto& p = params_;
  const Scalar deltaH = hsig ? Scalar(0) : p.cc * (2 - p.cc);
  return 1 + p.c1 * deltaH - p.c1 - p.cMu * p.weightSum;
}

// Rank-one + rank-mu with the active weights (rankedWeight).
template <typename S, int D>
void BasicCmaEs<S, D>::updateCovariance(bool hsig) {
  const auto& p = params_;
  const int lambda = p.lambda;
  for (int i = 0; i < lambda; ++i) {
    const int k = order_[static_cast<std::size_t>(i)];
    const Scalar w = rankedWeight(i);
    weightsCirc_[i] = w;
    sorted_.col(i) = Y_.col(k);
    scaledSorted_.col(i) = (p.cMu * w) * Y_.col(k);
  }
  C_ *= covarianceDecay(hsig);  // eq. 47
  tmp_ = p.c1 * pc_;
  C_.noalias() += tmp_ * pc_.transpose();
  C_.noalias() += scaledSorted_ * sorted_.transpose();
}

// sep-CMA-ES: eq. 47 on the diagonal alone (C = diag(c), B = I, D = √c), with the same
// active weights and their n/||z||² rescaling. Every generation: there is nothing to
// decompose.
template <typename S, int D>
void BasicCmaEs<S, D>::updateDiagonal(bool hsig) {
  const auto& p = params_;
  const int lambda = p.lambda;
  tmp_ = covarianceDecay(hsig) * C_.diagonal() + p.c1 * pc_.cwiseAbs2();
  for (int i = 0; i < lambda; ++i) {
    const int k = order_[static_cast<std::size_t>(i)];
    const Scalar w = rankedWeight(i);
    tmp_ += (p.cMu * w) * Y_.col(k).cwiseAbs2();
  }
  if (!tmp_.allFinite() || !(tmp_.minCoeff() > 0)) {
    stop_.set(StopReason::Numerical);
    return;
  }
  C_.diagonal() = tmp_;
  D_ = tmp_.cwiseSqrt();
}

template <typename S, int D>
void BasicCmaEs<S, D>::updateEigen() {
  const int n = params_.n;
  // The GEMM above leaves C symmetric only up to rounding: use the lower triangle.
  for (int j = 1; j < n; ++j)
    for (int i = 0; i < j; ++i) C_(i, j) = C_(j, i);
  if (!C_.allFinite()) {
    stop_.set(StopReason::Numerical);
    return;
  }
  eigenSolver_.compute(C_, Eigen::ComputeEigenvectors);
  if (eigenSolver_.info() != Eigen::Success) {
    stop_.set(StopReason::Numerical);
    return;
  }
  const auto& ev = eigenSolver_.eigenvalues();
  const Scalar maxEv = ev.maxCoeff();
  if (!(maxEv > 0) || !std::isfinite(maxEv)) {
    stop_.set(StopReason::Numerical);
    return;
  }
  // Rounding can make tiny eigenvalues negative; keep D real and the condition finite.
  const Scalar floor = maxEv * std::numeric_limits<Scalar>::epsilon() * std::numeric_limits<Scalar>::epsilon();
  for (int i = 0; i < n; ++i) D_[i] = std::sqrt(std::max(ev[i], floor));
  B_ = eigenSolver_.eigenvectors();
  lastEigenGeneration_ = generation_;
  ++eigenCount_;
}

// --- termination -------------------------------------------------------------------------

template <typename S, int D>
template <class Ring>
void BasicCmaEs<S, D>::push(Ring& ring, std::int64_t& head, std::int64_t& count, Scalar v) {
  const auto cap = static_cast<std::int64_t>(ring.size());
  if (cap == 0) return;
  ring[head] = v;
  head = (head + 1) % cap;
  count = std::min(count + 1, cap);
}

namespace detail {
template <typename Scalar>
Scalar medianInPlace(Scalar* first, std::int64_t count) {
  const auto mid = count / 2;
  std::nth_element(first, first + mid, first + count);
  const Scalar upper = first[mid];
  if (count % 2 == 1) return upper;
  const Scalar lower = *std::max_element(first, first + mid);
  return (lower + upper) / 2;
}
}  // namespace detail

template <typename S, int D>
void BasicCmaEs<S, D>::checkTermination(std::span<const Scalar> fitness) {
  const auto& t = options_.termination;
  const int n = params_.n, lambda = params_.lambda;

  if (t.maxFevals > 0 && fevals_ >= static_cast<std::uint64_t>(t.maxFevals)) stop_.set(StopReason::MaxFevals);
  if (maxIter_ > 0 && generation_ >= static_cast<std::uint64_t>(maxIter_)) stop_.set(StopReason::MaxIter);
  if (t.fTarget && lastBest_ <= static_cast<Scalar>(*t.fTarget)) stop_.set(StopReason::FTarget);

  if (!std::isnan(lastBest_)) push(funHistory_, funHead_, funCount_, lastBest_);
  if (t.tolFun > 0 && funCount_ >= funHistoryLength_) {
    const Scalar histRange = funHistory_.maxCoeff() - funHistory_.minCoeff();
    const Scalar genRange = fitness[static_cast<std::size_t>(order_[static_cast<std::size_t>(lambda - 1)])] - lastBest_;
    if (histRange < t.tolFun && genRange < t.tolFun) stop_.set(StopReason::TolFun);  // NaN compares false
  }

  if (t.tolX > 0) {
    bool small = true;
    for (int i = 0; i < n && small; ++i)
      small = sigma_ * std::sqrt(C_(i, i)) < t.tolX && sigma_ * std::abs(pc_[i]) < t.tolX;
    if (small) stop_.set(StopReason::TolX);
  }
  if (t.tolUpSigma > 0 && sigma_ / sigma0_ > static_cast<Scalar>(t.tolUpSigma) * D_.maxCoeff())
    stop_.set(StopReason::TolUpSigma);
  if (t.tolConditionCov > 0) {
    const Scalar ratio = D_.maxCoeff() / D_.minCoeff();
    if (ratio * ratio > static_cast<Scalar>(t.tolConditionCov)) stop_.set(StopReason::ConditionCov);
  }
  if (t.noEffectAxis) {
    const int axis = static_cast<int>(generation_ % static_cast<std::uint64_t>(n));
    const Scalar step = Scalar(0.1) * sigma_ * D_[axis];
    bool noEffect = true;
    for (int k = 0; k < n && noEffect; ++k) noEffect = mean_[k] + step * B_(k, axis) == mean_[k];
    if (noEffect) stop_.set(StopReason::NoEffectAxis);
  }
  if (t.noEffectCoord) {
    for (int k = 0; k < n; ++k) {
      if (mean_[k] + Scalar(0.2) * sigma_ * std::sqrt(C_(k, k)) == mean_[k]) {
        stop_.set(StopReason::NoEffectCoord);
        break;
      }
    }
  }
  if (tolStagnation_ > 0 && !std::isnan(lastBest_) && !std::isnan(lastMedian_)) {
    std::int64_t headCopy = stagHead_, countCopy = stagCount_;
    push(stagBest_, stagHead_, stagCount_, lastBest_);
    push(stagMedian_, headCopy, countCopy, lastMedian_);
    const double minGenerations = n * (5.0 + 100.0 / lambda);
    const std::int64_t l = std::max<std::int64_t>(tolStagnation_ / 10, stagCount_ / 10);
    if (static_cast<double>(generation_) > minGenerations && stagCount_ > 100 && 2 * l < stagCount_) {
      // Window 0 = the newest l generations, window 1 = the l before them.
      auto window = [&](const FitnessVector& ring, std::int64_t w, FitnessVector& out) {
        const std::int64_t cap = ring.size();
        for (std::int64_t j = 0; j < l; ++j) out[j] = ring[((stagHead_ - 1 - (w * l + j)) % cap + cap) % cap];
        return detail::medianInPlace(out.data(), l);
      };
      const bool bestStalled = window(stagBest_, 0, scratchA_) >= window(stagBest_, 1, scratchB_);
      const bool medianStalled = window(stagMedian_, 0, scratchA_) >= window(stagMedian_, 1, scratchB_);
      if (bestStalled && medianStalled) stop_.set(StopReason::Stagnation);
    }
  }
}

// --- checkpoints -------------------------------------------------------------------------

template <typename S, int D>
template <class Archive>
void BasicCmaEs<S, D>::serialize(Archive& ar, std::uint32_t version) {
  auto& o = options_;
  auto& t = o.termination;
  ar(o.populationSize), ar(o.seed), ar(o.normalizeToBox), ar(o.maxResamplesPerCandidate);
  if (version >= 2) ar(o.separable);
  else if constexpr (Archive::kLoading) o.separable = false;
  ar(t.maxFevals), ar(t.maxIter), ar(t.fTarget), ar(t.tolFun), ar(t.tolX), ar(t.tolUpSigma), ar(t.tolConditionCov);
  ar(t.noEffectAxis), ar(t.noEffectCoord), ar(t.tolStagnation);
  bool hasBox = box_.has_value();
  ar(hasBox);
  if (Archive::kLoading && hasBox) box_.emplace();
  if (hasBox) ar(box_->lower), ar(box_->upper);

  auto& p = params_;
  ar(p.n), ar(p.lambda), ar(p.mu), ar(p.weights), ar(p.muEff), ar(p.muEffMinus), ar(p.cSigma), ar(p.dSigma);
  ar(p.cc), ar(p.c1), ar(p.cMu), ar(p.cm), ar(p.alphaMuMinus), ar(p.alphaMuEffMinus), ar(p.alphaPosDefMinus);
  ar(p.weightSum), ar(p.chiN), ar(p.eigenGap);

  ar(mean_), ar(sigma_), ar(sigma0_), ar(ps_), ar(pc_), ar(C_), ar(B_), ar(D_);
  ar(lastEigenGeneration_), ar(eigenCount_);
  ar(Z_), ar(Y_), ar(Xin_), ar(batch_.generation), ar(batch_.x), ar(pending_);
  ar(generation_), ar(fevals_), ar(bestF_), ar(lastBest_), ar(lastMedian_), ar(bestX_), ar(hasBest_);
  std::uint32_t stopBits = stop_.bits();
  ar(stopBits);
  stop_ = StopFlags(stopBits);
  ar(maxIter_), ar(tolStagnation_), ar(funHistoryLength_);
  ar(funHistory_), ar(funHead_), ar(funCount_), ar(stagBest_), ar(stagMedian_), ar(stagHead_), ar(stagCount_);
  RngState rs = rng_.state();
  ar(rs);
  rng_.setState(rs);
}

template <typename S, int D>
void BasicCmaEs<S, D>::save(const std::string& path) const {
  // A full CMA-ES writes version 1, byte for byte what every run so far wrote.
  const std::uint32_t version = options_.separable ? 2 : 1;
  checkpoint::Writer w;
  const_cast<BasicCmaEs&>(*this).serialize(w, version);  // serialize() only reads when writing
  checkpoint::Header h{};
  h.formatVersion = version;
  h.scalarBytes = sizeof(Scalar);
  h.compiledDimension = Dim;
  h.dimension = static_cast<std::uint64_t>(params_.n);
  checkpoint::writeFile(path, h, w.bytes());
}

template <typename S, int D>
void BasicCmaEs<S, D>::validateLoaded(const std::string& path) const {
  auto bad = [&](const char* what) {
    throw CheckpointError("romrl checkpoint '" + path + "': inconsistent state (" + what + ")");
  };
  const auto& p = params_;
  const auto n = p.n, lambda = p.lambda;
  if (n < 1 || lambda < 2 || p.mu != lambda / 2) bad("dimension or population");
  if (p.weights.size() != lambda) bad("weights");
  auto isVec = [&](const auto& v) { return v.size() == n; };
  auto isPop = [&](const auto& m) { return m.rows() == n && m.cols() == lambda; };
  if (!isVec(mean_) || !isVec(ps_) || !isVec(pc_) || !isVec(D_) || !isVec(bestX_)) bad("vector sizes");
  if (C_.rows() != n || C_.cols() != n || B_.rows() != n || B_.cols() != n) bad("matrix sizes");
  if (!isPop(Z_) || !isPop(Y_) || !isPop(Xin_) || !isPop(batch_.x)) bad("batch sizes");
  if (box_ && (box_->lower.size() != n || box_->upper.size() != n)) bad("box size");
  if (options_.normalizeToBox && !box_) bad("normalised without a box");
  if (!(sigma_ > 0) || !(sigma0_ > 0)) bad("step size");
  if (funHistory_.size() != funHistoryLength_ || funHead_ < 0 || funCount_ < 0 || funCount_ > funHistoryLength_ ||
      (funHistoryLength_ > 0 && funHead_ >= funHistoryLength_))
    bad("f history");
  if (stagBest_.size() != tolStagnation_ || stagMedian_.size() != tolStagnation_ || stagHead_ < 0 || stagCount_ < 0 ||
      stagCount_ > tolStagnation_ || (tolStagnation_ > 0 && stagHead_ >= tolStagnation_))
    bad("stagnation history");
}

template <typename S, int D>
auto BasicCmaEs<S, D>::fromFile(const std::string& path) -> BasicCmaEs {
  std::vector<char> payload;
  const auto h = checkpoint::readFile(path, kCheckpointVersion, sizeof(Scalar), payload, checkpoint::kMagic, "CMA-ES", 1);
  if (Dim != Eigen::Dynamic && h.dimension != static_cast<std::uint64_t>(Dim))
    throw CheckpointError("romrl checkpoint '" + path + "': dimension " + std::to_string(h.dimension) +
                          " does not match this optimizer's " + std::to_string(Dim));
  BasicCmaEs es;
  checkpoint::Reader r(payload.data(), payload.size(), path);
  es.serialize(r, h.formatVersion);
  if (r.remaining() != 0) r.fail("unread bytes at the end");
  if (static_cast<std::uint64_t>(es.params_.n) != h.dimension) r.fail("header and payload disagree on the dimension");
  es.validateLoaded(path);
  try {
    es.buildSegments();
  } catch (const std::invalid_argument&) {
    throw CheckpointError("romrl checkpoint '" + path + "': invalid box bounds");
  }
  es.allocateScratch();
  return es;
}

}  // namespace romrl::optim
