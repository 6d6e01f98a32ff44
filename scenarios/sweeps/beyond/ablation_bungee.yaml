# The ablation of ours_plus on the grid_bungee.yaml cells: every addition on, each
# switched off in turn, all off (= ours: those rows must equal the grid's ours rows
# trial for trial, and all on its ours_plus rows). The plus_ keys are linked: the
# i-th value of each makes variant i (one plus_ key per entry of kPlusPartNames,
# reaction/swing_reaction.hpp: add a key here when an addition is added).
#   sim_host sweep scenarios/sweeps/beyond/ablation_bungee.yaml -j2    (or make beyond)
name: ablation_bungee
scenario: ../one_bungee.yaml
trials: 3
seed: 1
axes:
  controller.strategy: [ours_plus]
  obstacles[0].force_scale: [0.5, 1, 2, 4]
  obstacles[0].height: {from: 0.05, to: 0.26, step: 0.01}
linked:
  # variants: all on, no free_by_load, no retract_again, no localise, no body_hold, no held_load, all off
  controller.plus_free_by_load: [true, false, true, true, true, true, false]
  controller.plus_retract_again: [true, true, false, true, true, true, false]
  controller.plus_localise: [true, true, true, false, true, true, false]
  controller.plus_body_hold: [true, true, true, true, false, true, false]
  controller.plus_held_load: [true, true, true, true, true, false, false]
