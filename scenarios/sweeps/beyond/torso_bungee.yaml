# The torso rows of the bungee grid (grid_bungee.yaml): cord heights
# 0.20-0.26 m, where the cord rides over the belly (0.214-0.218 m) and the
# torso holds it, at 1/2, 1, 2 and 4 times the paper's force law; ours_plus
# with its body_hold part on and off (the planner's body-held estimate, the
# raise at level 3, the back-up of level 4), 3 trials a cell.
#   sim_host sweep scenarios/sweeps/beyond/torso_bungee.yaml -j2
# torso_rope.yaml, torso_rigid.yaml and torso_soft_bungee.yaml are the other kinds.
name: torso_bungee
scenario: ../one_bungee.yaml
trials: 3
seed: 1
axes:
  controller.strategy: [ours_plus]
  controller.plus_body_hold: [true, false]
  obstacles[0].force_scale: [0.5, 1, 2, 4]
  obstacles[0].height: {from: 0.20, to: 0.26, step: 0.01}
