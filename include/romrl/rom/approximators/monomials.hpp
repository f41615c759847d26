#pragma once
// Monomials<D>: all monomials of (y, ẏ) of degree ≤ D, lexicographic multiset order
// (degree 2 → 28 terms, degree 1 → 7).
#include <array>
#include <cstddef>

#include "romrl/rom/approximators/concept.hpp"

namespace romrl {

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

}  // namespace romrl
