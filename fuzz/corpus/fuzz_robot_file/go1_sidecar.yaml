# Unitree Go1 as a robot file (docs/ROBOT_FILE.md): go1.urdf (next to this
# file) gives the geometry, masses, inertias and the URDF's joint limits; this
# sidecar gives what a URDF lacks.
# Sources: unitreerobotics/unitree_ros, robots/go1_description/urdf/go1.urdf and
# xacro/const.xacro (BSD-3-Clause) for the URDF's numbers; the Unitree legged SDK's
# go1_const.h for the hardware joint ranges; rotor inertia and gear ratios as
# published by Unitree for the Go1 motor. Assumed (not published) and marked below:
# torque constant, friction, winding resistance.
name: go1

urdf:
  file: go1.urdf
  base: trunk
  joints: [FL_hip_joint, FL_thigh_joint, FL_calf_joint]   # ab/ad, hip, knee
  foot: FL_foot
  # Each corner's chain is read from the URDF: its names are the front-left
  # ones with the prefix replaced (Go1's back legs are RL, RR).
  corner_prefixes: {FL: FL_, BL: RL_, FR: FR_, BR: RR_}

leg:
  abad:
    # go1_const.h gives +-1.047 rad, wider than the URDF's +-0.863: the URDF's stands.
    motor:
      rotor_inertia_kgm2: 1.118e-4   # motor side (the URDF rotor links' axial inertia)
      gear_ratio: 6.33
      torque_constant_NmpA: 0.3165   # ASSUMED: 0.05 N m/A on the motor side x 6.33
      coulomb_friction_Nm: 0.2       # ASSUMED
      viscous_friction_Nms: 0.02     # ASSUMED
      winding_resistance_ohm: 0.2    # ASSUMED
  hip:
    motor:
      rotor_inertia_kgm2: 1.118e-4
      gear_ratio: 6.33
      torque_constant_NmpA: 0.3165   # ASSUMED, as the ab/ad's
      coulomb_friction_Nm: 0.2       # ASSUMED
      viscous_friction_Nms: 0.02     # ASSUMED
      winding_resistance_ohm: 0.2    # ASSUMED
    # go1_const.h: -0.663 ... 2.966 rad, inside the URDF's -0.686 ... 4.501.
    limits: {q_min_rad: -0.663, q_max_rad: 2.966}
  knee:
    motor:
      rotor_inertia_kgm2: 1.118e-4
      gear_ratio: 9.5                # 6.33 x 1.5 (the knee's extra linkage reduction)
      torque_constant_NmpA: 0.475    # ASSUMED: 0.05 N m/A on the motor side x 9.5
      coulomb_friction_Nm: 0.2       # ASSUMED
      viscous_friction_Nms: 0.02     # ASSUMED
      winding_resistance_ohm: 0.2    # ASSUMED
    # go1_const.h: -2.721 ... -0.837 rad; its upper end is wider than the URDF's
    # -0.888, so only the lower end tightens the URDF's -2.818 ... -0.888.
    limits: {q_min_rad: -2.721}
  shin_radius_m: 0.008               # half the URDF calf's 0.016 m collision box
  thigh_radius_m: 0.017              # half the thigh collision box's 0.034 m side-view thickness (unitree_ros go1.urdf)
