// What the single-shooting first-order solvers (agd, gd, nesterov) share:
// a rollout and an adjoint gradient, each timed into the solve's split.
#pragma once

#include "solvers/budget.h"

namespace mpc {

// Rolls out us from the OCP's x0 into xs; returns J (non-finite if it diverged).
double timedRollout(const Ocp& ocp, OcpData& d, const std::vector<Vec>& us, std::vector<Vec>& xs,
                    SolveTimes& t);
// dJ/dU at the rolled-out (xs, us) into grad (with an extension, of J plus
// its P_k: Ocp::gradient); returns its norm.
double timedGradient(const Ocp& ocp, OcpData& d, const std::vector<Vec>& xs,
                     const std::vector<Vec>& us, std::vector<Vec>& grad, SolveTimes& t,
                     ObjectiveExtension* extension = nullptr);
// Resizes v to the OCP's N controls of size nu (no-op when already so).
void resizeControls(const Ocp& ocp, std::vector<Vec>& v);

}  // namespace mpc
