#pragma once
// Inputs, options and outputs of the ROM planner, and the Planner concept.
#include <Eigen/Core>

#include <concepts>
#include <vector>

#include "romrl/core/ground.hpp"
#include "romrl/rom/embedding.hpp"

namespace romrl {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// The high-level command as the planner is given it. A walk makes it from its
// WalkingTask (env/walking_task.hpp: plannerTaskFor), which sets the step duration and the
// CoM height.
struct PlannerTask {
  double strideLength = 0.0;    // m per step, along the heading
  double turningRate = 0.0;     // rad/s, positive = turning left (counter-clockwise)
  double groundIncline = 0.0;   // rad, positive = walking downhill (the reference's sign)
  double stepDuration = 0.30;   // s, single-support duration of one step (a walk: its controller's)
  double comHeight = 0.80;      // m, desired CoM height above the stance contact point
  double yawOffset = 0.0;       // rad, extra heading change at the first touchdown (0 = none)
  // rad: the pelvis turned by this much from the walking direction (the turned-pelvis task
  // of the paper's §V-D). Only the pelvis-yaw regularization target moves; the ROM frame,
  // the footsteps and the stride follow the walking direction (WalkingController).
  double pelvisYawOffset = 0.0;

  // The steepest ground the walking stack accepts: core/ground.hpp's kMaxGroundIncline,
  // whose one test (groundInclineInRange) validateTask() in env/ and the walking controller
  // use; the programs' range checks read the constant.
  static constexpr double kMaxIncline = kMaxGroundIncline;
  static bool inclineInRange(double incline) noexcept { return groundInclineInRange(incline); }
};

// What the planner is given each time it runs.
struct PlannerState {
  double time = 0.0;   // s, absolute (aligns warm starts and the output trajectory)
  double phase = 0.0;  // ∈ [0, 1): elapsed fraction of the current stance mode
  Side stance = Side::Left;
  // The ROM state as the embedding gives it: CoM − stance contact point in the pelvis-yaw
  // frame, mirrored for right stance (always "as left stance").
  Eigen::Vector3d y = Eigen::Vector3d(0.0, -0.1, 0.8);
  Eigen::Vector3d ydot = Eigen::Vector3d::Zero();
  Eigen::Vector3d stanceFootWorld = Eigen::Vector3d::Zero();    // contact point, world
  double pelvisYaw = 0.0;                                       // rad, world
  // In the double support that ends a mode the next stance foot is already down: the
  // first footstep is then fixed to it instead of being planned.
  bool firstFootstepFixed = false;
  Eigen::Vector3d firstFootstepWorld = Eigen::Vector3d::Zero();    // its contact point, world
};

struct PlannerWeights {
  // The reference's springed configuration (April 2023); the fixed-spring values are in
  // parentheses: w_reg_xy_vel 0.4, w_predict_lipm_v 0.4, y_vel_offset 0.2.
  double regularization = 1e-6;  // ‖z_k − z_reg,k‖² at every knot
  double slack = 1.0;            // ε² of the initial ż relaxation
  double position = 0.1;         // ‖(x, y) − p_des‖² at the start of each mode after the first
  double velocity = 0.1;         // ‖(ẋ, ẏ) − v_des‖² at the same knots
  double predictedVelocity = 0.1;   // ‖v_LIP(one step past the horizon) − v_des‖²
  // The same LIP prediction from the start of every mode after the first (romrl's
  // addition, on by default; 0 = the reference's cost set). Without it a 2-step horizon leaves the
  // second mode's motion to no cost: its start velocity is fixed by the first mode, and
  // the last footstep alone meets the end-of-horizon prediction.
  double intermediatePredictedVelocity = 0.1;
  double lateralVelocityOffset = 0.15;    // m/s, ẏ of v_des at the start of a mode
};

struct PlannerBounds {
  double xy = 2.0;                       // |x|, |y| of the ROM state
  double zMin = 0.5, zMax = 1.1;         // ROM height
  double velocity = 10.0;                // |ẋ|, |ẏ|, |ż|
  double regionX = 0.6;                  // step region |x| (CoM vs stance foot)
  double regionYMin = -0.5, regionYMax = -0.02;      // step region y (left-stance frame)
  double footstepX = 0.8;                // |p_x|
  double footstepYMin = -0.8, footstepYMax = -0.02;      // p_y (left-stance frame)
  double maxDesiredStepLength = 0.5;     // clamp of the desired stride in the targets
};

// How the planner hands the NLP to SLSQP (the same problem either way).
enum class PlanFormulation {
  // SLSQP over ż0 and the footsteps; each evaluation solves the collocation for the knot
  // states (CondensedRomNlp). A condensed solve that fails is retried dense.
  Condensed,
  // SLSQP over every free knot state too, the collocation as equalities (HybridRomNlp).
  Dense,
};

constexpr const char* toString(PlanFormulation f) noexcept {
  return f == PlanFormulation::Condensed ? "condensed" : "dense";
}

struct SolverSettings {
  double timeLimit = 0.04;        // s (NLopt maxtime); the policy runs at 20 Hz
  int maxEvaluations = 400;       // NLopt maxeval (SLSQP: one evaluation per line-search step)
  double ftolRel = 1e-7;
  double xtolRel = 1e-5;
  double constraintTolerance = 1e-7;    // handed to NLopt per constraint
  double acceptableViolation = 1e-4;    // a stopped solve below this is kept (reference feas_tol)
  bool warmStart = true;
  // SLSQP starts its quasi-Newton Hessian at the identity, so the objective's scale
  // matters: the costs are small (weights 1e-6 … 0.1) next to the collocation residuals.
  double objectiveScale = 1.0;
  PlanFormulation formulation = PlanFormulation::Condensed;
};

struct PlannerOptions {
  int nStep = 2;           // modes (steps) in the horizon
  int knotsPerMode = 4;    // knots per full mode; the first mode keeps K − ⌊(K−1)·phase⌋
  double doubleSupport = 0.10;   // s; a mode lasts stepDuration + doubleSupport
  bool constantRomVelDuringDoubleSupport = true;
  double doubleSupportAccelFactor = 0.1;     // multiplies ẍ, ÿ at double-support knots
  double predictionGravity = 9.81;   // ω = √(g/z_des) of the LIP velocity prediction (reference value)
  PlannerWeights weights{};
  PlannerBounds bounds{};
  SolverSettings solver{};

  // The reference's fixed-spring configuration: 0.35 s single support, no double support,
  // and its weights.
  static PlannerOptions fixedSpring() {
    PlannerOptions o;
    o.doubleSupport = 0.0;
    o.constantRomVelDuringDoubleSupport = false;
    o.weights.velocity = 0.4;
    o.weights.predictedVelocity = 0.4;
    o.weights.intermediatePredictedVelocity = 0.4;
    o.weights.lateralVelocityOffset = 0.2;
    return o;
  }
};

enum class PlanStatus {
  Solved,           // NLopt converged and the constraints hold
  RoundoffLimited,  // NLopt stopped on round-off at an acceptable point (plan kept)
  TimeLimit,        // the time limit stopped it (plan kept if acceptable, else fallback)
  IterationLimit,   // the evaluation cap stopped it (same rule)
  Infeasible,       // stopped with constraint violation above acceptableViolation → fallback
  InvalidTheta,     // θ has the wrong size, NaN/inf or absurdly large entries → fallback
  InvalidInput,     // non-finite or out-of-range state/task/options → fallback
  SolverFailure,    // NLopt failed or threw, or produced non-finite values → fallback
  Heuristic,        // asked for the heuristic LIP plan (RomPlanner::heuristicPlan), no NLP
};
inline constexpr int kPlanStatusCount = 9;

constexpr const char* toString(PlanStatus s) noexcept {
  switch (s) {
    case PlanStatus::Solved: return "solved";
    case PlanStatus::RoundoffLimited: return "roundoff-limited";
    case PlanStatus::TimeLimit: return "time-limit";
    case PlanStatus::IterationLimit: return "iteration-limit";
    case PlanStatus::Infeasible: return "infeasible";
    case PlanStatus::InvalidTheta: return "invalid-theta";
    case PlanStatus::InvalidInput: return "invalid-input";
    case PlanStatus::SolverFailure: return "solver-failure";
    case PlanStatus::Heuristic: return "heuristic";
  }
  return "?";
}

struct SolveStats {
  int evaluations = 0;          // objective evaluations by SLSQP (≈ iterations + line-search steps), all tries
  int variables = 0, equalities = 0, inequalities = 0;   // of the NLP SLSQP solved last
  double solveSeconds = 0.0;      // whole plan() call
  double nloptSeconds = 0.0;      // inside nlopt::opt::optimize (callbacks included)
  double callbackSeconds = 0.0;   // inside romrl's objective and constraint callbacks
  double maxViolation = 0.0;      // of the returned plan's NLP (bounds included)
  double cost = 0.0;
  bool warmStarted = false;
  // The formulation whose solution was kept (Dense also after a failed condensed try,
  // which `condensedRetried` says), and the condensed evaluations' Newton iterations.
  PlanFormulation formulation = PlanFormulation::Dense;
  bool condensedRetried = false;
  int newtonIterations = 0;
};

// One evaluation of the planned ROM trajectory.
struct RomSample {
  int mode = 0;
  Side stance = Side::Left;
  Eigen::Vector3d y = Eigen::Vector3d::Zero(), ydot = Eigen::Vector3d::Zero(), yddot = Eigen::Vector3d::Zero();
};

struct WorldSample {
  Eigen::Vector3d position = Eigen::Vector3d::Zero(), velocity = Eigen::Vector3d::Zero(),
                  acceleration = Eigen::Vector3d::Zero();
};

// One mode (stance phase) of a plan. ROM states are CoM − stance contact point in this
// mode's frame: origin at the stance contact point, axes yawed by `yaw`, y mirrored for
// right stance.
struct PlanMode {
  double t0 = 0.0;        // absolute time of the first knot
  double dt = 0.0;        // knot spacing
  double tau0 = 0.0;      // time since the mode's touchdown at the first knot (phase·T for mode 0)
  int knots = 0;
  Side stance = Side::Left;
  Eigen::Vector3d footWorld = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  std::vector<Vector6d> z;  // knots × [y; ẏ] (capacity preallocated)
  std::vector<Eigen::Vector3d> ydd;  // ROM accelerations at the knots (as planned)
  double tEnd() const noexcept { return t0 + dt * (knots - 1); }
};

// The planner's output: the ROM/CoM trajectory (cubic Hermite through the knots) and
// the footsteps, plus status and statistics.
class Plan {
 public:
  PlanStatus status = PlanStatus::InvalidInput;
  bool fallback = true;  // true: a heuristic LIP plan, not an NLP solution
  SolveStats stats{};
  int nModes = 0;
  std::vector<PlanMode> modes;
  std::vector<Eigen::Vector3d> footstepsWorld;   // touchdown contact points, one per mode
  std::vector<Eigen::Vector2d> footstepsLocal;   // the same, relative to each mode's stance foot, in its frame
  Vector6d finalState = Vector6d::Zero();        // post-impact state after the last touchdown
  double groundSlope = 0.0;                      // dz/dx along the heading (−tan(incline))

  bool usable() const noexcept { return nModes > 0; }
  double startTime() const noexcept { return nModes ? modes[0].t0 : 0.0; }
  double endTime() const noexcept { return nModes ? modes[nModes - 1].tEnd() : 0.0; }
  // Index of the mode that contains t (clamped to the horizon).
  int modeAt(double t) const noexcept;
  // ROM trajectory in the frame of the mode containing t (the OSC's target), with the
  // incline shift z += slope·x applied. Times outside the horizon are clamped.
  RomSample rom(double t) const noexcept;
  // The same, as world-frame CoM position, velocity, acceleration.
  WorldSample comWorld(double t) const noexcept;
  const Eigen::Vector3d& footstepWorld(int i) const { return footstepsWorld[i]; }
};

// The policy interface the closed loop is templated on.
template <class P>
concept Planner = requires(P& planner, const PlannerState& state, const PlannerTask& task,
                           const Eigen::VectorXd& theta) {
  { planner.plan(state, task, theta) } -> std::same_as<const Plan&>;
  { planner.thetaSize() } -> std::convertible_to<int>;
  planner.reset();  // forget the warm start
};

}  // namespace romrl

#include "romrl/planner/plan_impl.hpp"
