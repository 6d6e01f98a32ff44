# The ablation of ours_plus on the grid_rigid.yaml cells. The sweep format has no
# "one switch off at a time" (its axes form a grid), so this is the factorial
# over every plus_ key (one per entry of kPlusPartNames,
# reaction/swing_reaction.hpp: add an axis here when an addition is added);
# scripts/beyond_tables.py picks out the rows that matter: all on, each
# addition off in turn, all off (= ours: those rows must equal the grid's ours
# rows, trial for trial).
#   sim_host sweep scenarios/sweeps/beyond/ablation_rigid.yaml -j2    (or make beyond)
name: ablation_rigid
scenario: one_rigid.yaml
trials: 3
seed: 1
axes:
  controller.strategy: [ours_plus]
  controller.plus_free_by_load: [true, false]
  controller.plus_retract_again: [true, false]
  controller.plus_localise: [true, false]
  obstacles[0].height: {from: 0.05, to: 0.26, step: 0.01}
