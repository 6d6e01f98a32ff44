# The grid cell the published method misses without a single retraction: the
# paper's bungee at 0.08 m (grid_bungee.yaml, force_scale 1). Its summary's
# contact timeline shows the cord come onto the front-left shin in stance and
# the front-right one in swing; its CSV the true external torque at each later
# lift-off of those legs (FL_tau_ext_hip, FL_tau_ext_knee and FR's), all under
# the 2 N m threshold:
#   sim_host run scenarios/sweeps/beyond/low_bungee.yaml --trials 1
robot: spirit40
controller: {strategy: ours}
gait: {period: 0.54, duty: 0.5, speed: 0.5, body_height: 0.27, ground_clearance: 0.07}
sensors: {encoder_bits: 16, current_noise: 0.05}
sim: {duration: 8.0, seed: 1, course_length: 1.4}
obstacles:
  - {type: bungee, x: 0.60, height: 0.08}
