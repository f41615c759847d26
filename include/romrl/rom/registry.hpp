#pragma once
// The ROMs a program can choose by name at run time (a config file, a flag), and the one
// place a name becomes a type:
//
//   withRom("lip-monomial2", [&]<class A>() { return train<A>(…); });   // A = LipMonomial2
//
// A library user composes any Approximator at compile time and needs none of this; it is
// for the programs, whose θ files and configs name their model.
#include <array>
#include <string_view>
#include <utility>

#include "romrl/rom/approximators/models.hpp"
#include "romrl/rom/reduced_order_model.hpp"

namespace romrl {

// The names, in the order help texts list them.
inline constexpr std::array<std::string_view, 2> kRomNames{"lip-monomial2", "fixed-lip-monomial1"};

// Whether `name` is one of kRomNames.
constexpr bool isRomName(std::string_view name) noexcept {
  for (std::string_view n : kRomNames)
    if (n == name) return true;
  return false;
}

// Calls f.template operator()<A>() with the named approximator and returns its result;
// `otherwise()` for an unknown name.
template <class F, class Otherwise>
decltype(auto) withRom(std::string_view name, F&& f, Otherwise&& otherwise) {
  if (name == kRomNames[0]) return std::forward<F>(f).template operator()<LipMonomial2>();
  if (name == kRomNames[1]) return std::forward<F>(f).template operator()<FixedLipMonomial1>();
  return std::forward<Otherwise>(otherwise)();
}

// θ's length for a named ROM, 0 for an unknown name.
inline int romParameterCount(std::string_view name) {
  return withRom(
      name, []<class A>() { return ReducedOrderModel<A>::kParameters; }, [] { return 0; });
}

}  // namespace romrl
