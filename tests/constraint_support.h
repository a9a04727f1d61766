// What the constraint tests share: the constrained scenarios' configs, a
// penalty of fixed weights (an ObjectiveExtension), and a trajectory's violation.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "problems/ocp.h"

namespace mpc::test {

inline const std::string kWall = std::string(MPC_SOURCE_DIR) + "/configs/circle-wall.json";
inline const std::string kJointLimit =
    std::string(MPC_SOURCE_DIR) + "/configs/circle-joint-limit.json";

// The constrained scenarios' open-loop problems (harness/loop/open_loop.h). The
// wall binds there; circle-joint-limit's A6 <= 1.0 rad does not (from rest
// at q0 the 0.2 s horizon takes A6 only to 0.89 rad), so its open-loop test
// tightens A6 to 0.85 rad, where the joint family binds.
struct ConstrainedProblem {
  const char* name;
  std::string config;
  std::vector<std::string> overrides;
};
inline std::vector<ConstrainedProblem> constrainedProblems() {
  return {{"wall", kWall, {}},
          {"joint_limit",
           kJointLimit,
           {"constraints[0].upper_rad=[2.96706,2.0944,2.96706,2.0944,2.96706,0.85,"
            "3.05433]"}}};
}

// P_k = w_k . g(x_k), fixed weights: Ocp's gradients then differentiate
// J + sum_k w_k . g(x_k).
class FixedWeights : public ObjectiveExtension {
 public:
  FixedWeights(const Ocp& ocp, std::vector<Vec> w)
      : set_(ocp.constraints()),
        scratch_(set_.createData(ocp.familyFrames())),
        w_(std::move(w)),
        g_(set_.dim()) {}
  double evaluate(const OcpData& data, const std::vector<Vec>& xs) override {
    value_ = 0;
    for (size_t k = 1; k < xs.size(); ++k) value_ += trialValue(k, *data.node(k).dyn, xs[k]);
    return value_;
  }
  void addStateGradient(int k, const DynamicsData& d, const VecRef& x, Vec& lx) override {
    set_.addJacobianTransposeTimes(*scratch_, d, x, w_[k], lx);
  }
  // Linear in g: the Gauss-Newton Hessian of a linearised g is zero.
  void addGaussNewton(int k, const DynamicsData& d, const VecRef& x, Vec& lx, Mat&) override {
    addStateGradient(k, d, x, lx);
  }
  double trialValue(int k, const DynamicsData& d, const VecRef& x) override {
    set_.calc(*scratch_, d, x, g_);
    return w_[k].dot(g_);
  }
  double iterationDone(int) override { return value_; }

 private:
  const ConstraintSet& set_;
  std::unique_ptr<ConstraintSet::Data> scratch_;
  std::vector<Vec> w_;
  Vec g_;
  double value_ = 0;
};

// g(x_k) of nodes 0..N of us's rollout (node 0's is the fixed state's).
inline std::vector<Vec> constraintValues(const Ocp& ocp, const std::vector<Vec>& us) {
  const auto data = ocp.createData();
  std::vector<Vec> xs(ocp.horizon() + 1);
  ocp.rollout(*data, us, xs);
  std::vector<Vec> g(ocp.horizon() + 1, Vec(ocp.constraints().dim()));
  for (int k = 0; k <= ocp.horizon(); ++k)
    ocp.constraints().calc(data->constraints(), *data->node(k).dyn, xs[k], g[k]);
  return g;
}

// max(0, g) over the rows of nodes 1..N of us's rollout.
inline double maxViolation(const Ocp& ocp, const std::vector<Vec>& us) {
  const std::vector<Vec> g = constraintValues(ocp, us);
  double worst = 0;
  for (int k = 1; k <= ocp.horizon(); ++k) worst = std::max(worst, g[k].maxCoeff());
  return worst;
}

}  // namespace mpc::test
