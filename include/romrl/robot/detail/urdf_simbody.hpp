#pragma once
// Generic URDF -> Simbody tree builder (compiled only where the Simbody model is
// defined; public headers never include it).
//
// Each URDF link becomes part of a Simbody mobilized body: the root link gets a Free
// mobilizer, revolute/continuous joints Pin mobilizers, and links attached through fixed
// (or welded-on-request) joints are merged into their parent's body, mass properties
// lumped, so the tree has as few bodies as the motion needs.
#include <Eigen/Dense>

#include "romrl/robot/detail/simbody.hpp"
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "romrl/robot/detail/urdf_prescan.hpp"
#include "romrl/robot/urdf_error.hpp"

namespace romrl::detail {

struct UrdfLink {
  std::string name;
  int mobod = -1;            // index into UrdfTree::mobods
  SimTK::Transform X_BL;     // link frame in its mobilized body's frame
  double mass = 0.0;
  SimTK::Vec3 comInLink{0.0};
};

struct UrdfJoint {
  std::string name;
  int mobod = -1;            // the mobilized body it moves (-1: merged, no mobility)
  int q = -1, u = -1;        // first coordinate / speed index, after topology
  double lower = -SimTK::Infinity, upper = SimTK::Infinity;
  double effort = 0.0, damping = 0.0;
  bool hasLimits = false;
};

struct UrdfTree {
  std::string file;
  std::vector<UrdfLink> links;
  std::vector<UrdfJoint> joints;          // movable joints only, in mobilized-body order
  std::vector<SimTK::MobilizedBody> mobods;  // [0] is the floating root
  std::vector<int> parent;                // parent mobod, -1 for the root (attached to Ground)
  std::vector<int> joint;                 // joint index moving each mobod, -1 for the root
  std::vector<double> mass;               // lumped mass per mobod
  std::vector<SimTK::Vec3> com;           // lumped CoM per mobod (body frame)
  std::vector<SimTK::Vec3> axis;          // Pin axis in the body frame (root: unused)
  std::vector<Eigen::Matrix3d> inertiaAboutCom;  // body frame

  int linkIndex(const std::string& n) const {
    for (std::size_t i = 0; i < links.size(); ++i)
      if (links[i].name == n) return static_cast<int>(i);
    return -1;
  }
  int jointIndex(const std::string& n) const {
    for (std::size_t i = 0; i < joints.size(); ++i)
      if (joints[i].name == n) return static_cast<int>(i);
    return -1;
  }
};

namespace urdf_internal {

// urdfdom reports problems through console_bridge and often carries on (a mass that is
// not a number is logged and dropped). Collect its error messages while parsing.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
  }
  std::vector<std::string> errors;
};

inline std::mutex& parseMutex() {
  static std::mutex m;
  return m;
}

// A link's inertia (about its CoM, in the inertial frame) is physical: finite, principal
// moments not negative and each at most the sum of the other two. Returns the reason if not.
inline std::string inertiaProblem(const Eigen::Matrix3d& I) {
  if (!I.allFinite()) return "inertia is not finite";
  const Eigen::Vector3d m = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I, Eigen::EigenvaluesOnly).eigenvalues();
  const double tol = 1e-12 * std::max(m.cwiseAbs().maxCoeff(), 1e-300);
  char buf[160];
  std::snprintf(buf, sizeof buf, " (principal moments %g, %g, %g)", m[0], m[1], m[2]);
  if (m.minCoeff() < -tol) return std::string("inertia is not positive semidefinite") + buf;
  if (m[0] + m[1] < m[2] - tol) return std::string("inertia violates the triangle inequality") + buf;
  return "";
}

inline SimTK::Transform toTransform(const urdf::Pose& p) {
  const SimTK::Quaternion quat(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  return SimTK::Transform(SimTK::Rotation(quat), SimTK::Vec3(p.position.x, p.position.y, p.position.z));
}

// The file's text, after the checks that run before urdfdom sees it (size, structure,
// numbers: urdf_prescan.hpp).
inline std::string readCheckedUrdfText(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw UrdfError(file, "", "cannot open the file");
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  if (text.size() > kMaxUrdfBytes)
    throw UrdfError(file, "", std::to_string(text.size()) + " bytes: larger than any robot description (" +
                                  std::to_string(kMaxUrdfBytes) + " at most)");
  checkStructure(file, text);
  checkNumbers(file, text);
  return text;
}

// urdfdom's model of `text`; its errors (collected, never printed) become one UrdfError.
inline urdf::ModelInterfaceSharedPtr parseUrdfModel(const std::string& file, const std::string& text) {
  urdf::ModelInterfaceSharedPtr model;
  std::vector<std::string> errors;
  {
    std::lock_guard<std::mutex> lock(parseMutex());
    CollectingHandler handler;
    console_bridge::useOutputHandler(&handler);
    try {
      model = urdf::parseURDF(text);
    } catch (const std::exception& e) {
      handler.errors.push_back(e.what());
    }
    console_bridge::restorePreviousOutputHandler();
    errors = handler.errors;
  }
  if (!errors.empty() || !model) {
    std::string msg = errors.empty() ? std::string("urdfdom could not parse the model") : errors.front();
    for (std::size_t i = 1; i < errors.size(); ++i) msg += "; " + errors[i];
    throw UrdfError(file, elementNamedIn(msg), msg);
  }
  return model;
}

// urdfdom keeps the last parent when a link is the child of two joints (a kinematic loop
// through a second parent) without a word: refused here.
inline void checkSingleParents(const std::string& file, const urdf::ModelInterface& model) {
  for (const auto& [name, j] : model.joints_) {
    const auto child = model.getLink(j->child_link_name);
    if (child && child->parent_joint && child->parent_joint->name != name)
      throw UrdfError(file, "joint [" + name + "]",
                      "closes a kinematic loop: link [" + j->child_link_name + "] already has parent joint [" +
                          child->parent_joint->name + "]");
  }
}

// One body to create: links merged across fixed joints, their mass lumped.
struct BodyPlan {
  int parent;
  std::string link;                 // the link whose frame is the body frame
  urdf::JointConstSharedPtr joint;  // null for the root
  SimTK::Transform X_PJ;            // joint frame in the parent body frame
  double mass = 0;
  Eigen::Vector3d mc = Eigen::Vector3d::Zero();  // mass-weighted CoM sum (body frame)
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();   // inertia about the body origin
};
// A link waiting on planBodies' depth-first stack.
struct Pending {
  urdf::LinkConstSharedPtr link;
  urdf::JointConstSharedPtr joint;  // non-null: starts a new body moved by this joint
  int mobod;                        // new body: the parent body; merged: its body
  SimTK::Transform X;               // new body: X_PJ; merged: X_BL
};

// Pass 1 (depth first, children in urdfdom's order): assigns links to bodies, merging
// across fixed joints, lumps their mass properties, and records each link in tree.links.
inline std::vector<BodyPlan> planBodies(const std::string& file, const urdf::ModelInterface& model,
                                        const urdf::LinkConstSharedPtr& root, const std::set<std::string>& weld,
                                        UrdfTree& tree) {
  std::vector<BodyPlan> plan;
  std::vector<Pending> stack{{root, nullptr, -1, SimTK::Transform()}};
  while (!stack.empty()) {
    Pending cur = stack.back();
    stack.pop_back();
    const auto& link = cur.link;
    int mobod = cur.mobod;
    SimTK::Transform X_BL = cur.X;
    if (cur.joint || mobod < 0) {
      plan.push_back({cur.mobod, link->name, cur.joint, cur.X});
      mobod = static_cast<int>(plan.size()) - 1;
      X_BL = SimTK::Transform();
    }
    UrdfLink info;
    info.name = link->name;
    info.mobod = mobod;
    info.X_BL = X_BL;
    if (link->inertial) {
      const auto& in = *link->inertial;
      if (!(in.mass >= 0.0)) throw UrdfError(file, "link [" + link->name + "]", "negative mass");
      if (!std::isfinite(in.mass)) throw UrdfError(file, "link [" + link->name + "]", "mass is not finite");
      const SimTK::Transform X_LI = toTransform(in.origin);
      Eigen::Matrix3d I_I;
      I_I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      if (const std::string why = inertiaProblem(I_I); !why.empty())
        throw UrdfError(file, "link [" + link->name + "]", why);
      const SimTK::Rotation R_BI = X_BL.R() * X_LI.R();
      // SimTK::Mat33 stores its 9 elements column-major, as Eigen does.
      const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix3d>(reinterpret_cast<const double*>(&R_BI));
      const SimTK::Vec3 cs = X_BL * X_LI.p();
      const Eigen::Vector3d c(cs[0], cs[1], cs[2]);
      auto& bp = plan[static_cast<std::size_t>(mobod)];
      bp.mass += in.mass;
      bp.mc += in.mass * c;
      bp.I += R * I_I * R.transpose() + in.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
      info.mass = in.mass;
      info.comInLink = X_LI.p();
    }
    tree.links.push_back(info);
    for (auto it = link->child_joints.rbegin(); it != link->child_joints.rend(); ++it) {
      const auto& j = *it;
      const auto child = model.getLink(j->child_link_name);
      const SimTK::Transform X_PJ = X_BL * toTransform(j->parent_to_joint_origin_transform);
      if (j->type == urdf::Joint::FIXED || weld.count(j->name) > 0) {
        stack.push_back({child, nullptr, mobod, X_PJ});
        continue;
      }
      if (j->type != urdf::Joint::REVOLUTE && j->type != urdf::Joint::CONTINUOUS)
        throw UrdfError(file, "joint [" + j->name + "]", "unsupported joint type (revolute, continuous, fixed only)");
      const double an = std::sqrt(j->axis.x * j->axis.x + j->axis.y * j->axis.y + j->axis.z * j->axis.z);
      if (!(an > 1e-12)) throw UrdfError(file, "joint [" + j->name + "]", "zero axis");
      stack.push_back({child, j, mobod, X_PJ});
    }
  }
  if (tree.links.size() != model.links_.size())
    for (const auto& [name, link] : model.links_)
      if (tree.linkIndex(name) < 0)
        throw UrdfError(file, "link [" + name + "]", "not connected to the root link [" + root->name + "]");
  return plan;
}

// Pass 2: creates the mobilized bodies; plan order is topological (parents first).
// Simbody checks what it is given and throws its own exceptions: they become UrdfErrors
// naming the body's link.
inline void addMobilizedBodies(const std::string& file, const std::vector<BodyPlan>& plan,
                               SimTK::SimbodyMatterSubsystem& matter, UrdfTree& tree) {
  tree.mobods.reserve(plan.size());
  for (std::size_t b = 0; b < plan.size(); ++b) {
    const auto& bp = plan[b];
    const std::string element = "link [" + bp.link + "]";
    if (!(bp.mass > 0.0)) throw UrdfError(file, element, "a moving body without mass");
    const Eigen::Vector3d c = bp.mc / bp.mass;
    const Eigen::Matrix3d Icom = bp.I - bp.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
    if (!std::isfinite(bp.mass) || !c.allFinite() || !bp.I.allFinite() || !Icom.allFinite())
      throw UrdfError(file, element, "the body's mass properties overflow");
    const SimTK::Vec3 com(c.x(), c.y(), c.z());
    try {
      const SimTK::Inertia Io(SimTK::Vec3(bp.I(0, 0), bp.I(1, 1), bp.I(2, 2)),
                              SimTK::Vec3(bp.I(0, 1), bp.I(0, 2), bp.I(1, 2)));
      const SimTK::Body::Rigid body(SimTK::MassProperties(bp.mass, com, Io));
      tree.mass.push_back(bp.mass);
      tree.com.push_back(com);
      tree.inertiaAboutCom.push_back(Icom);
      if (bp.parent < 0) {
        tree.mobods.push_back(SimTK::MobilizedBody::Free(matter.Ground(), SimTK::Transform(), body, SimTK::Transform()));
        tree.parent.push_back(-1);
        tree.joint.push_back(-1);
        tree.axis.push_back(SimTK::Vec3(0));
        continue;
      }
      const auto& j = *bp.joint;
      const SimTK::UnitVec3 axis(SimTK::Vec3(j.axis.x, j.axis.y, j.axis.z));
      const SimTK::Rotation R_JM(axis, SimTK::ZAxis);  // Pin turns about M's z
      tree.mobods.push_back(SimTK::MobilizedBody::Pin(tree.mobods[static_cast<std::size_t>(bp.parent)],
                                                      SimTK::Transform(bp.X_PJ.R() * R_JM, bp.X_PJ.p()), body,
                                                      SimTK::Transform(R_JM, SimTK::Vec3(0))));
      tree.parent.push_back(bp.parent);
      UrdfJoint info;
      info.name = j.name;
      info.mobod = static_cast<int>(b);
      if (j.limits) {
        info.effort = j.limits->effort;
        if (j.type == urdf::Joint::REVOLUTE) {
          info.lower = j.limits->lower;
          info.upper = j.limits->upper;
          info.hasLimits = true;
          if (!(info.lower <= info.upper))
            throw UrdfError(file, "joint [" + j.name + "]", "lower limit above upper limit");
        }
      }
      if (j.dynamics) info.damping = j.dynamics->damping;
      if (!(info.damping >= 0.0)) throw UrdfError(file, "joint [" + j.name + "]", "negative damping");
      tree.joint.push_back(static_cast<int>(tree.joints.size()));
      tree.joints.push_back(info);
      tree.axis.push_back(SimTK::Vec3(axis));
    } catch (const SimTK::Exception::Base& e) {
      throw UrdfError(file, element, std::string("Simbody rejects the body: ") + e.getMessage());
    }
  }
}

}  // namespace urdf_internal

// Parses `file` and adds its tree to `matter`. Joints named in `weld` are treated as
// fixed. Throws UrdfError naming the file and element on any defect.
inline UrdfTree buildUrdfTree(const std::string& file, const std::set<std::string>& weld,
                              SimTK::SimbodyMatterSubsystem& matter) {
  using namespace urdf_internal;
  const std::string text = readCheckedUrdfText(file);
  const urdf::ModelInterfaceSharedPtr model = parseUrdfModel(file, text);
  // urdfdom's links hold their children by shared pointers: unlinked when this returns, so
  // nothing of the model outlives the call whatever its graph (checkStructure keeps loops
  // from urdfdom; this is the second guard).
  struct ReleaseLinks {
    const urdf::ModelInterfaceSharedPtr& model;
    ~ReleaseLinks() {
      for (auto& [name, link] : model->links_)
        if (link) {
          link->child_links.clear();
          link->child_joints.clear();
          link->parent_joint.reset();
        }
    }
  } releaseLinks{model};
  checkSingleParents(file, *model);
  const auto root = model->getRoot();
  if (!root) throw UrdfError(file, "", "no root link");
  UrdfTree tree;
  tree.file = file;
  const std::vector<BodyPlan> plan = planBodies(file, *model, root, weld, tree);
  addMobilizedBodies(file, plan, matter, tree);
  return tree;
}

}  // namespace romrl::detail
