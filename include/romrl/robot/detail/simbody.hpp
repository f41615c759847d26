#pragma once
// The one place romrl includes Simbody.
//
// Simbody 3.7's typed index classes (SimTK_DEFINE_UNIQUE_INDEX_TYPE) compare only with
// built-in integers. Under C++20's rewritten comparison rules `a == b` for two indices
// of the same type is then ambiguous (the reversed member candidate against the
// built-in int comparison), and GCC 12 rejects Simbody's own headers. This header
// defines the index classes before Simbody does, with the same members and layout (one
// int) plus same-type comparisons, which C++20 resolves without ambiguity. Everything
// else is Simbody's unchanged.
//
// Debian builds Simbody without NDEBUG, and some of its classes have debug-only members
// (CacheEntryInfo's version records). Inline Simbody code compiled here with NDEBUG
// would disagree with the library's layout (and may interpose the library's copy), so
// Simbody's headers are always read with NDEBUG undefined; <cassert> is re-read after
// them to restore the including file's assert().
#pragma push_macro("NDEBUG")
#undef NDEBUG
#include <SimTKcommon/internal/common.h>

#include <limits>
#include <type_traits>

#define ROMRL_SIMTK_INDEX_COMPARE(T)                                 \
  bool operator==(T i) const { return ix == static_cast<int>(i); } \
  bool operator!=(T i) const { return ix != static_cast<int>(i); } \
  bool operator<(T i) const { return ix < static_cast<int>(i); }   \
  bool operator<=(T i) const { return ix <= static_cast<int>(i); } \
  bool operator>(T i) const { return ix > static_cast<int>(i); }   \
  bool operator>=(T i) const { return ix >= static_cast<int>(i); }

#undef SimTK_DEFINE_AND_EXPORT_UNIQUE_LOCAL_INDEX_TYPE
#define SimTK_DEFINE_AND_EXPORT_UNIQUE_LOCAL_INDEX_TYPE(EXPORT, PARENT, SEP, NAME)                          \
  class EXPORT NAME {                                                                                   \
    int ix;                                                                                             \
    template <class I>                                                                                  \
    using IfInt = std::enable_if_t<std::is_integral_v<I>, int>;                                         \
                                                                                                        \
   public:                                                                                              \
    NAME() : ix(SimTK::InvalidIndex) {}                                                                 \
    explicit NAME(int i) : ix(i) {}                                                                     \
    template <class I, IfInt<I> = 0>                                                                    \
    explicit NAME(I i) : ix(static_cast<int>(i)) {}                                                     \
    operator int() const { return ix; }                                                                 \
    bool isValid() const { return ix >= 0; }                                                            \
    bool isValidExtended() const { return ix >= -1; }                                                   \
    void invalidate() { ix = SimTK::InvalidIndex; }                                                     \
    void clear() { ix = SimTK::InvalidIndex; }                                                          \
    bool operator==(const NAME& o) const { return ix == o.ix; }                                         \
    bool operator!=(const NAME& o) const { return ix != o.ix; }                                         \
    bool operator<(const NAME& o) const { return ix < o.ix; }                                           \
    bool operator<=(const NAME& o) const { return ix <= o.ix; }                                         \
    bool operator>(const NAME& o) const { return ix > o.ix; }                                           \
    bool operator>=(const NAME& o) const { return ix >= o.ix; }                                         \
    ROMRL_SIMTK_INDEX_COMPARE(int)                                                                     \
    ROMRL_SIMTK_INDEX_COMPARE(short)                                                                     \
    ROMRL_SIMTK_INDEX_COMPARE(long)                                                                     \
    ROMRL_SIMTK_INDEX_COMPARE(long long)                                                                     \
    ROMRL_SIMTK_INDEX_COMPARE(unsigned int)                                                                     \
    ROMRL_SIMTK_INDEX_COMPARE(unsigned short)                                                                     \
    ROMRL_SIMTK_INDEX_COMPARE(unsigned long)                                                                     \
    ROMRL_SIMTK_INDEX_COMPARE(unsigned long long)                                                                     \
    const NAME& operator++() { ++ix; return *this; }                                                    \
    NAME operator++(int) { ++ix; return NAME(ix - 1); }                                                 \
    const NAME& operator--() { --ix; return *this; }                                                    \
    NAME operator--(int) { --ix; return NAME(ix + 1); }                                                 \
    NAME next() const { return NAME(ix + 1); }                                                          \
    NAME prev() const { return NAME(ix - 1); }                                                          \
    template <class I, IfInt<I> = 0> NAME& operator+=(I i) { ix += static_cast<int>(i); return *this; } \
    template <class I, IfInt<I> = 0> NAME& operator-=(I i) { ix -= static_cast<int>(i); return *this; } \
    static const NAME& Invalid() { static const NAME invalid; return invalid; }                         \
    template <class I, IfInt<I> = 0> static bool isValid(I i) {                                         \
      return i >= 0 && static_cast<long long>(i) <= std::numeric_limits<int>::max();                    \
    }                                                                                                   \
    template <class I, IfInt<I> = 0> static bool isValidExtended(I i) {                                 \
      return static_cast<long long>(i) >= -1 && static_cast<long long>(i) <= std::numeric_limits<int>::max(); \
    }                                                                                                   \
    typedef int size_type;                                                                              \
    typedef int difference_type;                                                                        \
    static size_type max_size() { return std::numeric_limits<int>::max(); }                             \
  };

// Clang (the fuzz build, tests/fuzz) reads two simmath headers romrl never uses, and that
// it cannot take here, skipped (their include guards defined; everything else of Simbody
// is read as usual):
//  - MultibodyGraphMaker.h: inline members over std::vectors of its own incomplete types,
//    which clang instantiates, and rejects, under C++20's constexpr std::vector;
//  - LinearAlgebra.h: its class SimTK::Eigen makes `Eigen::` ambiguous in romrl's
//    functions that say `using namespace SimTK;` (GCC does not diagnose it).
// With clang, a program gets neither header's classes (SimTK::FactorLU & co.) through romrl.
#if defined(__clang__)
#ifndef SimTK_SIMMATH_MULTIBODY_GRAPH_MAKER_H_
#define SimTK_SIMMATH_MULTIBODY_GRAPH_MAKER_H_
#endif
#ifndef SimTK_LINEAR_ALGEBRA_H_
#define SimTK_LINEAR_ALGEBRA_H_
#endif
#endif
#include <Simbody.h>
#pragma pop_macro("NDEBUG")
#include <cassert>
