// The "plug in your own approximator" example of docs/rom.md, compiled and run.
#include <catch2/catch.hpp>

#include <cmath>

#include "romrl/planner.hpp"
#include "romrl/rom.hpp"

// --- docs/rom.md snippet begins ---
// Two Fourier features of the forward velocity: sin(ẋ/v0), cos(ẋ/v0).
struct ForwardVelocityFourier {
  static constexpr int kFeatures = 2;
  double v0 = 1.0;

  void evaluate(const romrl::RomVector&, const romrl::RomVector& yd,
                romrl::FeatureVector<2>& phi) const noexcept {
    phi << std::sin(yd.x() / v0), std::cos(yd.x() / v0);
  }
  void evaluateWithJacobians(const romrl::RomVector& y, const romrl::RomVector& yd,
                             romrl::FeatureVector<2>& phi, romrl::FeatureJacobian<2>& dphiDy,
                             romrl::FeatureJacobian<2>& dphiDyd) const noexcept {
    evaluate(y, yd, phi);
    dphiDy.setZero();
    dphiDyd.setZero();
    dphiDyd(0, 0) = std::cos(yd.x() / v0) / v0;
    dphiDyd(1, 0) = -std::sin(yd.x() / v0) / v0;
  }
};
static_assert(romrl::Approximator<ForwardVelocityFourier>);

// LIP terms first, so that lipTheta() is the LIP; 2 + 7 + 2 = 11 features, θ ∈ R^33.
using MyModel = romrl::Concat<romrl::LipTerms, romrl::Monomials<1>, ForwardVelocityFourier>;

inline const romrl::Plan& planWithMyModel(romrl::RomPlanner<MyModel>& planner) {
  romrl::PlannerState state;           // ROM state, phase, stance, foot, yaw
  state.y = {0.0, -0.1, 0.8};
  state.ydot = {0.4, 0.15, 0.0};
  romrl::PlannerTask task;             // stride, turning rate, incline, timing, height
  task.strideLength = 0.2;
  Eigen::VectorXd theta = romrl::ReducedOrderModel<MyModel>::lipTheta();
  theta[9] = 0.05;                     // a little sin(ẋ) in ẍ
  return planner.plan(state, task, theta);
}
// --- docs/rom.md snippet ends ---

TEST_CASE("a user-defined approximator plugs into the ROM and the planner", "[rom][planner]") {
  STATIC_REQUIRE(MyModel::kFeatures == 11);
  STATIC_REQUIRE(romrl::RomPlanner<MyModel>::kThetaSize == 33);
  romrl::RomPlanner<MyModel> planner;
  const romrl::Plan& p = planWithMyModel(planner);
  REQUIRE(p.status == romrl::PlanStatus::Solved);
  REQUIRE_FALSE(p.fallback);
}
