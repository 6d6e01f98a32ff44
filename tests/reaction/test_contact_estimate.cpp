// Contact localisation (reaction/contact_estimate.hpp) against scripted forces
// at known points. The joint torques a force turns are formed here by virtual
// work, tau_j = F . dp/dq_j with dp/dq_j by central differences of the point's
// position: a path independent of the estimate's lever-arm algebra.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "leg_model/fixed_point.hpp"
#include "leg_model/spirit40_params.hpp"
#include "reaction/contact_estimate.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle;

namespace {

using Leg = PlanarLeg<double>;

Leg spirit_leg(Corner c) {
  Leg leg;
  leg.set_params(spirit40_planar_params<double>(c));
  return leg;
}

/// A point on link `link` (0 thigh, 1 shin) at share `s` from its joint to
/// the next joint (the knee) or the toe.
Eigen::Vector2d point_on(const Leg& leg, const Eigen::Vector2d& q, int link, double s) {
  const Eigen::Vector2d from =
      link == 0 ? Eigen::Vector2d(leg.params().joints[0].origin_m.x(), leg.params().joints[0].origin_m.z())
                : leg.knee_position(q);
  const Eigen::Vector2d to = link == 0 ? leg.knee_position(q) : leg.foot_position(q);
  return from + (to - from) * s;
}

/// tau = J^T F by virtual work, J by central differences of the point's position.
Eigen::Vector2d torque_of(const Leg& leg, const Eigen::Vector2d& q, int link, double s,
                          const Eigen::Vector2d& force_N) {
  Eigen::Vector2d tau;
  const double h = 1e-6;
  for (int j = 0; j < 2; ++j) {
    Eigen::Vector2d dq = Eigen::Vector2d::Zero();
    dq(j) = h;
    const Eigen::Vector2d dp = (point_on(leg, q + dq, link, s) - point_on(leg, q - dq, link, s)) / (2 * h);
    tau(j) = force_N.dot(dp);
  }
  return tau;
}

/// Poses through a swing and a retraction (hip, knee), front and back legs.
const std::vector<Eigen::Vector2d> kPoses = {{0.76, 1.52}, {0.5, 1.9}, {0.2, 2.3}, {-0.3, 2.6}, {0.9, 1.2}};

}  // namespace

TEST_GROUP(ContactEstimate){};

// A horizontal force against travel anywhere on the lower link is placed
// where it acts, with its size, whatever its size (the observer's first-order
// filter scales both torques alike, so a partly converged estimate places it
// in the same spot).
TEST(ContactEstimate, PlacesHorizontalForcesOnTheLowerLink) {
  double worst_cm = 0.0;
  double worst_force = 0.0;
  for (Corner c : {Corner::kFrontLeft, Corner::kBackLeft}) {
    const Leg leg = spirit_leg(c);
    for (const Eigen::Vector2d& q : kPoses) {
      for (double s = 0.15; s <= 1.0001; s += 0.05) {
        for (double f : {5.0, 30.0, 120.0}) {
          const Eigen::Vector2d tau = torque_of(leg, q, 1, s, Eigen::Vector2d(-f, 0.0));
          const ContactEstimate<double> e = locate_contact(leg, q, tau, 1.0);
          const Eigen::Vector2d truth = point_on(leg, q, 1, s);
          // Within 2 cm in height of the knee, a point reads as the knee.
          const bool below_knee = truth.y() < leg.knee_position(q).y() - 0.02;
          CHECK(e.site == (below_knee ? ContactSite::kLowerLink : ContactSite::kAtKneeOrAbove));
          const Eigen::Vector2d placed = point_on(leg, q, 1, e.share_of_lower);
          worst_cm = std::fmax(worst_cm, 100.0 * (placed - truth).norm());
          worst_force = std::fmax(worst_force, std::fabs(e.force_N - f) / f);
          DOUBLES_EQUAL(s, e.share_of_lower, 1e-6);
        }
      }
    }
  }
  std::printf("\n  contact estimate, horizontal forces on the lower link: worst point error %.2g cm, "
              "worst force error %.2g\n",
              worst_cm, worst_force);
  CHECK(worst_cm < 1e-4);
  CHECK(worst_force < 1e-6);
}

// Walking backward (the mirrored posture), the force against travel points
// +x: placed the same way; the same force read as walking forward pushes along
// travel and is not placed.
TEST(ContactEstimate, TravelDirectionDecidesWhatIsAgainstTravel) {
  Leg leg;
  leg.set_params(mirrored_front_to_back(spirit40_planar_params<double>(Corner::kFrontLeft)));
  for (const Eigen::Vector2d& q : kPoses) {  // the same angles give the mirror image of the pose
    const Eigen::Vector2d tau = torque_of(leg, q, 1, 0.6, Eigen::Vector2d(25.0, 0.0));
    const ContactEstimate<double> back = locate_contact(leg, q, tau, -1.0);
    CHECK(back.site == ContactSite::kLowerLink);
    DOUBLES_EQUAL(point_on(leg, q, 1, 0.6).y(), back.height_m, 1e-6);
    CHECK(locate_contact(leg, q, tau, 1.0).site == ContactSite::kNone);
  }
}

// A force on the thigh turns no knee torque: placed at the knee ("at the knee
// or above"), with the smallest force that turns that hip torque there, never
// more than the true force.
TEST(ContactEstimate, ThighForcesReadAtTheKneeOrAbove) {
  const Leg leg = spirit_leg(Corner::kFrontLeft);
  for (const Eigen::Vector2d& q : kPoses) {
    for (double s : {0.3, 0.6, 0.9}) {
      const Eigen::Vector2d tau = torque_of(leg, q, 0, s, Eigen::Vector2d(-40.0, 0.0));
      const ContactEstimate<double> e = locate_contact(leg, q, tau, 1.0);
      CHECK(e.site == ContactSite::kAtKneeOrAbove);
      DOUBLES_EQUAL(leg.knee_position(q).y(), e.height_m, 1e-6);
      CHECK(e.force_N <= 40.0 + 1e-6);
    }
  }
}

// Forces along travel, forces too small to tell from the observer's error,
// and no force at all are not placed.
TEST(ContactEstimate, NoPlaceForForcesAlongTravelOrTooSmall) {
  const Leg leg = spirit_leg(Corner::kFrontLeft);
  const Eigen::Vector2d q = kPoses[1];
  CHECK(locate_contact(leg, q, torque_of(leg, q, 1, 0.5, Eigen::Vector2d(30.0, 0.0)), 1.0).site ==
        ContactSite::kNone);
  CHECK(locate_contact(leg, q, torque_of(leg, q, 1, 0.5, Eigen::Vector2d(-1.0, 0.0)), 1.0).site ==
        ContactSite::kNone);
  CHECK(locate_contact(leg, q, Eigen::Vector2d(0.0, 0.0), 1.0).site == ContactSite::kNone);
}

// The estimate assumes a horizontal force. A rope that pulls down as the leg
// lifts into it, or a branch pushing up, tilts the force, and the height is
// then off: this test reports by how much (cm, median and worst over the
// poses and points; a placement never leaves the lower link, so the worst is
// bounded by its length). Exact at no tilt.
TEST(ContactEstimate, HeightErrorGrowsWithTheForceAngle) {
  const Leg leg = spirit_leg(Corner::kFrontLeft);
  const double shin_m = leg.params().foot_m.norm();
  std::printf("\n  contact height error against the force's tilt from the horizontal (median / worst, cm):");
  double previous_median = -1.0;
  for (double deg : {0.0, 2.0, 5.0, 10.0, 20.0}) {
    const double a = deg * M_PI / 180.0;
    std::vector<double> errors_cm;
    for (const Eigen::Vector2d& q : kPoses) {
      for (double s : {0.3, 0.5, 0.7, 0.9}) {
        for (double sign : {-1.0, 1.0}) {
          const Eigen::Vector2d force = 30.0 * Eigen::Vector2d(-std::cos(a), sign * std::sin(a));
          const ContactEstimate<double> e = locate_contact(leg, q, torque_of(leg, q, 1, s, force), 1.0);
          if (e.site == ContactSite::kNone) continue;
          errors_cm.push_back(100.0 * std::fabs(e.height_m - point_on(leg, q, 1, s).y()));
        }
      }
    }
    std::sort(errors_cm.begin(), errors_cm.end());
    CHECK(!errors_cm.empty());
    const double median = errors_cm[errors_cm.size() / 2];
    const double worst = errors_cm.back();
    std::printf(" %.0f deg %.1f / %.1f;", deg, median, worst);
    CHECK(worst <= 100.0 * shin_m + 1e-9);
    if (deg == 0.0) CHECK(worst < 1e-6);
    if (deg > 0.0) CHECK(median > previous_median);  // the tilt matters, more with more tilt
    previous_median = median;
  }
  std::printf("\n");
}

// The Q20 board places the same contacts as the double reference, to the
// format's resolution over the divisions (within 1 mm and 0.1 N).
TEST(ContactEstimate, Q20AgreesWithDouble) {
  using Q = Fixed<20>;
  PlanarLeg<Q> leg_q;
  leg_q.set_params(spirit40_planar_params<Q>(Corner::kFrontLeft));
  const Leg leg = spirit_leg(Corner::kFrontLeft);
  double worst_mm = 0.0;
  for (const Eigen::Vector2d& q : kPoses) {
    for (double s : {0.2, 0.5, 0.8, 1.0}) {
      const Eigen::Vector2d tau = torque_of(leg, q, 1, s, Eigen::Vector2d(-20.0, 0.0));
      const ContactEstimate<double> e = locate_contact(leg, q, tau, 1.0);
      const ContactEstimate<Q> e_q = locate_contact(leg_q, Vec2<Q>(Q(q(0)), Q(q(1))),
                                                    Vec2<Q>(Q(tau(0)), Q(tau(1))), Q(1.0));
      CHECK(e_q.site == e.site);
      worst_mm = std::fmax(worst_mm, 1000.0 * std::fabs(static_cast<double>(e_q.height_m) - e.height_m));
      DOUBLES_EQUAL(e.force_N, static_cast<double>(e_q.force_N), 0.1);
    }
  }
  CHECK(worst_mm < 1.0);
}
