#pragma once
// RolloutRecorder: samples a simulated robot into a viz::Recording at a fixed frame rate
// (simulated time), for writeReplayHtml. Generic over the model (any romrl::KinematicModel
// with body names) and the controller (anything with hasPlan() and plan() → romrl::Plan):
//
//   viz::RolloutRecorder<Cassie> rec(model);          // shapes from the model's URDF
//   rec.setTask(task, comHeightOf(task, model));      // the ground incline and the text
//   loop.run(task, theta, nullptr, rec);              // an observer of the walk (onControlTick)
//   viz::writeReplayHtml("walk.html", rec.recording());
//
// or, from any program's own loop: rec.record(t, model, data) (+ rec.recordPlan(t, plan)).
// record() keeps a frame when one is due (every 1/fps s of simulated time since the first
// frame); the others return at once, so calling it every 1 kHz tick is cheap.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <concepts>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "romrl/env/walking_task.hpp"
#include "romrl/robot/cassie_model.hpp"  // Side (Simbody-free)
#include "romrl/robot/robot_model.hpp"
#include "romrl/viz/recording.hpp"
#include "romrl/viz/urdf_geometry.hpp"

namespace romrl::viz {

// What the recorder reads from a model: the KinematicModel queries plus body names.
template <class M>
concept RecordableModel = KinematicModel<M> && requires(const M& m, int body) {
  { m.nBodies() } -> std::convertible_to<int>;
  { m.bodyName(body) } -> std::convertible_to<std::string>;
};

// A controller whose plan can be overlaid.
template <class C>
concept PlanSource = requires(const C& c) {
  { c.hasPlan() } -> std::convertible_to<bool>;
  { c.plan() } -> std::convertible_to<const Plan&>;
};

struct RecorderOptions {
  double fps = 100.0;           // frames per simulated second (≥ 60 plays smoothly)
  double contactHeight = 2e-3;  // m: a contact point this close to the ground touches it
  int planSamples = 32;         // points of the CoM plan polyline
  GeometryOptions geometry{};
};

template <class Model>
class RolloutRecorder {
  static_assert(RecordableModel<Model>,
                "RolloutRecorder<M>: M must be a romrl::KinematicModel with nBodies() and bodyName(i)");

 public:
  using Data = typename Model::Data;

  // Shapes from the model's default URDF (Model::defaultUrdfPath(), e.g. CassieModel) and,
  // where the model has them (toeBody, toeFront, toeRear), the feet's contact points.
  explicit RolloutRecorder(const Model& model, RecorderOptions options = {})
    requires requires { { Model::defaultUrdfPath() } -> std::convertible_to<std::string>; }
      : RolloutRecorder(model, urdfShapes(Model::defaultUrdfPath(), model, options.geometry), options) {}

  // Any shapes (Shape::body = the model's body index), e.g. urdfShapes(path, model).
  RolloutRecorder(const Model& model, std::vector<Shape> shapes, RecorderOptions options = {})
      : model_(model), options_(std::move(options)) {
    if (!(options_.fps > 0.0) || !std::isfinite(options_.fps))
      throw std::invalid_argument("RolloutRecorder: fps must be positive and finite");
    if (options_.planSamples < 2) throw std::invalid_argument("RolloutRecorder: planSamples must be at least 2");
    const int nb = model.nBodies();
    for (int b = 0; b < nb; ++b) rec_.bodyNames.emplace_back(model.bodyName(b));
    for (const Shape& s : shapes)
      if (s.body < 0 || s.body >= nb) throw std::invalid_argument("RolloutRecorder: a shape's body index is out of range");
    rec_.shapes = std::move(shapes);
    const int pelvis = model.bodyIndex("pelvis");
    rec_.followBody = pelvis >= 0 ? pelvis : 0;
    if constexpr (requires { model.toeBody(Side::Left); Model::toeFront(); Model::toeRear(); }) {
      for (Side s : {Side::Left, Side::Right}) {
        const char* side = s == Side::Left ? "left" : "right";
        addContactPoint(model.toeBody(s), Model::toeFront(), std::string("toe front ") + side);
        addContactPoint(model.toeBody(s), Model::toeRear(), std::string("toe rear ") + side);
      }
      // The feet: a flat bar between each foot's two contact points.
      for (Side s : {Side::Left, Side::Right}) {
        Shape f;
        f.kind = Shape::Kind::Capsule;
        f.body = model.toeBody(s);
        f.a = Model::toeFront().template cast<float>();
        f.b = Model::toeRear().template cast<float>();
        f.radius = 0.012f;
        f.colour = 0x30343a;
        rec_.shapes.push_back(f);
      }
    }
    // The four-bar closures, where the model has them (CassieModel's achilles rods).
    if constexpr (requires { { model.achillesRod(Side::Left) } -> std::convertible_to<const RodAttachment&>; }) {
      for (Side s : {Side::Left, Side::Right}) {
        const RodAttachment& r = model.achillesRod(s);
        if (r.bodyA < 0 || r.bodyB < 0) continue;
        Rod rod;
        rod.bodyA = r.bodyA;
        rod.bodyB = r.bodyB;
        rod.a = r.pointA.template cast<float>();
        rod.b = r.pointB.template cast<float>();
        rec_.rods.push_back(rod);
      }
    }
  }

  // A contact point to mark (body index of the model, point in the body frame).
  void addContactPoint(int body, const Eigen::Vector3d& point, std::string name = {}) {
    if (body < 0 || body >= rec_.bodies()) throw std::invalid_argument("RolloutRecorder: contact body out of range");
    if (!rec_.time.empty()) throw std::logic_error("RolloutRecorder: add contact points before the first frame");
    rec_.contacts.push_back({body, point.cast<float>(), std::move(name)});
  }

  // The task: the ground incline and the text the page shows; `comHeight` as the walk runs
  // it (comHeightOf(task, model): the task's own, or the reference's for 0).
  void setTask(const WalkingTask& task, double comHeight) {
    rec_.incline = task.groundIncline;
    setInfo("stride", fmt(task.strideLength) + " m");
    setInfo("turning rate", fmt(task.turningRate) + " rad/s");
    setInfo("incline", fmt(task.groundIncline) + " rad");
    setInfo("CoM height", fmt(comHeight) + " m");
  }
  void setIncline(double incline) { rec_.incline = incline; }
  void setTitle(std::string title) { rec_.title = std::move(title); }
  // A "key value" line of text on the page (replaces the value of an existing key).
  void setInfo(const std::string& key, std::string value) {
    for (auto& kv : rec_.info)
      if (kv.first == key) {
        kv.second = std::move(value);
        return;
      }
    rec_.info.emplace_back(key, std::move(value));
  }

  // Whether a frame is due at time t (record() would keep one).
  bool due(double t) const {
    if (!std::isfinite(t)) return false;
    return rec_.time.empty() || t >= t0_ + static_cast<double>(rec_.frames()) / options_.fps - 1e-9;
  }

  // Records a frame of `data` (the model's current state) if one is due at time t.
  // Returns whether it did. Times must not decrease.
  bool record(double t, Data& data) {
    if (!std::isfinite(t)) return false;
    if (!rec_.time.empty()) {
      if (t < rec_.time.back()) throw std::invalid_argument("RolloutRecorder: time went backwards");
      const double due = t0_ + static_cast<double>(rec_.frames()) / options_.fps;
      if (t < due - 1e-9) return false;
    } else {
      t0_ = t;
    }
    const int nb = rec_.bodies();
    rec_.time.push_back(t);
    for (int b = 0; b < nb; ++b) {
      const Eigen::Vector3d p = model_.pointPosition(data, b, Eigen::Vector3d::Zero());
      const Eigen::Quaterniond q(model_.bodyRotation(data, b));
      const double v[7] = {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()};
      for (double x : v) rec_.pose.push_back(static_cast<float>(x));
    }
    const Eigen::Vector3d c = model_.comPosition(data);
    for (int k = 0; k < 3; ++k) rec_.com.push_back(static_cast<float>(c[k]));
    const Eigen::Vector3d n(std::sin(rec_.incline), 0.0, std::cos(rec_.incline));
    for (const ContactPointDef& cp : rec_.contacts) {
      const Eigen::Vector3d p = model_.pointPosition(data, cp.body, cp.point.cast<double>());
      rec_.touching.push_back(n.dot(p) <= options_.contactHeight ? 1 : 0);
    }
    return true;
  }
  // The same, with the model given (for a call that names it; it must be this recorder's).
  bool record(double t, const Model& model, Data& data) {
    if (&model != &model_) throw std::invalid_argument("RolloutRecorder::record: a different model than the recorder's");
    return record(t, data);
  }

  // Adds the plan as the overlay from time t on, unless it equals the last one recorded.
  void recordPlan(double t, const Plan& plan) {
    if (!plan.usable()) return;
    PlanOverlay o;
    o.time = t;
    for (const auto& f : plan.footstepsWorld) o.footsteps.push_back(f.cast<float>());
    const double a = plan.startTime(), b = plan.endTime();
    for (int k = 0; k < options_.planSamples; ++k) {
      const double s = a + (b - a) * k / (options_.planSamples - 1);
      o.com.push_back(plan.comWorld(s).position.cast<float>());
    }
    if (!rec_.plans.empty()) {
      const PlanOverlay& last = rec_.plans.back();
      if (last.footsteps == o.footsteps && last.com == o.com) return;
    }
    rec_.plans.push_back(std::move(o));
  }

  // As an observer of the walking environment (CassieWalkingEnv's onControlTick): a frame
  // when due and, with it, the controller's plan; the simulated model is evaluated only then.
  template <class Env, class Tick>
    requires requires(const Tick& k) {
      { k.t } -> std::convertible_to<double>;
      { k.simData() } -> std::same_as<Data&>;
      k.controller;
    }
  void onControlTick(const Env&, const Tick& k) {
    if (due(k.t)) (*this)(k.t, k.simData(), k.controller);
  }

  // A frame when due and, with it, the controller's plan (for a program's own loop).
  template <class Controller>
  void operator()(double t, Data& data, const Controller& controller) {
    if (!record(t, data)) return;
    if constexpr (PlanSource<Controller>) {
      if (controller.hasPlan()) recordPlan(t, controller.plan());
    }
  }

  const Recording& recording() const noexcept { return rec_; }
  Recording& recording() noexcept { return rec_; }
  const RecorderOptions& options() const noexcept { return options_; }
  // Drops the frames and plans (shapes, contact points, task text stay).
  void clearFrames() {
    rec_.time.clear();
    rec_.pose.clear();
    rec_.com.clear();
    rec_.touching.clear();
    rec_.plans.clear();
  }

 private:
  static std::string fmt(double x) {
    std::ostringstream s;
    s.precision(3);
    s << x;
    return s.str();
  }
  const Model& model_;
  RecorderOptions options_;
  Recording rec_;
  double t0_ = 0.0;
};

}  // namespace romrl::viz
