# The model-mismatch free walk at a -1.098 A current bias (mismatch_bias_free.yaml's
# -30 % point) under ours_plus with held_load switched off: where held_load reads
# the bias as a held load (the mismatch table's free-walk retractions), this shows
# what the other parts do alone.
#   sim_host run scenarios/sweeps/beyond/bias_held_load_off.yaml --trials 3
robot: spirit40
controller: {strategy: ours_plus, plus_held_load: false}
gait: {period: 0.54, duty: 0.5, speed: 0.5, body_height: 0.27, ground_clearance: 0.07}
sensors: {encoder_bits: 16, current_noise: 0.05}
mismatch: {current_bias: -1.098}
sim: {duration: 60.0, seed: 1, course_length: 40.0}
obstacles: []
