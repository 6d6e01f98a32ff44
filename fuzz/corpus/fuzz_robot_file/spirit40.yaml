# Ghost Robotics Spirit-40 as a robot file (docs/ROBOT_FILE.md): the same
# numbers as leg_model/spirit40_params.hpp (Quad-SDK's spirit_description URDF
# and the paper's identification, docs/METHOD.md section 1), written out as
# data. tests/robots checks that this file and the built-in spirit40_robot()
# agree field by field: two independent paths to the same leg.
name: spirit40

# The front-left leg. The other corners copy it (ab/ad origin and ab/ad COM:
# x sign by end, y sign by side; everything below: y sign by side; axes unchanged).
leg:
  abad:
    axis: [1, 0, 0]
    origin_m: [0.2263, 0.07, 0]
    limits: {q_min_rad: -0.707, q_max_rad: 0.707, qd_max_radps: 37.7, tau_max_Nm: 21}
    motor:
      rotor_inertia_kgm2: 8.57e-5   # motor side; the joint sees gear^2 times this
      gear_ratio: 6
      torque_constant_NmpA: 0.546   # joint side, after the gearbox
      coulomb_friction_Nm: 0.198
      viscous_friction_Nms: 0.035
      winding_resistance_ohm: 0.18  # assumed
    link:                           # the hip pod; COM assumed on the ab/ad joint
      mass_kg: 0.575
      com_m: [0, 0, 0]
      inertia_diag_kgm2: [6.70e-4, 6.70e-4, 8.70e-4]
  hip:
    axis: [0, -1, 0]
    origin_m: [0, 0.10098, 0]
    # front-leg range; the back legs' is in overrides.back below
    limits: {q_min_rad: -1.57, q_max_rad: 3.14, qd_max_radps: 37.7, tau_max_Nm: 21}
    motor:
      rotor_inertia_kgm2: 8.57e-5
      gear_ratio: 6
      torque_constant_NmpA: 0.546
      coulomb_friction_Nm: 0.224
      viscous_friction_Nms: 0.045
      winding_resistance_ohm: 0.18
    link:                           # the upper leg
      mass_kg: 0.792
      com_m: [-0.040, -0.041, 0]
      inertia_diag_kgm2: [5e-3, 7e-3, 7e-3]
  knee:
    axis: [0, 1, 0]
    origin_m: [-0.206, 0, 0]
    limits: {q_min_rad: 0, q_max_rad: 3.14159265358979, qd_max_radps: 25.1, tau_max_Nm: 32}
    motor:
      rotor_inertia_kgm2: 1.24e-4
      gear_ratio: 12
      torque_constant_NmpA: 1.092
      coulomb_friction_Nm: 0.436
      viscous_friction_Nms: 0.027
      winding_resistance_ohm: 0.18
    link:                           # the lower leg, without the toe
      mass_kg: 0.096
      com_m: [0.092, 0, 0]
      inertia_diag_kgm2: [1.3e-5, 4.7e-4, 4.7e-4]
  foot_m: [0.206, 0, 0]
  foot_radius_m: 0.02
  shin_radius_m: 0.013
  thigh_radius_m: 0.0275             # half the URDF upper link box's 0.055 m (side view)
  toe: {mass_kg: 0.015}             # the URDF's toe link, folded into the lower leg at the foot

overrides:
  back:
    hip: {q_min_rad: -3.14, q_max_rad: 1.57}

body:
  torso_mass_kg: 7.388
  torso_pitch_inertia_kgm2: 0.1285
  torso_length_m: 0.335
  torso_height_m: 0.104
  hip_pod_mass_kg: 0.575
  hip_pod_pitch_inertia_kgm2: 6.7e-4
  hip_pod_radius_m: 0.055

soft_stops: {hip_rad: -0.5, knee_rad: 0.3}
gravity_mps2: [0, 0, -9.81]
friction_smoothing_radps: 0.1
