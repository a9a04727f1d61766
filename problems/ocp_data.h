// What the OCP's passes write (problems/ocp.h): one solver's (or the closed
// loop's) node caches, derivatives and work buffers, made by Ocp::createData
// for that OCP and valid while it lives. Its residual data read their
// per-node parameters in the OCP, so a task's new targets reach every data
// without a copy.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "problems/constraints/constraint_set.h"
#include "problems/costs/cost_sum.h"
#include "problems/dynamics.h"

namespace mpc {

class Ocp;

// One node: its dynamics cache, its terms' residual data and the cost's
// derivatives (running nodes use all; the terminal node lx, lxx).
struct NodeData : CostDerivatives {
  NodeData(std::unique_ptr<DynamicsData> dynamics, TermData terms, int nx, int nu);
  std::unique_ptr<DynamicsData> dyn;  // fx, fu live here
  TermData costs;                     // in the term list's order
};

class OcpData {
 public:
  explicit OcpData(const Ocp& ocp);
  OcpData(const OcpData&) = delete;
  OcpData& operator=(const OcpData&) = delete;

  const NodeData& node(int k) const { return nodes_[k]; }
  // The families' scratch, for ConstraintSet's calls on a node's dyn.
  ConstraintSet::Data& constraints() { return *constraints_; }

 private:
  friend class Ocp;
  std::uint64_t ocp_id_;
  std::uint64_t revision_;               // the OCP's, as the nodes' rotations follow it
  std::uint64_t derivatives_revision_;   // the OCP's at the last calcDiff
  bool derivatives_current_ = false;     // no gradient() overwrote them since
  std::vector<NodeData> nodes_;          // N running nodes and the terminal node
  std::unique_ptr<DynamicsData> scratch_;  // for runningTerms and gravity
  std::unique_ptr<ConstraintSet::Data> constraints_;
  Vec lambda_, lambda_next_;  // adjoint
};

}  // namespace mpc
