#include "problems/model.h"

#include <array>
#include <fstream>
#include <stdexcept>

namespace mpc {

namespace {
[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("model file " + path + ": " + what);
}
}  // namespace

std::shared_ptr<const ArmModel> ArmModel::load(const std::string& path) {
  if (!std::ifstream(path).good()) fail(path, "cannot be read");
  std::array<char, 1000> error{};
  MjModelPtr model(mj_loadXML(path.c_str(), nullptr, error.data(), error.size()));
  if (!model) fail(path, std::string("does not load: ") + error.data());
  const mjModel* m = model.get();
  if (m->nq != m->nv) fail(path, "nq != nv: only hinge and slide joints are supported");
  const int site = mj_name2id(m, mjOBJ_SITE, "ee");
  if (site < 0) fail(path, "no site named 'ee'");
  if (m->nu != m->nv) fail(path, "needs one motor per dof (nu = " + std::to_string(m->nu) +
                                     ", nv = " + std::to_string(m->nv) + ")");
  for (int a = 0; a < m->nu; ++a) {
    const std::string name = "actuator " + std::to_string(a);
    if (m->actuator_trntype[a] != mjTRN_JOINT ||
        m->jnt_dofadr[m->actuator_trnid[2 * a]] != a)
      fail(path, name + " must drive the joint of dof " + std::to_string(a));
    if (m->actuator_gear[6 * a] != 1.0 || m->actuator_dyntype[a] != mjDYN_NONE ||
        m->actuator_gaintype[a] != mjGAIN_FIXED || m->actuator_gainprm[mjNGAIN * a] != 1.0 ||
        m->actuator_biastype[a] != mjBIAS_NONE)
      fail(path, name + " must be a plain motor with gear 1");
    if (!m->actuator_ctrllimited[a]) fail(path, name + " needs a ctrlrange (the torque limit)");
  }
  return std::shared_ptr<const ArmModel>(new ArmModel(std::move(model), path, site));
}

ArmModel::ArmModel(MjModelPtr model, std::string path, int ee_site)
    : model_(std::move(model)), path_(std::move(path)), ee_site_(ee_site) {
  const int nu = model_->nu;
  torque_lower_.resize(nu);
  torque_upper_.resize(nu);
  for (int a = 0; a < nu; ++a) {
    torque_lower_[a] = model_->actuator_ctrlrange[2 * a];
    torque_upper_[a] = model_->actuator_ctrlrange[2 * a + 1];
  }
}

}  // namespace mpc
