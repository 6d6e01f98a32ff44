# 60 s of free walking backward (the course is longer than the walk: each trial
# ends in a timeout after 60 s), 3 trials per strategy: false detections,
# retractions and free-walking power of default, ours and ours_plus.
#   sim_host sweep scenarios/sweeps/beyond/free_walk_backward.yaml -j2
name: free_walk_backward
scenario: free_backward.yaml
trials: 3
seed: 1
axes:
  controller.strategy: [default, ours, ours_plus]
