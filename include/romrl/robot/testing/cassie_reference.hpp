#pragma once
// Simbody's own paths through the Cassie model: the references the model's fast paths
// (setState's array reads, the recursive mass matrix and bias forces) are tested and
// benchmarked against. Not for control code: they allocate or realize more than needed.
#include <Eigen/Core>

#include "romrl/robot/cassie_model.hpp"

namespace romrl::testing {

struct CassieReference {
  // As setState, reading Simbody's caches through one accessor call per body and
  // realizing both stages at once.
  template <class V>
  static void setState(const CassieModel<V>& model, typename CassieModel<V>::Data& data,
                       const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v) {
    model.setStateReference(data, q, v);
  }
  // Simbody's rigid-body mass matrix (no reflected inertia; the fast path is massMatrix()).
  template <class V>
  static void massMatrix(const CassieModel<V>& model, typename CassieModel<V>::Data& data,
                         Eigen::Ref<Eigen::MatrixXd> M) {
    model.simbodyMassMatrix(data, M);
  }
  // h from Simbody's inverse dynamics (allocates; the fast path is biasForces()).
  template <class V>
  static void biasForces(const CassieModel<V>& model, typename CassieModel<V>::Data& data,
                         Eigen::Ref<Eigen::VectorXd> h) {
    model.simbodyBiasForces(data, h);
  }
};

}  // namespace romrl::testing
