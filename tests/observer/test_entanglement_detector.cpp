// Detector: the sign convention against the contact Jacobian, the threshold
// rules, and the detection latency of a step against its closed form.
#include <cmath>
#include <cstdio>
#include <limits>

#include "leg_model/planar_leg.hpp"
#include "leg_model/spirit3_leg.hpp"
#include "leg_model/spirit40_params.hpp"
#include "observer/entanglement_detector.hpp"
#include "observer/momentum_observer.hpp"
#include "observer_run.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle;
using namespace untangle_test;

namespace {

using Planar = PlanarLeg<double>;
using Spirit = Spirit3Leg<double>;

const Corner kCorners[] = {Corner::kFrontLeft, Corner::kBackLeft, Corner::kFrontRight, Corner::kBackRight};
const TravelDirection kDirections[] = {TravelDirection::kForward, TravelDirection::kBackward};

double travel_sign(TravelDirection d) { return d == TravelDirection::kForward ? 1.0 : -1.0; }

/// s_j tau_j for a force against travel at `offset` on `link`, tau = J^T f.
template <typename Model>
typename Model::Vector opposing_torque(const Model& model, const EntanglementDetector<double, Model::kDof>& det,
                                       const typename Model::Vector& q, int link, const Vec3<double>& offset,
                                       TravelDirection travel) {
  const auto jac = model.point_jacobian(q, link, offset);
  typename Model::Vector tau;
  if constexpr (Model::kDof == 2) {
    tau = jac.transpose() * Vec2<double>(-travel_sign(travel) * 10.0, 0.0);
  } else {
    tau = jac.transpose() * Vec3<double>(-travel_sign(travel) * 10.0, 0.0, 0.0);
  }
  for (int j = 0; j < Model::kDof; ++j) tau(j) *= det.sign(j);
  return tau;
}

DetectorConfig<double> default_detector() { return DetectorConfig<double>{}; }

/// A swing through the detector's working range, as a leg in mid-swing.
SwingReference<Planar::Vector> planar_swing_for_latency() {
  SwingReference<Planar::Vector> ref;
  ref.q0 = Planar::Vector(0.76, 1.52);
  ref.amplitude_rad = Planar::Vector(0.4, 0.5);
  ref.frequency_hz = 1.5;
  return ref;
}

}  // namespace

TEST_GROUP(DetectorSigns){};

// The worked example of docs/METHOD.md section 3: Spirit axes, forward travel: s_hip = -1,
// s_knee = +1; ab/ad takes no part; reversing travel flips both.
TEST(DetectorSigns, SpiritWorkedExample) {
  for (Corner c : kCorners) {
    EntanglementDetector<double, 3> det;
    CHECK(det.configure(default_detector(), spirit40_leg_params<double>(c), TravelDirection::kForward) ==
          DetectorConfigStatus::kOk);
    DOUBLES_EQUAL(0.0, det.sign(0), 0.0);
    DOUBLES_EQUAL(-1.0, det.sign(1), 0.0);
    DOUBLES_EQUAL(1.0, det.sign(2), 0.0);
    CHECK(det.configure(default_detector(), spirit40_leg_params<double>(c), TravelDirection::kBackward) ==
          DetectorConfigStatus::kOk);
    DOUBLES_EQUAL(1.0, det.sign(1), 0.0);
    DOUBLES_EQUAL(-1.0, det.sign(2), 0.0);
  }
}

// Independent check through the contact Jacobian: a force against travel on
// the front of the leg, anywhere below a joint, gives s_j tau_j > 0 there.
// Poses: standing, early and late swing, and the mirrored (knee-forward)
// posture; in all of them each link hangs below its joint, the assumption the
// sign rule rests on.
TEST(DetectorSigns, ForceAgainstTravelGivesPositiveOpposingTorque) {
  const Planar::Vector planar_poses[] = {Planar::Vector(0.76, 1.52), Planar::Vector(0.3, 1.9),
                                         Planar::Vector(1.2, 2.0), Planar::Vector(2.38, -1.52)};
  const double along_shin[] = {0.03, 0.1, 0.206};
  const double along_thigh[] = {-0.05, -0.15};
  int checked = 0;
  for (Corner c : kCorners) {
    // The mirrored posture needs the knee past its URDF range: relax the limits for the kinematic check.
    auto p3 = spirit40_leg_params<double>(c);
    p3.joints[2].q_min_rad = -3.14;
    Spirit spirit;
    CHECK(spirit.set_params(p3) == ParamStatus::kOk);
    Planar planar;
    CHECK(planar.set_params(sagittal_leg_params(p3)) == ParamStatus::kOk);
    for (TravelDirection d : kDirections) {
      EntanglementDetector<double, 2> det2;
      EntanglementDetector<double, 3> det3;
      CHECK(det2.configure(default_detector(), planar.params(), d) == DetectorConfigStatus::kOk);
      CHECK(det3.configure(default_detector(), spirit.params(), d) == DetectorConfigStatus::kOk);
      for (const auto& qp : planar_poses) {
        const Spirit::Vector qs(0.1, qp(0), qp(1));
        for (double s : along_shin) {
          const auto t2 = opposing_torque(planar, det2, qp, 1, Vec3<double>(s, 0, 0), d);
          const auto t3 = opposing_torque(spirit, det3, qs, 2, Vec3<double>(s, 0, 0), d);
          CHECK_TRUE(t2(0) > 0.0 && t2(1) > 0.0);
          CHECK_TRUE(t3(1) > 0.0 && t3(2) > 0.0);
          checked += 2;
        }
        for (double s : along_thigh) {
          const auto t2 = opposing_torque(planar, det2, qp, 0, Vec3<double>(s, 0, 0), d);
          CHECK_TRUE(t2(0) > 0.0);
          DOUBLES_EQUAL(0.0, t2(1), 1e-12);  // above the knee: no knee torque
          ++checked;
        }
      }
    }
  }
  CHECK_TRUE(checked > 100);
}

TEST_GROUP(DetectorRules){};

// Feeds r directly to test each rule on its own.
TEST(DetectorRules, HipIgnoredUntilTupKneeAtOnce) {
  EntanglementDetector<double, 2> det;
  CHECK(det.configure(default_detector(), spirit40_planar_params<double>(Corner::kFrontLeft), TravelDirection::kForward) ==
        DetectorConfigStatus::kOk);
  det.start_swing();
  const Eigen::Vector2d hip_push(-3.0, 0.0);  // s_hip = -1: opposing 3 N m
  for (int k = 0; k < 40; ++k) CHECK_FALSE(det.update(hip_push).stuck);  // t_up = 40 ms
  CHECK_TRUE(det.update(hip_push).stuck);
  det.start_swing();
  CHECK_TRUE(det.update(Eigen::Vector2d(0.0, 2.5)).stuck);  // knee: no delay
}

TEST(DetectorRules, OtherSignIsIgnored) {
  EntanglementDetector<double, 2> det;
  CHECK(det.configure(default_detector(), spirit40_planar_params<double>(Corner::kFrontLeft), TravelDirection::kForward) ==
        DetectorConfigStatus::kOk);
  for (int k = 0; k < 100; ++k) CHECK_FALSE(det.update(Eigen::Vector2d(8.0, -8.0)).stuck);
}

TEST(DetectorRules, FreeNeedsEveryJointBelowEndThreshold) {
  auto cfg = default_detector();
  cfg.tau_contact_start_Nm = 2.0;
  cfg.tau_contact_end_Nm = 1.5;
  cfg.t_up_s = 0.0;
  EntanglementDetector<double, 2> det;
  CHECK(det.configure(cfg, spirit40_planar_params<double>(Corner::kFrontLeft), TravelDirection::kForward) ==
        DetectorConfigStatus::kOk);
  CHECK_TRUE(det.update(Eigen::Vector2d(0.0, 2.1)).stuck);
  CHECK_TRUE(det.update(Eigen::Vector2d(0.0, 1.8)).stuck);   // between thresholds: stays stuck
  CHECK_TRUE(det.update(Eigen::Vector2d(-1.8, 1.0)).stuck);  // hip still above end
  const auto out = det.update(Eigen::Vector2d(-1.0, 1.4));
  CHECK_TRUE(out.free_condition);
  CHECK_FALSE(out.stuck);
  // The reference's knee-only rule frees the leg with the hip still loaded.
  cfg.free_on_knee_only = true;
  CHECK(det.configure(cfg, spirit40_planar_params<double>(Corner::kFrontLeft), TravelDirection::kForward) ==
        DetectorConfigStatus::kOk);
  CHECK_TRUE(det.update(Eigen::Vector2d(0.0, 2.1)).stuck);
  CHECK_FALSE(det.update(Eigen::Vector2d(-1.8, 1.0)).stuck);
}

TEST(DetectorRules, BadEstimateHoldsTheDecision) {
  EntanglementDetector<double, 2> det;
  CHECK(det.configure(default_detector(), spirit40_planar_params<double>(Corner::kFrontLeft), TravelDirection::kForward) ==
        DetectorConfigStatus::kOk);
  CHECK_TRUE(det.update(Eigen::Vector2d(0.0, 3.0)).stuck);
  const auto out = det.update(Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 0.0));
  CHECK_TRUE(out.input_fault);
  CHECK_TRUE(out.stuck);
  CHECK_FALSE(det.update(Eigen::Vector2d(0.0, 0.5)).stuck);
}

TEST(DetectorRules, RejectsBadConfiguration) {
  EntanglementDetector<double, 2> det;
  const auto leg = spirit40_planar_params<double>(Corner::kFrontLeft);
  auto cfg = default_detector();
  cfg.tau_contact_end_Nm = 3.0;  // above start
  CHECK(det.configure(cfg, leg, TravelDirection::kForward) == DetectorConfigStatus::kBadThreshold);
  cfg = default_detector();
  cfg.tau_contact_start_Nm = std::nan("");
  CHECK(det.configure(cfg, leg, TravelDirection::kForward) == DetectorConfigStatus::kBadThreshold);
  cfg = default_detector();
  cfg.t_up_s = -1.0;
  CHECK(det.configure(cfg, leg, TravelDirection::kForward) == DetectorConfigStatus::kBadTime);
}

TEST_GROUP(DetectorLatency){};

// A step of tau against travel at t0: r = tau (1 - e^{-K t}) crosses the
// threshold after -ln(1 - tau_th / tau) / K. Measured through the observer on
// a swinging leg, it must agree within one control tick.
TEST(DetectorLatency, StepLatencyMatchesClosedForm) {
  const Planar model = [] {
    Planar m;
    m.set_params(spirit40_planar_params<double>(Corner::kFrontLeft));
    return m;
  }();
  const double period = 0.001;
  const double t0 = 0.15;
  for (double step_Nm : {2.5, 4.0, 10.0}) {
    for (Discretisation disc : {Discretisation::kTrapezoidal, Discretisation::kExponential}) {
      MomentumObserver<Planar> obs(model);
      CHECK(obs.configure(observer_config<Planar>(period, disc)) == ObserverConfigStatus::kOk);
      EntanglementDetector<double, 2> det;
      CHECK(det.configure(default_detector(), model.params(), TravelDirection::kForward) == DetectorConfigStatus::kOk);
      // Knee torque against travel: s_knee = +1.
      auto external = [&](double t) { return t >= t0 - 1e-12 ? Planar::Vector(0.0, step_Nm) : Planar::Vector::Zero().eval(); };
      const auto run = run_observer(model, obs, planar_swing_for_latency(), period, 400, false, external,
                                    [](int, MomentumObserver<Planar>&) {});
      double detected_at = -1.0;
      for (size_t k = 0; k < run.t_s.size(); ++k) {
        if (det.update(run.r[k]).stuck && detected_at < 0.0) detected_at = run.t_s[k];
      }
      const double expected = -std::log(1.0 - 2.0 / step_Nm) / 25.0;
      CHECK_TRUE(detected_at > 0.0);
      DOUBLES_EQUAL(expected, detected_at - t0, period);
    }
  }
}
