# The torso rows of the rigid-bar grid (grid_rigid.yaml): bar heights
# 0.20-0.26 m; ours_plus with body_hold on and off, 3 trials a cell
# (torso_bungee.yaml says why).
#   sim_host sweep scenarios/sweeps/beyond/torso_rigid.yaml -j2
name: torso_rigid
scenario: one_rigid.yaml
trials: 3
seed: 1
axes:
  controller.strategy: [ours_plus]
  controller.plus_body_hold: [true, false]
  obstacles[0].height: {from: 0.20, to: 0.26, step: 0.01}
