# Validation set (generated after ours_plus was frozen): single_rigid.
#   sim_host sweep scenarios/sweeps/beyond/validation_single_rigid.yaml -j2
name: validation_single_rigid
scenario: vbase_rigid.yaml
trials: 3
seed: 101
axes:
  controller.strategy: [default, always_retract, ours, ours_plus]
samples:
  count: 16
  seed: 2027
  keys:
    obstacles[0].x: [0.45, 1.0]
    obstacles[0].height: [0.05, 0.26]
