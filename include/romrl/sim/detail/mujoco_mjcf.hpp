#pragma once
// MJCF of the Cassie from romrl's own description: the URDF tree exactly as CassieModel
// builds it (detail::buildUrdfTree: links merged across fixed joints, lumped mass
// properties, joint frames and axes) plus the model's constants (springs, damping,
// reflected inertia, torque limits, rod and toe points). Nothing is copied by hand.
// Included by mujoco_impl.hpp (Simbody is needed for the tree builder).
#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>
#include <sstream>
#include <string>
#include <vector>

#include "romrl/robot/cassie_model.hpp"
#include "romrl/robot/detail/urdf_simbody.hpp"

namespace romrl {
struct MujocoOptions;
}

namespace romrl::detail {

// Names the generated model uses beside the joints' own (tests and the simulator look
// them up): the free joint, the rod tendons and the toe-point geoms.
inline constexpr const char* kMjBaseJoint = "base";
inline constexpr const char* kMjRodTendon[2] = {"achilles_rod_left", "achilles_rod_right"};
inline constexpr const char* kMjToeGeom[4] = {"toe_front_left", "toe_rear_left", "toe_front_right", "toe_rear_right"};

struct MujocoMjcf {
  std::string xml;
  std::vector<std::string> bodyLink;  // per Simbody mobilized body (= MuJoCo body − 1): its link
};

namespace mjcf_internal {
inline std::string num(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}
inline std::string vec(const SimTK::Vec3& v) { return num(v[0]) + " " + num(v[1]) + " " + num(v[2]); }
inline std::string vec(const Eigen::Vector3d& v) { return num(v[0]) + " " + num(v[1]) + " " + num(v[2]); }
// MuJoCo's quaternion (w x y z) of a rotation.
inline std::string quat(const SimTK::Rotation& R) {
  const SimTK::Quaternion q = R.convertRotationToQuaternion();
  return num(q[0]) + " " + num(q[1]) + " " + num(q[2]) + " " + num(q[3]);
}
}  // namespace mjcf_internal

namespace mjcf_internal {

// The Simbody tree's bodies, each with its own (first) link's name.
struct BodyTree {
  UrdfTree tree;
  std::vector<std::string> bodyLink;
  int bodies() const { return static_cast<int>(tree.mobods.size()); }
};

// A point of model link `link` in its Simbody body's frame; `body` gets that body.
inline SimTK::Vec3 inBody(const UrdfTree& tree, const std::string& link, const Eigen::Vector3d& p, int& body) {
  const int li = tree.linkIndex(link);
  if (li < 0) throw std::runtime_error("generateMujocoMjcf: URDF has no link " + link);
  const auto& l = tree.links[static_cast<std::size_t>(li)];
  body = l.mobod;
  return l.X_BL * SimTK::Vec3(p[0], p[1], p[2]);
}

// Sites and geoms per body: the rods' ends and the toes' contact spheres.
template <class Model, class O>
std::vector<std::string> bodyExtras(const Model& model, const O& o, const UrdfTree& tree, int nb) {
  std::vector<std::string> extra(static_cast<std::size_t>(nb));
  for (int s = 0; s < 2; ++s) {
    const RodAttachment& rod = model.achillesRod(sideAt(s));
    int bA = -1, bB = -1;
    const SimTK::Vec3 pA = inBody(tree, model.bodyName(rod.bodyA), rod.pointA, bA);
    const SimTK::Vec3 pB = inBody(tree, model.bodyName(rod.bodyB), rod.pointB, bB);
    const std::string n = kMjRodTendon[s];
    extra[static_cast<std::size_t>(bA)] += "<site name=\"" + n + "_a\" pos=\"" + vec(pA) + "\" size=\"0.005\"/>\n";
    extra[static_cast<std::size_t>(bB)] += "<site name=\"" + n + "_b\" pos=\"" + vec(pB) + "\" size=\"0.005\"/>\n";
    const std::string toe = model.bodyName(model.toeBody(sideAt(s)));
    for (int k = 0; k < 2; ++k) {
      int b = -1;
      const SimTK::Vec3 p = inBody(tree, toe, k == 0 ? Model::toeFront() : Model::toeRear(), b);
      extra[static_cast<std::size_t>(b)] += std::string("<geom name=\"") + kMjToeGeom[2 * s + k] +
                                            "\" type=\"sphere\" size=\"" + num(o.contactRadius) + "\" pos=\"" + vec(p) +
                                            "\" contype=\"0\" conaffinity=\"0\"/>\n";
    }
  }
  return extra;
}

// Body b's joint: attributes from the model (by name), its range from the URDF tree.
template <class Model, class O>
std::string jointXml(const Model& model, const O& o, const UrdfTree& tree, int b) {
  const auto& j = tree.joints[static_cast<std::size_t>(tree.joint[static_cast<std::size_t>(b)])];
  const int vi = model.velocityIndex(j.name);
  if (vi < 0) throw std::runtime_error("generateMujocoMjcf: the model has no joint " + j.name);
  std::string x = "<joint name=\"" + j.name + "\" type=\"hinge\" pos=\"0 0 0\" axis=\"" +
                  vec(tree.axis[static_cast<std::size_t>(b)]) + "\"";
  if (o.jointLimits && j.hasLimits)
    x += " limited=\"true\" range=\"" + num(j.lower) + " " + num(j.upper) + "\" solreflimit=\"" + num(o.solrefLimit[0]) +
         " " + num(o.solrefLimit[1]) + "\" solimplimit=\"" + num(o.solimpLimit[0]) + " " + num(o.solimpLimit[1]) + " " +
         num(o.solimpLimit[2]) + "\"";
  else
    x += " limited=\"false\"";
  const double k = model.jointStiffness()[vi], c = o.jointDamping ? model.jointDamping()[vi] : 0.0;
  x += " stiffness=\"" + num(k) + "\" springref=\"0\" damping=\"" + num(c) + "\" armature=\"" +
       num(model.reflectedInertia()[vi]) + "\"/>\n";
  return x;
}

// Body b's opening tag, joint, inertial and extras (its children and </body> follow).
template <class Model, class O>
std::string bodyXml(const Model& model, const O& o, const BodyTree& t, const std::vector<std::string>& extra, int b) {
  const auto& mb = t.tree.mobods[static_cast<std::size_t>(b)];
  std::string x;
  if (b == 0) {
    x = "<body name=\"" + t.bodyLink[0] + "\">\n<freejoint name=\"" + std::string(kMjBaseJoint) + "\"/>\n";
  } else {
    // The body frame in its parent's at q = 0: X_PF · X_BM⁻¹ (Pin about M's z).
    const SimTK::Transform X_PB = mb.getDefaultInboardFrame() * ~mb.getDefaultOutboardFrame();
    x = "<body name=\"" + t.bodyLink[static_cast<std::size_t>(b)] + "\" pos=\"" + vec(X_PB.p()) + "\" quat=\"" +
        quat(X_PB.R()) + "\">\n" + jointXml(model, o, t.tree, b);
  }
  const Eigen::Matrix3d& I = t.tree.inertiaAboutCom[static_cast<std::size_t>(b)];
  x += "<inertial pos=\"" + vec(t.tree.com[static_cast<std::size_t>(b)]) + "\" mass=\"" +
       num(t.tree.mass[static_cast<std::size_t>(b)]) + "\" fullinertia=\"" + num(I(0, 0)) + " " + num(I(1, 1)) + " " +
       num(I(2, 2)) + " " + num(I(0, 1)) + " " + num(I(0, 2)) + " " + num(I(1, 2)) + "\"/>\n";
  return x + extra[static_cast<std::size_t>(b)];
}

// All bodies, nested depth first in mobilizer order, so MuJoCo's dofs follow Simbody's.
template <class Model, class O>
std::string bodiesXml(const Model& model, const O& o, const BodyTree& t) {
  const int nb = t.bodies();
  const std::vector<std::string> extra = bodyExtras(model, o, t.tree, nb);
  std::vector<std::vector<int>> children(static_cast<std::size_t>(nb));
  for (int b = 1; b < nb; ++b) children[static_cast<std::size_t>(t.tree.parent[static_cast<std::size_t>(b)])].push_back(b);
  std::string bodies;
  auto emit = [&](auto&& self, int b) -> void {
    bodies += bodyXml(model, o, t, extra, b);
    for (int c : children[static_cast<std::size_t>(b)]) self(self, c);
    bodies += "</body>\n";
  };
  emit(emit, 0);
  return bodies;
}

// <compiler>, <option> and the <worldbody>: the inclined ground plane, then the bodies.
template <class O>
void writeWorld(std::ostringstream& x, const O& o, bool fixedSpring, const std::string& bodies) {
  const double g = o.incline, r = o.contactRadius;
  const Eigen::Vector3d n(std::sin(g), 0.0, std::cos(g));
  const char* integ[] = {"Euler", "implicit", "RK4"};
  x << "<mujoco model=\"romrl_cassie_" << (fixedSpring ? "fixed_spring" : "springed") << "\">\n"
    << "<compiler angle=\"radian\" inertiafromgeom=\"false\" autolimits=\"false\"/>\n"
    << "<option timestep=\"" << num(o.timeStep) << "\" integrator=\"" << integ[static_cast<int>(o.integrator)]
    << "\" cone=\"" << (o.cone == MujocoCone::Elliptic ? "elliptic" : "pyramidal") << "\" solver=\"Newton\" iterations=\""
    << o.iterations << "\" tolerance=\"" << num(o.tolerance) << "\" gravity=\"0 0 " << (o.gravity ? "-9.81" : "0")
    << "\">\n<flag refsafe=\"" << (o.refsafe ? "enable" : "disable") << "\"/>\n</option>\n"
    << "<worldbody>\n"
    // The plane through −r·n, so a sphere's distance is its centre's (the point's) height.
    << "<geom name=\"ground\" type=\"plane\" size=\"0 0 1\" pos=\"" << vec(Eigen::Vector3d(-r * n)) << "\" quat=\""
    << num(std::cos(g / 2)) << " 0 " << num(std::sin(g / 2)) << " 0\" contype=\"0\" conaffinity=\"0\"/>\n"
    << bodies << "</worldbody>\n";
}

// The Achilles rods as spatial tendons held at their length by equality constraints.
template <class O>
void writeRods(std::ostringstream& x, const O& o) {
  x << "<tendon>\n";
  for (int s = 0; s < 2; ++s)
    x << "<spatial name=\"" << kMjRodTendon[s] << "\"><site site=\"" << kMjRodTendon[s] << "_a\"/><site site=\""
      << kMjRodTendon[s] << "_b\"/></spatial>\n";
  x << "</tendon>\n<equality>\n";
  // polycoef[0] (length − length at qpos0) is set after compiling (MujocoSystem).
  for (int s = 0; s < 2; ++s)
    x << "<tendon name=\"" << kMjRodTendon[s] << "\" tendon1=\"" << kMjRodTendon[s] << "\" polycoef=\"0 0 0 0 0\" solref=\""
      << num(o.solrefRod[0]) << " " << num(o.solrefRod[1]) << "\" solimp=\"" << num(o.solimpRod[0]) << " "
      << num(o.solimpRod[1]) << " " << num(o.solimpRod[2]) << "\"/>\n";
  x << "</equality>\n";
}

// The toe spheres' contact pairs with the ground (none when contact is off).
template <class O>
void writeContact(std::ostringstream& x, const O& o) {
  if (!o.contactEnabled) return;
  const double mu = o.friction >= 0 ? o.friction : (o.incline != 0.0 ? cassie::kFrictionIncline : cassie::kFrictionFlat);
  x << "<contact>\n";
  for (const char* toe : kMjToeGeom)
    x << "<pair geom1=\"" << toe << "\" geom2=\"ground\" condim=\"3\" friction=\"" << num(mu) << " " << num(mu)
      << " 0.005 0.0001 0.0001\" solref=\"" << num(o.solrefContact[0]) << " " << num(o.solrefContact[1])
      << "\" solimp=\"" << num(o.solimpContact[0]) << " " << num(o.solimpContact[1]) << " " << num(o.solimpContact[2])
      << "\"/>\n";
  x << "</contact>\n";
}

// One motor per actuated joint, limited to the model's torque limits when saturating.
template <class Model, class O>
void writeActuators(std::ostringstream& x, const Model& model, const O& o) {
  x << "<actuator>\n";
  for (int i = 0; i < Model::kNu; ++i) {
    const double L = model.torqueLimits()[i];
    x << "<motor name=\"" << model.actuatorName(i) << "\" joint=\"" << model.actuatorName(i) << "\" gear=\"1\"";
    if (o.saturate) x << " ctrllimited=\"true\" ctrlrange=\"" << num(-L) << " " << num(L) << "\"";
    else x << " ctrllimited=\"false\"";
    x << "/>\n";
  }
  x << "</actuator>\n";
}

}  // namespace mjcf_internal

// `Model`: CassieModel<V>; `O`: MujocoOptions. `weld`: joints made fixed (the fixed-spring
// variant's springs), as CassieModel does.
template <class Model, class O>
MujocoMjcf generateMujocoMjcf(const Model& model, const O& o, const std::string& urdfPath,
                              const std::set<std::string>& weld) {
  using namespace mjcf_internal;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  BodyTree t{buildUrdfTree(urdfPath, weld, matter), {}};
  t.bodyLink.assign(static_cast<std::size_t>(t.bodies()), "");
  for (const auto& l : t.tree.links)  // a body's own link comes first (buildUrdfTree's pass 1)
    if (t.bodyLink[static_cast<std::size_t>(l.mobod)].empty()) t.bodyLink[static_cast<std::size_t>(l.mobod)] = l.name;
  std::ostringstream x;
  writeWorld(x, o, !weld.empty(), bodiesXml(model, o, t));
  writeRods(x, o);
  writeContact(x, o);
  writeActuators(x, model, o);
  x << "</mujoco>\n";
  return {x.str(), std::move(t.bodyLink)};
}

}  // namespace romrl::detail
