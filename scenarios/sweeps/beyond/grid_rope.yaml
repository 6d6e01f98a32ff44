# The success map's rope rows: height 0.05-0.26 m by 1 cm x slack 0.02, 0.05
# and 0.10 m x strategy, 3 trials a cell (grid_bungee.yaml says how to run it).
name: grid_rope
scenario: one_rope.yaml
trials: 3
seed: 1
axes:
  controller.strategy: [default, always_retract, ours, ours_plus]
  obstacles[0].slack: [0.02, 0.05, 0.1]
  obstacles[0].height: {from: 0.05, to: 0.26, step: 0.01}
