#pragma once
// A decomposition with its storage preallocated for size n, and a defined info().
//
//   llt_ = preallocated<Eigen::LLT<Eigen::MatrixXd>>(n);   // no allocation in compute() later
//
// Eigen 3.4's size constructors of LLT and SelfAdjointEigenSolver (and LLT's default one)
// leave info() uninitialized, so assigning, copying or moving such an object before its
// first compute() reads an invalid enum value: undefined behaviour, which UBSan reports
// (the asan preset, docs/contributing.md, Sanitizers). Here it is InvalidInput, the value
// SelfAdjointEigenSolver's default constructor gives it, until compute() sets it.
#include <Eigen/Core>

namespace romrl {

template <class Decomposition>
Decomposition preallocated(Eigen::Index n) {
  struct WithInfo : Decomposition {
    explicit WithInfo(Eigen::Index size) : Decomposition(size) {
      this->m_info = Eigen::InvalidInput;
      if constexpr (requires { this->m_l1_norm; }) this->m_l1_norm = 0;  // LLT's, also left uninitialized
    }
  };
  return WithInfo(n);  // moved into a plain Decomposition; its info() is now defined
}

}  // namespace romrl
