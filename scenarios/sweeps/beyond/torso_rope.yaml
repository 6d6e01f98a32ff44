# The torso rows of the rope grid (grid_rope.yaml): cord heights 0.20-0.26 m
# at slack 0.02, 0.05 and 0.10 m; ours_plus with body_hold on and off, 3
# trials a cell (torso_bungee.yaml says why).
#   sim_host sweep scenarios/sweeps/beyond/torso_rope.yaml -j2
name: torso_rope
scenario: one_rope.yaml
trials: 3
seed: 1
axes:
  controller.strategy: [ours_plus]
  controller.plus_body_hold: [true, false]
  obstacles[0].slack: [0.02, 0.05, 0.1]
  obstacles[0].height: {from: 0.20, to: 0.26, step: 0.01}
