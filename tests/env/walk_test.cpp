// The closed walking loop: real Simbody model, real NLopt plans, real OSC QPs, real
// rollouts (shorter than the acceptance walks).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "romrl/env.hpp"
#include "romrl/rom.hpp"
#include "support/alloc_counter.hpp"
#include "support/cassie_models.hpp"

using namespace romrl;

namespace {

using romrl::testing::springed;
using romrl::testing::fixedSpring;

using Rom = LipMonomial2;
using Loop = WalkingLoop<RomPlanner<Rom>>;

WalkResult walk(WalkingTask task, double duration, WalkOptions o = {}) {
  o.duration = duration;
  RomPlanner<Rom> planner(ReducedOrderModel<Rom>{}, walkingPlannerOptions(o.controller));
  Loop loop(springed(), fixedSpring(), planner, o);
  return loop.run(task, ReducedOrderModel<Rom>::lipTheta());
}

WalkResult walk(double stride, double duration, WalkOptions o = {}) {
  WalkingTask task;
  task.strideLength = stride;
  return walk(task, duration, o);
}

WalkingTask task(double stride, double turn = 0.0, double incline = 0.0) {
  WalkingTask t;
  t.strideLength = stride;
  t.turningRate = turn;
  t.groundIncline = incline;
  return t;
}

int solvedPlans(const WalkResult& r) {
  return r.plannerStatus[static_cast<std::size_t>(PlanStatus::Solved)] +
         r.plannerStatus[static_cast<std::size_t>(PlanStatus::RoundoffLimited)];
}

}  // namespace

TEST_CASE("state map: the springed Cassie onto the fixed-spring model, knee springs folded", "[walk]") {
  const Cassie& s = springed();
  const CassieFixedSpring& f = fixedSpring();
  StateMap map(s, f);
  CHECK(map.nq() == f.nq());
  CHECK(map.nv() == f.nv());
  Eigen::VectorXd q = standingPose(s, 0.0).q, v = Eigen::VectorXd::LinSpaced(s.nv(), -1.0, 1.0);
  Eigen::VectorXd qf(f.nq()), vf(f.nv());
  map.map(q, v, qf, vf);
  CHECK(qf[f.positionIndex("knee_left")] == q[s.positionIndex("knee_left")]);
  map.fold(s, f, "knee_joint_left", "knee_left");
  map.map(q, v, qf, vf);
  CHECK(qf[f.positionIndex("knee_left")] == Approx(q[s.positionIndex("knee_left")] + q[s.positionIndex("knee_joint_left")]));
  CHECK(vf[f.velocityIndex("knee_left")] == Approx(v[s.velocityIndex("knee_left")] + v[s.velocityIndex("knee_joint_left")]));
  CHECK(vf[f.velocityIndex("hip_pitch_right")] == v[s.velocityIndex("hip_pitch_right")]);
  // Folding moves the foot to within millimetres of the springed kinematics.
  auto ds = s.makeData();
  auto df = f.makeData();
  s.setState(ds, q, Eigen::VectorXd::Zero(s.nv()));
  f.setState(df, qf, Eigen::VectorXd::Zero(f.nv()));
  const Eigen::Vector3d toeS = s.pointPosition(ds, s.toeBody(Side::Left), Cassie::toeMid());
  const Eigen::Vector3d toeF = f.pointPosition(df, f.toeBody(Side::Left), CassieFixedSpring::toeMid());
  CHECK((toeS - toeF).norm() < 0.01);
  // The reverse direction has coordinates the source lacks.
  CHECK_THROWS_AS(StateMap(f, s), std::invalid_argument);
  CHECK_THROWS_AS(map.fold(s, f, "no_such_joint", "knee_left"), std::invalid_argument);
}

TEST_CASE("walking task: the planner's input is made from it in one place", "[walk]") {
  WalkingTask t;
  t.strideLength = 0.2;
  t.turningRate = -0.3;
  t.groundIncline = 0.1;
  t.yawOffset = 0.05;
  t.pelvisYawOffset = 0.4;
  control::WalkingSettings ws;
  ws.timing.singleSupport = 0.35;
  const PlannerTask p = plannerTaskFor(t, ws, 0.77);
  CHECK(p.strideLength == 0.2);
  CHECK(p.turningRate == -0.3);
  CHECK(p.groundIncline == 0.1);
  CHECK(p.yawOffset == 0.05);
  CHECK(p.pelvisYawOffset == 0.4);
  CHECK(p.stepDuration == 0.35);  // the controller's, whatever the planner's default
  CHECK(p.comHeight == 0.77);

  // CoM height 0 is the reference's; a positive one is the task's own, and then the
  // reference is not solved for.
  CHECK(comHeightOf(t, springed()) == romrl::testing::referenceHeight());
  int solved = 0;
  CHECK(comHeightOf(t, [&] { return ++solved, 0.7; }) == 0.7);
  t.comHeight = 0.82;
  CHECK(comHeightOf(t, [&] { return ++solved, 0.7; }) == 0.82);
  CHECK(solved == 1);

  // Bad tasks, with what is wrong.
  CHECK(validateTask(t).empty());
  WalkingTask bad = t;
  bad.comHeight = -0.1;
  CHECK(validateTask(bad).find("CoM height") != std::string::npos);
  bad = t;
  bad.pelvisYawOffset = std::numeric_limits<double>::quiet_NaN();
  CHECK(validateTask(bad).find("non-finite") != std::string::npos);
  bad = t;
  bad.groundIncline = WalkingTask::kMaxIncline + 0.01;
  CHECK(validateTask(bad).find("incline") != std::string::npos);
}

TEST_CASE("walking environment: reset makes the planner's task, CoM height 0 at the reference's", "[walk][sim]") {
  WalkOptions o;
  o.duration = 0.2;
  o.controller.timing.singleSupport = 0.32;
  CassieWalkingEnv<> env(springed(), fixedSpring(), o);
  WalkingTask t;
  t.strideLength = 0.1;
  env.reset(t);
  REQUIRE_FALSE(env.done());
  CHECK(env.task().comHeight == 0.0);  // the task as given
  CHECK(env.plannerTask().comHeight == romrl::testing::referenceHeight());
  CHECK(env.plannerTask().stepDuration == 0.32);
  CHECK(env.plannerTask().strideLength == 0.1);
  CHECK(env.observation().plannerTask.comHeight == env.plannerTask().comHeight);
  CHECK(env.controller().task().comHeight == env.plannerTask().comHeight);
  t.comHeight = 0.78;
  env.reset(t);
  CHECK(env.plannerTask().comHeight == 0.78);
  t.comHeight = -1.0;
  env.reset(t);
  CHECK(env.done());
  CHECK(env.message().find("invalid task") != std::string::npos);
}

TEST_CASE("walking controller: no heap allocation per control tick", "[walk]") {
  const Cassie& s = springed();
  const CassieFixedSpring& f = fixedSpring();
  control::WalkingController<CassieFixedSpring> ctrl(f);
  RomPlanner<Rom> planner(ReducedOrderModel<Rom>{}, walkingPlannerOptions());
  StateMap map(s, f);
  const StandingPose pose = standingPose(s, 0.0);
  Eigen::VectorXd qf(f.nq()), vf(f.nv());
  map.map(pose.q, pose.v, qf, vf);
  auto d = f.makeData();
  f.setState(d, qf, vf);
  ctrl.setPlan(planner.plan(ctrl.plannerState(0.0, d), PlannerTask{}, ReducedOrderModel<Rom>::lipTheta()));
  REQUIRE(ctrl.update(0.0, d) == control::QpStatus::Optimal);
  REQUIRE(ctrl.update(0.15, d) == control::QpStatus::Optimal);  // a single support: the swing spline is fitted
  const Plan plan = planner.plan(ctrl.plannerState(0.15, d), PlannerTask{}, ReducedOrderModel<Rom>::lipTheta());
  ctrl.setPlan(plan);
  int optimal = 0;
  {
    test::AllocationScope scope;
    for (int k = 0; k < 50; ++k) {
      vf[3] = 0.001 * k;
      f.setState(d, qf, vf);
      optimal += ctrl.update(0.1 + 0.004 * k, d) == control::QpStatus::Optimal;  // double and single support
      ctrl.setPlan(plan);  // same sizes: the copy reuses its storage
    }
    CHECK(scope.count() == 0);
  }
  CHECK(optimal == 50);
  CHECK(ctrl.lastTick().gait.state == control::GaitState::LeftSupport);
}

TEST_CASE("walking loop: the LIP walks in place 4 s, deterministically", "[walk][sim]") {
  const WalkResult r = walk(0.0, 4.0);
  INFO(r.message);
  REQUIRE(r.walked());
  CHECK(r.time == Approx(4.0));
  CHECK(r.qpFailures == 0);
  CHECK(r.plannerCalls == 80);
  // Touchdowns every 0.4 s, alternating feet, with the feet apart and the pelvis up.
  REQUIRE(r.steps.size() == 9);
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    CHECK(r.steps[i].time == Approx(0.4 * static_cast<double>(i + 1)).margin(1e-6));
    CHECK(r.steps[i].stance == sideAt(i % 2));
    CHECK(r.steps[i].pelvisHeight > 0.8);
    CHECK(r.steps[i].sideStep > 0.01);
    CHECK(std::abs(r.steps[i].stride) < 0.45);
  }
  CHECK(solvedPlans(r) >= 70);
  CHECK(r.torqueCost > 0.0);
  CHECK(r.times.total > 0.0);
  // The same task and θ give the same rollout.
  const WalkResult again = walk(0.0, 4.0);
  REQUIRE(again.steps.size() == r.steps.size());
  CHECK(again.torqueCost == r.torqueCost);
  for (std::size_t i = 0; i < r.steps.size(); ++i) CHECK(again.steps[i].stride == r.steps[i].stride);
}

TEST_CASE("walking loop: a fixed planner delay", "[walk][sim]") {
  WalkOptions o;
  o.plannerDelay = 0.02;  // 20 ticks between the planner's input state and the plan's first use
  const WalkResult delayed = walk(0.1, 3.0, o);
  INFO(delayed.message);
  CHECK(delayed.walked());
  CHECK(delayed.plannerCalls == 60);
  const WalkResult immediate = walk(0.1, 3.0);
  CHECK(immediate.walked());
  CHECK(delayed.torqueCost != immediate.torqueCost);    // the delay changes the rollout
  // A delay of a whole period or more is refused with a message.
  o.plannerDelay = 0.05;
  const WalkResult bad = walk(0.1, 1.0, o);
  CHECK(bad.outcome == Outcome::Diverged);
  CHECK_FALSE(bad.message.empty());
}

TEST_CASE("walking loop: the acceptance tasks, 5 s each: no fall, periodic, on task", "[walk][sim]") {
  // The acceptance walks are 20 s (examples/walk, docs/control.md); the suite runs 5 s of
  // each: the initial curriculum set, turning ±0.45 rad/s and inclines ±0.1 rad at 0.2 m.
  const WalkingTask tasks[] = {task(-0.1), task(0.0), task(0.1), task(0.2), task(0.2, 0.45), task(0.2, -0.45),
                               task(0.2, 0.0, 0.1), task(0.2, 0.0, -0.1)};
  double strideBack = 0.0, strideFore = 0.0;
  WalkOptions o;
  o.settleTime = 1.0;
  for (const WalkingTask& t : tasks) {
    INFO("stride " << t.strideLength << " turn " << t.turningRate << " incline " << t.groundIncline);
    const WalkResult r = walk(t, 5.0, o);
    INFO(r.message);
    CHECK(r.walked());
    CHECK(r.qpFailures == 0);
    CHECK(solvedPlans(r) >= r.plannerCalls - 8);
    CHECK(r.steps.size() == 12);
    for (const StepRecord& st : r.steps) CHECK(st.pelvisHeight > 0.8);
    // The pelvis turns at the task's rate (yaw measured continuously over the turn).
    CHECK(std::abs(r.summary.yawRate - t.turningRate) < 0.1);
    if (t.turningRate == 0.0 && t.groundIncline == 0.0) {
      if (t.strideLength < 0.0) strideBack = r.summary.strideMean;
      if (t.strideLength > 0.15) strideFore = r.summary.strideMean;
    }
    // After 3 s a straight gait is periodic by the paper's criteria (variation over the
    // steps of one foot: stride < 2 cm, side step < 3 cm, pelvis height < 3 cm; a turn
    // settles into a 4-step pattern, docs/control.md), and on flat ground the stride is
    // near the task (docs/control.md has the 20 s figures).
    double lo[2][3], hi[2][3], worst = 0.0;
    for (int f = 0; f < 2; ++f)
      for (int k = 0; k < 3; ++k) lo[f][k] = 1e9, hi[f][k] = -1e9;
    int late = 0;
    for (const StepRecord& st : r.steps) {
      if (st.time <= 3.0) continue;
      ++late;
      const int f = st.stance == Side::Left ? 0 : 1;
      const double v[3] = {st.stride, st.sideStep, st.pelvisHeight};
      for (int k = 0; k < 3; ++k) lo[f][k] = std::min(lo[f][k], v[k]), hi[f][k] = std::max(hi[f][k], v[k]);
      worst = std::max(worst, std::abs(st.stride - t.strideLength));
    }
    REQUIRE(late >= 4);
    for (int f = 0; f < 2 && t.turningRate == 0.0; ++f) {
      CHECK(hi[f][0] - lo[f][0] < 0.02);
      CHECK(hi[f][1] - lo[f][1] < 0.03);
      CHECK(hi[f][2] - lo[f][2] < 0.03);
    }
    if (t.turningRate == 0.0 && t.groundIncline == 0.0) CHECK(worst < 0.03);
  }
  // The achieved stride follows the task.
  CHECK(strideFore > strideBack + 0.2);
}

TEST_CASE("walking loop: a task the robot cannot do ends as a fall, bad input as a message", "[walk][sim]") {
  SECTION("motors too weak to carry the robot: a fall, not a crash") {
    WalkOptions o;
    o.controller.osc.torqueLimits = Eigen::VectorXd::Constant(10, 2.0);
    o.sim.saturate = true;
    const WalkResult r = walk(0.1, 3.0, o);
    CHECK(r.outcome == Outcome::Fallen);
    CHECK(r.time < 3.0);
    CHECK_FALSE(r.message.empty());
  }
  SECTION("θ of the wrong size") {
    RomPlanner<Rom> planner(ReducedOrderModel<Rom>{}, walkingPlannerOptions());
    Loop loop(springed(), fixedSpring(), planner, {});
    const WalkResult r = loop.run(WalkingTask{}, Eigen::VectorXd::Zero(7));
    CHECK(r.outcome == Outcome::Diverged);
    CHECK(r.message.find("theta") != std::string::npos);
  }
  SECTION("NaN θ: every plan falls back, the rollout still ends with an outcome") {
    RomPlanner<Rom> planner(ReducedOrderModel<Rom>{}, walkingPlannerOptions());
    WalkOptions o;
    o.duration = 1.0;
    Loop loop(springed(), fixedSpring(), planner, o);
    Eigen::VectorXd theta = ReducedOrderModel<Rom>::lipTheta();
    theta[3] = std::numeric_limits<double>::quiet_NaN();
    const WalkResult r = loop.run(WalkingTask{}, theta);
    CHECK(r.plannerStatus[static_cast<std::size_t>(PlanStatus::InvalidTheta)] == r.plannerCalls);
    CHECK(r.time > 0.0);
  }
  SECTION("an incline out of range") {
    RomPlanner<Rom> planner(ReducedOrderModel<Rom>{}, walkingPlannerOptions());
    Loop loop(springed(), fixedSpring(), planner, {});
    WalkingTask t;
    t.groundIncline = 0.9;
    CHECK(loop.run(t, ReducedOrderModel<Rom>::lipTheta()).outcome == Outcome::Diverged);
  }
}

namespace {
// Counts every event of the driver and of the walking environment.
struct EventCount {
  int resets = 0, plans = 0, steps = 0, ends = 0;
  long tickStarts = 0, ticks = 0, touchdowns = 0;
  double lastTouchdown = 0.0;
  template <class E>
  void onReset(const E&) { ++resets; }
  template <class E>
  void onPlan(const E&, const Plan&) { ++plans; }
  template <class E>
  void onStep(const E&, const StepResult&) { ++steps; }
  template <class E>
  void onEnd(const E&, const EpisodeResult&) { ++ends; }
  template <class E>
  void onTickStart(const E&) { ++tickStarts; }
  template <class E, class K>
  void onControlTick(const E&, const K&) { ++ticks; }
  template <class E, class D>
  void onTouchdown(const E&, const D& d) {
    ++touchdowns;
    lastTouchdown = d.t;
  }
};
}  // namespace

TEST_CASE("episode driver on the walk: observers see every tick, plan and touchdown, and change nothing", "[walk][sim][episode]") {
  WalkOptions o;
  o.duration = 2.0;
  RomPlanner<Rom> planner(ReducedOrderModel<Rom>{}, walkingPlannerOptions(o.controller));
  Loop loop(springed(), fixedSpring(), planner, o);
  EventCount c;
  WalkingTask task;
  task.strideLength = 0.1;
  const WalkResult observed = loop.run(task, ReducedOrderModel<Rom>::lipTheta(), nullptr, c);
  const WalkResult plain = walk(task, 2.0);
  REQUIRE(observed.walked());
  CHECK(c.resets == 1);
  CHECK(c.ends == 1);
  CHECK(c.plans == 40);  // 20 Hz for 2 s
  CHECK(c.steps == 40);
  CHECK(c.plans == observed.plannerCalls);
  CHECK(c.ticks == 2000);  // 1 kHz
  CHECK(c.tickStarts == 2000);
  CHECK(c.ticks == observed.ticks);
  CHECK(c.touchdowns == 4);  // 0.4, 0.8, 1.2, 1.6 s
  CHECK(c.touchdowns == static_cast<long>(observed.steps.size()));
  CHECK(c.lastTouchdown == observed.steps.back().time);
  // The observer only reads: the same walk as without it, bit for bit.
  REQUIRE(plain.steps.size() == observed.steps.size());
  CHECK(plain.torqueCost == observed.torqueCost);
  for (std::size_t i = 0; i < plain.steps.size(); ++i) {
    CHECK(plain.steps[i].stride == observed.steps[i].stride);
    CHECK(plain.steps[i].yaw == observed.steps[i].yaw);
  }
}

TEST_CASE("walking environment: no heap allocation per step, with or without the walk's observers", "[walk][sim][episode]") {
  WalkOptions o;
  o.duration = 2.0;
  CassieWalkingEnv<> env(springed(), fixedSpring(), o);
  RomPolicy<Rom> policy(walkingPlannerOptions(o.controller));
  WalkingTask task;
  task.strideLength = 0.1;
  StepRecorder steps;
  WalkCounts counts;
  StageTimer timer;
  ObserverSet<StepRecorder, WalkCounts, StageTimer> observers(steps, counts, timer);
  for (int withObservers = 0; withObservers < 2; ++withObservers) {
    env.reset(task);
    policy.reset();
    steps.onReset(env);
    counts.onReset(env);
    timer.onReset(env);
    // Warm up: the first decisions size the plan and the controller's storage.
    for (int k = 0; k < 10; ++k) env.step(policy.act(env.observation(), env.task()));
    std::size_t allocations = 0;
    for (int k = 0; k < 10 && !env.done(); ++k) {
      const Plan& plan = policy.act(env.observation(), env.task());  // the planner: not counted here
      test::AllocationScope scope;
      if (withObservers) env.step(plan, observers);
      else env.step(plan);
      allocations += scope.count();
    }
    INFO("with observers: " << withObservers);
    CHECK(allocations == 0);
  }
  CHECK(counts.qpFailures == 0);
  CHECK(steps.steps().size() >= 1);
}
