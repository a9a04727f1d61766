// The "analytic" provider: rigid-body dynamics of a tree of hinge and slide
// joints and their exact first derivatives, written here.
//
// From MuJoCo: model parameters only, read once from the mjModel (tree
// topology, body and joint frames, masses and inertias, joint axes, anchors and
// qpos0, armature, damping, the sites, gravity). Computed here: everything
// else: forward kinematics, the frames' poses and Jacobians, M(q)
// (composite rigid bodies), b(q, v) and g(q) (recursive Newton-Euler), the
// accelerations (a sparse L^T D L factorisation of M), and the RNEA
// derivatives dID/dq, dID/dv, from which da/dx = -M^-1 dID/dx and
// da/du = M^-1. No MuJoCo function is called per step.
//
// All spatial quantities live in the world frame (as in Pinocchio), so a change
// of q_j acts on the subtree of dof j as one rigid motion about S_j, and the
// derivatives reduce to O(n) per-dof vectors combined by dot products over
// ancestor pairs (Carpentier & Mansard, RSS 2018). vjp() differentiates
// nu . ID(q, v, a) the same way, by one more pass over the dofs, so the
// adjoint never forms a Jacobian.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "problems/dynamics.h"

namespace mpc {

struct AnalyticData;

class AnalyticDynamics : public DynamicsProvider {
 public:
  // Throws std::invalid_argument, naming the model file and the element, on
  // what these dynamics do not describe: joints other than hinge and slide,
  // joint stiffness, mocap bodies, tendons, equality constraints, fluid forces.
  // A body may carry several hinge and slide joints; they compose in order,
  // as in MuJoCo.
  explicit AnalyticDynamics(std::shared_ptr<const ArmModel> model);

  std::string name() const override { return "analytic"; }
  std::unique_ptr<DynamicsData> createData() const override;
  void calc(DynamicsData& data, const VecRef& x, const VecRef& u, double dt) const override;
  void calcDiff(DynamicsData& data, const VecRef& x, const VecRef& u, double dt) const override;
  void kinematics(DynamicsData& data, const VecRef& q, bool with_jacobian) const override;
  void ensureCalc(DynamicsData& data, const VecRef& x, const VecRef& u, double dt) const override;
  void vjp(DynamicsData& data, const VecRef& x, const VecRef& u, double dt, const VecRef& lambda,
           const VecRef& rho, Vec& out_x, Vec& out_u) const override;

 private:
  struct Body {
    int parent;              // body index; 0 is the world
    int dof;                 // last dof moving this body; -1: welded to the world
    int first_dof, end_dof;  // this body's own dofs, in joint order
    Eigen::Matrix3d rot;     // frame relative to the parent at qpos0
    Eigen::Vector3d pos;
    double mass;
    Eigen::Vector3d com;      // body frame
    Eigen::Matrix3d inertia;  // about the com, body frame
  };
  struct Dof {
    int parent;              // -1: no other dof moves this one
    bool hinge;              // otherwise slide
    Eigen::Vector3d axis;    // body frame, unit (MuJoCo normalises it)
    Eigen::Vector3d anchor;  // body frame
    double qpos0;
    double armature, damping;
  };

  void forwardKinematics(AnalyticData& d, const VecRef& q) const;
  // Every frame of d at the kinematics already computed.
  void frames(AnalyticData& d, bool with_jacobian) const;
  void site(AnalyticData& d, Frame& f, bool with_jacobian) const;
  void siteRotation(AnalyticData& d, Frame& f, bool with_jacobian) const;
  // M and its factor, b, g and a = M^-1 (u - b - D v) at the kinematics
  // already computed; with_momenta also fills what the derivatives need.
  void dynamics(AnalyticData& d, const VecRef& v, const VecRef& u, bool with_momenta) const;
  void derivatives(AnalyticData& d, double dt) const;
  void integrate(AnalyticData& d, const VecRef& x, double dt) const;
  // calc()'s work, recorded as done at (x, u, dt).
  void values(AnalyticData& d, const VecRef& x, const VecRef& u, double dt) const;
  // vjp()'s products from the values at the step's (x, u, dt).
  void reverse(AnalyticData& d, double dt, const VecRef& lambda, const VecRef& rho, Vec& out_x,
               Vec& out_u) const;
  // M = L^T D L in place in its lower triangle (L unit lower triangular below
  // the diagonal, D on it). L(k, i) != 0 only for i an ancestor of k, as in M:
  // the tree leaves no fill-in, and factor and solves visit ancestor pairs only.
  void factorMass(Mat& m) const;
  // b <- M^-1 b, for b row-major with one row per dof.
  void solveMass(const Mat& factor, double* b, int cols) const;

  std::vector<Body> bodies_;  // bodies_[0] is the world
  std::vector<Dof> dofs_;
  struct Site {
    int body;
    Eigen::Vector3d pos;
    Eigen::Matrix3d rot;  // in its body's frame
  };
  std::vector<Site> sites_;  // every site of the model, by id
  Eigen::Vector3d gravity_;  // zero when the model disables gravity
};

}  // namespace mpc
