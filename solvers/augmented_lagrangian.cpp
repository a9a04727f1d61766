#include "solvers/augmented_lagrangian.h"

#include <algorithm>
#include <limits>

#include "problems/params.h"

namespace mpc {

namespace {
const double kInf = std::numeric_limits<double>::infinity();
}  // namespace

FieldTable<AugmentedLagrangian::Settings> AugmentedLagrangian::fields(int default_update_every) {
  using S = Settings;
  return FieldTable<S>()
      .number("penalty_initial", &S::penalty_initial, 100, in(1e-12, 1e12), "",
              "mu at the start and after a reset")
      .number("penalty_max", &S::penalty_max, 1e6, in(1e-12, 1e12).notBelow("penalty_initial"),
              "", "the cap on mu")
      .number("penalty_growth", &S::penalty_growth, 10, in(1, 1e6), "", "mu's growth factor")
      .number("violation_decrease", &S::violation_decrease, 0.25, in(0, 1), "",
              "mu grows when the violation did not fall by this factor since the last update")
      .number("violation_tolerance", &S::violation_tolerance, 1e-4, atLeast(0), "",
              "a violation at or below it never grows mu")
      .integer("multiplier_update_every", &S::update_every, default_update_every, 1, 1000000,
               "iterations", "inner iterations per multiplier update")
      .boolean("reset_multipliers", &S::reset_multipliers, false,
               "start every solve from zero multipliers and `penalty_initial` instead of "
               "carrying them over");
}

AugmentedLagrangian::AugmentedLagrangian(int default_update_every)
    : fields_(fields(default_update_every)), s_(fields_.defaults()) {}

void AugmentedLagrangian::setParameters(const nlohmann::json& params, Solver& inner) {
  Params p(params, "solver.params");
  const Settings next = fields_.read(p);
  nlohmann::json rest = params;
  for (const std::string& key : fields_.keys()) rest.erase(key);
  inner.setParameters(rest);  // which names any key neither knows
  s_ = next;
}

void AugmentedLagrangian::addParameters(nlohmann::json& j) const { fields_.write(s_, j); }

std::vector<ParameterPart> AugmentedLagrangian::parameterDocs(const Solver& inner) const {
  std::vector<ParameterPart> parts = inner.parameterDocs();
  parts.push_back({"augmented Lagrangian", fields_.docs()});
  return parts;
}

void AugmentedLagrangian::begin(const Ocp& ocp) {
  const ConstraintSet& constraints = ocp.constraints();
  const size_t nodes = ocp.horizon() + 1;
  const int rows = constraints.dim();
  // The Jacobian's columns too: another model's OCP may have the same rows.
  const bool fits = lambda_.size() == nodes && lambda_[0].size() == rows &&
                    jacobian_.cols() == ocp.nx();
  if (!fits) {
    g_.assign(nodes, Vec::Zero(rows));
    weight_.assign(nodes, Vec::Zero(rows));
    active_.assign(nodes, false);
    lambda_.assign(nodes, Vec::Zero(rows));
    g_trial_.setZero(rows);
    jacobian_.setZero(rows, ocp.nx());
  }
  if (s_.reset_multipliers || !fits) {
    for (Vec& l : lambda_) l.setZero();  // in place: a reset every cycle allocates nothing
    mu_ = s_.penalty_initial;
    previous_violation_ = kInf;
  }
  if (scratch_ocp_ != ocp.id()) {
    scratch_ = constraints.createData(ocp.familyFrames());
    scratch_ocp_ = ocp.id();
  }
  constraints_ = &constraints;
}

double AugmentedLagrangian::updateWeights() {
  double sum = 0;
  for (size_t k = 1; k < g_.size(); ++k) {
    weight_[k] = (lambda_[k] + mu_ * g_[k]).cwiseMax(0.0);
    active_[k] = (weight_[k].array() > 0).any();
    sum += (weight_[k].squaredNorm() - lambda_[k].squaredNorm()) / (2 * mu_);
  }
  penalty_sum_ = sum;
  return sum;
}

double AugmentedLagrangian::evaluate(const OcpData& data, const std::vector<Vec>& xs) {
  for (size_t k = 1; k < g_.size(); ++k)
    constraints_->calc(*scratch_, *data.node(k).dyn, xs[k], g_[k]);
  return updateWeights();
}

double AugmentedLagrangian::iterationDone(int iteration) {
  // Between updates the weights and the penalty are evaluate()'s.
  if ((iteration + 1) % s_.update_every != 0) return penalty_sum_;
  double violation = 0;
  for (size_t k = 1; k < g_.size(); ++k) {
    lambda_[k] = weight_[k];
    violation = std::max(violation, g_[k].maxCoeff());
  }
  if (violation > s_.violation_tolerance && violation > s_.violation_decrease * previous_violation_)
    mu_ = std::min(s_.penalty_max, s_.penalty_growth * mu_);
  previous_violation_ = violation;
  return updateWeights();
}

double AugmentedLagrangian::trialValue(int k, const DynamicsData& d, const VecRef& x) {
  constraints_->calc(*scratch_, d, x, g_trial_);
  const Vec& lambda = lambda_[k];
  return ((lambda + mu_ * g_trial_).cwiseMax(0.0).squaredNorm() - lambda.squaredNorm()) / (2 * mu_);
}

void AugmentedLagrangian::addStateGradient(int k, const DynamicsData& d, const VecRef& x,
                                           Vec& lx) {
  if (active_[k]) constraints_->addJacobianTransposeTimes(*scratch_, d, x, weight_[k], lx);
}

void AugmentedLagrangian::addGaussNewton(int k, const DynamicsData& d, const VecRef& x, Vec& lx,
                                         Mat& lxx) {
  if (!active_[k]) return;
  constraints_->jacobian(*scratch_, d, x, jacobian_);
  for (int i = 0; i < jacobian_.rows(); ++i) {
    if (weight_[k][i] <= 0) continue;
    lx.noalias() += weight_[k][i] * jacobian_.row(i).transpose();
    lxx.noalias() += mu_ * jacobian_.row(i).transpose() * jacobian_.row(i);
  }
}

}  // namespace mpc
