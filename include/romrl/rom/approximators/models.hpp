#pragma once
// The named models: LipMonomial2 (the paper's, LipTerms ⊕ Monomials<2>, 30 features),
// FixedLipMonomial1 (the reference's lighter one, 9 features) and LipRbf<N>.
#include "romrl/rom/approximators/concat.hpp"
#include "romrl/rom/approximators/gaussian_rbf.hpp"
#include "romrl/rom/approximators/lip_terms.hpp"
#include "romrl/rom/approximators/monomials.hpp"

namespace romrl {

// The paper's model (reference rom_option 30): 30 features, θ ∈ R^90.
using LipMonomial2 = Concat<LipTerms, Monomials<2>>;
// The reference's lighter model (rom_option 32): 9 features, θ ∈ R^27.
using FixedLipMonomial1 = Concat<FixedHeightLipTerms, Monomials<1>>;
// LIP-initialisable RBF model: g·x/z, g·y/z, then N Gaussians.
template <int N>
using LipRbf = Concat<LipTerms, GaussianRbf<N>>;

}  // namespace romrl
