# Free walking backward for 60 s at the paper's gait with the default sensor
# noise: the false-reaction and power check of the beyond-the-paper strategies
# (free_walk_backward.yaml sweeps the strategy over it).
robot: spirit40
controller: {strategy: ours_plus}
gait: {period: 0.54, duty: 0.5, speed: -0.5, body_height: 0.27, ground_clearance: 0.07}
sensors: {encoder_bits: 16, current_noise: 0.05}
sim: {duration: 60.0, seed: 1, course_length: -40.0}
obstacles: []
