#pragma once
// Drawable shapes of a robot from its URDF, for replays. Cassie's URDF has no visual
// meshes, so the shapes come from what it does have:
//  - the kinematic chain: a capsule from each link's origin to each child joint's origin
//    (in the link's frame), its radius from the link's mass spread over that length
//    (a solid of density `density`), clamped to [minRadius, maxRadius];
//  - the inertia: for links of at least `boxMinMass` (the pelvis, the thighs with their
//    knee motors) a box with the same mass and moments as the link (uniform density), at
//    the link's centre of mass on the axes of its inertial frame;
//  - a leaf link (no children) with a centre of mass off its origin: a capsule to twice
//    that offset.
// <visual> box/cylinder/sphere geometry, where a URDF has it, is used as well.
// Needs urdfdom (target romrl::sim).
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "romrl/viz/recording.hpp"

namespace romrl::viz {

struct GeometryOptions {
  double boxMinMass = 2.0;   // kg: links this heavy also get their inertia box (Cassie: pelvis, thighs)
  double density = 1000.0;   // kg/m³ for the capsule radii
  double minRadius = 0.012, maxRadius = 0.035;  // m
  std::uint32_t leftColour = 0x3b7dd8, rightColour = 0xe0803a, centreColour = 0x8c96a0;
};

namespace detail {
inline Eigen::Vector3f toVec(const urdf::Vector3& v) { return {float(v.x), float(v.y), float(v.z)}; }
inline Eigen::Quaternionf toQuat(const urdf::Rotation& r) {
  return Eigen::Quaternionf(float(r.w), float(r.x), float(r.y), float(r.z)).normalized();
}
inline std::uint32_t sideColour(const std::string& name, const GeometryOptions& o) {
  if (name.find("left") != std::string::npos) return o.leftColour;
  if (name.find("right") != std::string::npos) return o.rightColour;
  return o.centreColour;
}

// Capsules along the link's chain: to each child joint, or through the CoM of a leaf,
// sized so that the link's mass fills them at the options' density.
inline void chainCapsules(const urdf::Link& link, int body, std::uint32_t colour, const GeometryOptions& o,
                          std::vector<Shape>& shapes) {
  const double mass = link.inertial ? link.inertial->mass : 0.0;
  std::vector<Eigen::Vector3f> ends;
  for (const auto& j : link.child_joints) ends.push_back(toVec(j->parent_to_joint_origin_transform.position));
  if (ends.empty() && link.inertial) {
    const Eigen::Vector3f c = toVec(link.inertial->origin.position);
    if (c.norm() > 0.01f) ends.push_back(2.0f * c);
  }
  double length = 0.0;
  for (const auto& e : ends) length += e.norm();
  for (const auto& e : ends) {
    if (e.norm() < 0.02f) continue;  // joint offsets of a few mm carry no shape
    Shape s;
    s.kind = Shape::Kind::Capsule;
    s.body = body;
    s.b = e;
    const double r = mass > 0.0 ? std::sqrt(mass / (o.density * std::numbers::pi * length)) : o.minRadius;
    s.radius = float(std::clamp(r, o.minRadius, o.maxRadius));
    s.colour = colour;
    shapes.push_back(s);
  }
}

// The inertia box: the moments I1..I3 of a uniform box with sides a, b, c are
// m(b²+c²)/12 …, so a² = 6(I2 + I3 − I1)/m. Taken on the axes of the URDF's inertial
// frame (products of inertia dropped): where two moments are close, the principal axes
// swing far on a small product (Cassie's pelvis: ~60°) and the box would look tilted.
inline void inertiaBox(const urdf::Link& link, int body, std::uint32_t colour, const GeometryOptions& o,
                       std::vector<Shape>& shapes) {
  const double mass = link.inertial ? link.inertial->mass : 0.0;
  if (!link.inertial || mass < o.boxMinMass) return;
  const auto& in = *link.inertial;
  const double I[3] = {in.ixx, in.iyy, in.izz};
  Shape s;
  s.kind = Shape::Kind::Box;
  s.body = body;
  for (int k = 0; k < 3; ++k) {
    const double sq = 6.0 * (I[0] + I[1] + I[2] - 2.0 * I[k]) / mass;
    s.half[k] = float(0.5 * std::sqrt(std::max(sq, 1e-4)));
  }
  s.a = toVec(in.origin.position);
  s.rotation = toQuat(in.origin.rotation);
  s.colour = colour;
  shapes.push_back(s);
}

// Visual geometry, where the URDF has primitives (meshes are not drawn).
inline void visualShapes(const urdf::Link& link, int body, std::uint32_t colour, std::vector<Shape>& shapes) {
  for (const auto& vis : link.visual_array) {
    if (!vis || !vis->geometry) continue;
    Shape s;
    s.body = body;
    s.colour = colour;
    s.a = toVec(vis->origin.position);
    s.rotation = toQuat(vis->origin.rotation);
    if (vis->geometry->type == urdf::Geometry::BOX) {
      const auto& g = static_cast<const urdf::Box&>(*vis->geometry);
      s.kind = Shape::Kind::Box;
      s.half = 0.5f * toVec(g.dim);
    } else if (vis->geometry->type == urdf::Geometry::CYLINDER) {
      const auto& g = static_cast<const urdf::Cylinder&>(*vis->geometry);
      const Eigen::Vector3f axis = s.rotation * Eigen::Vector3f(0.0f, 0.0f, float(0.5 * g.length));
      s.kind = Shape::Kind::Capsule;
      s.b = s.a + axis;
      s.a -= axis;
      s.radius = float(g.radius);
    } else if (vis->geometry->type == urdf::Geometry::SPHERE) {
      s.kind = Shape::Kind::Capsule;
      s.b = s.a;
      s.radius = float(static_cast<const urdf::Sphere&>(*vis->geometry).radius);
    } else {
      continue;
    }
    shapes.push_back(s);
  }
}
}  // namespace detail

// Shapes for every URDF link that `model.bodyIndex(link)` knows (others are skipped);
// Shape::body is that index. Throws std::runtime_error when the file cannot be read or parsed.
template <class Model>
std::vector<Shape> urdfShapes(const std::string& urdfPath, const Model& model, const GeometryOptions& o = {}) {
  std::ifstream in(urdfPath);
  if (!in) throw std::runtime_error("urdfShapes: cannot read " + urdfPath);
  std::stringstream text;
  text << in.rdbuf();
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(text.str());
  if (!urdf) throw std::runtime_error("urdfShapes: " + urdfPath + " is not a valid URDF");
  std::vector<urdf::LinkSharedPtr> links;
  urdf->getLinks(links);
  std::sort(links.begin(), links.end(), [](const auto& a, const auto& b) { return a->name < b->name; });
  std::vector<Shape> shapes;
  for (const auto& link : links) {
    const int body = model.bodyIndex(link->name);
    if (body < 0) continue;
    const std::uint32_t colour = detail::sideColour(link->name, o);
    detail::chainCapsules(*link, body, colour, o, shapes);
    detail::inertiaBox(*link, body, colour, o, shapes);
    detail::visualShapes(*link, body, colour, shapes);
  }
  return shapes;
}

}  // namespace romrl::viz
