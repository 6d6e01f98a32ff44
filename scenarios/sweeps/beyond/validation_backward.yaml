# Validation set (generated after ours_plus was frozen): backward.
#   sim_host sweep scenarios/sweeps/beyond/validation_backward.yaml -j2
name: validation_backward
scenario: vbase_backward.yaml
trials: 3
seed: 101
axes:
  controller.strategy: [default, always_retract, ours, ours_plus]
samples:
  count: 16
  seed: 2027
  keys:
    obstacles[0].x: [-1.0, -0.45]
    obstacles[0].height: [0.05, 0.26]
    obstacles[0].force_scale: [0.5, 4.0]
