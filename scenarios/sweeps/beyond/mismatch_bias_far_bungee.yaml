# Model mismatch beyond +-30 % (the bias beyond +-1.1 A): where
# mismatch.current_bias breaks detection, beside mismatch_bias_bungee.yaml
# (the same base, strategies and trials).
#   sim_host sweep scenarios/sweeps/beyond/mismatch_bias_far_bungee.yaml -j2
name: mismatch_bias_far_bungee
scenario: ../one_bungee.yaml
trials: 3
seed: 1
axes:
  controller.strategy: [ours, ours_plus]
  obstacles[0].height: [0.15]
  mismatch.current_bias: [-3, -2.5, -2, -1.5, 1.5, 2, 2.5, 3]
