#pragma once
// One zero-order-hold control tick shared by every simulator: calls the user's
// controller(t, q, v, u) with u preset to the held command, and turns anything it throws
// into an error message, so an exception never escapes a rollout.
#include <Eigen/Core>
#include <exception>
#include <string>

namespace romrl::detail {

// Returns true when the controller returned normally; otherwise `why` says what it threw.
template <class Controller>
bool runControlTick(Controller& controller, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                    Eigen::VectorXd& u, std::string& why) {
  try {
    controller(t, q, v, Eigen::Ref<Eigen::VectorXd>(u));
    return true;
  } catch (const std::exception& e) {
    why = std::string("controller threw: ") + e.what();
  } catch (...) {
    why = "controller threw";
  }
  return false;
}

}  // namespace romrl::detail
