#include "problems/costs/paper_terms.h"

#include <cmath>
#include <stdexcept>

#include "problems/costs/ee_orientation.h"
#include "problems/costs/ee_position.h"
#include "problems/costs/state_regularisation.h"
#include "problems/costs/torque_regularisation.h"
#include "problems/keys.h"

namespace mpc {

std::vector<Cost> paperTerms(const CostWeights& w, const TermContext& context) {
  const int nv = context.dynamics.nv();
  const double dt = context.dt_s;
  Vec state_w = w.state_w, torque_w = w.torque_w;
  if (state_w.size() == 0) {
    if (nv != 7) throw std::invalid_argument("ocp.weights.state_w has no default for nv != 7");
    state_w = paperStateWeights();
  }
  if (torque_w.size() == 0) torque_w = Vec::Ones(nv);
  if (state_w.size() != 2 * nv) throw std::invalid_argument("ocp.weights.state_w needs nx entries");
  if (torque_w.size() != nv) throw std::invalid_argument("ocp.weights.torque_w needs nu entries");
  const double reaching_terminal = w.ee_reaching_terminal.value_or(10 * dt);
  const keys::Site ee{context.dynamics.model().eeSite(), ""};

  std::vector<Cost> terms;
  terms.emplace_back("state_reg", "state_reg",
                     std::make_shared<StateRegularisation>(state_w, context.x_ref), w.state_reg,
                     w.state_reg_terminal.value_or(w.state_reg * dt));
  terms.emplace_back("ee_position", "ee_tracking",
                     std::make_shared<EePosition>(ee, w.ee_reaching, reaching_terminal),
                     w.ee_tracking, w.ee_tracking_terminal);
  terms.emplace_back("torque_reg", "torque_reg", std::make_shared<TorqueRegularisation>(torque_w),
                     w.torque_reg, 0.0);
  checkWeight(w.ee_orientation, "ocp.weights.ee_orientation");
  if (w.ee_orientation > 0)
    terms.emplace_back("ee_orientation", "ee_orientation",
                       std::make_shared<EeOrientation>(context, ee, w.ee_orientation_ref),
                       w.ee_orientation, w.ee_orientation);
  return terms;
}

Vec paperInitialConfiguration() {
  Vec q0(7);
  q0 << 0, 1.0471975511965976, 0, -1.1344640137963142, 0.2, 0.7853981633974483, 0;
  return q0;
}

Vec paperStateWeights() {
  Vec s(14);
  s << 20, 20, 20, 10, 10, 10, 10, 2, 2, 2, 2, 2, 2, 2;
  return s;
}

}  // namespace mpc
