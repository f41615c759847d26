#pragma once
// fieldCount<T>(): how many members an aggregate has, found at compile time by brace-
// initializing it from ever more values convertible to anything. A conversion that copies
// an options struct by hand asserts the count it was written for, so a member added later
// stops the build there instead of being dropped in silence:
//   static_assert(fieldCount<SimulatorOptions>() == 18, "…: copy the new field or say why not");
// A member that is itself an aggregate counts once (it is initialized whole, not by brace
// elision); an array member counts once per element. T must be an aggregate without base
// classes.
#include <cstddef>
#include <type_traits>

namespace romrl {

namespace detail {
struct AnyField {
  template <class T>
  constexpr operator T() const noexcept;  // never defined: only used in unevaluated checks
};
template <class T, class... A>
consteval std::size_t fieldCountFrom() {
  if constexpr (requires { T{A{}..., AnyField{}}; })
    return fieldCountFrom<T, A..., AnyField>();
  else
    return sizeof...(A);
}
}  // namespace detail

template <class T>
consteval std::size_t fieldCount() {
  static_assert(std::is_aggregate_v<T>, "romrl fieldCount: T must be an aggregate");
  return detail::fieldCountFrom<T>();
}

}  // namespace romrl
