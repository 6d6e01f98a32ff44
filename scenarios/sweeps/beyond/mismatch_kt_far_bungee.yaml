# Model mismatch beyond +-30 % (the bias beyond +-1.1 A): where
# mismatch.torque_constant breaks detection, beside mismatch_kt_bungee.yaml
# (the same base, strategies and trials).
#   sim_host sweep scenarios/sweeps/beyond/mismatch_kt_far_bungee.yaml -j2
name: mismatch_kt_far_bungee
scenario: ../one_bungee.yaml
trials: 3
seed: 1
axes:
  controller.strategy: [ours, ours_plus]
  obstacles[0].height: [0.15]
  mismatch.torque_constant: [-0.5, -0.45, -0.4, -0.35, -0.25, 0.4, 0.5]
