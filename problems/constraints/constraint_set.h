// The OCP's inequality constraints g(x_k) <= 0 as a list of families (the
// way Crocoddyl's constraint manager holds residuals), each a Residual whose
// r is g, switched on by the config (configs/README.md, "constraints"; the
// family types are the registry below). They apply to the states
// x_1..x_N: x_0 is the measured state, which no control can change. The
// families here constrain the state alone (dg/du = 0). Rows are the
// families' rows in the registry's order, so a row of g means the same thing
// at every node. Control bounds are a box on u, handled as bounds
// (problems/control_bounds.h), not as residuals.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "problems/fields.h"
#include "problems/residual.h"
#include "problems/model.h"
#include "problems/params.h"
#include "problems/registry.h"

namespace mpc {

using VecOut = Eigen::Ref<Eigen::VectorXd>;
using MatOut = Eigen::Ref<Eigen::MatrixXd>;

// One family that is on: its type's name and its residual.
struct ConstraintFamily {
  std::string name;
  std::shared_ptr<const Residual> residual;
};

// A family is spelled in the config either as an entry of the constraints
// list, {"type": <name>, <its keys>}, or (the older spelling) as the key
// constraints.<name> of a constraints object: an object with `enabled`
// beside its keys, or for a family with parse_items its items bare
// (constraints.ee_half_spaces: [...]).
struct ConstraintType {
  const char* name;
  const char* doc;  // what the family bounds, in markdown
  std::vector<KeyDoc> keys;
  // Reads the family's own keys from its entry against the model, entry.finish()
  // included; null when off. Throws std::invalid_argument naming the key.
  std::shared_ptr<const Residual> (*parse)(Params& entry, const ArmModel& arm, bool enabled);
  // The older spelling's bare items at key, for a family that has one; null otherwise.
  std::shared_ptr<const Residual> (*parse_items)(const nlohmann::json& items,
                                                 const std::string& key, const ArmModel& arm);
};

// The families in their rows' order. A new family is its residual's file
// pair and one entry in constraint_set.cpp's table.
const Registry<ConstraintType>& constraintTypes();
// Their keys as configs/README.md's markdown table (`mpcbench list --markdown
// constraint-families`).
std::string constraintTypeTable();

// constraints.<type.name> of the object spelling from the constraints object
// (a list entry is type.parse(entry, arm, true)).
std::shared_ptr<const Residual> parseFamilyKey(const ConstraintType& type, Params& constraints,
                                               const ArmModel& arm);
// The families in the registry's (their rows') order.
void sortFamilies(std::vector<ConstraintFamily>& families);
// The object spelling of every type: the family's keys when it is on, its
// off value otherwise (the metrics echo this; parseable back).
nlohmann::json toJson(const std::vector<ConstraintFamily>& families);

class ConstraintSet {
 public:
  struct Family {
    std::string name;
    std::shared_ptr<const Residual> residual;
    int row;  // its first row in g
  };
  // What the calls below write, an evaluator's own (a solver's, the loop's):
  // each family's residual data and dense Jacobians, allocated once.
  struct Data {
    Data(int nx, int nu) : products(nx, nu) {}
    std::vector<std::unique_ptr<ResidualData>> families;
    std::vector<Mat> rx, ru;
    CostDerivatives products;  // addVjp's, for lx
  };

  // families in the registry's order, each at most once; throws
  // std::invalid_argument naming constraints.<family> otherwise or when a
  // family bounds another number of joints than nv.
  ConstraintSet(const std::vector<ConstraintFamily>& families, int nv);

  int dim() const { return dim_; }
  bool empty() const { return dim_ == 0; }
  const std::vector<Family>& families() const { return families_; }

  // Registers the families' sites as frames of d and returns each family's
  // frames there (Residual::addFrames). Every DynamicsData the calls below
  // evaluate on registers the same frames in the same order.
  std::vector<std::vector<int>> addFrames(DynamicsData& d) const;
  // Data for DynamicsData whose frames addFrames gave.
  std::unique_ptr<Data> createData(const std::vector<std::vector<int>>& frames) const;
  // g(x) into g (dim() entries); d holds its frames' pos at x's q.
  void calc(Data& data, const DynamicsData& d, const VecRef& x, VecOut g) const;
  // lx += (dg/dx)^T w (w: dim() entries); d holds its frames' jac at x's q.
  void addJacobianTransposeTimes(Data& data, const DynamicsData& d, const VecRef& x,
                                 const VecRef& w, VecOut lx) const;
  // dg/dx into gx (dim() x nx); d holds its frames' jac at x's q.
  void jacobian(Data& data, const DynamicsData& d, const VecRef& x, MatOut gx) const;

 private:
  std::vector<Family> families_;
  int nv_;
  int dim_ = 0;
};

// max(0, max_i g_i) over rows [row, row + n) of g: how far a state is outside
// the family's set (0 inside it).
double violation(const VecRef& g, int row, int n);

}  // namespace mpc
