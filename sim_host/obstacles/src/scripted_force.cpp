#include "sim_obstacles/scripted_force.hpp"

#include <stdexcept>
#include <utility>

namespace untangle {
namespace sim {

Vec2d interpolate_force(const std::vector<ForceSample>& table, double key) {
  if (table.empty()) return Vec2d::Zero();
  if (key <= table.front().key) return table.front().force_N;
  if (key >= table.back().key) return table.back().force_N;
  for (size_t k = 1; k < table.size(); ++k) {
    const ForceSample& b = table[k];
    if (key > b.key) continue;
    const ForceSample& a = table[k - 1];
    const double span = b.key - a.key;
    if (span <= 0.0) return b.force_N;  // a step in the table
    const double s = (key - a.key) / span;
    return (1.0 - s) * a.force_N + s * b.force_N;
  }
  return table.back().force_N;
}

ScriptedForce::ScriptedForce(int leg, int link, const Vec3<double>& offset_m, std::vector<ForceSample> table,
                             Key key)
    : leg_(leg), link_(link), offset_(offset_m), table_(std::move(table)), key_(key) {
  if (leg < 0 || leg >= kLegCount) throw std::invalid_argument("ScriptedForce: leg index out of range");
  if (link < 0 || link > 1) throw std::invalid_argument("ScriptedForce: link must be 0 (upper) or 1 (lower)");
  for (size_t k = 1; k < table_.size(); ++k)
    if (table_[k].key < table_[k - 1].key) throw std::invalid_argument("ScriptedForce: table keys must be sorted");
}

void ScriptedForce::apply(const Plant& plant, int64_t plant_step, ExternalLoadSet& out) {
  double key = 0.0;
  if (key_ == Key::kTime) {
    key = static_cast<double>(plant_step) * plant.config().step_s;
  } else {
    const Vec2d point = plant.body_position() + plant.leg(leg_).point_position(plant.leg_state(leg_).q, link_, offset_);
    key = point.x();
  }
  last_force_ = interpolate_force(table_, key);
  if (last_force_.x() != 0.0 || last_force_.y() != 0.0) out.add_link_force(plant, leg_, link_, offset_, last_force_);
}

}  // namespace sim
}  // namespace untangle
