// Parameter oracle: the strategy parameters against Hansen's tutorial (arXiv:1604.00772,
// Table 1, eqs. 48-58) evaluated independently (values of CMAES-NOTES §2).
#include <catch2/catch.hpp>

#include <cmath>

#include "romrl/optim.hpp"

using romrl::optim::CmaEsParameters;

namespace {
void requireRel(double actual, double expected, double rel) {
  INFO("actual " << actual << " expected " << expected);
  REQUIRE(std::abs(actual - expected) <= rel * std::abs(expected));
}
}  // namespace

TEST_CASE("default population size is 4 + floor(3 ln n)", "[optim][parameters]") {
  REQUIRE(CmaEsParameters<>::defaultPopulation(2) == 6);
  REQUIRE(CmaEsParameters<>::defaultPopulation(5) == 8);
  REQUIRE(CmaEsParameters<>::defaultPopulation(10) == 10);
  REQUIRE(CmaEsParameters<>::defaultPopulation(20) == 12);
  REQUIRE(CmaEsParameters<>::defaultPopulation(40) == 15);
  REQUIRE(CmaEsParameters<>::defaultPopulation(90) == 17);
}

TEST_CASE("strategy parameters equal the tutorial formulas (independent oracle)", "[optim][parameters]") {
  struct Row {
    int n, lambda, mu;
    double muEff, muEffMinus, cSigma, dSigma, cc, c1, cMu, aMu, aMuEff, aPosDef, sumW, chiN, gap, wLast;
  };
  // Table 1 / eqs. 48-58 evaluated independently in double precision (Python, math module).
  const Row rows[] = {
      {2, 6, 3, 2.0286114646100617, 2.4319189586928855, 0.44620498737831715, 1.4462049873783172, 0.62455453902682645, 0.1548153998964136, 0.057859085071916304, 3.6757319045744477, 2.2073236548406019, 6.8038192623773694, -1.2073236548406017, 1.254272742818995, 0.23510107480662604, -1.1559817781589212},
      {5, 8, 4, 2.6001788261131793, 3.2070717505292339, 0.36508837609348538, 1.3650883760934853, 0.45019955799280792, 0.047292304159400896, 0.038169160703857813, 2.2390187074409784, 2.394324817254541, 4.7920285291696629, -1.2390187074409786, 2.1285237557247996, 0.23402360387808344, -0.91349809551171746},
      {10, 10, 5, 3.1672992814107026, 3.989115019106924, 0.28442858794636749, 1.2844285879463675, 0.29499038303562225, 0.015283824524751714, 0.02015428276120838, 1.7583412769304299, 2.5439845079063712, 4.785890443943579, -0.75834127693042963, 3.0847265651690123, 0.28218211315032088, -0.58622182877883544},
      {20, 12, 6, 3.729458934303068, 4.7745950990022124, 0.19942801385173584, 1.1994280138517359, 0.17176721127681213, 0.0043723544351602457, 0.0081914032773546738, 1.5337735534578942, 2.6666827195203537, 6.0272715727308634, -0.53377355345789446, 4.416766652699585, 0.39797010690674461, -0.43192399698144884},
      {40, 15, 7, 4.5409152090759566, 5.889051308557435, 0.13203056870208271, 1.1320305687020826, 0.093009216634249173, 0.0011694327252618397, 0.0031225007109974066, 1.3745180012747837, 2.8006811341587134, 7.9720403509987205, -0.37451800127478374, 6.2852150803977596, 0.58248806444187184, -0.31550462179603478},
      {90, 17, 8, 5.0961888786101728, 6.6859606505123326, 0.070893696934015593, 1.0708936969340157, 0.043103647779872759, 0.00023978554955248092, 0.00077751246918634858, 1.3084009055229837, 2.8843806907861831, 14.276051175626188, -0.30840090552298394, 9.4605364387631727, 1.0922179053180345, -0.26624276535317759},
  };
  constexpr double tol = 1e-12;
  for (const auto& row : rows) {
    INFO("n = " << row.n);
    const auto p = CmaEsParameters<>::compute(row.n);
    REQUIRE(p.lambda == row.lambda);
    REQUIRE(p.mu == row.mu);
    requireRel(p.muEff, row.muEff, tol);
    requireRel(p.muEffMinus, row.muEffMinus, tol);
    requireRel(p.cSigma, row.cSigma, tol);
    requireRel(p.dSigma, row.dSigma, tol);
    requireRel(p.cc, row.cc, tol);
    requireRel(p.c1, row.c1, tol);
    requireRel(p.cMu, row.cMu, tol);
    requireRel(p.alphaMuMinus, row.aMu, tol);
    requireRel(p.alphaMuEffMinus, row.aMuEff, tol);
    requireRel(p.alphaPosDefMinus, row.aPosDef, tol);
    requireRel(p.weightSum, row.sumW, tol);
    requireRel(p.chiN, row.chiN, tol);
    requireRel(p.eigenGap, row.gap, tol);
    requireRel(p.weights[p.lambda - 1], row.wLast, tol);
    REQUIRE(p.cm == 1.0);
    // Positive weights sum to one; where alpha_mu^- is the limiting factor the total is
    // -c1/c_mu, so the decay factor of C in eq. 47 is exactly 1 + c1 delta(h_sigma).
    REQUIRE(p.weights.head(p.mu).sum() == Approx(1.0).epsilon(1e-14));
    if (p.alphaMuMinus <= std::min(p.alphaMuEffMinus, p.alphaPosDefMinus))
      REQUIRE(p.weightSum == Approx(-p.c1 / p.cMu).epsilon(1e-12));
    for (int i = 1; i < p.lambda; ++i) REQUIRE(p.weights[i] <= p.weights[i - 1]);
  }
}

TEST_CASE("strategy parameters agree with the table of CMAES-NOTES section 2", "[optim][parameters]") {
  struct Row {
    int n;
    double muEff, muEffMinus, cSigma, dSigma, cc, c1, cMu, aMu, aMuEff, aPosDef, sumW, chiN, gap;
  };
  // The table's values, as printed (4-5 significant digits). Its c1 and c_mu at n = 90
  // (2.4008e-4, 7.7815e-4) and c_mu at n = 40 (0.0031227) differ from eqs. 57/58 in the
  // 4th digit (the formulas give 2.3979e-4, 7.7751e-4, 0.0031225), hence 0.2 % here.
  const Row rows[] = {
      {10, 3.1673, 3.9891, 0.28443, 1.28443, 0.29499, 0.015284, 0.020154, 1.758, 2.544, 4.786, -0.758, 3.0847, 0.28},
      {40, 4.5409, 5.8891, 0.13203, 1.13203, 0.093009, 0.0011694, 0.0031227, 1.375, 2.801, 7.972, -0.375, 6.2852, 0.58},
      {90, 5.0962, 6.6860, 0.070894, 1.070894, 0.043104, 2.4008e-4, 7.7815e-4, 1.308, 2.884, 14.28, -0.308, 9.4605, 1.09},
  };
  for (const auto& row : rows) {
    INFO("n = " << row.n);
    const auto p = CmaEsParameters<>::compute(row.n);
    requireRel(p.muEff, row.muEff, 1e-4);
    requireRel(p.muEffMinus, row.muEffMinus, 1e-4);
    requireRel(p.cSigma, row.cSigma, 1e-4);
    requireRel(p.dSigma, row.dSigma, 1e-5);
    requireRel(p.cc, row.cc, 1e-4);
    requireRel(p.c1, row.c1, 2e-3);
    requireRel(p.cMu, row.cMu, 2e-3);
    requireRel(p.alphaMuMinus, row.aMu, 1e-3);
    requireRel(p.alphaMuEffMinus, row.aMuEff, 1e-3);
    requireRel(p.alphaPosDefMinus, row.aPosDef, 1e-3);
    requireRel(p.weightSum, row.sumW, 2e-3);
    requireRel(p.chiN, row.chiN, 1e-4);
    requireRel(p.eigenGap, row.gap, 1e-2);
  }
}

TEST_CASE("the n = 90 weights are the tutorial's", "[optim][parameters]") {
  const double expected[] = {0.3151,  0.2157,  0.1575,  0.1163,  0.0843,  0.0581,  0.0360,  0.0169, 0.0000,
                             -0.0441, -0.0840, -0.1204, -0.1539, -0.1850, -0.2138, -0.2409, -0.2662};
  const auto p = CmaEsParameters<>::compute(90);
  REQUIRE(p.weights.size() == 17);
  for (int i = 0; i < 17; ++i) REQUIRE(p.weights[i] == Approx(expected[i]).margin(5e-5));
  REQUIRE(p.weights[8] == 0.0);  // lambda odd: ln((lambda+1)/2) - ln 9 = 0 exactly
}

TEST_CASE("the tutorial's n = 20 example", "[optim][parameters]") {
  const auto p = CmaEsParameters<>::compute(20);
  REQUIRE(p.lambda == 12);
  requireRel(p.c1, 0.00437235, 1e-5);
  requireRel(p.cc, 0.171767, 5e-6);
  requireRel(p.muEff, 3.72946, 5e-6);
  requireRel(p.cMu, 0.0081914, 1e-5);  // without pycma's +1/4 (0.00921656)
}

TEST_CASE("parameters for other population sizes stay valid", "[optim][parameters]") {
  for (auto [n, lambda] : {std::pair{2, 6}, {5, 8}, {1, 4}, {3, 2}, {10, 200}, {90, 1000}}) {
    const auto p = CmaEsParameters<>::compute(n, lambda);
    INFO("n = " << n << " lambda = " << lambda);
    REQUIRE(p.lambda == lambda);
    REQUIRE(p.c1 + p.cMu <= 1.0);
    REQUIRE(p.cMu >= 0.0);
    REQUIRE(std::isfinite(p.weightSum));
    REQUIRE(p.weights.head(p.mu).sum() == Approx(1.0));
  }
  REQUIRE_THROWS_AS(CmaEsParameters<>::compute(0), std::invalid_argument);
  REQUIRE_THROWS_AS(CmaEsParameters<>::compute(5, 1), std::invalid_argument);
}
