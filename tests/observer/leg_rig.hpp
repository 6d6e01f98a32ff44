// A test rig: one leg on a fixed base, integrated with its true dynamics by
// RK4 (many sub-steps per control period), driven by a PD law held over each
// control period (zero-order hold, as motors are), with an optional external
// torque and true friction. The observer under test sees what a motor board
// would: q and qd at the sample, and the torque held over the step just ended.
#pragma once

#include <cmath>

#include <Eigen/Dense>

#include "leg_model/leg_dynamics.hpp"

namespace untangle_test {

template <typename Model> struct LegRig {
  using Vector = typename Model::Vector;
  using Matrix = typename Model::Matrix;
  static constexpr int n = Model::kDof;

  const Model* model;
  Vector q;
  Vector qd;
  Vector tau_ext = Vector::Zero();   ///< external torque acting on the plant
  bool true_friction = false;        ///< plant feels the model's friction
  int substeps = 50;

  LegRig(const Model& m, const Vector& q0) : model(&m), q(q0), qd(Vector::Zero()) {}

  Vector acceleration(const Vector& qa, const Vector& qda, const Vector& tau) const {
    typename Model::Dynamics d;
    model->dynamics(qa, qda, d);
    Vector rhs = tau + tau_ext - d.coriolis - d.gravity;
    if (true_friction) rhs += model->friction(qda);
    return d.mass.llt().solve(rhs);
  }

  /// Advance one control period with `tau` held.
  void advance(const Vector& tau, double period_s) {
    const double h = period_s / substeps;
    for (int i = 0; i < substeps; ++i) {
      const Vector k1q = qd;
      const Vector k1v = acceleration(q, qd, tau);
      const Vector k2q = qd + 0.5 * h * k1v;
      const Vector k2v = acceleration(q + 0.5 * h * k1q, k2q, tau);
      const Vector k3q = qd + 0.5 * h * k2v;
      const Vector k3v = acceleration(q + 0.5 * h * k2q, k3q, tau);
      const Vector k4q = qd + h * k3v;
      const Vector k4v = acceleration(q + h * k3q, k4q, tau);
      q += h / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
      qd += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    }
  }
};

/// A swing-like reference: each joint swings sinusoidally about q0.
template <typename Vector> struct SwingReference {
  Vector q0;
  Vector amplitude_rad;
  double frequency_hz = 2.0;

  Vector position(double t) const {
    Vector v = q0;
    for (int i = 0; i < v.size(); ++i) v(i) += amplitude_rad(i) * std::sin(2.0 * M_PI * frequency_hz * t);
    return v;
  }
  Vector velocity(double t) const {
    Vector v = Vector::Zero();
    const double w = 2.0 * M_PI * frequency_hz;
    for (int i = 0; i < v.size(); ++i) v(i) = amplitude_rad(i) * w * std::cos(w * t);
    return v;
  }
};

/// Quad-SDK's joint law with gravity compensation: kp 10, kd 1.
template <typename Model>
typename Model::Vector pd_torque(const Model& model, const typename Model::Vector& q, const typename Model::Vector& qd,
                                 const typename Model::Vector& q_ref, const typename Model::Vector& qd_ref) {
  return 10.0 * (q_ref - q) + 1.0 * (qd_ref - qd) + model.gravity(q);
}

}  // namespace untangle_test
