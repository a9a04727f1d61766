// The end-effector position residual r = p_s(q) - p_k, p_s a site's position
// and p_k the node's target (the task's tracking term: the task drives the
// list's first term of this type). Its entry's keys: site (default the
// config's ee_site), reaching_weight and reaching_terminal_weight, the
// weights of the authors' reaching phase (before the task's start; the
// entry's weight and terminal_weight hold from the start).
#pragma once

#include "problems/keys.h"
#include "problems/params.h"
#include "problems/residual.h"

namespace mpc {

class EePosition : public Residual {
 public:
  struct Params : ResidualParams {
    Eigen::Vector3d target = Eigen::Vector3d::Zero();
  };

  // Throws std::invalid_argument on a negative or non-finite weight.
  EePosition(keys::Site site, double reaching_weight, double reaching_terminal_weight);
  std::unique_ptr<ResidualParams> createParams() const override;
  nlohmann::json keys() const override;
  // The reaching phase's weight of a running or the terminal node.
  double reachingWeight(bool terminal) const { return terminal ? reaching_terminal_ : reaching_; }

  void calc(ResidualData& d, const NodePoint& p) const override;
  void jacobians(ResidualData& d, const NodePoint& p, Mat& rx, Mat& ru) const override;
  void addVjp(ResidualData& d, const NodePoint& p, double c, const VecRef& g,
              CostDerivatives& out) const override;
  void addGaussNewton(ResidualData& d, const NodePoint& p, double c,
                      CostDerivatives& out) const override;

 private:
  std::string site_;  // as the entry gave it
  double reaching_, reaching_terminal_;
};

// An ocp.costs entry's keys: site (default the config's ee_site), reaching_weight
// (default 1), reaching_terminal_weight (default 10 dt).
std::shared_ptr<const Residual> makeEePosition(Params& keys, const TermContext& context);

}  // namespace mpc
