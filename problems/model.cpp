#include "problems/model.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace mpc {

namespace {
[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("model file " + path + ": " + what);
}

// The first warning while a model loads; warnings at other times are dropped.
thread_local std::string* load_warning = nullptr;

void routeMujocoMessages() {
  static const bool routed = [] {
    mju_user_error = [](const char* message) { throw MujocoError(message); };
    mju_user_warning = [](const char* message) {
      if (load_warning && load_warning->empty()) *load_warning = message;
    };
    return true;
  }();
  (void)routed;
}
}  // namespace

std::shared_ptr<const ArmModel> ArmModel::load(const std::string& path,
                                               const std::string& ee_site) {
  routeMujocoMessages();
  if (!std::ifstream(path).good()) fail(path, "cannot be read");
  std::array<char, 1000> error{};
  std::string warning;
  MjModelPtr model;
  {
    struct Collect {  // the handler writes to `warning` only while loading
      explicit Collect(std::string* w) { load_warning = w; }
      ~Collect() { load_warning = nullptr; }
    } collect(&warning);
    try {
      model.reset(mj_loadXML(path.c_str(), nullptr, error.data(), error.size()));
    } catch (const MujocoError& e) {
      fail(path, std::string("does not load: ") + e.what());
    }
  }
  if (!model) fail(path, std::string("does not load: ") + error.data());
  // Parse warnings come through the handler, compile warnings in `error`.
  if (warning.empty()) warning = error.data();
  if (!warning.empty()) fail(path, "MuJoCo warns while loading it: " + warning);
  return fromModel(std::move(model), path, ee_site);
}

std::shared_ptr<const ArmModel> ArmModel::fromModel(MjModelPtr model, const std::string& path,
                                                    const std::string& ee_site) {
  routeMujocoMessages();
  const mjModel* m = model.get();
  if (!(m->opt.timestep > 0 && std::isfinite(m->opt.timestep))) {
    std::array<char, 32> got{};
    std::snprintf(got.data(), got.size(), "%g", m->opt.timestep);
    fail(path, std::string("option timestep must be a positive number (got ") + got.data() + ")");
  }
  if (m->nv == 0) fail(path, "has no joints");
  if (m->nq != m->nv) fail(path, "nq != nv: only hinge and slide joints are supported");
  const int site = mj_name2id(m, mjOBJ_SITE, ee_site.c_str());
  if (site < 0) fail(path, "no site named '" + ee_site + "'");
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
