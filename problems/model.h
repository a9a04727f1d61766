// The arm's MuJoCo model: loading with clear errors, and the facts the OCP needs
// (site, torque limits) checked once at load time.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <memory>
#include <stdexcept>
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

// A MuJoCo error (mju_error: a stack overflow, a bad model at run time). By
// default MuJoCo prints it, waits for Enter and exits the process.
class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A torque-controlled arm: nq == nv >= 1, one motor with gear 1 per dof in
// dof order, an end-effector site (by name) and a positive timestep.
// Immutable after load.
class ArmModel {
 public:
  // Throws std::runtime_error naming the file on a missing/malformed model
  // (a MuJoCo warning while loading included), and naming the element on a
  // model that is not a torque-controlled arm. The first load also turns
  // MuJoCo's errors into MujocoError and silences its warnings (which print
  // and append to MUJOCO_LOG.TXT in the working directory) process-wide:
  // callers read the warning counters in mjData instead. ee_site names the
  // site the OCP tracks (eeSite()).
  static std::shared_ptr<const ArmModel> load(const std::string& path,
                                              const std::string& ee_site = "ee");
  // The same checks on a model already in memory (an edited copy of a loaded
  // one: the plant with a payload, the OCP's scaled masses); path names it in
  // errors.
  static std::shared_ptr<const ArmModel> fromModel(MjModelPtr model, const std::string& path,
                                                   const std::string& ee_site);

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
