// Control bounds of the OCP, lower <= u_k <= upper on every running node: the
// motors' torque limits or tighter ones (configs/README.md, constraints.torque).
// A box, not a residual: ddp-box solves its QP on it, agd projects onto it,
// Ipopt takes it as variable bounds.
#pragma once

#include <vector>

#include "problems/dynamics.h"

namespace mpc {

struct ControlBounds {
  Vec lower, upper;  // nu entries each; both empty: no bounds
  bool enabled() const { return lower.size() > 0; }
};

// The empty box, for a solver that leaves an OCP's bounds alone.
const ControlBounds& unbounded();

// Throws std::invalid_argument naming ocp.control_bounds when the bounds are
// set but not nu entries each, not finite, or lower > upper somewhere.
void checkControlBounds(const ControlBounds& bounds, int nu);

// How far u lies outside the box: max_i max(0, lower_i - u_i, u_i - upper_i);
// 0 without bounds.
double boundViolation(const ControlBounds& bounds, const VecRef& u);

// u clamped into the box, in place; unchanged without bounds.
void clampToBounds(const ControlBounds& bounds, Vec& u);

// |dJ/dU| projected onto the box at us: a component whose control sits on a
// bound with the gradient pointing out of the box (descent would leave it)
// counts 0. The stationarity measure of the bounded problem; without bounds
// the plain norm.
double projectedGradientNorm(const ControlBounds& bounds, const std::vector<Vec>& us,
                             const std::vector<Vec>& grad);

}  // namespace mpc
