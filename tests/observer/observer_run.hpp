// Closed-loop runs of one leg with the observer watching, for the tests.
#pragma once

#include <vector>

#include "leg_rig.hpp"
#include "observer/momentum_observer.hpp"

namespace untangle_test {

template <typename Model> struct ObserverRun {
  using Vector = typename Model::Vector;
  std::vector<double> t_s;          ///< sample times
  std::vector<Vector> r;            ///< observer output at each sample
  std::vector<Vector> tau_ext;      ///< true external torque held over the step ending at each sample
  std::vector<Vector> qd;           ///< joint velocity at each sample
};

/// Runs `samples` control periods. `external(t)` gives the external torque on
/// the plant over [t, t + T); `on_sample(k, observer)` runs before each step
/// (to call start_swing(), say). The observer sees the torque held over the
/// step that just ended.
template <typename Model, typename External, typename OnSample>
ObserverRun<Model> run_observer(const Model& model, untangle::MomentumObserver<Model>& observer,
                                const SwingReference<typename Model::Vector>& ref, double period_s, int samples,
                                bool true_friction, External external, OnSample on_sample) {
  using Vector = typename Model::Vector;
  LegRig<Model> rig(model, ref.position(0.0));
  rig.qd = ref.velocity(0.0);
  rig.true_friction = true_friction;
  ObserverRun<Model> out;
  Vector held = pd_torque(model, rig.q, rig.qd, ref.position(0.0), ref.velocity(0.0));
  Vector ext_held = Vector::Zero();
  for (int k = 0; k < samples; ++k) {
    const double t = k * period_s;
    on_sample(k, observer);
    observer.step(rig.q, rig.qd, held, period_s);
    out.t_s.push_back(t);
    out.r.push_back(observer.residual());
    out.tau_ext.push_back(ext_held);
    out.qd.push_back(rig.qd);
    held = pd_torque(model, rig.q, rig.qd, ref.position(t), ref.velocity(t));
    ext_held = external(t);
    rig.tau_ext = ext_held;
    rig.advance(held, period_s);
  }
  return out;
}

template <typename Model>
untangle::ObserverConfig<double, Model::kDof> observer_config(double period_s,
                                                              untangle::Discretisation d = untangle::Discretisation::kTrapezoidal) {
  untangle::ObserverConfig<double, Model::kDof> cfg;
  cfg.period_s = period_s;
  cfg.discretisation = d;
  cfg.friction_compensation = false;
  cfg.reset_window_s = 0.0;
  return cfg;
}

}  // namespace untangle_test
