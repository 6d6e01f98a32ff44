# Free walking: no obstacles. The default (Quad-SDK) swing at the paper's gait;
# P_f_W and v_f_mps here are the free-walking baseline.
robot: spirit40
controller:
  strategy: default       # ours | default | high_step | knee_forward | always_retract | ours_plus
gait: {period: 0.54, duty: 0.5, speed: 0.5, body_height: 0.27, ground_clearance: 0.07}
sensors: {encoder_bits: 16, current_noise: 0.05}
sim: {duration: 20.0, seed: 1, course_length: 3.0}
obstacles: []
