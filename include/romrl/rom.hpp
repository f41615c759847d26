#pragma once
// Reduced-order model: feature maps (Approximator), dynamics ÿ = Θ·φ(y, ẏ), and the
// embedding y = r(q) on any romrl::KinematicModel.
#include "romrl/rom/approximator.hpp"
#include "romrl/rom/embedding.hpp"
#include "romrl/rom/reduced_order_model.hpp"
#include "romrl/rom/theta_io.hpp"
