# Validation base (vines): the base of validation_*.yaml that names it.
robot: spirit40
controller: {strategy: ours}
gait: {period: 0.54, duty: 0.5, speed: 0.4, body_height: 0.27, ground_clearance: 0.07}
sensors: {encoder_bits: 16, current_noise: 0.05}
sim: {duration: 12.0, seed: 1, course_length: 2.8}
obstacles:
  - {type: vines, x: 0.50, length: 2.0}
