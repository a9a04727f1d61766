#include "problems/control_bounds.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mpc {

const ControlBounds& unbounded() {
  static const ControlBounds none;
  return none;
}

void checkControlBounds(const ControlBounds& b, int nu) {
  if (!b.enabled() && b.upper.size() == 0) return;
  if (b.lower.size() != nu || b.upper.size() != nu)
    throw std::invalid_argument("ocp.control_bounds: lower and upper need nu entries each");
  if (!b.lower.allFinite() || !b.upper.allFinite())
    throw std::invalid_argument("ocp.control_bounds: bounds must be finite");
  if ((b.lower.array() > b.upper.array()).any())
    throw std::invalid_argument("ocp.control_bounds: lower > upper");
}

double boundViolation(const ControlBounds& b, const VecRef& u) {
  if (!b.enabled()) return 0;
  return std::max(0.0, std::max((b.lower - u).maxCoeff(), (u - b.upper).maxCoeff()));
}

void clampToBounds(const ControlBounds& b, Vec& u) {
  if (b.enabled()) u = u.cwiseMax(b.lower).cwiseMin(b.upper);
}

double projectedGradientNorm(const ControlBounds& b, const std::vector<Vec>& us,
                             const std::vector<Vec>& grad) {
  double squared = 0;
  for (size_t k = 0; k < grad.size(); ++k) {
    // A node without a held component takes the plain norm's own sum, so
    // the measure is the unbounded one bit for bit while no bound holds.
    double free_squared = 0;
    bool held_any = false;
    for (int i = 0; b.enabled() && i < grad[k].size(); ++i) {
      const double g = grad[k][i], u = us[k][i];
      const bool held = (u <= b.lower[i] && g > 0) || (u >= b.upper[i] && g < 0);
      held_any = held_any || held;
      if (!held) free_squared += g * g;
    }
    squared += held_any ? free_squared : grad[k].squaredNorm();
  }
  return std::sqrt(squared);
}

}  // namespace mpc
