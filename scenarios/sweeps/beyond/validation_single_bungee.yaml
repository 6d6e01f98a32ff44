# Validation set (generated after ours_plus was frozen): single_bungee.
#   sim_host sweep scenarios/sweeps/beyond/validation_single_bungee.yaml -j2
name: validation_single_bungee
scenario: vbase_bungee.yaml
trials: 3
seed: 101
axes:
  controller.strategy: [default, always_retract, ours, ours_plus]
samples:
  count: 24
  seed: 2027
  keys:
    obstacles[0].x: [0.45, 1.0]
    obstacles[0].height: [0.05, 0.26]
    obstacles[0].force_scale: [0.5, 4.0]
