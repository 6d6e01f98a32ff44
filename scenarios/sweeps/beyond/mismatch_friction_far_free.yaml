# Model mismatch beyond +-30 % (the bias beyond +-1.1 A): where
# mismatch.joint_friction breaks detection, beside mismatch_friction_free.yaml
# (the same base, strategies and trials).
#   sim_host sweep scenarios/sweeps/beyond/mismatch_friction_far_free.yaml -j2
name: mismatch_friction_far_free
scenario: free_forward.yaml
trials: 3
seed: 1
axes:
  controller.strategy: [ours, ours_plus]
  mismatch.joint_friction: [-0.5, -0.4, 0.4, 0.5]
