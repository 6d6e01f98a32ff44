# Model mismatch, mismatch.torque_constant (the motors make (1 + e) x the torque per ampere the board assumes):
# the paper's bungee at 0.15 m (success, missed detections), ours and
# ours_plus, 3 trials a point.
# The error at -30 ... +30 %.
#   sim_host sweep scenarios/sweeps/beyond/mismatch_kt_bungee.yaml -j2
# scripts/mismatch_table.py out/sweep prints the table of all eight.
name: mismatch_kt_bungee
scenario: ../one_bungee.yaml
trials: 3
seed: 1
axes:
  controller.strategy: [ours, ours_plus]
  obstacles[0].height: [0.15]
  mismatch.torque_constant: [-0.3, -0.2, -0.1, 0, 0.1, 0.2, 0.3]
