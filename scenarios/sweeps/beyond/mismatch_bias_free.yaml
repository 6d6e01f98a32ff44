# Model mismatch, mismatch.current_bias (a constant offset on every phase-current reading, A):
# 60 s of free walking forward with the default sensor noise (false
# detections), ours and ours_plus, 3 trials a point.
# The bias values: +-10, 20, 30 % of 3.66 A, the hip current whose torque
# reading alone (k_t 0.546 N m/A) is the detector's 2 N m threshold.
#   sim_host sweep scenarios/sweeps/beyond/mismatch_bias_free.yaml -j2
# scripts/mismatch_table.py out/sweep prints the table of all eight.
name: mismatch_bias_free
scenario: free_forward.yaml
trials: 3
seed: 1
axes:
  controller.strategy: [ours, ours_plus]
  mismatch.current_bias: [-1.098, -0.732, -0.366, 0, 0.366, 0.732, 1.098]
