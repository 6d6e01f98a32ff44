# Validation set (generated after ours_plus was frozen): mixed.
#   sim_host sweep scenarios/sweeps/beyond/validation_mixed.yaml -j2
name: validation_mixed
scenario: vbase_mixed.yaml
trials: 3
seed: 101
axes:
  controller.strategy: [default, always_retract, ours, ours_plus]
samples:
  count: 12
  seed: 2027
  keys:
    obstacles[0].height: [0.06, 0.22]
    obstacles[1].height: [0.06, 0.22]
    obstacles[2].height: [0.06, 0.22]
