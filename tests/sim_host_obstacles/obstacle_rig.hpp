// A legs-in-the-air rig for the obstacle tests: a Plant with its torso held
// and no ground, every leg at the same angles, so geometry can be placed by
// hand and the field asked one step at a time.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "sim_obstacles/obstacle_field.hpp"
#include "sim_plant/plant.hpp"

namespace rig {

using untangle::sim::Vec2d;

inline untangle::sim::PlantConfig rig_config() {
  untangle::sim::PlantConfig c;
  c.body_fixed = true;
  c.ground_contact = false;
  return c;
}

struct Rig {
  untangle::sim::Plant plant{rig_config()};
  Vec2d body0 = Vec2d(0.0, 0.4);
  int64_t step = 0;

  explicit Rig(const Vec2d& q = Vec2d(0.76, 1.52)) {
    plant.set_body(body0, Vec2d::Zero());
    for (int i = 0; i < untangle::sim::kLegCount; ++i) plant.set_leg(i, q, Vec2d::Zero());
  }
  void move_body(const Vec2d& to, double pitch_rad = 0.0) { plant.set_body(to, Vec2d::Zero(), pitch_rad); }
  // World points through the body's pose (it may pitch).
  Vec2d knee(int leg = 0) const {
    return plant.body_to_world(plant.leg(leg).knee_position(plant.leg_state(leg).q));
  }
  Vec2d foot(int leg = 0) const {
    return plant.body_to_world(plant.leg(leg).foot_position(plant.leg_state(leg).q));
  }
  Vec2d hip(int leg = 0) const {
    return plant.body_to_world(
        plant.leg(leg).point_position(plant.leg_state(leg).q, 0, untangle::Vec3<double>::Zero()));
  }
  /// One plant step of the field on the current state.
  untangle::sim::ExternalLoadSet ask(untangle::sim::ExternalLoads& loads) {
    untangle::sim::ExternalLoadSet out;
    out.clear();
    loads.apply(plant, step++, out);
    return out;
  }
};

/// Unit vector along a -> b and its perpendicular with a positive x component.
inline void frame(const Vec2d& a, const Vec2d& b, Vec2d& along, Vec2d& front) {
  along = (b - a).normalized();
  front = Vec2d(-along.y(), along.x());
  if (front.x() < 0.0) front = -front;
}

inline untangle::sim::ObstacleSpec cord_at(untangle::sim::ObstacleType type, const Vec2d& at) {
  untangle::sim::ObstacleSpec s;
  s.type = type;
  s.x_m = at.x();
  s.height_m = at.y();
  return s;
}

}  // namespace rig
