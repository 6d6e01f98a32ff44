# Validation base (net): the base of validation_*.yaml that names it.
robot: spirit40
controller: {strategy: ours}
gait: {period: 0.54, duty: 0.5, speed: 0.4, body_height: 0.35, ground_clearance: 0.07}
sensors: {encoder_bits: 16, current_noise: 0.05}
sim: {duration: 20.0, seed: 1, course_length: 2.4}
obstacles:
  - {type: net, x: 0.60, length: 1.0, height: 0.076, mesh: 0.14}
