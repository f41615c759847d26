#include <catch2/catch.hpp>

#include <random>
#include <vector>

#include "romrl/planner/hybrid_rom_nlp.hpp"
#include "support/alloc_counter.hpp"
#include "support/finite_differences.hpp"

using namespace romrl;

namespace {

PlannerState sampleState(double phase, Side stance) {
  PlannerState s;
  s.phase = phase;
  s.stance = stance;
  s.y = Eigen::Vector3d(0.05, -0.11, 0.82);
  s.ydot = Eigen::Vector3d(0.35, 0.12, 0.02);
  return s;
}

// Checks every gradient of the NLP against central differences at x.
template <class A>
void checkGradients(HybridRomNlp<A>& nlp, std::vector<double> x) {
  const int n = nlp.numVariables(), me = nlp.numEqualities(), mi = nlp.numInequalities();
  std::vector<double> g(n), ce(me), ci(mi), Je(me * n), Ji(mi * n);
  nlp.objective(x.data(), g.data());
  nlp.equalities(ce.data(), x.data(), Je.data());
  nlp.inequalities(ci.data(), x.data(), Ji.data());
  using romrl::testing::centralPartial;
  auto constraints = [&](int kind) {
    return [&nlp, kind, m = kind == 0 ? me : mi](const std::vector<double>& xs) {
      Eigen::VectorXd c(m);
      kind == 0 ? nlp.equalities(c.data(), xs.data(), nullptr) : nlp.inequalities(c.data(), xs.data(), nullptr);
      return c;
    };
  };
  for (int j = 0; j < n; ++j) {
    INFO("variable " << j);
    const double fd = centralPartial([&](const std::vector<double>& xs) { return nlp.objective(xs.data(), nullptr); }, x, j);
    REQUIRE(std::abs(fd - g[j]) <= 1e-6 * (1 + std::abs(g[j])));
    for (int kind = 0; kind < 2; ++kind) {
      const int m = kind == 0 ? me : mi;
      const std::vector<double>& J = kind == 0 ? Je : Ji;
      const Eigen::VectorXd fdc = centralPartial(constraints(kind), x, j);
      for (int r = 0; r < m; ++r) {
        const double an = J[static_cast<std::size_t>(r) * n + j];
        INFO((kind == 0 ? "equality " : "inequality ") << r << " analytic " << an << " fd " << fdc[r]);
        REQUIRE(std::abs(fdc[r] - an) <= 2e-6 * (1 + std::abs(an)));
      }
    }
  }
}

template <class A>
std::vector<double> perturbedGuess(HybridRomNlp<A>& nlp, unsigned seed) {
  std::vector<double> x(nlp.numVariables());
  nlp.heuristicGuess(x.data());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double& v : x) v += 0.02 * u(rng);
  return x;
}

}  // namespace

TEST_CASE("NLP layout: variables, constraints and eliminated knots", "[planner][nlp]") {
  using Rom = ReducedOrderModel<LipMonomial2>;
  const Rom rom;
  PlannerOptions opt;
  HybridRomNlp<LipMonomial2> nlp(rom, opt);
  REQUIRE(nlp.configure(sampleState(0.0, Side::Left), PlannerTask{}, rom.lipTheta()));
  // 2 × 4: ż0 + 6 free knots × 6 + 2 footsteps × 2
  REQUIRE(nlp.numVariables() == 1 + 36 + 4);
  REQUIRE(nlp.numEqualities() == 6 * 6);
  REQUIRE(nlp.numInequalities() == 4 * 2);
  // phase 0.5 → the first mode keeps 4 − ⌊1.5⌋ = 3 knots
  REQUIRE(nlp.configure(sampleState(0.5, Side::Left), PlannerTask{}, rom.lipTheta()));
  REQUIRE(nlp.modeKnots(0) == 3);
  REQUIRE(nlp.modeKnots(1) == 4);
  REQUIRE(nlp.modeDt(0) == Approx(0.4 * 0.5 / 2));
  REQUIRE(nlp.modeDt(1) == Approx(0.4 / 3));
  REQUIRE(nlp.configure(sampleState(0.99, Side::Left), PlannerTask{}, rom.lipTheta()));
  REQUIRE(nlp.modeKnots(0) == 2);
  // Double-support knots: only the last knot of a full mode (τ = 0.4 ≥ 0.3).
  REQUIRE(nlp.knot(nlp.modeFirstKnot(1) + 3).scale == 0.1);
  REQUIRE(nlp.knot(nlp.modeFirstKnot(1) + 2).scale == 1.0);
  // Reset with no turning is the reference's x⁺ = x⁻ − p_x, y⁺ = p_y − y⁻.
  REQUIRE((nlp.resetMatrix(0) - Eigen::Vector3d(1, -1, 1).asDiagonal().toDenseMatrix()).norm() < 1e-15);
  // Invalid inputs are refused.
  auto bad = sampleState(0.2, Side::Left);
  bad.y.x() = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_FALSE(nlp.configure(bad, PlannerTask{}, rom.lipTheta()));
  PlannerTask t;
  t.comHeight = 3.0;
  REQUIRE_FALSE(nlp.configure(sampleState(0.2, Side::Left), t, rom.lipTheta()));
  REQUIRE_FALSE(nlp.configure(sampleState(1.0, Side::Left), PlannerTask{}, rom.lipTheta()));
}

TEST_CASE("NLP gradients of every cost and constraint match finite differences", "[planner][nlp]") {
  using Rom = ReducedOrderModel<LipMonomial2>;
  const Rom rom;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Rom::Theta theta = rom.lipTheta();
  for (int j = 0; j < theta.size(); ++j) theta[j] += 0.05 * u(rng);
  PlannerTask task;
  task.strideLength = 0.2;
  task.turningRate = 0.6;   // non-trivial reset rotation
  for (Side st : {Side::Left, Side::Right}) {
    for (double phase : {0.0, 0.4, 0.8}) {
      for (int nStep : {2, 3}) {
        INFO("stance " << int(st) << " phase " << phase << " n_step " << nStep);
        PlannerOptions opt;
        opt.nStep = nStep;
        HybridRomNlp<LipMonomial2> nlp(rom, opt);
        REQUIRE(nlp.configure(sampleState(phase, st), task, theta));
        checkGradients(nlp, perturbedGuess(nlp, 17));
      }
    }
  }
  SECTION("fixed-spring timing, degree-1 and RBF models") {
    PlannerOptions opt = PlannerOptions::fixedSpring();
    task.stepDuration = 0.35;
    const ReducedOrderModel<FixedLipMonomial1> rom27;
    HybridRomNlp<FixedLipMonomial1> nlp27(rom27, opt);
    auto t27 = rom27.lipTheta();
    for (int j = 0; j < t27.size(); ++j) t27[j] += 0.05 * u(rng);
    REQUIRE(nlp27.configure(sampleState(0.3, Side::Left), task, t27));
    checkGradients(nlp27, perturbedGuess(nlp27, 3));

    GaussianRbf<4>::Centres c = GaussianRbf<4>::Centres::Random() * 0.2;
    c.col(2).array() += 0.8;
    GaussianRbf<4>::Scales sc = GaussianRbf<4>::Scales::Constant(0.3);
    const ReducedOrderModel<LipRbf<4>> romr(LipRbf<4>(LipTerms{}, GaussianRbf<4>(c, sc)));
    HybridRomNlp<LipRbf<4>> nlpr(romr, PlannerOptions{});
    auto tr = romr.lipTheta();
    for (int j = 0; j < tr.size(); ++j) tr[j] += 0.1 * u(rng);
    REQUIRE(nlpr.configure(sampleState(0.1, Side::Right), task, tr));
    checkGradients(nlpr, perturbedGuess(nlpr, 4));
  }
}

TEST_CASE("NLP callbacks do not allocate", "[planner][nlp]") {
  using Rom = ReducedOrderModel<LipMonomial2>;
  const Rom rom;
  HybridRomNlp<LipMonomial2> nlp(rom, PlannerOptions{});
  REQUIRE(nlp.configure(sampleState(0.2, Side::Left), PlannerTask{}, rom.lipTheta()));
  const int n = nlp.numVariables();
  std::vector<double> x(n), g(n), ce(nlp.numEqualities()), ci(nlp.numInequalities()),
      Je(ce.size() * n), Ji(ci.size() * n);
  nlp.heuristicGuess(x.data());
  romrl::test::AllocationScope scope;
  for (int it = 0; it < 5; ++it) {
    x[3] += 1e-3;  // new point each time: no cache hits
    nlp.objective(x.data(), g.data());
    nlp.equalities(ce.data(), x.data(), Je.data());
    nlp.inequalities(ci.data(), x.data(), Ji.data());
    (void)nlp.maxViolation(x.data());
  }
  // configure() for a new state and phase reuses the preallocated buffers too.
  REQUIRE(nlp.configure(sampleState(0.7, Side::Right), PlannerTask{}, rom.lipTheta()));
  nlp.heuristicGuess(x.data());
  REQUIRE(scope.count() == 0);
}
