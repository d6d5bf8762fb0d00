parameters:
  l1_m: 0.45
  d3_m: 0.25
  thigh_length_m: 0.42
  link_radius_m: 0.02
  masses_kg: [1.74, 1.34, 1.34]
  coms_m: [[0.225, 0, 0], [0, -0.125, 0], [0, 0, 0.125]]
  inertias_kgm2: [[0.03, 0.03, 0.0003], [[0.007, 0, 0], [0, 0.0003, 0], [0, 0, 0.007]], [0.007, 0.007, 0.0003]]
  viscous_friction_Nms_per_rad: [0.1, 0.1, 0.05]
  coulomb_friction_Nm: [0.2, 0.2, 0.1]
  friction_velocity_scale_radps: 0.01
  gravity_mps2: 9.81
  reflected_inertia: true
  contact:
    sphere_radius_m: 0.01
    heel_center_frame3_m: [0.07, 0, -0.05]
    toe_center_frame3_m: [0.07, 0, 0.20]
    stiffness_N_per_m1_5: 1e6
    dissipation_s_per_m: 1.0
    static_friction: 0.9
    dynamic_friction: 0.7
    viscous_friction_s_per_m: 0.0
    transition_velocity_mps: 0.01
