# One soft bungee (three in series, the paper's) across the aisle at x 0.60 m
# (height as the sweep sets it), a 1.4 m course: torso_soft_bungee.yaml's base.
robot: spirit40
controller: {strategy: ours}
gait: {period: 0.54, duty: 0.5, speed: 0.5, body_height: 0.27, ground_clearance: 0.07}
sensors: {encoder_bits: 16, current_noise: 0.05}
sim: {duration: 8.0, seed: 1, course_length: 1.4}
obstacles:
  - {type: soft_bungee, x: 0.60, height: 0.203}
