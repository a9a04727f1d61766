// One interface for every solver: the same OCP, the same warm start, the same
// budget, so the differences measured are the algorithms' own.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "problems/fields.h"
#include "problems/ocp.h"

namespace mpc {

// Whichever comes first ends the solve. A wall-clock budget stops before an
// iteration that, predicted from the iterations timed so far, would overrun it.
struct Budget {
  int iterations = 100;
  double wall_us = 0;     // <= 0: no wall-clock limit
  double tolerance = 0;   // stop when the gradient (KKT) norm <= tolerance; 0: off
};

enum class SolveStatus { Converged, MaxIterations, WallClock, Diverged, Failed };
const char* toString(SolveStatus s);

// A state and control trajectory: xs has N+1 states, us N controls.
struct Trajectory {
  std::vector<Vec> xs, us;
  static Trajectory constant(const Ocp& ocp, const Vec& u);
};

struct IterationRecord {
  double cost;        // after the iteration
  double grad_norm;   // |dJ/dU| (Ipopt: its KKT error) at the iterate the iteration started from
  double elapsed_us;  // since the solve started
};

struct SolveTimes {
  double derivatives_us = 0, algebra_us = 0, rollout_us = 0;
  double total() const { return derivatives_us + algebra_us + rollout_us; }
};

struct SolveResult {
  SolveStatus status = SolveStatus::MaxIterations;
  int iterations = 0;
  double initial_cost = 0;
  double cost = 0;
  double grad_norm = 0;  // at the returned solution when the solver knows it, else the last one
  std::vector<IterationRecord> trace;
  SolveTimes times;
  double elapsed_us = 0;
};

// One part of a solver's parameters: the rows of a field table
// (problems/fields.h) under the name of whose they are. ddp-box's one part is
// ddp's; agd-al's are agd's, then the augmented Lagrangian's.
struct ParameterPart {
  std::string owner;  // "ddp", "augmented Lagrangian"
  std::vector<FieldDoc> fields;
};

class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string name() const = 0;
  // Throws std::invalid_argument naming an unknown parameter or a bad value.
  virtual void setParameters(const nlohmann::json& params) = 0;
  virtual nlohmann::json parameters() const = 0;
  // The field tables behind both, for the generated docs (solvers/parameter_table.h).
  virtual std::vector<ParameterPart> parameterDocs() const = 0;
  // Improves the warm start in place under the budget. On return the
  // trajectory is finite, feasible (xs rolled out from the OCP's x0) and
  // the best the solver has: a diverging iterate is never returned.
  // The result is the solver's own, overwritten by its next solve (copy it to
  // keep it): its trace keeps its capacity, so that a solve of no more
  // iterations than an earlier one allocates no result.
  // The OCP is read, never changed: the passes write into the solver's own
  // data (dataFor).
  virtual const SolveResult& solve(const Ocp& ocp, Trajectory& trajectory,
                                   const Budget& budget) = 0;
  // Forgets what carries over between warm-started solves.
  virtual void reset() = 0;
  // Feedback gains K_k (u = u_k + K_k (x - x_k)) of the last solve; empty if none.
  virtual const std::vector<Mat>& feedbackGains() const;

 protected:
  // The solver's data for ocp (Ocp::data): kept across the solves of one OCP.
  OcpData& dataFor(const Ocp& ocp) { return ocp.data(data_); }

 private:
  std::unique_ptr<OcpData> data_;
};

}  // namespace mpc
