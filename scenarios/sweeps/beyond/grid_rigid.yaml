# The success map's rigid-bar row: height 0.05-0.26 m by 1 cm x strategy,
# 3 trials a cell (grid_bungee.yaml says how to run it).
name: grid_rigid
scenario: one_rigid.yaml
trials: 3
seed: 1
axes:
  controller.strategy: [default, always_retract, ours, ours_plus]
  obstacles[0].height: {from: 0.05, to: 0.26, step: 0.01}
