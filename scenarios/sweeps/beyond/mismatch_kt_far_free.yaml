# Model mismatch beyond +-30 % (the bias beyond +-1.1 A): where
# mismatch.torque_constant breaks detection, beside mismatch_kt_free.yaml
# (the same base, strategies and trials).
#   sim_host sweep scenarios/sweeps/beyond/mismatch_kt_far_free.yaml -j2
name: mismatch_kt_far_free
scenario: free_forward.yaml
trials: 3
seed: 1
axes:
  controller.strategy: [ours, ours_plus]
  mismatch.torque_constant: [-0.5, -0.45, -0.4, -0.35, -0.25, 0.4, 0.5]
