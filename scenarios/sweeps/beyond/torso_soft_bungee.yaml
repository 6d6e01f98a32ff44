# The fourth kind beside the grid's three: the paper's soft bungee at cord
# heights 0.20-0.26 m; ours_plus with body_hold on and off, 3 trials a cell
# (torso_bungee.yaml says why).
#   sim_host sweep scenarios/sweeps/beyond/torso_soft_bungee.yaml -j2
name: torso_soft_bungee
scenario: one_soft_bungee.yaml
trials: 3
seed: 1
axes:
  controller.strategy: [ours_plus]
  controller.plus_body_hold: [true, false]
  obstacles[0].height: {from: 0.20, to: 0.26, step: 0.01}
