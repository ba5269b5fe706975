// friction_load: can the pads hold the object's weight? (docs/measures.md, "friction_load")
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "grasp/tangent_basis.hpp"
#include "graspmap/measures.hpp"

namespace graspmap {

double friction_load(const std::vector<FingerPatch>& patches, const ObjectContext& object,
                     const MeasureParams& params) {
  const double weight = object.mass * object.gravity;
  if (!(weight > 0)) return 0.0;  // nothing to hold
  const double force = params.grip_force, mu = params.friction;
  std::vector<const FingerPatch*> pads;
  for (const FingerPatch& p : patches)
    if (!p.points.empty()) pads.push_back(&p);
  if (pads.size() < 2 || !(force > 0) || !(mu > 0)) return std::numeric_limits<double>::infinity();

  // The soft-finger contact model per pad, four unknowns each divided by its capacity:
  // tangential friction along u and v (mu F), a change of the normal force (F), and torsional
  // friction about the normal (gamma F), gamma = mu x the patch's mean distance from its centroid
  // in the pad plane (the torsional arm of a uniformly pressed patch), at most
  // params.torsional_friction.
  const int n = int(pads.size());
  Eigen::MatrixXd A(6, 4 * n);
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();  // the contacts' centroid: the point between the pads
  for (int i = 0; i < n; ++i) {
    const FingerPatch& pad = *pads[std::size_t(i)];
    const Eigen::Vector3d normal = pad.force_direction.normalized();
    Eigen::Vector3d u, v;
    tangent_basis(normal, u, v);
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const auto& p : pad.points) centroid += p;
    centroid /= double(pad.points.size());
    pivot += centroid / double(n);
    double arm = 0;
    for (const auto& p : pad.points) {
      const Eigen::Vector3d d = p - centroid;
      arm += (d - d.dot(normal) * normal).norm();
    }
    // A patch of one point still spans about a point spacing.
    arm = std::max(arm / double(pad.points.size()), 0.5 * object.spacing);
    const double torsion = std::min(mu * arm, params.torsional_friction);
    const Eigen::Vector3d r = centroid - object.center;
    const auto column = [&](int k, const Eigen::Vector3d& f, const Eigen::Vector3d& m, double capacity) {
      A.block<3, 1>(0, 4 * i + k) = capacity * f;
      A.block<3, 1>(3, 4 * i + k) = capacity * (r.cross(f) + m);
    };
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    column(0, u, zero, mu * force);
    column(1, v, zero, mu * force);
    column(2, normal, zero, force);
    column(3, zero, normal, torsion * force);
  }
  // The pads must supply the opposite of the weight's wrench about the object's centre, where it
  // acts (a pure force), and on top of it, one case at a time, the force that accelerates the
  // mass along each axis and the wrench that turns the object about each axis through the point
  // between the pads, both signs: the hand turns the object about the grasp (as validate's shake
  // turns the wrist about the TCP), so its centre is accelerated by alpha x (centre - pivot) as
  // well as its inertia turned. For each case the smallest scaled loads that do (least norm); the
  // worst pad's, over the cases.
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> pads_wrench(A);
  double worst = 0;
  const auto hold = [&](const Eigen::Matrix<double, 6, 1>& wrench) {
    const Eigen::VectorXd y = pads_wrench.solve(-wrench);
    // A wrench outside what the pads can supply at all (e.g. every pad in one plane with the
    // weight's line outside it) is not held.
    if (!((A * y + wrench).norm() <= 1e-9 * std::max(weight, wrench.norm())))
      return std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) worst = std::max(worst, y.segment<4>(4 * i).norm());
    return worst;
  };
  Eigen::Matrix<double, 6, 1> wrench = Eigen::Matrix<double, 6, 1>::Zero();
  wrench.head<3>() = weight * object.down;
  if (std::isinf(hold(wrench))) return std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis)
    for (double sign : {-1.0, 1.0}) {
      const Eigen::Vector3d e = sign * Eigen::Vector3d::Unit(axis);
      Eigen::Matrix<double, 6, 1> moved = wrench, turned = wrench;
      moved.head<3>() -= object.mass * params.acceleration * e;
      const Eigen::Vector3d alpha = params.angular_acceleration * e;
      turned.head<3>() -= object.mass * alpha.cross(object.center - pivot);
      turned.tail<3>() -= object.inertia * alpha;
      if (std::isinf(hold(moved)) || std::isinf(hold(turned))) return std::numeric_limits<double>::infinity();
    }
  return worst;
}

}  // namespace graspmap
