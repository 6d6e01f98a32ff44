# Validation set (generated after ours_plus was frozen): net.
#   sim_host sweep scenarios/sweeps/beyond/validation_net.yaml -j2
name: validation_net
scenario: vbase_net.yaml
trials: 3
seed: 101
axes:
  controller.strategy: [default, always_retract, ours, ours_plus]
samples:
  count: 8
  seed: 2027
  keys:
    obstacles[0].height: [0.05, 0.12]
    obstacles[0].mesh: [0.08, 0.25]
    obstacles[0].length: [0.5, 1.5]
