#pragma once
// Feature maps φ(y, ẏ) for ROM dynamics ÿ = Θ·φ(y, ẏ).
//
// An Approximator (the concept, approximators/concept.hpp) is a small immutable object with
// a compile-time feature count. The ROM state is (y, ẏ) ∈ R^3 × R^3, y = CoM − stance
// contact point. Variable order everywhere: 0 = x, 1 = y, 2 = z, 3 = ẋ, 4 = ẏ, 5 = ż.
//
// One header per map under approximators/; this one includes them all:
//   Monomials<D>             (monomials.hpp) all monomials of (y, ẏ) of degree ≤ D, lexicographic
//                            multiset order (degree 2 → 28 terms, degree 1 → 7)
//   LipTerms                 (lip_terms.hpp) g·x/z, g·y/z with a smooth, odd guard near z = 0
//   FixedHeightLipTerms      (lip_terms.hpp) g·x/h, g·y/h for a constant height h (default 0.8 m)
//   GaussianRbf<N>           (gaussian_rbf.hpp) N Gaussian radial basis functions on (y, ẏ)
//   Concat<A, B, ...>        (concat.hpp) the features of A, then those of B, ...
//   LipMonomial2             (models.hpp) the paper's model: LipTerms ⊕ Monomials<2> (30 features)
//   FixedLipMonomial1        (models.hpp) the reference's lighter model (9 features)
#include "romrl/rom/approximators/concept.hpp"
#include "romrl/rom/approximators/monomials.hpp"
#include "romrl/rom/approximators/lip_terms.hpp"
#include "romrl/rom/approximators/gaussian_rbf.hpp"
#include "romrl/rom/approximators/concat.hpp"
#include "romrl/rom/approximators/models.hpp"
