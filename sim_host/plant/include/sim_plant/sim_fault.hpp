// A simulator fault: the plant left physics (a state that is not finite, a
// speed no actuator or fall can give, energy from nowhere, a contact force its
// law does not allow). A trial that trips one ends with outcome `sim_fault`;
// its figures are not figures.
#pragma once

#include <cstdint>
#include <string>

namespace untangle {
namespace sim {

struct SimFault {
  int64_t tick = -1;          ///< control tick at which it tripped
  int64_t plant_step = -1;    ///< plant step (from 0) after which it tripped
  std::string invariant;      ///< "finite_state", "joint_speed", "body_speed", "energy_balance",
                              ///< "ground_passivity", "obstacle_passivity", "contact_force"
  std::string values;         ///< the numbers that broke it, with their limit
  std::string contact;        ///< the contact active then with the largest force ("" if none)
};

}  // namespace sim
}  // namespace untangle
