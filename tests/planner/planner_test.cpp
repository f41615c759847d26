#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "romrl/planner.hpp"
#include "romrl/rom.hpp"
#include "support/alloc_counter.hpp"

using namespace romrl;

static_assert(Planner<RomPlanner<LipMonomial2>>, "RomPlanner must model romrl::Planner");
static_assert(Planner<RomPlanner<FixedLipMonomial1>>, "RomPlanner must model romrl::Planner");

namespace {

PlannerState midStance(double phase = 0.0, Side stance = Side::Left) {
  PlannerState s;
  s.time = 1.0;
  s.phase = phase;
  s.stance = stance;
  s.y = Eigen::Vector3d(-0.05, -0.1, 0.8);
  s.ydot = Eigen::Vector3d(0.3, 0.25, 0.0);
  s.stanceFootWorld = Eigen::Vector3d(0.2, 0.1, 0.0);
  s.pelvisYaw = 0.3;
  return s;
}

PlannerTask walkTask() {
  PlannerTask t;
  t.strideLength = 0.2;
  t.comHeight = 0.8;
  return t;
}

bool planFinite(const Plan& p) {
  if (!p.usable()) return false;
  for (int i = 0; i < p.nModes; ++i) {
    for (int j = 0; j < p.modes[i].knots; ++j)
      if (!p.modes[i].z[j].allFinite() || !p.modes[i].ydd[j].allFinite()) return false;
    if (!p.footstepsWorld[i].allFinite()) return false;
  }
  for (double t = p.startTime(); t <= p.endTime(); t += 0.01)
    if (!p.rom(t).y.allFinite() || !p.comWorld(t).acceleration.allFinite()) return false;
  return true;
}

}  // namespace

TEST_CASE("with theta0 the planned CoM follows the closed-form LIP solution", "[planner]") {
  // Fixed-spring timing: no double support, so the ROM is the pure LIP in every mode.
  PlannerOptions opt = PlannerOptions::fixedSpring();
  RomPlanner<LipMonomial2> planner(ReducedOrderModel<LipMonomial2>{}, opt);
  PlannerTask task = walkTask();
  task.stepDuration = 0.35;
  const auto theta = ReducedOrderModel<LipMonomial2>::lipTheta();
  for (double phase : {0.0, 0.5}) {
    const PlannerState s = midStance(phase);
    const Plan& p = planner.plan(s, task, theta);
    INFO("phase " << phase << " status " << toString(p.status));
    REQUIRE(p.status == PlanStatus::Solved);
    REQUIRE_FALSE(p.fallback);
    REQUIRE(p.stats.maxViolation < 1e-6);
    const double zdot0 = p.modes[0].z[0][5];
    REQUIRE(std::abs(zdot0) < 1e-2);  // the ż slack stays small
    const double omega = std::sqrt(kStandardGravity / task.comHeight);
    // Stated tolerance: 1 mm in position, 5 mm/s in velocity over the whole horizon
    // (Hermite–Simpson over ~0.1 s intervals plus the cubic Hermite output).
    double worstP = 0, worstV = 0;
    for (int i = 0; i < p.nModes; ++i) {
      const PlanMode& m = p.modes[i];
      const Vector6d z0 = i == 0 ? Vector6d((Vector6d() << s.y.head<2>(), task.comHeight, s.ydot.head<2>(), zdot0).finished())
                                 : m.z[0];
      for (double t = m.t0; t < m.tEnd() - 1e-9; t += 0.005) {
        const double tau = t - m.t0, ch = std::cosh(omega * tau), sh = std::sinh(omega * tau);
        const RomSample r = p.rom(t);
        REQUIRE(r.mode == i);
        for (int c = 0; c < 2; ++c) {
          const double pos = z0[c] * ch + z0[3 + c] / omega * sh;
          const double vel = z0[c] * omega * sh + z0[3 + c] * ch;
          worstP = std::max(worstP, std::abs(r.y[c] - pos));
          worstV = std::max(worstV, std::abs(r.ydot[c] - vel));
        }
        REQUIRE(std::abs(r.y.z() - (z0[2] + z0[5] * tau)) < 1e-3);
      }
    }
    INFO("worst position error " << worstP << " velocity error " << worstV);
    REQUIRE(worstP < 1e-3);
    REQUIRE(worstV < 5e-3);
  }
}

TEST_CASE("the plan is consistent: reset map, footsteps, world trajectory", "[planner]") {
  RomPlanner<LipMonomial2> planner;
  PlannerTask task = walkTask();
  task.turningRate = 0.5;
  const Plan& p = planner.plan(midStance(0.2), task, ReducedOrderModel<LipMonomial2>::lipTheta());
  REQUIRE(p.status == PlanStatus::Solved);
  REQUIRE(planFinite(p));
  REQUIRE(p.nModes == 2);
  REQUIRE(p.modes[0].knots == 4 - 0);  // ⌊3·0.2⌋ = 0
  REQUIRE(p.modes[1].stance == Side::Right);
  // Mode 1 starts where mode 0 ends in time, at the planned footstep.
  REQUIRE(p.modes[1].t0 == Approx(p.modes[0].tEnd()));
  REQUIRE((p.modes[1].footWorld - p.footstepsWorld[0]).norm() < 1e-12);
  // The world CoM is continuous across the touchdown (zero-impact reset).
  const double tb = p.modes[0].tEnd();
  const WorldSample before = p.comWorld(tb - 1e-9), after = p.comWorld(tb + 1e-9);
  REQUIRE((before.position - after.position).norm() < 1e-6);
  REQUIRE((before.velocity - after.velocity).norm() < 1e-5);
  // Footsteps inside their bounds (left-stance frame), the step region holds after touchdown.
  for (int i = 0; i < p.nModes; ++i) {
    REQUIRE(std::abs(p.footstepsLocal[i].x()) <= 0.8 + 1e-9);
    REQUIRE(p.footstepsLocal[i].y() <= -0.02 + 1e-6);
    REQUIRE(p.footstepsLocal[i].y() >= -0.8 - 1e-9);
  }
  REQUIRE(p.modes[1].z[0][1] <= -0.02 + 1e-6);
  // The right foot lands to the right of the left stance foot in the heading frame.
  const Eigen::Vector3d d = p.footstepsWorld[0] - p.modes[0].footWorld;
  REQUIRE(-std::sin(0.3) * d.x() + std::cos(0.3) * d.y() < 0.0);
  // Knot accelerations of the output agree with the ROM at the knots.
  REQUIRE((p.modes[1].ydd[1] - ReducedOrderModel<LipMonomial2>{}.acceleration(
                                     ReducedOrderModel<LipMonomial2>::lipTheta(), p.modes[1].z[1].head<3>(),
                                     p.modes[1].z[1].tail<3>()))
              .norm() < 1e-12);
}

TEST_CASE("warm start from the previous plan cuts evaluations", "[planner]") {
  RomPlanner<LipMonomial2> planner;
  const auto theta = ReducedOrderModel<LipMonomial2>::lipTheta();
  const PlannerTask task = walkTask();
  PlannerState s = midStance(0.0);
  const Plan& first = planner.plan(s, task, theta);
  REQUIRE(first.status == PlanStatus::Solved);
  // 50 ms later, on the planned trajectory (a policy step at 20 Hz).
  int warmTotal = 0, coldTotal = 0;
  for (int step = 1; step <= 4; ++step) {
    const double t = s.time + 0.05;
    const RomSample r = planner.lastPlan().rom(t);
    PlannerState next = s;
    next.time = t;
    next.phase = s.phase + 0.05 / 0.4;
    next.y = r.y;
    next.ydot = r.ydot;
    const Plan& warm = planner.plan(next, task, theta);
    REQUIRE(warm.status == PlanStatus::Solved);
    REQUIRE(warm.stats.warmStarted);
    warmTotal += warm.stats.evaluations;
    RomPlanner<LipMonomial2> coldPlanner;
    const Plan& cold = coldPlanner.plan(next, task, theta);
    REQUIRE(cold.status == PlanStatus::Solved);
    REQUIRE_FALSE(cold.stats.warmStarted);
    coldTotal += cold.stats.evaluations;
    // Both solve the same problem, to the solver's tolerances (ftolRel 1e-7 and
    // xtolRel 1e-5 stop SLSQP once its steps stall on a flat cost): same cost within
    // 1 %, footsteps within 1 cm.
    INFO("warm cost " << warm.stats.cost << " cold " << cold.stats.cost);
    REQUIRE(warm.stats.cost == Approx(cold.stats.cost).epsilon(0.01));
    for (int i = 0; i < warm.nModes; ++i) {
      INFO("footstep " << i << " warm " << warm.footstepsLocal[i].transpose() << " cold "
                       << cold.footstepsLocal[i].transpose());
      REQUIRE((warm.footstepsLocal[i] - cold.footstepsLocal[i]).norm() < 0.01);
    }
    s = next;
  }
  INFO("warm evaluations " << warmTotal << " cold " << coldTotal);
  REQUIRE(warmTotal < coldTotal);
}

TEST_CASE("left and right stance give mirrored plans", "[planner]") {
  const auto theta = ReducedOrderModel<LipMonomial2>::lipTheta();
  PlannerTask task = walkTask();
  task.turningRate = 0.4;
  PlannerState left = midStance(0.3, Side::Left);
  left.pelvisYaw = 0.0;
  PlannerState right = left;
  right.stance = Side::Right;
  right.stanceFootWorld.y() = -left.stanceFootWorld.y();
  PlannerTask mirrored = task;
  mirrored.turningRate = -task.turningRate;    // the mirror image turns the other way
  RomPlanner<LipMonomial2> pl, pr;
  const Plan& a = pl.plan(left, task, theta);
  const Plan& b = pr.plan(right, mirrored, theta);
  REQUIRE(a.status == PlanStatus::Solved);
  REQUIRE(b.status == PlanStatus::Solved);
  // Local (mirrored) plans agree, world plans are mirror images about the x–z plane.
  for (int i = 0; i < a.nModes; ++i) {
    for (int j = 0; j < a.modes[i].knots; ++j) REQUIRE((a.modes[i].z[j] - b.modes[i].z[j]).norm() < 1e-6);
    const Eigen::Vector3d fa = a.footstepsWorld[i], fb = b.footstepsWorld[i];
    REQUIRE(fa.x() == Approx(fb.x()).margin(1e-6));
    REQUIRE(fa.y() == Approx(-fb.y()).margin(1e-6));
    REQUIRE(fa.z() == Approx(fb.z()).margin(1e-9));
  }
  for (double t = a.startTime(); t < a.endTime(); t += 0.02) {
    const WorldSample wa = a.comWorld(t), wb = b.comWorld(t);
    REQUIRE(wa.position.x() == Approx(wb.position.x()).margin(1e-5));
    REQUIRE(wa.position.y() == Approx(-wb.position.y()).margin(1e-5));
    REQUIRE(wa.velocity.y() == Approx(-wb.velocity.y()).margin(1e-5));
  }
}

TEST_CASE("NaN, huge or wrong-size theta and bad inputs give a defined status and a fallback", "[planner]") {
  RomPlanner<LipMonomial2> planner;
  const PlannerState s = midStance(0.1);
  const PlannerTask task = walkTask();
  Eigen::VectorXd theta = ReducedOrderModel<LipMonomial2>::lipTheta();

  theta[40] = std::numeric_limits<double>::quiet_NaN();
  const Plan& p1 = planner.plan(s, task, theta);
  REQUIRE(p1.status == PlanStatus::InvalidTheta);
  REQUIRE(p1.fallback);
  REQUIRE(planFinite(p1));

  theta[40] = 1e12;
  REQUIRE(planner.plan(s, task, theta).status == PlanStatus::InvalidTheta);
  REQUIRE(planner.plan(s, task, Eigen::VectorXd::Zero(27)).status == PlanStatus::InvalidTheta);

  PlannerState bad = s;
  bad.ydot.x() = std::numeric_limits<double>::infinity();
  const Plan& p2 = planner.plan(bad, task, ReducedOrderModel<LipMonomial2>::lipTheta());
  REQUIRE(p2.status == PlanStatus::InvalidInput);
  REQUIRE(planFinite(p2));
  PlannerTask badTask = task;
  badTask.stepDuration = -1.0;
  REQUIRE(planner.plan(s, badTask, ReducedOrderModel<LipMonomial2>::lipTheta()).status == PlanStatus::InvalidInput);

  // Garbage but finite θ within the bound: whatever NLopt does, the status is defined
  // and the plan finite.
  std::srand(3);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd g = Eigen::VectorXd::Random(90) * 2.0;
    const Plan& p = planner.plan(s, task, g);
    INFO("trial " << trial << " status " << toString(p.status));
    REQUIRE(planFinite(p));
    if (p.fallback)
      REQUIRE(p.status != PlanStatus::Solved);
    else
      REQUIRE(p.stats.maxViolation <= 1e-4);
  }
}

TEST_CASE("a time limit gives a defined status", "[planner]") {
  PlannerOptions opt;
  opt.solver.timeLimit = 1e-7;
  RomPlanner<LipMonomial2> planner(ReducedOrderModel<LipMonomial2>{}, opt);
  const Plan& p = planner.plan(midStance(0.1), walkTask(), ReducedOrderModel<LipMonomial2>::lipTheta());
  REQUIRE(p.status == PlanStatus::TimeLimit);
  REQUIRE(planFinite(p));
  opt.solver.timeLimit = 1.0;
  opt.solver.maxEvaluations = 2;
  RomPlanner<LipMonomial2> capped(ReducedOrderModel<LipMonomial2>{}, opt);
  const Plan& q = capped.plan(midStance(0.1), walkTask(), ReducedOrderModel<LipMonomial2>::lipTheta());
  REQUIRE(q.status == PlanStatus::IterationLimit);
  REQUIRE(planFinite(q));
}

TEST_CASE("the degree-1 and RBF models plan too", "[planner]") {
  const PlannerState s = midStance(0.25);
  const PlannerTask task = walkTask();
  RomPlanner<FixedLipMonomial1> p27;
  const Plan& a = p27.plan(s, task, ReducedOrderModel<FixedLipMonomial1>::lipTheta());
  REQUIRE(a.status == PlanStatus::Solved);
  REQUIRE(p27.thetaSize() == 27);
  REQUIRE(planFinite(a));

  GaussianRbf<6>::Centres c;
  for (int k = 0; k < 6; ++k) c.row(k) << -0.1 + 0.04 * k, -0.1, 0.8, 0.3, 0.1 * (k - 3), 0.0;
  const GaussianRbf<6>::Scales sc = (GaussianRbf<6>::Scales() << 0.2, 0.1, 0.1, 0.5, 0.5, 0.5).finished();
  RomPlanner<LipRbf<6>> prbf(ReducedOrderModel<LipRbf<6>>(LipRbf<6>(LipTerms{}, GaussianRbf<6>(c, sc))));
  Eigen::VectorXd theta = ReducedOrderModel<LipRbf<6>>::lipTheta();
  theta[2] = 0.3;   // some RBF weight on ẍ
  theta[8 + 4] = -0.2;
  const Plan& b = prbf.plan(s, task, theta);
  REQUIRE(b.status == PlanStatus::Solved);
  REQUIRE(planFinite(b));
}

TEST_CASE("three steps and eight knots plan, and steady-state planning allocates only SLSQP's work array", "[planner]") {
  PlannerOptions opt;
  opt.nStep = 3;
  opt.knotsPerMode = 8;
  opt.solver.timeLimit = 2.0;   // SLSQP's dense subproblem grows as O(n³) (133 variables here)
  for (PlanFormulation f : {PlanFormulation::Condensed, PlanFormulation::Dense}) {
    opt.solver.formulation = f;
    RomPlanner<LipMonomial2> planner(ReducedOrderModel<LipMonomial2>{}, opt);
    const auto theta = ReducedOrderModel<LipMonomial2>::lipTheta();
    const Plan& p = planner.plan(midStance(0.0), walkTask(), theta);
    INFO(toString(f) << ": status " << toString(p.status) << " evaluations " << p.stats.evaluations << " nlopt s "
                     << p.stats.nloptSeconds << " callbacks s " << p.stats.callbackSeconds << " violation "
                     << p.stats.maxViolation);
    REQUIRE(p.status == PlanStatus::Solved);
    REQUIRE(p.nModes == 3);
    REQUIRE(p.stats.formulation == f);
    REQUIRE(p.stats.variables == (f == PlanFormulation::Dense ? 1 + 6 * 21 + 6 : 1 + 2 * 3));
    REQUIRE(planFinite(p));
  }

  RomPlanner<LipMonomial2> small;
  const Eigen::VectorXd th = ReducedOrderModel<LipMonomial2>::lipTheta();
  small.plan(midStance(0.1), walkTask(), th);  // builds the solver for this knot count
  romrl::test::AllocationScope scope;
  const Plan& q = small.plan(midStance(0.1), walkTask(), th);
  REQUIRE(q.status == PlanStatus::Solved);
  // romrl allocates nothing here; NLopt's SLSQP mallocs its work array once per solve.
  REQUIRE(scope.count() == (q.stats.condensedRetried ? 2u : 1u));
}

TEST_CASE("replayed at 20 Hz along its own plans, the 2 x 4 policy walks forward", "[planner]") {
  // Perfect tracking of each plan for 50 ms, then re-plan: the LIP policy must settle into
  // forward walking near the commanded speed (stride 0.2 m per 0.4 s = 0.5 m/s).
  RomPlanner<LipMonomial2> planner;
  const auto theta = ReducedOrderModel<LipMonomial2>::lipTheta();
  const PlannerTask task = walkTask();
  PlannerState s = midStance(0.0);
  s.time = 0.0;
  REQUIRE(planner.plan(s, task, theta).status == PlanStatus::Solved);
  double vx = 0.0;
  int n = 0, switches = 0;
  for (int step = 0; step < 80; ++step) {
    const PlannerState next = stateAlongPlan(planner.lastPlan(), s.time + 0.05, 0.4);
    switches += next.stance != s.stance;
    s = next;
    const Plan& p = planner.plan(s, task, theta);
    REQUIRE_FALSE(p.fallback);
    if (step >= 40) {
      vx += p.comWorld(s.time).velocity.x();
      ++n;
    }
  }
  vx /= n;
  INFO("mean forward velocity " << vx);
  REQUIRE(switches >= 8);
  REQUIRE(vx > 0.25);
  REQUIRE(vx < 0.75);
}

TEST_CASE("on an incline the height target follows the slope and footsteps land on it", "[planner]") {
  RomPlanner<LipMonomial2> planner;
  PlannerTask task = walkTask();
  task.groundIncline = 0.2;   // downhill
  PlannerState s = midStance(0.0);
  s.pelvisYaw = 0.0;
  const Plan& p = planner.plan(s, task, ReducedOrderModel<LipMonomial2>::lipTheta());
  REQUIRE(p.status == PlanStatus::Solved);
  const double slope = -std::tan(0.2);
  REQUIRE(p.groundSlope == Approx(slope));
  for (double t = p.startTime(); t < p.endTime(); t += 0.03) {
    const RomSample r = p.rom(t);
    Eigen::Vector3d y, yd, ydd;
    sampleMode(p.modes[r.mode], t, y, yd, ydd);
    REQUIRE(r.y.z() == Approx(y.z() + slope * y.x()));
    REQUIRE(r.ydot.z() == Approx(yd.z() + slope * yd.x()));
  }
  // Downhill: a step forward lands lower.
  const Eigen::Vector3d step = p.footstepsWorld[0] - p.modes[0].footWorld;
  REQUIRE(step.x() > 0.0);
  REQUIRE(step.z() == Approx(slope * p.footstepsLocal[0].x()));
  REQUIRE(step.z() < 0.0);
}

TEST_CASE("in double support the first footstep can be fixed to the foot already down", "[planner]") {
  for (Side stance : {Side::Left, Side::Right}) {
    INFO(toString(stance));
    RomPlanner<LipMonomial2> planner;
    PlannerState s = midStance(0.8, stance);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(s.pelvisYaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    // The other foot 0.12 m ahead and 0.25 m to the side (to the right of a left stance foot).
    const double side = stance == Side::Left ? -0.25 : 0.25;
    s.firstFootstepFixed = true;
    s.firstFootstepWorld = s.stanceFootWorld + R * Eigen::Vector3d(0.12, side, 0.0);
    const Plan& p = planner.plan(s, walkTask(), ReducedOrderModel<LipMonomial2>::lipTheta());
    REQUIRE_FALSE(p.fallback);
    CHECK((p.footstepsWorld[0] - s.firstFootstepWorld).head<2>().norm() < 1e-9);
    CHECK(p.footstepsLocal[0].x() == Approx(0.12));
    CHECK(p.footstepsLocal[0].y() == Approx(-0.25));
    // Without the flag the planner moves that footstep.
    PlannerState free = s;
    free.firstFootstepFixed = false;
    planner.reset();
    const Plan& q = planner.plan(free, walkTask(), ReducedOrderModel<LipMonomial2>::lipTheta());
    CHECK((q.footstepsWorld[0] - s.firstFootstepWorld).head<2>().norm() > 1e-3);
  }
}
