// The condensed NLP (SLSQP over ż0 and the footsteps, the collocation solved inside each
// evaluation) against the dense one it condenses.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "romrl/planner.hpp"
#include "romrl/rom.hpp"
#include "support/alloc_counter.hpp"
#include "support/finite_differences.hpp"

using namespace romrl;

namespace {

PlannerState state(double phase, Side stance) {
  PlannerState s;
  s.time = 1.0;
  s.phase = phase;
  s.stance = stance;
  s.y = Eigen::Vector3d(0.05, -0.11, 0.82);
  s.ydot = Eigen::Vector3d(0.35, 0.12, 0.02);
  s.stanceFootWorld = Eigen::Vector3d(0.2, 0.1, 0.0);
  s.pelvisYaw = 0.3;
  return s;
}

PlannerTask task(double stride = 0.2, double turn = 0.6) {
  PlannerTask t;
  t.strideLength = stride;
  t.turningRate = turn;
  return t;
}

template <class A>
typename ReducedOrderModel<A>::Theta perturbed(const ReducedOrderModel<A>& rom, double size, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto theta = rom.lipTheta();
  for (int j = 0; j < theta.size(); ++j) theta[j] += size * u(rng);
  return theta;
}

// p from the dense heuristic guess, moved a little.
template <class A>
std::vector<double> startPoint(HybridRomNlp<A>& dense, CondensedRomNlp<A>& nlp, unsigned seed) {
  std::vector<double> x(dense.numVariables()), p(nlp.numVariables());
  dense.heuristicGuess(x.data());
  nlp.fromDense(x.data(), p.data());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double& v : p) v += 0.02 * u(rng);
  return p;
}

}  // namespace

TEST_CASE("condensed NLP: its knots satisfy the dense collocation to round-off", "[planner][nlp][condensed]") {
  using Rom = ReducedOrderModel<LipMonomial2>;
  const Rom rom;
  const auto theta = perturbed(rom, 0.05, 5);
  for (Side st : {Side::Left, Side::Right})
    for (double phase : {0.0, 0.4, 0.8, 0.99})
      for (int nStep : {1, 2, 3}) {
        INFO("stance " << int(st) << " phase " << phase << " n_step " << nStep);
        PlannerOptions opt;
        opt.nStep = nStep;
        HybridRomNlp<LipMonomial2> dense(rom, opt);
        CondensedRomNlp<LipMonomial2> nlp(dense);
        REQUIRE(dense.configure(state(phase, st), task(), theta));
        nlp.configure();
        REQUIRE(nlp.numVariables() == 1 + 2 * nStep);
        REQUIRE(nlp.numInequalities() == dense.numInequalities() + 12 * (dense.numVariables() - 1 - 2 * nStep) / 6);
        const auto p = startPoint(dense, nlp, 11);
        std::vector<double> x(dense.numVariables()), c(dense.numEqualities());
        REQUIRE(nlp.toDense(p.data(), x.data()));
        dense.equalities(c.data(), x.data(), nullptr);
        double worst = 0.0;
        for (double v : c) worst = std::max(worst, std::abs(v));
        CHECK(worst < 1e-10);
        // The same point gives the same cost in both formulations.
        REQUIRE(nlp.objective(p.data(), nullptr) == Approx(dense.objective(x.data(), nullptr)).epsilon(1e-12));
        // And the same knots, the virtual one included.
        Vector6d z;
        for (int k = 0; k <= dense.numKnots(); ++k) {
          dense.knotState(x.data(), k, z);
          REQUIRE((z - nlp.knotState(k)).norm() < 1e-12);
        }
      }
}

TEST_CASE("condensed NLP: gradients match central differences", "[planner][nlp][condensed]") {
  using romrl::testing::centralPartial;
  auto check = [](auto& nlp, std::vector<double> p) {
    const int n = nlp.numVariables(), m = nlp.numInequalities();
    std::vector<double> g(n), c(m), J(static_cast<std::size_t>(m) * n);
    nlp.configure();
    nlp.objective(p.data(), g.data());
    nlp.inequalities(c.data(), p.data(), J.data());
    REQUIRE_FALSE(nlp.failed());
    // The analytic values and the differences solve every point afresh (configure() drops the cached knots). An
    // evaluation that starts from its predecessor's knots moved along their sensitivities
    // may stop as soon as the collocation residual is under Newton's tolerance, and the
    // differences' 1/h would amplify that tolerance; such an evaluation agrees with the
    // fresh one to within it (below).
    for (int j = 0; j < n; ++j) {
      INFO("variable " << j);
      const double fd = centralPartial(
          [&](const std::vector<double>& ps) {
            nlp.configure();
            return nlp.objective(ps.data(), nullptr);
          },
          p, j);
      REQUIRE(std::abs(fd - g[j]) <= 1e-6 * (1 + std::abs(g[j])));
      const Eigen::VectorXd fdc = centralPartial(
          [&](const std::vector<double>& ps) {
            nlp.configure();
            Eigen::VectorXd cs(m);
            nlp.inequalities(cs.data(), ps.data(), nullptr);
            return cs;
          },
          p, j);
      for (int r = 0; r < m; ++r) {
        const double an = J[static_cast<std::size_t>(r) * n + j];
        INFO("inequality " << r << " analytic " << an << " fd " << fdc[r]);
        REQUIRE(std::abs(fdc[r] - an) <= 2e-6 * (1 + std::abs(an)));
      }
    }
    nlp.configure();
    const double exact = nlp.objective(p.data(), nullptr);
    std::vector<double> near = p;
    near[0] += 1e-3;
    nlp.objective(near.data(), nullptr);
    const double fromNeighbour = nlp.objective(p.data(), nullptr);  // Newton from near's knots
    REQUIRE(std::abs(fromNeighbour - exact) <= 1e-9 * (1 + std::abs(exact)));
  };
  using Rom = ReducedOrderModel<LipMonomial2>;
  const Rom rom;
  const auto theta = perturbed(rom, 0.05, 7);
  for (Side st : {Side::Left, Side::Right})
    for (double phase : {0.0, 0.5, 0.9})
      for (int nStep : {2, 3}) {
        INFO("stance " << int(st) << " phase " << phase << " n_step " << nStep);
        PlannerOptions opt;
        opt.nStep = nStep;
        HybridRomNlp<LipMonomial2> dense(rom, opt);
        CondensedRomNlp<LipMonomial2> nlp(dense);
        REQUIRE(dense.configure(state(phase, st), task(), theta));
        nlp.configure();
        check(nlp, startPoint(dense, nlp, 3));
      }
  SECTION("fixed-spring timing and an RBF model") {
    PlannerOptions opt = PlannerOptions::fixedSpring();
    PlannerTask t = task(0.1, -0.3);
    t.stepDuration = 0.35;
    HybridRomNlp<LipMonomial2> dense(rom, opt);
    CondensedRomNlp<LipMonomial2> nlp(dense);
    REQUIRE(dense.configure(state(0.3, Side::Left), t, theta));
    nlp.configure();
    check(nlp, startPoint(dense, nlp, 4));

    GaussianRbf<4>::Centres c = GaussianRbf<4>::Centres::Random() * 0.2;
    c.col(2).array() += 0.8;
    const ReducedOrderModel<LipRbf<4>> romr(LipRbf<4>(LipTerms{}, GaussianRbf<4>(c, GaussianRbf<4>::Scales::Constant(0.3))));
    HybridRomNlp<LipRbf<4>> denser(romr, PlannerOptions{});
    CondensedRomNlp<LipRbf<4>> nlpr(denser);
    REQUIRE(denser.configure(state(0.1, Side::Right), t, perturbed(romr, 0.1, 8)));
    nlpr.configure();
    check(nlpr, startPoint(denser, nlpr, 5));
  }
}

TEST_CASE("condensed and dense planners find the same plan", "[planner][condensed]") {
  using Rom = ReducedOrderModel<LipMonomial2>;
  const Rom rom;
  PlannerOptions dopt;
  dopt.solver.formulation = PlanFormulation::Dense;
  dopt.solver.timeLimit = 1.0;   // compare converged solves, not the clock
  PlannerOptions copt = dopt;
  copt.solver.formulation = PlanFormulation::Condensed;
  RomPlanner<LipMonomial2> dense(Rom{}, dopt), condensed(Rom{}, copt);
  struct Case {
    double phase, stride, turn, incline;
    Side stance;
    bool fixedFoot;
  };
  const Case cases[] = {{0.0, 0.2, 0.0, 0.0, Side::Left, false},  {0.5, 0.2, 0.0, 0.0, Side::Right, false},
                        {0.3, -0.1, 0.0, 0.0, Side::Left, false}, {0.2, 0.2, 0.45, 0.0, Side::Left, false},
                        {0.7, 0.2, -0.45, 0.1, Side::Right, false}, {0.9, 0.1, 0.0, -0.1, Side::Left, true},
                        {0.0, 0.0, 0.0, 0.0, Side::Left, false}};
  for (const Eigen::VectorXd& theta : {Eigen::VectorXd(rom.lipTheta()), Eigen::VectorXd(perturbed(rom, 0.02, 9))})
    for (const Case& c : cases) {
      INFO("phase " << c.phase << " stride " << c.stride << " turn " << c.turn << " incline " << c.incline
                    << " fixed foot " << c.fixedFoot);
      PlannerState s = state(c.phase, c.stance);
      s.firstFootstepFixed = c.fixedFoot;
      // (0.1, 0.2) ahead and to the swing side, in the stance frame.
      s.firstFootstepWorld = s.stanceFootWorld + Eigen::AngleAxisd(s.pelvisYaw, Eigen::Vector3d::UnitZ()) *
                                                     Eigen::Vector3d(0.1, -0.2 * lateralSign(c.stance), 0.0);
      PlannerTask t = task(c.stride, c.turn);
      t.groundIncline = c.incline;
      dense.reset();
      condensed.reset();
      const Plan& a = dense.plan(s, t, theta);
      const Plan& b = condensed.plan(s, t, theta);
      INFO("dense " << toString(a.status) << " " << a.stats.evaluations << " evaluations, condensed "
                    << toString(b.status) << " " << b.stats.evaluations << " evaluations, " << b.stats.newtonIterations
                    << " Newton iterations");
      REQUIRE(a.status == PlanStatus::Solved);
      REQUIRE(b.status == PlanStatus::Solved);
      REQUIRE(a.stats.formulation == PlanFormulation::Dense);
      REQUIRE(b.stats.formulation == PlanFormulation::Condensed);
      REQUIRE_FALSE(b.stats.condensedRetried);
      REQUIRE(b.stats.variables == 5);
      REQUIRE(b.stats.equalities == 0);
      REQUIRE(b.stats.cost <= a.stats.cost + 1e-6);
      for (int i = 0; i < a.nModes; ++i) {
        INFO("mode " << i);
        CHECK((a.footstepsWorld[i] - b.footstepsWorld[i]).norm() < 2e-4);
        for (int j = 0; j < a.modes[i].knots; ++j) CHECK((a.modes[i].z[j] - b.modes[i].z[j]).norm() < 1e-3);
      }
    }
}

TEST_CASE("a mode that is almost over plans condensed too", "[planner][condensed]") {
  // Phase → 1 leaves the first mode one interval of h = T(1 − phase): (z1 − z0)/h then
  // amplifies the rounding of z by 1/h, and Newton must stop on its step, not the residual.
  using Rom = ReducedOrderModel<LipMonomial2>;
  RomPlanner<LipMonomial2> planner(Rom{}, PlannerOptions{});
  for (double phase : {0.99, 0.9999, 0.999999}) {
    INFO("phase " << phase);
    planner.reset();
    const Plan& p = planner.plan(state(phase, Side::Left), task(0.2, 0.0), Rom::lipTheta());
    REQUIRE(p.status == PlanStatus::Solved);
    REQUIRE(p.stats.formulation == PlanFormulation::Condensed);
    REQUIRE_FALSE(p.stats.condensedRetried);
  }
}

TEST_CASE("condensed NLP: evaluations do not allocate", "[planner][nlp][condensed]") {
  using Rom = ReducedOrderModel<LipMonomial2>;
  const Rom rom;
  HybridRomNlp<LipMonomial2> dense(rom, PlannerOptions{});
  CondensedRomNlp<LipMonomial2> nlp(dense);
  REQUIRE(dense.configure(state(0.2, Side::Left), task(), rom.lipTheta()));
  nlp.configure();
  auto p = startPoint(dense, nlp, 1);
  std::vector<double> g(p.size()), c(nlp.numInequalities()), J(c.size() * p.size()), x(dense.numVariables());
  romrl::test::AllocationScope scope;
  for (int it = 0; it < 5; ++it) {
    p[1] += 1e-3;
    nlp.objective(p.data(), g.data());
    nlp.inequalities(c.data(), p.data(), J.data());
    REQUIRE(nlp.toDense(p.data(), x.data()));
  }
  REQUIRE(dense.configure(state(0.7, Side::Right), task(), rom.lipTheta()));
  nlp.configure();
  nlp.objective(p.data(), g.data());
  REQUIRE(scope.count() == 0);
}

TEST_CASE("condensed NLP: a point where the collocation has no solution is a defined failure", "[planner][nlp][condensed]") {
  using Rom = ReducedOrderModel<LipMonomial2>;
  const Rom rom;
  HybridRomNlp<LipMonomial2> dense(rom, PlannerOptions{});
  CondensedRomNlp<LipMonomial2> nlp(dense);
  auto theta = rom.lipTheta();
  theta[5] = std::numeric_limits<double>::quiet_NaN();   // the planner refuses such θ; the NLP must not hang
  REQUIRE(dense.configure(state(0.2, Side::Left), task(), theta));
  nlp.configure();
  auto p = startPoint(dense, nlp, 2);
  std::vector<double> g(p.size()), c(nlp.numInequalities()), x(dense.numVariables());
  REQUIRE(nlp.objective(p.data(), g.data()) == std::numeric_limits<double>::infinity());
  REQUIRE(nlp.failed());
  nlp.inequalities(c.data(), p.data(), nullptr);
  REQUIRE(c[0] == std::numeric_limits<double>::infinity());
  REQUIRE_FALSE(nlp.toDense(p.data(), x.data()));
  // A finite θ afterwards evaluates normally again.
  REQUIRE(dense.configure(state(0.2, Side::Left), task(), rom.lipTheta()));
  nlp.configure();
  REQUIRE(std::isfinite(nlp.objective(p.data(), g.data())));
  REQUIRE_FALSE(nlp.failed());
}

TEST_CASE("a condensed solve whose result is not kept is retried dense", "[planner][condensed]") {
  // The first footstep fixed far outside what the step region allows after the touchdown:
  // no condensed point is feasible, so SLSQP stops without an acceptable solution, and
  // the planner runs the dense problem from the same start before it falls back.
  using Rom = ReducedOrderModel<LipMonomial2>;
  RomPlanner<LipMonomial2> planner(Rom{}, PlannerOptions{});
  PlannerState s = state(0.95, Side::Left);
  s.firstFootstepFixed = true;
  s.firstFootstepWorld = s.stanceFootWorld + Eigen::Vector3d(0.79, -0.79, 0.0);
  const Plan& p = planner.plan(s, task(0.2, 0.0), Rom::lipTheta());
  INFO("status " << toString(p.status) << " formulation " << toString(p.stats.formulation));
  REQUIRE(p.stats.condensedRetried);
  REQUIRE(p.stats.formulation == PlanFormulation::Dense);
  REQUIRE(p.usable());
}
