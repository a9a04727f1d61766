#include "solvers/agd_al.h"

#include <algorithm>
#include <limits>

#include "solvers/params.h"

namespace mpc {

namespace {
const char* const kAlKeys[] = {"penalty_initial",     "penalty_max",
                               "penalty_growth",      "violation_decrease",
                               "violation_tolerance", "multiplier_update_every",
                               "reset_multipliers"};
const double kInf = std::numeric_limits<double>::infinity();
}  // namespace

void AgdAlSolver::setParameters(const nlohmann::json& params) {
  Params p(params, "solver.params");
  Settings next;
  next.penalty_initial = p.number("penalty_initial", next.penalty_initial, 1e-12, 1e12);
  next.penalty_max = p.number("penalty_max", next.penalty_max, 1e-12, 1e12);
  if (next.penalty_max < next.penalty_initial)
    throw std::invalid_argument(p.keyPath("penalty_max") + ": must be >= penalty_initial");
  next.penalty_growth = p.number("penalty_growth", next.penalty_growth, 1, 1e6);
  next.violation_decrease = p.number("violation_decrease", next.violation_decrease, 0, 1);
  next.violation_tolerance = p.number("violation_tolerance", next.violation_tolerance, 0, kInf);
  next.update_every = p.integer("multiplier_update_every", next.update_every, 1, 1000000);
  next.reset_multipliers = p.boolean("reset_multipliers", next.reset_multipliers);
  // The rest are agd's, which names any key neither knows.
  nlohmann::json adam = params;
  for (const char* key : kAlKeys) adam.erase(key);
  inner_.setParameters(adam);
  s_ = next;
}

nlohmann::json AgdAlSolver::parameters() const {
  nlohmann::json j = inner_.parameters();
  j.update({{"penalty_initial", s_.penalty_initial},
            {"penalty_max", s_.penalty_max},
            {"penalty_growth", s_.penalty_growth},
            {"violation_decrease", s_.violation_decrease},
            {"violation_tolerance", s_.violation_tolerance},
            {"multiplier_update_every", s_.update_every},
            {"reset_multipliers", s_.reset_multipliers}});
  return j;
}

void AgdAlSolver::reset() {
  inner_.reset();
  lambda_.clear();
}

const SolveResult& AgdAlSolver::solve(Ocp& ocp, Trajectory& trajectory, const Budget& budget) {
  const ConstraintSet& constraints = ocp.constraints();
  if (constraints.empty()) return inner_.solve(ocp, trajectory, budget);
  const size_t nodes = ocp.horizon() + 1;
  const bool fits = lambda_.size() == nodes && lambda_[0].size() == constraints.dim();
  if (s_.reset_multipliers || !fits) {
    if (!fits) {
      g_.assign(nodes, Vec::Zero(constraints.dim()));
      weight_.assign(nodes, Vec::Zero(constraints.dim()));
      active_.assign(nodes, false);
      lambda_.assign(nodes, Vec::Zero(constraints.dim()));
    }
    for (Vec& l : lambda_) l.setZero();  // in place: a reset every cycle allocates nothing
    mu_ = s_.penalty_initial;
    previous_violation_ = kInf;
  }
  constraints_ = &constraints;
  const SolveResult& result = inner_.solve(ocp, trajectory, budget, this);
  constraints_ = nullptr;
  return result;
}

void AgdAlSolver::updateWeights() {
  for (size_t k = 1; k < g_.size(); ++k) {
    weight_[k] = (lambda_[k] + mu_ * g_[k]).cwiseMax(0.0);
    active_[k] = (weight_[k].array() > 0).any();
  }
}

void AgdAlSolver::rolledOut(const Ocp& ocp, const std::vector<Vec>& xs) {
  for (size_t k = 1; k < g_.size(); ++k) constraints_->calc(*ocp.node(k).dyn, xs[k], g_[k]);
  updateWeights();
}

void AgdAlSolver::iterationDone(int iteration) {
  if ((iteration + 1) % s_.update_every != 0) return;
  double violation = 0;
  for (size_t k = 1; k < g_.size(); ++k) {
    lambda_[k] = weight_[k];
    violation = std::max(violation, g_[k].maxCoeff());
  }
  if (violation > s_.violation_tolerance && violation > s_.violation_decrease * previous_violation_)
    mu_ = std::min(s_.penalty_max, s_.penalty_growth * mu_);
  previous_violation_ = violation;
  updateWeights();
}

void AgdAlSolver::addStateGradient(int k, const DynamicsData& d, const VecRef& x, Vec& lx) const {
  if (active_[k]) constraints_->addJacobianTransposeTimes(d, x, weight_[k], lx);
}

}  // namespace mpc
