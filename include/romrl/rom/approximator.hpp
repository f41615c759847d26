#pragma once
// Feature maps φ(y, ẏ) for ROM dynamics ÿ = Θ·φ(y, ẏ).
//
// An Approximator is a small immutable object with a compile-time feature count. The
// ROM state is (y, ẏ) ∈ R^3 × R^3, y = CoM − stance contact point. Variable order
// everywhere: 0 = x, 1 = y, 2 = z, 3 = ẋ, 4 = ẏ, 5 = ż.
//
// Provided here:
//   Monomials<D>             all monomials of (y, ẏ) of degree ≤ D, lexicographic
//                            multiset order (degree 2 → 28 terms, degree 1 → 7)
//   LipTerms                 g·x/z, g·y/z with a smooth, odd guard near z = 0
//   FixedHeightLipTerms      g·x/h, g·y/h for a constant height h (default 0.8 m)
//   GaussianRbf<N>           N Gaussian radial basis functions on (y, ẏ)
//   Concat<A, B, ...>        the features of A, then those of B, ...
//   LipMonomial2             the paper's model: LipTerms ⊕ Monomials<2> (30 features)
//   FixedLipMonomial1        the reference's lighter model (9 features)
#include <Eigen/Core>

#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>

namespace romrl {

// Standard gravity, the value the reference ROM uses (9.80665 m/s², not 9.81).
inline constexpr double kStandardGravity = 9.80665;

using RomVector = Eigen::Vector3d;

template <int N>
using FeatureVector = Eigen::Matrix<double, N, 1>;
// ∂φ/∂y or ∂φ/∂ẏ: N × 3.
template <int N>
using FeatureJacobian = Eigen::Matrix<double, N, 3>;

// A compile-time feature map. `evaluate` writes φ; `evaluateWithJacobians` writes φ,
// ∂φ/∂y and ∂φ/∂ẏ. Both are const, allocation-free and noexcept.
template <class A>
concept Approximator = requires(const A& a, const RomVector& y, const RomVector& yd,
                                FeatureVector<A::kFeatures>& phi, FeatureJacobian<A::kFeatures>& dy,
                                FeatureJacobian<A::kFeatures>& dyd) {
  { A::kFeatures } -> std::convertible_to<int>;
  requires(A::kFeatures > 0);
  { a.evaluate(y, yd, phi) } noexcept;
  { a.evaluateWithJacobians(y, yd, phi, dy, dyd) } noexcept;
};

// Θ's columns that multiply one approximator's features: T(i, k) = data[i·stride + k]
// (Θ is 3 × N, row-major, as θ stores it).
struct ThetaColumns {
  const double* data;
  int stride;
  double operator()(int i, int k) const noexcept { return data[i * stride + k]; }
  ThetaColumns shifted(int k0) const noexcept { return {data + k0, stride}; }
};

// ∂ÿ/∂(y, ẏ) as one 3 × 6 block.
using RomStateJacobian = Eigen::Matrix<double, 3, 6>;

// Optional, for speed: an approximator that adds Θ·φ to ÿ and Θ·∂φ/∂(y, ẏ) to J itself,
// without forming the N × 3 feature Jacobians (the planner's collocation needs ÿ and J at
// every knot and midpoint of every evaluation). ReducedOrderModel uses it when present.
template <class A>
concept DirectJacobians = requires(const A& a, ThetaColumns T, const RomVector& y, const RomVector& yd, RomVector& ydd,
                                   RomStateJacobian& J) {
  { a.accumulateAcceleration(T, y, yd, ydd, J) } noexcept;
};

// The same from evaluateWithJacobians, for an approximator without it.
template <class A>
void accumulateAccelerationGeneric(const A& a, ThetaColumns T, const RomVector& y, const RomVector& yd, RomVector& ydd,
                                   RomStateJacobian& J) noexcept {
  constexpr int N = A::kFeatures;
  FeatureVector<N> phi;
  FeatureJacobian<N> dy, dyd;
  a.evaluateWithJacobians(y, yd, phi, dy, dyd);
  for (int k = 0; k < N; ++k)
    for (int i = 0; i < 3; ++i) {
      const double t = T(i, k);
      ydd[i] += t * phi[k];
      for (int v = 0; v < 3; ++v) {
        J(i, v) += t * dy(k, v);
        J(i, 3 + v) += t * dyd(k, v);
      }
    }
}

// Readable failure for templates that take an approximator.
template <class A>
constexpr bool checkApproximator() {
  static_assert(Approximator<A>,
                "romrl: the type is not an Approximator: it needs `static constexpr int kFeatures` and "
                "noexcept const evaluate(y, yd, phi) / evaluateWithJacobians(y, yd, phi, dphi_dy, dphi_dyd) "
                "with fixed-size Eigen outputs (FeatureVector<kFeatures>, FeatureJacobian<kFeatures>)");
  return true;
}

// ---------------------------------------------------------------------------
// Monomials
namespace detail {

constexpr int binomial(int n, int k) {
  long long r = 1;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return static_cast<int>(r);
}

// Number of monomials of degree ≤ D in V variables: C(V + D, D).
constexpr int monomialCount(int vars, int degree) { return binomial(vars + degree, degree); }

template <int V, int D>
struct MonomialTable {
  static constexpr int kCount = monomialCount(V, D);
  // Each monomial is a non-decreasing list of variable indices, padded with -1.
  std::array<std::array<int, (D > 0 ? D : 1)>, kCount> factors{};
  std::array<int, kCount> degree{};

  // Depth-first enumeration emits a prefix before its extensions and tries smaller
  // variables first: exactly the lexicographic order of sorted multisets (the order of
  // a std::set<std::multiset<int>>), so {} < {0} < {0,0} < {0,1} < … < {1} < {1,1} < ….
  constexpr MonomialTable() {
    int next = 0;
    std::array<int, (D > 0 ? D : 1)> current{};
    for (auto& c : current) c = -1;
    emit(current, 0, 0, next);
  }

 private:
  constexpr void emit(std::array<int, (D > 0 ? D : 1)>& current, int depth, int minVar, int& next) {
    factors[next] = current;
    degree[next] = depth;
    ++next;
    if (depth == D) return;
    for (int v = minVar; v < V; ++v) {
      current[depth] = v;
      emit(current, depth + 1, v, next);
      current[depth] = -1;
    }
  }
};

}  // namespace detail

template <int Degree>
class Monomials {
  static_assert(Degree >= 0 && Degree <= 6, "romrl::Monomials: degree must be in [0, 6]");

 public:
  static constexpr int kVariables = 6;
  static constexpr int kDegree = Degree;
  static constexpr detail::MonomialTable<kVariables, Degree> kTable{};
  static constexpr int kFeatures = detail::monomialCount(kVariables, Degree);

  // Variable indices of monomial k (length = its degree).
  static constexpr int degreeOf(int k) { return kTable.degree[k]; }
  static constexpr int factor(int k, int j) { return kTable.factors[k][j]; }

  void evaluate(const RomVector& y, const RomVector& yd, FeatureVector<kFeatures>& phi) const noexcept {
    const std::array<double, 6> s{y[0], y[1], y[2], yd[0], yd[1], yd[2]};
    for (int k = 0; k < kFeatures; ++k) {
      double p = 1.0;
      for (int j = 0; j < kTable.degree[k]; ++j) p *= s[kTable.factors[k][j]];
      phi[k] = p;
    }
  }

  void evaluateWithJacobians(const RomVector& y, const RomVector& yd, FeatureVector<kFeatures>& phi,
                             FeatureJacobian<kFeatures>& dphiDy,
                             FeatureJacobian<kFeatures>& dphiDyd) const noexcept {
    const std::array<double, 6> s{y[0], y[1], y[2], yd[0], yd[1], yd[2]};
    dphiDy.setZero();
    dphiDyd.setZero();
    for (int k = 0; k < kFeatures; ++k) {
      const int deg = kTable.degree[k];
      double p = 1.0;
      for (int j = 0; j < deg; ++j) p *= s[kTable.factors[k][j]];
      phi[k] = p;
      // Product rule over the factors: d/ds_v Π s_f = Σ_{j: f_j = v} Π_{l ≠ j} s_{f_l}.
      // Computed without division so that zero variables are exact.
      for (int j = 0; j < deg; ++j) {
        double others = 1.0;
        for (int l = 0; l < deg; ++l)
          if (l != j) others *= s[kTable.factors[k][l]];
        const int v = kTable.factors[k][j];
        if (v < 3)
          dphiDy(k, v) += others;
        else
          dphiDyd(k, v - 3) += others;
      }
    }
  }

  // ÿ += Θφ, J += Θ∂φ/∂s by the same product rule, a column of Θ at a time; unrolled
  // over the monomials at compile time (the table is constexpr), so each term is a few
  // multiply-adds with fixed indices.
  void accumulateAcceleration(ThetaColumns T, const RomVector& y, const RomVector& yd, RomVector& ydd,
                              RomStateJacobian& J) const noexcept {
    const std::array<double, 6> s{y[0], y[1], y[2], yd[0], yd[1], yd[2]};
    [&]<int... K>(std::integer_sequence<int, K...>) {
      (accumulateTerm<K>(T, s, ydd, J), ...);
    }(std::make_integer_sequence<int, kFeatures>{});
  }

 private:
  template <int K>
  static void accumulateTerm(ThetaColumns T, const std::array<double, 6>& s, RomVector& ydd,
                             RomStateJacobian& J) noexcept {
    constexpr int deg = kTable.degree[K];
    const Eigen::Vector3d t(T(0, K), T(1, K), T(2, K));
    double p = 1.0;
    for (int j = 0; j < deg; ++j) p *= s[kTable.factors[K][j]];
    ydd += p * t;
    for (int j = 0; j < deg; ++j) {
      double others = 1.0;
      for (int l = 0; l < deg; ++l)
        if (l != j) others *= s[kTable.factors[K][l]];
      J.col(kTable.factors[K][j]) += others * t;
    }
  }
};

// ---------------------------------------------------------------------------
// LIP terms

// g·x/z and g·y/z. The exact 1/z is used for |z| ≥ zGuard; inside the guard band 1/z is
// replaced by the odd cubic w(z) = z·(2·z_g² − z²)/z_g⁴, which matches 1/z in value and
// slope at ±z_g (C¹), is 0 at z = 0, has the sign of z and is bounded by ≈1.09/z_g. So
// the features stay finite and smooth for any z, keep the sign of the pendulum
// (no spurious flip as a hard clamp of 1/z would give), and are exact — θ0 gives the LIP
// ODE to the last bit — at every height the planner allows (z ≥ 0.5 m ≫ z_g = 0.05 m).
// (The reference substitutes z = 1e-8 when z == 0 exactly, i.e. a 1e9 spike.)
class LipTerms {
 public:
  static constexpr int kFeatures = 2;

  explicit LipTerms(double gravity = kStandardGravity, double zGuard = 0.05) noexcept
      : g_(gravity), zg_(zGuard) {}

  double gravity() const noexcept { return g_; }
  double zGuard() const noexcept { return zg_; }

  // Guarded 1/z and its derivative.
  void inverseHeight(double z, double& w, double& dw) const noexcept {
    if (std::abs(z) >= zg_) {
      w = 1.0 / z;
      dw = -w * w;
    } else {
      const double zg2 = zg_ * zg_, zg4 = zg2 * zg2;
      w = z * (2.0 * zg2 - z * z) / zg4;
      dw = (2.0 * zg2 - 3.0 * z * z) / zg4;
    }
  }

  void evaluate(const RomVector& y, const RomVector&, FeatureVector<2>& phi) const noexcept {
    double w, dw;
    inverseHeight(y[2], w, dw);
    phi[0] = g_ * y[0] * w;
    phi[1] = g_ * y[1] * w;
  }

  void evaluateWithJacobians(const RomVector& y, const RomVector&, FeatureVector<2>& phi, FeatureJacobian<2>& dy,
                             FeatureJacobian<2>& dyd) const noexcept {
    double w, dw;
    inverseHeight(y[2], w, dw);
    phi[0] = g_ * y[0] * w;
    phi[1] = g_ * y[1] * w;
    dy << g_ * w, 0.0, g_ * y[0] * dw,  //
        0.0, g_ * w, g_ * y[1] * dw;
    dyd.setZero();
  }

  void accumulateAcceleration(ThetaColumns T, const RomVector& y, const RomVector&, RomVector& ydd,
                              RomStateJacobian& J) const noexcept {
    double w, dw;
    inverseHeight(y[2], w, dw);
    const Eigen::Vector3d t0(T(0, 0), T(1, 0), T(2, 0)), t1(T(0, 1), T(1, 1), T(2, 1));
    ydd += (g_ * y[0] * w) * t0 + (g_ * y[1] * w) * t1;
    J.col(0) += (g_ * w) * t0;
    J.col(1) += (g_ * w) * t1;
    J.col(2) += (g_ * y[0] * dw) * t0 + (g_ * y[1] * dw) * t1;
  }

 private:
  double g_;
  double zg_;
};

// g·x/h and g·y/h with a fixed height h (the reference's rom_option 32 uses h = 0.8 m).
class FixedHeightLipTerms {
 public:
  static constexpr int kFeatures = 2;

  explicit FixedHeightLipTerms(double height = 0.8, double gravity = kStandardGravity) noexcept
      : gOverH_(gravity / height) {}

  void evaluate(const RomVector& y, const RomVector&, FeatureVector<2>& phi) const noexcept {
    phi[0] = gOverH_ * y[0];
    phi[1] = gOverH_ * y[1];
  }
  void evaluateWithJacobians(const RomVector& y, const RomVector&, FeatureVector<2>& phi, FeatureJacobian<2>& dy,
                             FeatureJacobian<2>& dyd) const noexcept {
    phi[0] = gOverH_ * y[0];
    phi[1] = gOverH_ * y[1];
    dy << gOverH_, 0.0, 0.0, 0.0, gOverH_, 0.0;
    dyd.setZero();
  }

 private:
  double gOverH_;
};

// ---------------------------------------------------------------------------
// Gaussian radial basis functions on the 6-vector s = (y, ẏ):
//   φ_k = exp(−½ Σ_j ((s_j − c_kj) / σ_j)²)
// with centres c_k and one length scale σ_j per variable (shared by all centres).
template <int N>
class GaussianRbf {
  static_assert(N > 0, "romrl::GaussianRbf needs at least one centre");

 public:
  static constexpr int kFeatures = N;
  using Centres = Eigen::Matrix<double, N, 6>;
  using Scales = Eigen::Matrix<double, 1, 6>;

  GaussianRbf(const Centres& centres, const Scales& scales) noexcept
      : centres_(centres), invScale_(scales.cwiseInverse()) {}

  const Centres& centres() const noexcept { return centres_; }

  void evaluate(const RomVector& y, const RomVector& yd, FeatureVector<N>& phi) const noexcept {
    Eigen::Matrix<double, 1, 6> s;
    s << y.transpose(), yd.transpose();
    for (int k = 0; k < N; ++k)
      phi[k] = std::exp(-0.5 * ((s - centres_.row(k)).cwiseProduct(invScale_)).squaredNorm());
  }

  void evaluateWithJacobians(const RomVector& y, const RomVector& yd, FeatureVector<N>& phi, FeatureJacobian<N>& dy,
                             FeatureJacobian<N>& dyd) const noexcept {
    Eigen::Matrix<double, 1, 6> s;
    s << y.transpose(), yd.transpose();
    for (int k = 0; k < N; ++k) {
      const Eigen::Matrix<double, 1, 6> u = (s - centres_.row(k)).cwiseProduct(invScale_);
      const double v = std::exp(-0.5 * u.squaredNorm());
      phi[k] = v;
      // ∂φ_k/∂s_j = −φ_k · u_j / σ_j
      const Eigen::Matrix<double, 1, 6> d = -v * u.cwiseProduct(invScale_);
      dy.row(k) = d.template head<3>();
      dyd.row(k) = d.template tail<3>();
    }
  }

 private:
  Centres centres_;
  Scales invScale_;
};

// ---------------------------------------------------------------------------
// Concatenation: φ = [φ_A; φ_B; …].
template <class... Parts>
class Concat {
  static_assert(sizeof...(Parts) >= 1, "romrl::Concat needs at least one part");
  static_assert((Approximator<Parts> && ...), "romrl::Concat: every part must be an Approximator");

 public:
  static constexpr int kFeatures = (Parts::kFeatures + ...);

  Concat() = default;
  explicit Concat(Parts... parts) : parts_(std::move(parts)...) {}

  template <std::size_t I>
  const auto& part() const noexcept {
    return std::get<I>(parts_);
  }

  void evaluate(const RomVector& y, const RomVector& yd, FeatureVector<kFeatures>& phi) const noexcept {
    evaluateParts(y, yd, phi, std::index_sequence_for<Parts...>{});
  }

  void evaluateWithJacobians(const RomVector& y, const RomVector& yd, FeatureVector<kFeatures>& phi,
                             FeatureJacobian<kFeatures>& dy, FeatureJacobian<kFeatures>& dyd) const noexcept {
    jacobianParts(y, yd, phi, dy, dyd, std::index_sequence_for<Parts...>{});
  }

  // Each part adds its own share (directly where it can).
  void accumulateAcceleration(ThetaColumns T, const RomVector& y, const RomVector& yd, RomVector& ydd,
                              RomStateJacobian& J) const noexcept {
    accumulateParts(T, y, yd, ydd, J, std::index_sequence_for<Parts...>{});
  }

 private:
  template <std::size_t... I>
  void accumulateParts(ThetaColumns T, const RomVector& y, const RomVector& yd, RomVector& ydd, RomStateJacobian& J,
                       std::index_sequence<I...>) const noexcept {
    (accumulateOne<I>(T.shifted(offset<I>()), y, yd, ydd, J), ...);
  }
  template <std::size_t I>
  void accumulateOne(ThetaColumns T, const RomVector& y, const RomVector& yd, RomVector& ydd,
                     RomStateJacobian& J) const noexcept {
    using P = std::tuple_element_t<I, std::tuple<Parts...>>;
    if constexpr (DirectJacobians<P>)
      std::get<I>(parts_).accumulateAcceleration(T, y, yd, ydd, J);
    else
      accumulateAccelerationGeneric(std::get<I>(parts_), T, y, yd, ydd, J);
  }

  template <std::size_t I>
  static constexpr int offset() {
    constexpr int sizes[] = {Parts::kFeatures...};
    int o = 0;
    for (std::size_t i = 0; i < I; ++i) o += sizes[i];
    return o;
  }

  template <std::size_t... I>
  void evaluateParts(const RomVector& y, const RomVector& yd, FeatureVector<kFeatures>& phi,
                     std::index_sequence<I...>) const noexcept {
    (evaluateOne<I>(y, yd, phi), ...);
  }
  template <std::size_t I>
  void evaluateOne(const RomVector& y, const RomVector& yd, FeatureVector<kFeatures>& phi) const noexcept {
    using P = std::tuple_element_t<I, std::tuple<Parts...>>;
    FeatureVector<P::kFeatures> local;
    std::get<I>(parts_).evaluate(y, yd, local);
    phi.template segment<P::kFeatures>(offset<I>()) = local;
  }

  template <std::size_t... I>
  void jacobianParts(const RomVector& y, const RomVector& yd, FeatureVector<kFeatures>& phi,
                     FeatureJacobian<kFeatures>& dy, FeatureJacobian<kFeatures>& dyd,
                     std::index_sequence<I...>) const noexcept {
    (jacobianOne<I>(y, yd, phi, dy, dyd), ...);
  }
  template <std::size_t I>
  void jacobianOne(const RomVector& y, const RomVector& yd, FeatureVector<kFeatures>& phi,
                   FeatureJacobian<kFeatures>& dy, FeatureJacobian<kFeatures>& dyd) const noexcept {
    using P = std::tuple_element_t<I, std::tuple<Parts...>>;
    FeatureVector<P::kFeatures> lphi;
    FeatureJacobian<P::kFeatures> ldy, ldyd;
    std::get<I>(parts_).evaluateWithJacobians(y, yd, lphi, ldy, ldyd);
    phi.template segment<P::kFeatures>(offset<I>()) = lphi;
    dy.template middleRows<P::kFeatures>(offset<I>()) = ldy;
    dyd.template middleRows<P::kFeatures>(offset<I>()) = ldyd;
  }

  std::tuple<Parts...> parts_;
};

// The paper's model (reference rom_option 30): 30 features, θ ∈ R^90.
using LipMonomial2 = Concat<LipTerms, Monomials<2>>;
// The reference's lighter model (rom_option 32): 9 features, θ ∈ R^27.
using FixedLipMonomial1 = Concat<FixedHeightLipTerms, Monomials<1>>;
// LIP-initialisable RBF model: g·x/z, g·y/z, then N Gaussians.
template <int N>
using LipRbf = Concat<LipTerms, GaussianRbf<N>>;

// Whether the first two features are the LIP terms g·x/z, g·y/z (or their fixed-height
// version), so that θ0 = "1 on feature 0 of ẍ and feature 1 of ÿ" is the LIP.
template <class A>
struct LeadsWithLipTerms : std::false_type {};
template <>
struct LeadsWithLipTerms<LipTerms> : std::true_type {};
template <>
struct LeadsWithLipTerms<FixedHeightLipTerms> : std::true_type {};
template <class First, class... Rest>
struct LeadsWithLipTerms<Concat<First, Rest...>> : LeadsWithLipTerms<First> {};

}  // namespace romrl
