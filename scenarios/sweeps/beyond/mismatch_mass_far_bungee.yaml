# Model mismatch beyond +-30 % (the bias beyond +-1.1 A): where
# mismatch.leg_mass breaks detection, beside mismatch_mass_bungee.yaml
# (the same base, strategies and trials).
#   sim_host sweep scenarios/sweeps/beyond/mismatch_mass_far_bungee.yaml -j2
name: mismatch_mass_far_bungee
scenario: ../one_bungee.yaml
trials: 3
seed: 1
axes:
  controller.strategy: [ours, ours_plus]
  obstacles[0].height: [0.15]
  mismatch.leg_mass: [-0.5, -0.4, 0.4, 0.5]
