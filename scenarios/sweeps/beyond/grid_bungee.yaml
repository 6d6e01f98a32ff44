# The success map's bungee rows: cord height 0.05-0.26 m by 1 cm x the bungee
# at 1/2, 1, 2 and 4 times the paper's force law x strategy, 3 trials a cell.
#   sim_host sweep scenarios/sweeps/beyond/grid_bungee.yaml -j2
# grid_rope.yaml and grid_rigid.yaml are the other rows;
# scripts/beyond_maps.py draws the maps and the failure table from the three.
name: grid_bungee
scenario: ../one_bungee.yaml
trials: 3
seed: 1
axes:
  controller.strategy: [default, always_retract, ours, ours_plus]
  obstacles[0].force_scale: [0.5, 1, 2, 4]
  obstacles[0].height: {from: 0.05, to: 0.26, step: 0.01}
