# 60 s of free walking forward (the course is longer than the walk: each trial
# ends in a timeout after 60 s), 3 trials per strategy: false detections,
# retractions and free-walking power of default, ours and ours_plus.
#   sim_host sweep scenarios/sweeps/beyond/free_walk_forward.yaml -j2
name: free_walk_forward
scenario: free_forward.yaml
trials: 3
seed: 1
axes:
  controller.strategy: [default, ours, ours_plus]
