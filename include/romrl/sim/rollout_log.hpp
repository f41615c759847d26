#pragma once
// A rollout log: rows of (t, q, v, u, contact forces) recorded at a chosen rate and
// written as CSV with a header naming every column.
#include <Eigen/Core>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

namespace romrl {

class RolloutLog {
 public:
  // `rate` in Hz (rows per simulated second); columns are named once by the simulator.
  explicit RolloutLog(double rate = 100.0) : period_(1.0 / rate) {}

  void setColumns(std::vector<std::string> names) { names_ = std::move(names); }
  const std::vector<std::string>& columns() const { return names_; }
  double period() const { return period_; }
  std::size_t rows() const { return names_.empty() ? 0 : data_.size() / names_.size(); }
  double at(std::size_t row, std::size_t col) const { return data_[row * names_.size() + col]; }

  // True when a row is due at time t (the first call always records).
  bool due(double t) const { return !(t < next_ - 1e-9); }
  template <class Q, class V, class U, class F>
  void record(double t, const Q& q, const V& v, const U& u, const F& contactForces) {
    data_.push_back(t);
    for (Eigen::Index i = 0; i < q.size(); ++i) data_.push_back(q[i]);
    for (Eigen::Index i = 0; i < v.size(); ++i) data_.push_back(v[i]);
    for (Eigen::Index i = 0; i < u.size(); ++i) data_.push_back(u[i]);
    for (Eigen::Index j = 0; j < contactForces.cols(); ++j)
      for (Eigen::Index i = 0; i < contactForces.rows(); ++i) data_.push_back(contactForces(i, j));
    next_ = (std::floor(t / period_ + 1e-9) + 1.0) * period_;
  }
  void clear() {
    data_.clear();
    next_ = -1e300;
  }
  void reserve(std::size_t rows) { data_.reserve(rows * (names_.empty() ? 64 : names_.size())); }

  // Returns false if the file cannot be written.
  bool writeCsv(const std::string& path) const {
    std::ofstream out(path);
    if (!out) return false;
    for (std::size_t i = 0; i < names_.size(); ++i) out << (i ? "," : "") << names_[i];
    out << "\n";
    out.precision(10);
    const std::size_t n = names_.size();
    for (std::size_t r = 0; r < rows(); ++r) {
      for (std::size_t c = 0; c < n; ++c) out << (c ? "," : "") << data_[r * n + c];
      out << "\n";
    }
    return static_cast<bool>(out);
  }

 private:
  double period_;
  double next_ = -1e300;
  std::vector<std::string> names_;
  std::vector<double> data_;
};

}  // namespace romrl
