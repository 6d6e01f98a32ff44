# A second robot as data: a Unitree Go1 (robots/go1/go1.yaml, a sidecar over
# go1.urdf) walking into one bungee at its shins, at the paper's gait.
# The published method with its published parameters; the retraction's soft
# stops come from the Go1's own geometry and joint limits (its knee cannot fold
# to Spirit's 0.3 rad). Try strategy: default to see it stall.
robot: {file: ../robots/go1/go1.yaml}
controller:
  strategy: ours          # ours | default | high_step | knee_forward | always_retract | ours_plus
gait: {period: 0.54, duty: 0.5, speed: 0.5, body_height: 0.27, ground_clearance: 0.07}
sensors: {encoder_bits: 16, current_noise: 0.05}
sim: {duration: 20.0, seed: 1, course_length: 3.0}
obstacles:
  - {type: bungee, x: 0.60, height: 0.16}
