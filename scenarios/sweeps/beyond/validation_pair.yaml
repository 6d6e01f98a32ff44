# Validation set (generated after ours_plus was frozen): pair.
#   sim_host sweep scenarios/sweeps/beyond/validation_pair.yaml -j2
name: validation_pair
scenario: vbase_pair.yaml
trials: 3
seed: 101
axes:
  controller.strategy: [default, always_retract, ours, ours_plus]
samples:
  count: 16
  seed: 2027
  keys:
    obstacles[0].x: [0.45, 0.75]
    obstacles[0].height: [0.06, 0.22]
    obstacles[1].x: [0.85, 1.3]
    obstacles[1].height: [0.06, 0.22]
