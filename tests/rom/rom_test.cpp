#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "romrl/rom.hpp"
#include "support/alloc_counter.hpp"
#include "support/finite_differences.hpp"

using namespace romrl;

namespace {

// Central-difference check of ∂φ/∂y and ∂φ/∂ẏ.
template <class A>
void checkFeatureJacobians(const A& a, const RomVector& y, const RomVector& yd, double tol = 1e-7) {
  constexpr int N = A::kFeatures;
  FeatureVector<N> phi, phi2, pp, pm;
  FeatureJacobian<N> dy, dyd, tmp1, tmp2;
  a.evaluateWithJacobians(y, yd, phi, dy, dyd);
  a.evaluate(y, yd, phi2);
  REQUIRE((phi - phi2).cwiseAbs().maxCoeff() <= 1e-15);
  const double h = 1e-6;
  for (int j = 0; j < 6; ++j) {
    RomVector yp = y, ym = y, ydp = yd, ydm = yd;
    if (j < 3) {
      yp[j] += h;
      ym[j] -= h;
    } else {
      ydp[j - 3] += h;
      ydm[j - 3] -= h;
    }
    a.evaluate(yp, ydp, pp);
    a.evaluate(ym, ydm, pm);
    const FeatureVector<N> fd = romrl::testing::centralDifference(pp, pm, h);
    const FeatureVector<N> an = j < 3 ? FeatureVector<N>(dy.col(j)) : FeatureVector<N>(dyd.col(j - 3));
    INFO("variable " << j);
    for (int k = 0; k < N; ++k) {
      INFO("feature " << k << " analytic " << an[k] << " fd " << fd[k]);
      REQUIRE(std::abs(an[k] - fd[k]) <= tol * (1.0 + std::abs(fd[k])));
    }
  }
}

std::string monomialName(int k) {
  static const char* names[] = {"x", "y", "z", "xd", "yd", "zd"};
  std::string s;
  for (int j = 0; j < Monomials<2>::degreeOf(k); ++j) {
    if (!s.empty()) s += "*";
    s += names[Monomials<2>::factor(k, j)];
  }
  return s.empty() ? "1" : s;
}

GaussianRbf<5> makeRbf() {
  GaussianRbf<5>::Centres c;
  c << 0.0, -0.1, 0.9, 0.3, 0.1, 0.0,   //
      0.1, -0.1, 0.8, 0.5, 0.0, 0.0,    //
      -0.1, -0.15, 0.85, 0.4, 0.2, 0.1, //
      0.05, -0.05, 0.95, 0.2, -0.1, 0.0,//
      0.2, -0.2, 0.9, 0.6, 0.1, -0.1;
  GaussianRbf<5>::Scales s;
  s << 0.2, 0.1, 0.1, 0.5, 0.3, 0.3;
  return GaussianRbf<5>(c, s);
}

}  // namespace

TEST_CASE("monomial features: counts and the reference's lexicographic order", "[rom]") {
  STATIC_REQUIRE(Monomials<2>::kFeatures == 28);
  STATIC_REQUIRE(Monomials<1>::kFeatures == 7);
  STATIC_REQUIRE(Monomials<3>::kFeatures == 84);
  STATIC_REQUIRE(LipMonomial2::kFeatures == 30);
  STATIC_REQUIRE(FixedLipMonomial1::kFeatures == 9);
  STATIC_REQUIRE(ReducedOrderModel<LipMonomial2>::kParameters == 90);
  STATIC_REQUIRE(ReducedOrderModel<FixedLipMonomial1>::kParameters == 27);
  // PIPELINE.md §2, features 2..29 of the 30-feature model.
  const std::vector<std::string> expected = {
      "1",     "x",     "x*x",   "x*y",   "x*z",   "x*xd",  "x*yd",  "x*zd",  "y",     "y*y",
      "y*z",   "y*xd",  "y*yd",  "y*zd",  "z",     "z*z",   "z*xd",  "z*yd",  "z*zd",  "xd",
      "xd*xd", "xd*yd", "xd*zd", "yd",    "yd*yd", "yd*zd", "zd",    "zd*zd"};
  for (int k = 0; k < 28; ++k) REQUIRE(monomialName(k) == expected[k]);

  // Values at a point with distinct primes make the order visible.
  const RomVector y(2, 3, 5), yd(7, 11, 13);
  FeatureVector<30> phi;
  LipMonomial2{}.evaluate(y, yd, phi);
  REQUIRE(phi[0] == Approx(kStandardGravity * 2 / 5));
  REQUIRE(phi[1] == Approx(kStandardGravity * 3 / 5));
  REQUIRE(phi[2] == 1);
  REQUIRE(phi[5] == 6);     // x·y
  REQUIRE(phi[9] == 26);    // x·ż
  REQUIRE(phi[15] == 39);   // y·ż
  REQUIRE(phi[20] == 65);   // z·ż
  REQUIRE(phi[23] == 77);   // ẋ·ẏ
  REQUIRE(phi[29] == 169);  // ż²

  FeatureVector<9> phi1;
  FixedLipMonomial1{}.evaluate(y, yd, phi1);
  FeatureVector<9> expected1;
  expected1 << kStandardGravity * 2 / 0.8, kStandardGravity * 3 / 0.8, 1, 2, 3, 5, 7, 11, 13;
  REQUIRE((phi1 - expected1).norm() < 1e-12);
}

TEST_CASE("feature Jacobians match finite differences", "[rom]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    const RomVector y(u(rng) * 0.3, u(rng) * 0.3, 0.8 + 0.2 * u(rng));
    const RomVector yd(u(rng), u(rng), u(rng) * 0.3);
    checkFeatureJacobians(Monomials<2>{}, y, yd);
    checkFeatureJacobians(Monomials<3>{}, y, yd);
    checkFeatureJacobians(LipMonomial2{}, y, yd);
    checkFeatureJacobians(FixedLipMonomial1{}, y, yd);
    checkFeatureJacobians(makeRbf(), y, yd);
    checkFeatureJacobians(LipRbf<5>(LipTerms{}, makeRbf()), y, yd);
  }
}

TEST_CASE("the LIP guard is smooth, odd, bounded and exact outside the band", "[rom]") {
  const LipTerms lip;
  // Inside the guard band, both signs, and at z = 0 itself.
  for (double z : {0.0, 0.01, -0.01, 0.03, -0.04, 0.0499, -0.0499, 0.0501, 0.2})
    checkFeatureJacobians(lip, RomVector(0.1, -0.2, z), RomVector(0.3, 0.1, 0.0), 1e-6);
  FeatureVector<2> phi;
  lip.evaluate(RomVector(0.1, 0.1, 0.0), RomVector::Zero(), phi);
  REQUIRE(phi[0] == 0.0);
  double w, dw, wm, dwm;
  for (double z : {1e-9, 0.01, 0.03, 0.05}) {
    lip.inverseHeight(z, w, dw);
    lip.inverseHeight(-z, wm, dwm);
    REQUIRE(w > 0);
    REQUIRE(wm == -w);                     // odd: the pendulum keeps its sign
    REQUIRE(w <= 1.1 / lip.zGuard());      // bounded
  }
  // C¹ at the band edge.
  lip.inverseHeight(0.05 - 1e-12, w, dw);
  lip.inverseHeight(0.05 + 1e-12, wm, dwm);
  REQUIRE(w == Approx(wm).epsilon(1e-9));
  REQUIRE(dw == Approx(dwm).epsilon(1e-8));
  // Exact outside: 1/z to the last bit.
  lip.inverseHeight(0.83, w, dw);
  REQUIRE(w == 1.0 / 0.83);
}

TEST_CASE("theta0 reproduces the LIP ODE exactly", "[rom]") {
  const ReducedOrderModel<LipMonomial2> rom;
  const auto theta = rom.lipTheta();
  REQUIRE(theta.size() == 90);
  REQUIRE(theta[0] == 1.0);
  REQUIRE(theta[31] == 1.0);
  REQUIRE(theta.sum() == 2.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    const RomVector y(0.3 * u(rng), 0.3 * u(rng), 0.5 + 0.6 * std::abs(u(rng)));
    const RomVector yd(u(rng), u(rng), u(rng));
    const RomVector a = rom.acceleration(theta, y, yd);
    const double g = kStandardGravity;
    // Equal up to the rounding of g·x·(1/z) against g·x/z (a couple of ulps).
    REQUIRE(std::abs(a[0] - g * y[0] / y[2]) <= 4 * std::numeric_limits<double>::epsilon() * std::abs(g * y[0] / y[2]));
    REQUIRE(std::abs(a[1] - g * y[1] / y[2]) <= 4 * std::numeric_limits<double>::epsilon() * std::abs(g * y[1] / y[2]));
    REQUIRE(a[2] == 0.0);
  }
  const ReducedOrderModel<FixedLipMonomial1> rom27;
  const auto t27 = rom27.lipTheta();
  REQUIRE(t27.size() == 27);
  REQUIRE(t27[0] == 1.0);
  REQUIRE(t27[10] == 1.0);
  const RomVector a = rom27.acceleration(t27, RomVector(0.1, -0.05, 0.9), RomVector(0.2, 0.1, 0.0));
  REQUIRE(a[0] == Approx(kStandardGravity * 0.1 / 0.8));
  REQUIRE(a[1] == Approx(kStandardGravity * -0.05 / 0.8));
  REQUIRE(a[2] == 0.0);
}

TEST_CASE("ROM dynamics Jacobians wrt state and theta match finite differences", "[rom]") {
  using Rom = ReducedOrderModel<LipMonomial2>;
  const Rom rom;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Rom::Theta theta = rom.lipTheta();
  for (int j = 0; j < theta.size(); ++j) theta[j] += 0.3 * u(rng);
  const RomVector y(0.1, -0.12, 0.85), yd(0.4, 0.2, -0.05);
  RomVector a;
  Eigen::Matrix3d Jy, Jyd;
  rom.accelerationWithJacobians(theta, y, yd, a, Jy, Jyd);
  REQUIRE((a - rom.acceleration(theta, y, yd)).norm() < 1e-15);
  using romrl::testing::centralPartial;
  for (int j = 0; j < 3; ++j) {
    RomVector yv = y, ydv = yd;
    const RomVector fd = centralPartial([&](const RomVector& p) -> RomVector { return rom.acceleration(theta, p, yd); }, yv, j);
    REQUIRE((fd - Jy.col(j)).norm() < 1e-6 * (1 + fd.norm()));
    const RomVector fdd = centralPartial([&](const RomVector& p) -> RomVector { return rom.acceleration(theta, y, p); }, ydv, j);
    REQUIRE((fdd - Jyd.col(j)).norm() < 1e-6 * (1 + fdd.norm()));
  }
  Rom::ThetaJacobian Jt;
  rom.accelerationThetaJacobian(y, yd, Jt);
  Rom::Theta tv = theta;
  for (int j = 0; j < theta.size(); ++j) {
    const RomVector fd = centralPartial([&](const Rom::Theta& p) -> RomVector { return rom.acceleration(p, y, yd); }, tv, j);
    REQUIRE((fd - Jt.col(j)).norm() < 1e-7);
  }
}

TEST_CASE("direct ROM Jacobians equal Θ times the feature Jacobians", "[rom]") {
  // accumulateAcceleration (the planner's path) against ÿ = Θφ, J = Θ∂φ formed densely.
  auto check = [](const auto& approx, unsigned seed) {
    using A = std::decay_t<decltype(approx)>;
    static_assert(DirectJacobians<A>);
    constexpr int N = A::kFeatures;
    const ReducedOrderModel<A> rom(approx);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 30; ++trial) {
      typename ReducedOrderModel<A>::Theta theta;
      for (int j = 0; j < theta.size(); ++j) theta[j] = u(rng);
      const RomVector y(0.3 * u(rng), 0.3 * u(rng), trial == 0 ? 0.01 : 0.5 + 0.6 * std::abs(u(rng)));  // trial 0: in the LIP guard
      const RomVector yd(u(rng), u(rng), u(rng));
      FeatureVector<N> phi;
      FeatureJacobian<N> dy, dyd;
      approx.evaluateWithJacobians(y, yd, phi, dy, dyd);
      const auto T = ReducedOrderModel<A>::thetaMatrix(theta);
      const RomVector a0 = T * phi;
      const Eigen::Matrix3d Jy0 = T * dy, Jyd0 = T * dyd;
      RomVector a;
      Eigen::Matrix3d Jy, Jyd;
      rom.accelerationWithJacobians(theta, y, yd, a, Jy, Jyd);
      const double scale = 1.0 + a0.norm() + Jy0.norm() + Jyd0.norm();
      REQUIRE((a - a0).norm() <= 1e-14 * scale);
      REQUIRE((Jy - Jy0).norm() <= 1e-14 * scale);
      REQUIRE((Jyd - Jyd0).norm() <= 1e-14 * scale);
    }
  };
  check(LipMonomial2{}, 1);
  check(FixedLipMonomial1{}, 2);
  check(Monomials<3>{}, 3);
  check(LipRbf<5>(LipTerms{}, makeRbf()), 4);   // the RBF part through the generic path
  check(Concat<Monomials<1>, FixedHeightLipTerms, Monomials<2>>{}, 5);
  static_assert(!DirectJacobians<GaussianRbf<5>>);
}

TEST_CASE("theta validation gives a defined status", "[rom]") {
  const ReducedOrderModel<LipMonomial2> rom;
  auto theta = rom.lipTheta();
  REQUIRE(rom.validate(theta) == ThetaStatus::Ok);
  theta[17] = std::numeric_limits<double>::quiet_NaN();
  REQUIRE(rom.validate(theta) == ThetaStatus::NonFinite);
  theta[17] = std::numeric_limits<double>::infinity();
  REQUIRE(rom.validate(theta) == ThetaStatus::NonFinite);
  theta[17] = 1e9;
  REQUIRE(rom.validate(theta) == ThetaStatus::TooLarge);
  Eigen::VectorXd wrong = Eigen::VectorXd::Zero(27);
  REQUIRE(rom.validate(wrong) == ThetaStatus::WrongSize);
}

TEST_CASE("feature and dynamics evaluation do not allocate", "[rom]") {
  const ReducedOrderModel<LipMonomial2> rom;
  const auto theta = rom.lipTheta();
  const auto rbf = LipRbf<5>(LipTerms{}, makeRbf());
  RomVector a;
  Eigen::Matrix3d Jy, Jyd;
  FeatureVector<7> phi;
  FeatureJacobian<7> d1, d2;
  romrl::test::AllocationScope scope;
  for (int i = 0; i < 10; ++i) {
    rom.accelerationWithJacobians(theta, RomVector(0.1 * i, 0.1, 0.9), RomVector(0.2, 0.0, 0.1), a, Jy, Jyd);
    rbf.evaluateWithJacobians(RomVector(0.1 * i, 0.1, 0.9), RomVector(0.2, 0.0, 0.1), phi, d1, d2);
  }
  REQUIRE(scope.count() == 0);
  REQUIRE(std::isfinite(a.sum() + phi.sum()));
}

TEST_CASE("theta CSV files: round trip, shipped theta0, and clear errors", "[rom]") {
  const std::string dir = std::string(ROMRL_DATA_DIR) + "/theta/";
  const ThetaFile t90 = readThetaCsv(dir + "theta0_lip_monomial2.csv", {90, 27});
  REQUIRE(t90.ok());
  REQUIRE((t90.values - ReducedOrderModel<LipMonomial2>::lipTheta()).norm() == 0.0);
  const ThetaFile t27 = readThetaCsv(dir + "theta0_fixed_lip_monomial1.csv", {90, 27});
  REQUIRE(t27.ok());
  REQUIRE((t27.values - ReducedOrderModel<FixedLipMonomial1>::lipTheta()).norm() == 0.0);

  const std::string tmp = "romrl_theta_test.csv";
  Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(90, -1.0, 1.0) / 3.0;
  REQUIRE(writeThetaCsv(tmp, v));
  const ThetaFile back = readThetaCsv(tmp, {90});
  REQUIRE(back.ok());
  REQUIRE((back.values - v).norm() == 0.0);  // 17 significant digits round-trip exactly

  REQUIRE(readThetaCsv("no/such/file.csv").status == ThetaFileStatus::CannotOpen);
  {
    std::ofstream f(tmp);
    f << "1, 2, 3\n4 five 6\n";
  }
  const ThetaFile bad = readThetaCsv(tmp);
  REQUIRE(bad.status == ThetaFileStatus::Malformed);
  REQUIRE(bad.message.find(":2:") != std::string::npos);
  REQUIRE(bad.message.find("five") != std::string::npos);
  {
    std::ofstream f(tmp);
    f << "1, 2, 3\n";
  }
  const ThetaFile wrong = readThetaCsv(tmp, {90, 27});
  REQUIRE(wrong.status == ThetaFileStatus::WrongCount);
  REQUIRE(wrong.message.find("3 numbers") != std::string::npos);
  {
    std::ofstream f(tmp);
    f << "# only a comment\n\n";
  }
  REQUIRE(readThetaCsv(tmp).status == ThetaFileStatus::Empty);
  std::remove(tmp.c_str());
}

TEST_CASE("theta CSV files: non-finite values are malformed, naming the line and the token", "[rom]") {
  const std::string tmp = "romrl_theta_nonfinite_test.csv";
  for (const std::string tok : {"nan", "NaN", "-nan", "inf", "-Inf", "infinity", "1e999", "-1e400"}) {
    INFO(tok);
    {
      std::ofstream f(tmp);
      f << "0.5, 1\n2 " << tok << " 3\n";
    }
    const ThetaFile t = readThetaCsv(tmp);
    REQUIRE(t.status == ThetaFileStatus::Malformed);
    CHECK(!t.ok());
    CHECK(t.message.find(tmp + ":2:") != std::string::npos);
    CHECK(t.message.find("'" + tok + "'") != std::string::npos);
    CHECK(t.message.find("finite") != std::string::npos);
  }
  // Below the double range is no error: subnormals and underflow to zero read as strtod
  // rounds them, so every double writeThetaCsv writes reads back.
  Eigen::VectorXd tiny(3);
  tiny << 4.9406564584124654e-324, -1e-310, 2.2250738585072014e-308;
  REQUIRE(writeThetaCsv(tmp, tiny));
  const ThetaFile back = readThetaCsv(tmp);
  REQUIRE(back.ok());
  CHECK((back.values - tiny).norm() == 0.0);
  {
    std::ofstream f(tmp);
    f << "1e-400\n";
  }
  const ThetaFile zero = readThetaCsv(tmp);
  REQUIRE(zero.ok());
  CHECK(zero.values[0] == 0.0);
  std::remove(tmp.c_str());
}
