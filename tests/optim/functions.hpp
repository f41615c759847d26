#pragma once
// Benchmark functions of the CMA-ES tests (definitions as in CMAES-NOTES §3.3, start A).
#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <string>

namespace romrl::test {

enum class Fn { Sphere, Ellipsoid, Rosenbrock, Cigar, Tablet, DiffPow, Rastrigin };

inline const char* fnName(Fn f) {
  switch (f) {
    case Fn::Sphere: return "sphere";
    case Fn::Ellipsoid: return "elli";
    case Fn::Rosenbrock: return "rosen";
    case Fn::Cigar: return "cigar";
    case Fn::Tablet: return "tablet";
    case Fn::DiffPow: return "diffpow";
    case Fn::Rastrigin: return "rastrigin";
  }
  return "?";
}

// Coefficients are precomputed, so evaluating costs O(n) flops and the tests measure the optimizer.
class TestFunction {
 public:
  TestFunction(Fn fn, int n) : fn_(fn), n_(n), coef_(n) {
    for (int i = 0; i < n; ++i) {
      const double t = n > 1 ? static_cast<double>(i) / (n - 1) : 0.0;
      coef_[i] = fn == Fn::Ellipsoid ? std::pow(1e6, t) : fn == Fn::DiffPow ? 2.0 + 10.0 * t : 1.0;
    }
  }
  template <class V>
  double operator()(const V& x) const {
    double s = 0;
    switch (fn_) {
      case Fn::Sphere:
        return x.squaredNorm();
      case Fn::Ellipsoid:
        for (int i = 0; i < n_; ++i) s += coef_[i] * x[i] * x[i];
        return s;
      case Fn::Rosenbrock:
        for (int i = 0; i + 1 < n_; ++i) {
          const double a = x[i] * x[i] - x[i + 1], b = x[i] - 1;
          s += 100 * a * a + b * b;
        }
        return s;
      case Fn::Cigar:
        for (int i = 1; i < n_; ++i) s += x[i] * x[i];
        return x[0] * x[0] + 1e6 * s;
      case Fn::Tablet:
        for (int i = 1; i < n_; ++i) s += x[i] * x[i];
        return 1e6 * x[0] * x[0] + s;
      case Fn::DiffPow:
        for (int i = 0; i < n_; ++i) s += std::pow(std::abs(x[i]), coef_[i]);
        return s;
      case Fn::Rastrigin:
        for (int i = 0; i < n_; ++i) s += x[i] * x[i] - 10 * std::cos(2 * std::numbers::pi * x[i]);
        return 10.0 * n_ + s;
    }
    return 0;
  }
  Fn fn() const { return fn_; }
  int n() const { return n_; }

 private:
  Fn fn_;
  int n_;
  Eigen::VectorXd coef_;
};

}  // namespace romrl::test
