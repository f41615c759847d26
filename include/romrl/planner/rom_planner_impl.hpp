#pragma once
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <exception>
#include <new>
#include <stdexcept>

#include "romrl/core/timer.hpp"

namespace romrl {

template <class A>
RomPlanner<A>::RomPlanner(Rom rom, PlannerOptions options)
    : rom_(std::move(rom)), opt_(options), nlp_(rom_, opt_), cnlp_(nlp_) {
  const int n = std::max(1, opt_.nStep);
  const int K = std::max(2, opt_.knotsPerMode);
  PlanMode proto;
  proto.z.assign(K, Vector6d::Zero());
  proto.ydd.assign(K, Eigen::Vector3d::Zero());
  plan_.modes.assign(n, proto);
  plan_.footstepsWorld.assign(n, Eigen::Vector3d::Zero());
  plan_.footstepsLocal.assign(n, Eigen::Vector2d::Zero());
  previous_ = plan_;
  solvers_.resize(K + 1);
  condensedSolvers_.resize(K + 1);
  fallbackX_.assign(1 + 6 * n * (K - 1) + 2 * n, 0.0);
  condensedX_ = fallbackX_;
}

template <class A>
typename RomPlanner<A>::Solver* RomPlanner<A>::solverFor(int firstModeKnots) {
  Solver& s = solvers_[firstModeKnots];
  if (!s.opt) {
    const unsigned n = static_cast<unsigned>(nlp_.numVariables());
    s.opt = std::make_unique<nlopt::opt>(nlopt::LD_SLSQP, n);
    s.opt->set_min_objective(&RomPlanner::objectiveCallback, this);
    const double tol = opt_.solver.constraintTolerance;
    s.opt->add_equality_mconstraint(&RomPlanner::equalityCallback, this,
                                    std::vector<double>(nlp_.numEqualities(), tol));
    s.opt->add_inequality_mconstraint(&RomPlanner::inequalityCallback, this,
                                      std::vector<double>(nlp_.numInequalities(), tol));
    s.x.assign(n, 0.0);
  }
  return &s;
}

template <class A>
typename RomPlanner<A>::Solver* RomPlanner<A>::condensedSolverFor(int firstModeKnots) {
  Solver& s = condensedSolvers_[firstModeKnots];
  if (!s.opt) {
    const unsigned n = static_cast<unsigned>(cnlp_.numVariables());
    s.opt = std::make_unique<nlopt::opt>(nlopt::LD_SLSQP, n);
    s.opt->set_min_objective(&RomPlanner::condensedObjectiveCallback, this);
    s.opt->add_inequality_mconstraint(&RomPlanner::condensedInequalityCallback, this,
                                      std::vector<double>(cnlp_.numInequalities(), opt_.solver.constraintTolerance));
    s.x.assign(n, 0.0);
  }
  return &s;
}

template <class A>
PlanStatus RomPlanner<A>::runSolver(nlopt::opt& o, std::vector<double>& x, const std::vector<double>& lb,
                                    const std::vector<double>& ub, double timeLimit, bool& converged) noexcept {
  converged = false;
  try {
    o.set_lower_bounds(lb);
    o.set_upper_bounds(ub);
    o.set_maxtime(timeLimit);
    o.set_maxeval(opt_.solver.maxEvaluations);
    o.set_ftol_rel(opt_.solver.ftolRel);
    o.set_xtol_rel(opt_.solver.xtolRel);
    double f = 0.0;
    const nlopt::result r = o.optimize(x, f);
    switch (r) {
      case nlopt::MAXEVAL_REACHED: return PlanStatus::IterationLimit;
      case nlopt::MAXTIME_REACHED: return PlanStatus::TimeLimit;
      default: converged = r > 0; return converged ? PlanStatus::Solved : PlanStatus::SolverFailure;
    }
  } catch (const nlopt::roundoff_limited&) {
    return PlanStatus::RoundoffLimited;
  } catch (...) {  // forced_stop, std::runtime_error (NLopt failure), bad_alloc, invalid_argument, …
    return PlanStatus::SolverFailure;
  }
}

// The condensed solve from the dense start x; true (and x its solution, dense layout) when
// its solution is one plan() keeps.
template <class A>
bool RomPlanner<A>::solveCondensed(std::vector<double>& x, PlanStatus& status, bool& converged) {
  cnlp_.configure();
  Solver* cs = condensedSolverFor(nlp_.modeKnots(0));
  cnlp_.fromDense(x.data(), cs->x.data());
  status = runSolver(*cs->opt, cs->x, cnlp_.lowerBounds(), cnlp_.upperBounds(), opt_.solver.timeLimit, converged);
  if (status == PlanStatus::SolverFailure || !cnlp_.toDense(cs->x.data(), condensedX_.data())) return false;
  const int n = nlp_.numVariables();
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(condensedX_[i])) return false;
  if (!(nlp_.maxViolation(condensedX_.data()) <= opt_.solver.acceptableViolation)) return false;
  std::copy(condensedX_.begin(), condensedX_.begin() + n, x.begin());
  return true;
}

template <class A>
PlannerTask RomPlanner<A>::sanitized(PlannerTask t, const PlannerBounds& b) noexcept {
  const PlannerTask d{};
  auto fix = [](double v, double def) { return std::isfinite(v) ? v : def; };
  t.strideLength = fix(t.strideLength, d.strideLength);
  t.turningRate = fix(t.turningRate, d.turningRate);
  t.groundIncline = std::clamp(fix(t.groundIncline, d.groundIncline), -1.0, 1.0);
  t.yawOffset = fix(t.yawOffset, d.yawOffset);
  t.stepDuration = (std::isfinite(t.stepDuration) && t.stepDuration > 0.0) ? t.stepDuration : d.stepDuration;
  t.comHeight = std::clamp(fix(t.comHeight, d.comHeight), b.zMin, b.zMax);
  return t;
}

template <class A>
PlannerState RomPlanner<A>::sanitized(PlannerState s, const PlannerTask& t, const PlannerBounds& b) noexcept {
  auto fix = [](double v, double def) { return std::isfinite(v) ? v : def; };
  s.time = fix(s.time, 0.0);
  s.phase = std::clamp(fix(s.phase, 0.0), 0.0, 0.999);
  s.y = s.y.allFinite() ? Eigen::Vector3d(s.y) : Eigen::Vector3d(0.0, -0.1, t.comHeight);
  s.y.x() = std::clamp(s.y.x(), -b.xy, b.xy);
  s.y.y() = std::clamp(s.y.y(), -b.xy, b.xy);
  s.ydot = s.ydot.allFinite() ? Eigen::Vector3d(s.ydot.cwiseMax(-b.velocity).cwiseMin(b.velocity))
                              : Eigen::Vector3d::Zero();
  if (!s.stanceFootWorld.allFinite()) s.stanceFootWorld.setZero();
  s.pelvisYaw = fix(s.pelvisYaw, 0.0);
  if (!s.firstFootstepWorld.allFinite()) s.firstFootstepFixed = false;
  return s;
}

template <class A>
void RomPlanner<A>::fillPlan(const double* x, const PlannerState& state, const PlannerTask& task,
                             bool lipAccelerations) noexcept {
  Plan& p = plan_;
  p.nModes = nlp_.numModes();
  p.groundSlope = -std::tan(task.groundIncline);
  const double omega2 = kStandardGravity / task.comHeight;
  Eigen::Vector3d foot = state.stanceFootWorld;
  double t0 = state.time;
  Vector6d z;
  for (int i = 0; i < p.nModes; ++i) {
    PlanMode& m = p.modes[i];
    m.t0 = t0;
    m.dt = nlp_.modeDt(i);
    m.knots = nlp_.modeKnots(i);
    m.tau0 = nlp_.knot(nlp_.modeFirstKnot(i)).tau;
    m.stance = nlp_.modeStance(i);
    m.yaw = nlp_.modeYaw(i);
    m.footWorld = foot;
    for (int j = 0; j < m.knots; ++j) {
      const int k = nlp_.modeFirstKnot(i) + j;
      nlp_.knotState(x, k, z);
      m.z[j] = z;
      m.ydd[j] = lipAccelerations ? Eigen::Vector3d(omega2 * z[0], omega2 * z[1], 0.0) : nlp_.knotAcceleration(k, z);
    }
    const Eigen::Vector2d pl(x[nlp_.footVar(i)], x[nlp_.footVar(i) + 1]);
    p.footstepsLocal[i] = pl;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(m.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d step = R * Eigen::Vector3d(pl.x(), lateralSign(m.stance) * pl.y(), p.groundSlope * pl.x());
    foot += step;
    p.footstepsWorld[i] = foot;
    t0 += nlp_.modeDuration(i);
  }
  nlp_.knotState(x, nlp_.virtualKnot(), p.finalState);
}

template <class A>
void RomPlanner<A>::fallback(PlanStatus status, const PlannerState& state, const PlannerTask& task) noexcept {
  plan_.status = status;
  plan_.fallback = true;
  PlannerState s = state;
  PlannerTask t = task;
  bool ok = nlp_.configure(s, t, theta_);
  if (!ok) {
    t = sanitized(task, opt_.bounds);
    s = sanitized(state, t, opt_.bounds);
    ok = nlp_.configure(s, t, theta_);
  }
  if (!ok) {  // the options themselves are invalid: nothing to plan with
    plan_.nModes = 0;
    return;
  }
  nlp_.heuristicGuess(fallbackX_.data());
  xCurrent_ = &fallbackX_;
  fillPlan(fallbackX_.data(), s, t, /*lipAccelerations=*/true);
}

template <class A>
const Plan& RomPlanner<A>::heuristicPlan(const PlannerState& state, const PlannerTask& task) noexcept {
  const Stopwatch total;
  plan_.stats = SolveStats{};
  if constexpr (requires { Rom::lipTheta(); }) theta_ = Rom::lipTheta();
  fallback(PlanStatus::Heuristic, state, task);
  plan_.stats.solveSeconds = total.seconds();
  return plan_;
}

template <class A>
bool RomPlanner<A>::warmGuess(const PlannerState& state, double* x) const noexcept {
  const Plan& old = previous_;
  if (!havePrevious_ || !old.usable()) return false;
  if (state.time < old.startTime() || state.time >= old.endTime()) return false;
  const int m = old.modeAt(state.time);
  if (old.modes[m].stance != state.stance) return false;

  // New frames: mode 0 at the measured stance foot; later ones at the old plan's
  // touchdowns where it has them.
  const int n = nlp_.numModes();
  auto frameR = [](double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(); };
  Eigen::Vector3d footNew = state.stanceFootWorld;
  double tMode = state.time;
  Eigen::Vector3d y, yd, ydd;
  for (int j = 0; j < n; ++j) {
    const int om = m + j;
    const double yaw = nlp_.modeYaw(j);
    const double sgn = lateralSign(nlp_.modeStance(j));
    const Eigen::Matrix3d RT = frameR(yaw).transpose();
    auto toLocal = [&](const Eigen::Vector3d& w) {
      Eigen::Vector3d v = RT * w;
      v.y() *= sgn;
      return v;
    };
    if (om < old.nModes) {
      const PlanMode& pm = old.modes[om];
      const Eigen::Matrix3d Ro = frameR(pm.yaw);
      const double so = lateralSign(pm.stance);
      const int first = nlp_.modeFirstKnot(j);
      const double tauFirst = nlp_.knot(first).tau;
      for (int i = 0; i < nlp_.modeKnots(j); ++i) {
        const KnotInfo& kn = nlp_.knot(first + i);
        const double t = tMode + (kn.tau - tauFirst);
        if (t > pm.tEnd() + 1e-9 || kn.kind == KnotKind::Reset) continue;
        sampleMode(pm, t, y, yd, ydd);
        y.y() *= so;
        yd.y() *= so;
        const Eigen::Vector3d c = pm.footWorld + Ro * y, cd = Ro * yd;
        const Eigen::Vector3d yl = toLocal(c - footNew), ydl = toLocal(cd);
        if (kn.kind == KnotKind::Initial) {
          x[kn.var] = ydl.z();
        } else {
          for (int q = 0; q < 3; ++q) {
            x[kn.var + q] = yl[q];
            x[kn.var + 3 + q] = ydl[q];
          }
        }
      }
      // Footstep: the old touchdown, seen from this mode's frame.
      const Eigen::Vector3d next = old.footstepsWorld[om];
      const Eigen::Vector3d pl = toLocal(next - footNew);
      x[nlp_.footVar(j)] = pl.x();
      x[nlp_.footVar(j) + 1] = pl.y();
      footNew = next;
    } else {
      // Beyond the old horizon: keep the heuristic values already in x for this mode and
      // place the next frame where the heuristic footstep puts it.
      const Eigen::Vector2d pl(x[nlp_.footVar(j)], x[nlp_.footVar(j) + 1]);
      footNew += frameR(yaw) * Eigen::Vector3d(pl.x(), sgn * pl.y(), 0.0);
    }
    tMode += nlp_.modeDuration(j);
  }
  const auto& lb = nlp_.lowerBounds();
  const auto& ub = nlp_.upperBounds();
  for (int i = 0; i < nlp_.numVariables(); ++i) {
    if (!std::isfinite(x[i])) return false;
    x[i] = std::clamp(x[i], lb[i], ub[i]);
  }
  return true;
}

template <class A>
const Plan& RomPlanner<A>::plan(const PlannerState& state, const PlannerTask& task,
                                const Eigen::Ref<const Eigen::VectorXd>& theta) noexcept {
  const Stopwatch total;
  plan_.stats = SolveStats{};
  try {
    if (configureFor(state, task, theta)) {
      Solver* solver = solverFor(nlp_.modeKnots(0));
      std::vector<double>& x = solver->x;
      nlp_.heuristicGuess(x.data());
      plan_.stats.warmStarted = opt_.solver.warmStart && warmGuess(state, x.data());
      if (!plan_.stats.warmStarted) nlp_.heuristicGuess(x.data());
      bool converged = false;
      const PlanStatus status = solveFrom(*solver, converged);
      takeOrFallBack(x, status, converged, state, task);
    }
  } catch (...) {
    // Nothing above is expected to throw (first-use allocation of a solver may); keep
    // the promise regardless.
    fallback(PlanStatus::SolverFailure, state, task);
  }
  plan_.stats.solveSeconds = total.seconds();
  return plan_;
}

template <class A>
bool RomPlanner<A>::configureFor(const PlannerState& state, const PlannerTask& task,
                                 const Eigen::Ref<const Eigen::VectorXd>& theta) noexcept {
  // θ first: a garbage θ never reaches the solver.
  if (theta.size() != kThetaSize) {
    theta_.setZero();
    fallback(PlanStatus::InvalidTheta, state, task);
    return false;
  }
  theta_ = theta;
  if (rom_.validate(theta_) != ThetaStatus::Ok) {
    fallback(PlanStatus::InvalidTheta, state, task);
    return false;
  }
  if (!nlp_.configure(state, task, theta_)) {
    fallback(PlanStatus::InvalidInput, state, task);
    return false;
  }
  SolveStats& st = plan_.stats;
  st.variables = nlp_.numVariables();
  st.equalities = nlp_.numEqualities();
  st.inequalities = nlp_.numInequalities();
  return true;
}

template <class A>
PlanStatus RomPlanner<A>::solveFrom(Solver& solver, bool& converged) {
  SolveStats& st = plan_.stats;
  std::vector<double>& x = solver.x;
  PlanStatus status = PlanStatus::Solved;
  const Stopwatch solve;
  const bool condensedFirst = opt_.solver.formulation == PlanFormulation::Condensed;
  if (condensedFirst && solveCondensed(x, status, converged)) {
    st.formulation = PlanFormulation::Condensed;
    st.variables = cnlp_.numVariables();
    st.equalities = 0;
    st.inequalities = cnlp_.numInequalities();
  } else {
    // Dense, or the dense retry from the same start with what is left of the time limit
    // (at least a quarter of it).
    st.condensedRetried = condensedFirst;
    const double limit = condensedFirst ? std::max(opt_.solver.timeLimit - solve.seconds(), 0.25 * opt_.solver.timeLimit)
                                        : opt_.solver.timeLimit;
    status = runSolver(*solver.opt, x, nlp_.lowerBounds(), nlp_.upperBounds(), limit, converged);
  }
  st.nloptSeconds = solve.seconds();
  st.evaluations = nlp_.evaluations() + (condensedFirst ? cnlp_.evaluations() : 0);
  st.callbackSeconds = nlp_.callbackSeconds() + (condensedFirst ? cnlp_.callbackSeconds() : 0.0);
  st.newtonIterations = condensedFirst ? cnlp_.newtonIterations() : 0;
  return status;
}

template <class A>
void RomPlanner<A>::takeOrFallBack(std::vector<double>& x, PlanStatus status, bool converged,
                                   const PlannerState& state, const PlannerTask& task) noexcept {
  SolveStats& st = plan_.stats;
  bool finite = true;
  for (double v : x) finite = finite && std::isfinite(v);
  const double violation = finite ? nlp_.maxViolation(x.data()) : std::numeric_limits<double>::infinity();
  const double cost = finite ? nlp_.objective(x.data(), nullptr) : std::numeric_limits<double>::infinity();
  if (!std::isfinite(violation) || !std::isfinite(cost)) {
    const SolveStats keep = st;
    fallback(PlanStatus::SolverFailure, state, task);
    plan_.stats = keep;
    return;
  }
  if (status != PlanStatus::SolverFailure && violation > opt_.solver.acceptableViolation)
    status = converged ? PlanStatus::Infeasible : status;
  const bool keepSolution =
      status != PlanStatus::SolverFailure && status != PlanStatus::Infeasible &&
      violation <= opt_.solver.acceptableViolation;
  if (!keepSolution) {
    const SolveStats keep = st;
    fallback(status, state, task);
    plan_.stats = keep;
    plan_.stats.maxViolation = violation;
    plan_.stats.cost = cost;
    return;
  }
  st.maxViolation = violation;
  st.cost = cost;
  xCurrent_ = &x;
  fillPlan(x.data(), state, task, /*lipAccelerations=*/false);
  plan_.status = status;
  plan_.fallback = false;
  previous_ = plan_;
  havePrevious_ = true;
}

}  // namespace romrl
