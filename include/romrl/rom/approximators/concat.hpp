#pragma once
// Concat<A, B, ...>: the features of A, then those of B, ...; and LeadsWithLipTerms, whether
// a map starts with the LIP terms (so that θ0 can be the LIP).
#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>

#include "romrl/rom/approximators/concept.hpp"
#include "romrl/rom/approximators/lip_terms.hpp"

namespace romrl {

// ---------------------------------------------------------------------------
// Concatenation: φ = [φ_A; φ_B; …].
template <class... Parts>
class Concat {
  static_assert(sizeof...(Parts) >= 1, "romrl::Concat needs at least one part");
  static_assert((Approximator<Parts> && ...), "romrl::Concat: every part must be an Approximator");

 public:
  static constexpr int kFeatures = (Parts::kFeatures + ...);

  Concat() = default;
  explicit Concat(Parts... parts) : parts_(std::move(parts)...) {}

  template <std::size_t I>
  const auto& part() const noexcept {
    return std::get<I>(parts_);
  }

  void evaluate(const RomVector& y, const RomVector& yd, FeatureVector<kFeatures>& phi) const noexcept {
    evaluateParts(y, yd, phi, std::index_sequence_for<Parts...>{});
  }

  void evaluateWithJacobians(const RomVector& y, const RomVector& yd, FeatureVector<kFeatures>& phi,
                             FeatureJacobian<kFeatures>& dy, FeatureJacobian<kFeatures>& dyd) const noexcept {
    jacobianParts(y, yd, phi, dy, dyd, std::index_sequence_for<Parts...>{});
  }

  // Each part adds its own share (directly where it can).
  void accumulateAcceleration(ThetaColumns T, const RomVector& y, const RomVector& yd, RomVector& ydd,
                              RomStateJacobian& J) const noexcept {
    accumulateParts(T, y, yd, ydd, J, std::index_sequence_for<Parts...>{});
  }

 private:
  template <std::size_t... I>
  void accumulateParts(ThetaColumns T, const RomVector& y, const RomVector& yd, RomVector& ydd, RomStateJacobian& J,
                       std::index_sequence<I...>) const noexcept {
    (accumulateOne<I>(T.shifted(offset<I>()), y, yd, ydd, J), ...);
  }
  template <std::size_t I>
  void accumulateOne(ThetaColumns T, const RomVector& y, const RomVector& yd, RomVector& ydd,
                     RomStateJacobian& J) const noexcept {
    using P = std::tuple_element_t<I, std::tuple<Parts...>>;
    if constexpr (DirectJacobians<P>)
      std::get<I>(parts_).accumulateAcceleration(T, y, yd, ydd, J);
    else
      accumulateAccelerationGeneric(std::get<I>(parts_), T, y, yd, ydd, J);
  }

  template <std::size_t I>
  static constexpr int offset() {
    constexpr int sizes[] = {Parts::kFeatures...};
    int o = 0;
    for (std::size_t i = 0; i < I; ++i) o += sizes[i];
    return o;
  }

  template <std::size_t... I>
  void evaluateParts(const RomVector& y, const RomVector& yd, FeatureVector<kFeatures>& phi,
                     std::index_sequence<I...>) const noexcept {
    (evaluateOne<I>(y, yd, phi), ...);
  }
  template <std::size_t I>
  void evaluateOne(const RomVector& y, const RomVector& yd, FeatureVector<kFeatures>& phi) const noexcept {
    using P = std::tuple_element_t<I, std::tuple<Parts...>>;
    FeatureVector<P::kFeatures> local;
    std::get<I>(parts_).evaluate(y, yd, local);
    phi.template segment<P::kFeatures>(offset<I>()) = local;
  }

  template <std::size_t... I>
  void jacobianParts(const RomVector& y, const RomVector& yd, FeatureVector<kFeatures>& phi,
                     FeatureJacobian<kFeatures>& dy, FeatureJacobian<kFeatures>& dyd,
                     std::index_sequence<I...>) const noexcept {
    (jacobianOne<I>(y, yd, phi, dy, dyd), ...);
  }
  template <std::size_t I>
  void jacobianOne(const RomVector& y, const RomVector& yd, FeatureVector<kFeatures>& phi,
                   FeatureJacobian<kFeatures>& dy, FeatureJacobian<kFeatures>& dyd) const noexcept {
    using P = std::tuple_element_t<I, std::tuple<Parts...>>;
    FeatureVector<P::kFeatures> lphi;
    FeatureJacobian<P::kFeatures> ldy, ldyd;
    std::get<I>(parts_).evaluateWithJacobians(y, yd, lphi, ldy, ldyd);
    phi.template segment<P::kFeatures>(offset<I>()) = lphi;
    dy.template middleRows<P::kFeatures>(offset<I>()) = ldy;
    dyd.template middleRows<P::kFeatures>(offset<I>()) = ldyd;
  }

  std::tuple<Parts...> parts_;
};

// Whether the first two features are the LIP terms g·x/z, g·y/z (or their fixed-height
// version), so that θ0 = "1 on feature 0 of ẍ and feature 1 of ÿ" is the LIP.
template <class A>
struct LeadsWithLipTerms : std::false_type {};
template <>
struct LeadsWithLipTerms<LipTerms> : std::true_type {};
template <>
struct LeadsWithLipTerms<FixedHeightLipTerms> : std::true_type {};
template <class First, class... Rest>
struct LeadsWithLipTerms<Concat<First, Rest...>> : LeadsWithLipTerms<First> {};

}  // namespace romrl
