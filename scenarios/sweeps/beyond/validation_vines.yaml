# Validation set (generated after ours_plus was frozen): vines.
#   sim_host sweep scenarios/sweeps/beyond/validation_vines.yaml -j2
name: validation_vines
scenario: vbase_vines.yaml
trials: 3
seed: 101
axes:
  controller.strategy: [default, always_retract, ours, ours_plus]
samples:
  count: 8
  seed: 2027
  keys:
    obstacles[0].depth: [0.05, 0.12]
    obstacles[0].density: [10, 30]
