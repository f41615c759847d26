#pragma once
// Cholesky factorization of a symmetric positive-definite matrix with an arrow structure,
//
//       [ R   C₁ᵀ  C₂ᵀ … ]     R: the root block (Root × Root),
//   M = [ C₁  D₁   0     ]     Dᵢ: Branches diagonal blocks of Branch × Branch,
//       [ C₂  0    D₂    ]     zero between any two of them,
//       [ ⋮             ⋱ ]
//
// which the joint-space mass matrix of a floating base carrying identical, independent
// branches has (a legged robot: the base's six speeds, then one block per leg; joints of
// different legs are never each other's ancestors), and so has a step matrix M + h·C + h²·K
// whose extra terms act within one leg (joint springs and dampers, one foot's contact).
//
// Eliminating the branches first leaves no fill-in: with Dᵢ = Lᵢ Lᵢᵀ and Yᵢ = Lᵢ⁻¹ Cᵢ, the
// root's Schur complement S = R − Σ Yᵢᵀ Yᵢ is Root × Root, and a solve is
//   zᵢ = Lᵢ⁻¹ gᵢ,  x_R = S⁻¹ (g_R − Σ Yᵢᵀ zᵢ),  xᵢ = Lᵢ⁻ᵀ (zᵢ − Yᵢ x_R),
// all on compile-time sizes (Eigen unrolls the small triangular solves), and a branch whose
// right-hand side is zero (a unit torque column, one leg's loop closure) is skipped in the
// forward half. At Cassie's sizes this is several times cheaper than a dense dynamic-size
// LLT. Only the lower triangle of M is read, as Eigen::LLT does. A matrix whose branch
// blocks are not exactly uncoupled is factored densely instead (same results to rounding).
#include <array>

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace romrl {

// The same interface over Eigen::LLT, for matrices without that structure.
class DenseCholesky {
 public:
  explicit DenseCholesky(Eigen::Index n = 0) : llt_(n) {}
  template <class Derived>
  bool compute(const Eigen::MatrixBase<Derived>& M) {
    llt_.compute(M);
    return llt_.info() == Eigen::Success;
  }
  template <class Derived>
  void solveInPlace(Eigen::MatrixBase<Derived>& X) const {
    llt_.solveInPlace(X);
  }
  template <class Derived>
  void solveInPlace(Eigen::MatrixBase<Derived>&& X) const {
    llt_.solveInPlace(X);
  }

 private:
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

template <int Root, int Branch, int Branches>
class ArrowCholesky {
  static_assert(Root > 0 && Branch > 0 && Branches > 0, "ArrowCholesky: block sizes must be positive");

 public:
  static constexpr int kSize = Root + Branch * Branches;
  using RootMatrix = Eigen::Matrix<double, Root, Root>;
  using BranchMatrix = Eigen::Matrix<double, Branch, Branch>;
  using Coupling = Eigen::Matrix<double, Branch, Root>;
  using RootVector = Eigen::Matrix<double, Root, 1>;
  using BranchVector = Eigen::Matrix<double, Branch, 1>;

  ArrowCholesky() : dense_(kSize) {}
  explicit ArrowCholesky([[maybe_unused]] Eigen::Index n) : ArrowCholesky() { eigen_assert(n == kSize); }

  // Returns false when M is not positive definite (as Eigen::LLT's NumericalIssue).
  template <class Derived>
  bool compute(const Eigen::MatrixBase<Derived>& M) {
    eigen_assert(M.rows() == kSize && M.cols() == kSize);
    ok_ = false;
    arrow_ = isArrow(M);
    if (!arrow_) {
      dense_.compute(M);
      ok_ = dense_.info() == Eigen::Success;
      return ok_;
    }
    RootMatrix S = M.template topLeftCorner<Root, Root>().template selfadjointView<Eigen::Lower>();
    for (int b = 0; b < Branches; ++b) {
      const int o = Root + b * Branch;
      leaf_[b].compute(M.template block<Branch, Branch>(o, o));
      if (leaf_[b].info() != Eigen::Success) return false;
      Y_[b] = M.template block<Branch, Root>(o, 0);
      leaf_[b].matrixL().solveInPlace(Y_[b]);
      S.noalias() -= Y_[b].transpose() * Y_[b];
    }
    root_.compute(S);
    ok_ = root_.info() == Eigen::Success;
    return ok_;
  }

  bool ok() const { return ok_; }
  bool usedArrow() const { return arrow_; }  // false: the dense fallback factored the last M

  // X ← M⁻¹ X (kSize rows, any number of columns).
  template <class Derived>
  void solveInPlace(Eigen::MatrixBase<Derived>& X) const {
    eigen_assert(ok_ && X.rows() == kSize);
    if (!arrow_) {
      dense_.solveInPlace(X);
      return;
    }
    for (Eigen::Index c = 0; c < X.cols(); ++c) solveColumn(X.col(c));
  }
  template <class Derived>
  void solveInPlace(Eigen::MatrixBase<Derived>&& X) const {
    solveInPlace(X);
  }

 private:
  template <class Derived>
  static bool isArrow(const Eigen::MatrixBase<Derived>& M) {
    for (int a = 1; a < Branches; ++a)
      for (int b = 0; b < a; ++b)
        if (!M.template block<Branch, Branch>(Root + a * Branch, Root + b * Branch).isZero(0.0)) return false;
    return true;
  }

  template <class Col>
  void solveColumn(Col x) const {
    RootVector t = x.template head<Root>();
    std::array<BranchVector, Branches> z;
    std::array<bool, Branches> zero;
    for (int b = 0; b < Branches; ++b) {
      z[b] = x.template segment<Branch>(Root + b * Branch);
      zero[b] = z[b].isZero(0.0);
      if (zero[b]) continue;
      leaf_[b].matrixL().solveInPlace(z[b]);
      t.noalias() -= Y_[b].transpose() * z[b];
    }
    root_.solveInPlace(t);
    x.template head<Root>() = t;
    for (int b = 0; b < Branches; ++b) {
      if (zero[b])
        z[b].noalias() = -Y_[b] * t;
      else
        z[b].noalias() -= Y_[b] * t;
      leaf_[b].matrixU().solveInPlace(z[b]);
      x.template segment<Branch>(Root + b * Branch) = z[b];
    }
  }

  std::array<Eigen::LLT<BranchMatrix>, Branches> leaf_;
  std::array<Coupling, Branches> Y_;
  Eigen::LLT<RootMatrix> root_;
  Eigen::LLT<Eigen::MatrixXd> dense_;
  bool ok_ = false, arrow_ = false;
};

}  // namespace romrl
