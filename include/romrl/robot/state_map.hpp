#pragma once
// Maps the state of one robot model onto another model of the same robot with fewer
// joints, by coordinate name: e.g. the springed Cassie (q ∈ R^23) onto the fixed-spring
// Cassie (q ∈ R^19), whose spring joints are welded at zero deflection. The walking
// controller's QP runs on the fixed-spring model while the state comes from the springed
// robot (the reference pipeline does the same): the QP then does not try to control the
// fast passive spring modes, which it cannot (see docs/control.md).
#include <Eigen/Core>

#include <stdexcept>
#include <string>
#include <vector>

namespace romrl {

class StateMap {
 public:
  // Every coordinate of `to` must exist, by name, in `from`; throws std::invalid_argument
  // otherwise (construction time, before any loop).
  template <class From, class To>
  StateMap(const From& from, const To& to) : qIndex_(static_cast<std::size_t>(to.nq())), vIndex_(static_cast<std::size_t>(to.nv())) {
    for (int i = 0; i < to.nq(); ++i) {
      const int j = from.positionIndex(to.positionName(i));
      if (j < 0) throw std::invalid_argument("StateMap: no position coordinate '" + to.positionName(i) + "' in the source model");
      qIndex_[static_cast<std::size_t>(i)] = j;
    }
    for (int i = 0; i < to.nv(); ++i) {
      const int j = from.velocityIndex(to.velocityName(i));
      if (j < 0) throw std::invalid_argument("StateMap: no velocity coordinate '" + to.velocityName(i) + "' in the source model");
      vIndex_[static_cast<std::size_t>(i)] = j;
    }
  }
  // Adds the source coordinate `fromJoint` (absent in the target) onto the target joint
  // `intoJoint`, position and velocity: a series spring whose axis is parallel to a
  // joint next to it is folded into that joint, so that the distal links keep their
  // orientation (Cassie: the knee spring into the knee; the foot then lands within a few
  // millimetres of where the springed kinematics put it instead of centimetres off).
  template <class From, class To>
  void fold(const From& from, const To& to, const std::string& fromJoint, const std::string& intoJoint) {
    const int fq = from.positionIndex(fromJoint), fv = from.velocityIndex(fromJoint);
    const int tq = to.positionIndex(intoJoint), tv = to.velocityIndex(intoJoint);
    if (fq < 0 || fv < 0 || tq < 0 || tv < 0)
      throw std::invalid_argument("StateMap::fold: no joint '" + fromJoint + "' in the source or '" + intoJoint + "' in the target");
    folds_.push_back({fq, fv, tq, tv});
  }

  // No allocation: qTo and vTo must already have the target sizes.
  void map(const Eigen::Ref<const Eigen::VectorXd>& qFrom, const Eigen::Ref<const Eigen::VectorXd>& vFrom,
           Eigen::Ref<Eigen::VectorXd> qTo, Eigen::Ref<Eigen::VectorXd> vTo) const noexcept {
    for (std::size_t i = 0; i < qIndex_.size(); ++i) qTo[static_cast<Eigen::Index>(i)] = qFrom[qIndex_[i]];
    for (std::size_t i = 0; i < vIndex_.size(); ++i) vTo[static_cast<Eigen::Index>(i)] = vFrom[vIndex_[i]];
    for (const Fold& f : folds_) {
      qTo[f.toQ] += qFrom[f.fromQ];
      vTo[f.toV] += vFrom[f.fromV];
    }
  }
  int nq() const noexcept { return static_cast<int>(qIndex_.size()); }
  int nv() const noexcept { return static_cast<int>(vIndex_.size()); }

 private:
  struct Fold {
    int fromQ, fromV, toQ, toV;
  };
  std::vector<int> qIndex_, vIndex_;
  std::vector<Fold> folds_;
};

}  // namespace romrl
