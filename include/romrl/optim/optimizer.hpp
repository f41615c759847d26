#pragma once
// The Optimizer concept: what the trainer (and any other driver) needs from an optimizer of
// a parameter vector. CMA-ES (cmaes.hpp) is the first model of it.
#include <concepts>
#include <string>

namespace romrl::optim {

// ask() returns a batch of candidates tagged with a generation id; tell() gives back one
// fitness value per candidate (minimised). done() says whether a stop criterion fired.
// save()/load() round-trip the complete state, so a resumed run continues exactly.
template <class O>
concept Optimizer = requires(O& o, const O& co, const typename O::Candidates& c,
                             const typename O::FitnessVector& f, const std::string& path) {
  typename O::Scalar;
  typename O::Vector;
  typename O::Candidates;
  typename O::FitnessVector;
  { o.ask() } -> std::same_as<const typename O::Candidates&>;
  o.tell(c, f);
  { co.done() } -> std::convertible_to<bool>;
  { co.populationSize() } -> std::convertible_to<int>;
  { co.dimension() } -> std::convertible_to<int>;
  co.save(path);
  o.load(path);
};

}  // namespace romrl::optim
