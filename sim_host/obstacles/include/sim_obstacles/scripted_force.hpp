// Scripted loads for tests: a force that does not come from any geometry.
#pragma once

#include <vector>

#include "sim_plant/plant.hpp"

namespace untangle {
namespace sim {

/// One row of a piecewise-linear table: the force (world x, z) at `key`
/// (a time in s, or a world x position in m).
struct ForceSample {
  double key = 0.0;
  Vec2d force_N = Vec2d::Zero();
};

/// Linear between rows, the end rows' values beyond the ends; zero for an empty
/// table. Rows must be sorted by key (checked by ScriptedForce).
Vec2d interpolate_force(const std::vector<ForceSample>& table, double key);

/// A force on one point fixed in one link of one leg, from a table.
class ScriptedForce : public ExternalLoads {
 public:
  enum class Key {
    kTime,         ///< key = plant time, plant_step * step (s)
    kPointWorldX,  ///< key = the point's world x (m): a force that depends on where the point is
  };
  /// Throws std::invalid_argument for a bad leg or link, or an unsorted table.
  ScriptedForce(int leg, int link, const Vec3<double>& offset_m, std::vector<ForceSample> table, Key key = Key::kTime);

  void apply(const Plant& plant, int64_t plant_step, ExternalLoadSet& out) override;

  /// The force applied at the last step (world x, z).
  const Vec2d& last_force_N() const { return last_force_; }

 private:
  int leg_;
  int link_;
  Vec3<double> offset_;
  std::vector<ForceSample> table_;
  Key key_;
  Vec2d last_force_ = Vec2d::Zero();
};

/// Several load sources behind the plant's one hook (not owned), asked in order.
class ExternalLoadList : public ExternalLoads {
 public:
  void add(ExternalLoads* source) { sources_.push_back(source); }
  void apply(const Plant& plant, int64_t plant_step, ExternalLoadSet& out) override {
    for (ExternalLoads* s : sources_) s->apply(plant, plant_step, out);
  }

 private:
  std::vector<ExternalLoads*> sources_;
};

}  // namespace sim
}  // namespace untangle
