# The ablation of ours_plus on the grid_bungee.yaml cells: each addition switched
# off in turn (both off is ours again: the rows must equal ours's).
#   sim_host sweep scenarios/sweeps/beyond/ablation_bungee.yaml -j2
name: ablation_bungee
scenario: ../one_bungee.yaml
trials: 3
seed: 1
axes:
  controller.strategy: [ours_plus]
  controller.plus_free_by_load: [true, false]
  controller.plus_retract_again: [true, false]
  # the planner's body_hold stays off: this ablation is of the board's two parts
  controller.plus_body_hold: [false]
  obstacles[0].force_scale: [0.5, 1, 2, 4]
  obstacles[0].height: {from: 0.05, to: 0.26, step: 0.01}
