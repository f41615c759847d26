#pragma once
// What the CassieModel definitions share: the Simbody system with the per-body tables the
// model's own kinematics read (CassieSystem), the per-thread workspace behind Data
// (CassieWorkspace), and the Eigen ↔ SimTK conversions. Part of cassie_model_impl.hpp.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>

#include "romrl/robot/cassie_model.hpp"
#include "romrl/robot/detail/urdf_simbody.hpp"

namespace romrl {
namespace detail {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

inline Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d S;
  S << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return S;
}
inline Eigen::Vector3d toEigen(const SimTK::Vec3& v) { return {v[0], v[1], v[2]}; }
inline SimTK::Vec3 toSimTK(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
// SimTK::Mat33 (and Rotation) store their 9 elements column-major, as Eigen does.
static_assert(sizeof(SimTK::Rotation) == 9 * sizeof(double), "SimTK::Rotation layout");
inline Eigen::Matrix3d toEigen(const SimTK::Rotation& m) {
  return Eigen::Map<const Eigen::Matrix3d>(reinterpret_cast<const double*>(&m));
}

struct CassieSystem {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  UrdfTree tree;
  SimTK::State defaultState;
  int nq = 0, nv = 0, nb = 0;
  std::vector<int> uStart, uCount;           // per mobod
  std::vector<int> mbxOffset;                // per mobod: MobilizedBodyIndex − that of mobods[0]
  std::vector<std::vector<int>> ancestors;   // per mobod: itself, parent, ..., root
  std::vector<Eigen::Vector3d> axisB, comB;  // per mobod, body frame
  // Per mobod, for the recursive kinematics: Simbody's joint frames, X_PF (inboard, in the
  // parent body; Ground for the root) and X_MB = X_BM⁻¹ (outboard), and the first q index.
  // A pin turns F into M about their common z axis; the root's X_FM is its quaternion and
  // position.
  std::vector<Eigen::Matrix3d> R_PF, R_MB;
  std::vector<Eigen::Vector3d> p_PF, p_MB;
  std::vector<int> qStart;
  std::vector<Eigen::Matrix3d> inertiaB;     // about the CoM, body frame
  std::vector<double> massB;
  std::vector<int> linkMobod;                // per link
  std::vector<Eigen::Matrix3d> linkR;        // R_BL per link
  std::vector<Eigen::Vector3d> linkP;        // p_BL per link
  std::vector<std::string> qNames, vNames, actNames;
  std::vector<int> springV;                  // v indices of the spring joints
  std::vector<double> springK;
  double totalMass = 0;
  struct Rod {
    int thighLink, heelLink;
    Eigen::Vector3d pThigh, pHeel;  // in the link frames
  } rods[2];
};

struct CassieWorkspace {
  SimTK::State state;
  Eigen::VectorXd q, v;
  std::vector<Eigen::Matrix3d> R;       // R_WB per mobod
  std::vector<Eigen::Vector3d> p, w, vo, c;  // origin, angular vel, origin vel, CoM (world)
  std::vector<Eigen::Vector3d> aBias, alphaBias;  // Coriolis acceleration of the origin
  std::vector<double> subMass;
  std::vector<Eigen::Vector3d> subMc;
  std::vector<Matrix6d> Ic;
  std::vector<Eigen::Matrix<double, 6, 1>> wrench;
  Eigen::Matrix<double, 6, Eigen::Dynamic> S;  // world motion subspace about the origin
  Eigen::Vector3d com{0, 0, 0}, comVel{0, 0, 0};
  Eigen::MatrixXd M, comJ, loopJ;
  Eigen::VectorXd h, g, passive;
  Eigen::Vector3d comJdv{0, 0, 0};
  Eigen::Vector2d loopJdv{0, 0}, loopErr{0, 0};
  bool haveM = false, haveH = false, haveG = false, haveComJ = false, haveComJdv = false, haveLoop = false,
       haveLoopJdv = false;
  // setStateLazy(): the velocity level (Simbody's velocity stage and w, vo, the Coriolis
  // terms, comVel) is computed on the first query that reads it.
  bool velocityPending = false;
  // Simbody keeps X_GB, V_GB and the total Coriolis accelerations in arrays indexed by
  // MobilizedBodyIndex; when they are contiguous (checked once in makeData) one accessor
  // call per array replaces one per body (each a cache lookup with a dynamic_cast). The
  // numbers read are the same either way.
  bool contiguousCaches = false;
  SimTK::Vector simApplied, simZeroUdot, simResidual;
  SimTK::Vector_<SimTK::SpatialVec> simBodyForces;
  SimTK::Matrix simM;
};

}  // namespace detail

}  // namespace romrl
