// The arm's MuJoCo model: loading with clear errors, and the facts the OCP needs
// (site, torque limits) checked once at load time.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <memory>
#include <string>

namespace mpc {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

// A torque-controlled arm: nq == nv, one motor with gear 1 per dof in dof
// order, and the end-effector site "ee". Immutable after load.
class ArmModel {
 public:
  // Throws std::runtime_error naming the file on a missing/malformed model,
  // and naming the element on a model that is not a torque-controlled arm.
  static std::shared_ptr<const ArmModel> load(const std::string& path);

  const mjModel* mj() const { return model_.get(); }
  const std::string& path() const { return path_; }
  int nv() const { return model_->nv; }
  int eeSite() const { return ee_site_; }
  // Torque limits from the motors' ctrlrange.
  const Eigen::VectorXd& torqueLower() const { return torque_lower_; }
  const Eigen::VectorXd& torqueUpper() const { return torque_upper_; }
  MjDataPtr makeData() const { return MjDataPtr(mj_makeData(model_.get())); }

 private:
  ArmModel(MjModelPtr model, std::string path, int ee_site);
  MjModelPtr model_;
  std::string path_;
  int ee_site_;
  Eigen::VectorXd torque_lower_, torque_upper_;
};

}  // namespace mpc
