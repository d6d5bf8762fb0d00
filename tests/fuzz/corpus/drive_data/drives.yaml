# The three drives of the prosthesis: motor, planetary gearhead, final linkage and encoder per joint.
# Read by bench/config/drive_data.cpp (and compiled into the legbench binary); `legbench plant --drives
# FILE.yaml` reads another file of this same schema.
#
# Units: the numbers are written in the units of the maxon catalogue (mNm, rpm, gcm^2, mH), so that each
# one can be checked against its data sheet line by line; every key names its unit and the reader
# converts to SI. Beside EVERY number stands where it comes from:
#   "maxon ..."            a maxon catalogue / data sheet figure;
#   "recalled"             from maxon catalogue 2023/24 (value recalled, verify against the data sheet):
#                          no data sheet could be opened while this file was written (no internet), so
#                          these are best knowledge, cross-checked against public models of the same
#                          parts where one was found, and must be verified before hardware decisions;
#   "derived: ..."         computed from other numbers in this file by the formula given;
#   "chosen: ..."          a design choice of this project, with its reason.
#
# The paper names the parts only: "DCX35L motors with GP42 (16:1) and GP40 (15:1) planetary gearheads
# and ball screws" (plant-model.md, "Motor and gear data"). Two of its names do not match the maxon
# catalogue as recalled, and are kept as the paper says, flagged below: the GP 42 C has no 16:1 ratio
# (its 2-stage ratios are 12:1, 15:1 (absolute 91/6), 19:1, 26:1), and maxon has no "GP 40": the
# ankle_ie gearhead is modelled on the GP 42 C 15:1.

motors:
  dcx35l_gb_kl_24v:
    # maxon DCX 35 L, graphite brushes, ball bearings ("GB KL"), 24 V winding. The DCX is a configurable
    # maxon X drive: it has no fixed catalogue part number; the configuration code is generated online.
    # The 24 V winding is chosen: it matches a 6S Li-ion prosthesis battery (22.2 V nominal, 25.2 V full),
    # and its torque constant keeps the stall current (~70 A) within reach of a compact servo amplifier.
    name: "maxon DCX 35 L GB KL 24 V"
    nominal_voltage_V: 24                  # chosen: the 24 V winding (reason above)
    nominal_torque_mNm: 120                # recalled: DCX 35 L, 24 V, max. continuous torque ~ k_M (I_N - I_0) = 29.3 x (4.26 - ~0.17)
    stall_torque_mNm: 2030                 # derived: k_M U_N / R = 29.3 mNm/A x 24 V / 0.346 ohm = 2032 mNm (maxon's definition of stall torque)
    torque_constant_mNm_per_A: 29.3        # recalled; the same 29.3 mNm/A, 0.346 ohm and 4.26 A appear in a public motor-sizing model of the DCX 35 L
    speed_constant_rpm_per_V: 326          # derived: 30000/pi / k_M = 9549 / 29.3 = 325.9 rpm/V (maxon: k_n = 1 / k_M)
    terminal_resistance_ohm: 0.346         # recalled (see torque constant), verify
    terminal_inductance_mH: 0.13           # derived (estimate): L/R = 0.374 ms of the DCX 35 L high-voltage winding in a public model (1.76 ohm, 0.658 mH) x 0.346 ohm
    rotor_inertia_gcm2: 99.5               # recalled: DCX 35 L rotor inertia (a public model of the DCX 35 L uses 99.5 gcm^2), verify
    nominal_current_A: 4.26                # recalled: max. continuous current of the 24 V winding, verify
    max_speed_rpm: 10000                   # recalled: max. permissible speed of the DCX 35 L, verify; the gearhead's 8000 rpm input limit binds first

gearheads:
  gp42c_16:
    # maxon planetary gearhead GP 42 C, Ø42 mm, 3-15 Nm, ceramic version, 2 stages.
    name: "maxon GP 42 C 16:1 (2-stage)"
    ratio: 16                              # chosen: the paper's 16:1. The GP 42 C list (recalled) has 15:1 (absolute 91/6, part 203116) as its nearest ratio; use 15.1667 to model that part
    stages: 2                              # maxon: GP 42 C ratios 12:1 to 26:1 are 2-stage
    efficiency: 0.81                       # maxon: max. efficiency of the 2-stage GP 42 C (maxon data for 203115, 12:1)
    mass_inertia_gcm2: 15                  # recalled: GP 42 C 2-stage mass inertia (referred to the input), verify
    max_continuous_torque_Nm: 7.5          # maxon: max. continuous torque of the 2-stage GP 42 C (maxon data for 203115)
    max_intermittent_torque_Nm: 11.3       # recalled: GP 42 C 2-stage intermittently permissible torque at the output (1.5 x continuous), verify
    max_input_speed_rpm: 8000              # maxon: max. continuous input speed of the GP 42 C (data for 203116, maxon catalogue 2018 p. 354)
  gp40_15:
    # The paper's "GP40 15:1". maxon has no GP 40 (recalled); modelled on the GP 42 C 15:1, 2 stages
    # (part 203116), the nearest maxon part of that size and ratio. Verify when the real part is known.
    name: "GP40 15:1 (modelled on maxon GP 42 C 15:1, 2-stage)"
    ratio: 15                              # chosen: the paper's 15:1 (GP 42 C 15:1 absolute ratio 91/6 = 15.17)
    stages: 2                              # maxon: GP 42 C 15:1 is 2-stage
    efficiency: 0.81                       # maxon: max. efficiency of the 2-stage GP 42 C
    mass_inertia_gcm2: 15                  # recalled: GP 42 C 2-stage mass inertia, verify
    max_continuous_torque_Nm: 7.5          # maxon: 2-stage GP 42 C max. continuous torque
    max_intermittent_torque_Nm: 11.3       # recalled: 1.5 x continuous, verify
    max_input_speed_rpm: 8000              # maxon: GP 42 C max. continuous input speed (data for 203116)

encoders:
  enx16_easy_1024:
    # maxon ENX 16 EASY incremental encoder, 2 channels + index, on the motor shaft.
    name: "maxon ENX 16 EASY 1024 cpt"
    counts_per_turn: 1024                  # chosen: 1024 cpt, the highest standard resolution of the ENX 16 EASY (maxon, recalled)
    quadrature_counts_per_turn: 4096       # derived: 4 edges per count (quadrature, A/B) x 1024

# Final linkages. ball_screw_lever: the gearhead turns a ball screw; its nut pushes a lever of effective
# arm r about the joint axis; joint speed = nut speed / r, nut speed = screw speed x lead / (2 pi), so
# the linkage ratio is N_link = 2 pi r / lead and the total N = N_gear x N_link. The real arm changes
# with the joint angle (a slider-crank); r is the arm at mid-range, a constant in this model.
#
# Choice for knee and ankle_pf: lead 10 mm, r = 12 mm, efficiency 0.9.
#   - Speed: the drive's top speed is the gearhead input limit, 8000 rpm = 837.8 rad/s (below the motor's
#     10000 rpm). Gait needs the knee to reach ~7 rad/s in swing. N = 837.8 / 7 = 119.7, so
#     r = N lead / (2 pi N_gear) = 119.7 x 10 mm / (2 pi x 16) = 11.9 mm -> 12 mm, N = 16 x 2 pi x 12 / 10
#     = 120.6, top joint speed 6.95 rad/s.
#   - Torque: stall at the joint = 2.03 Nm x 120.6 x 0.81 x 0.9 = 179 Nm, above the ~1 Nm/kg stance peaks
#     of knee and ankle (80 to 120 Nm for an 80 kg user); continuous = 0.12 x 120.6 x 0.73 = 10.5 Nm.
#     The gearhead's intermittent 11.3 Nm (26 Nm at stall would exceed it) caps the joint's short peaks
#     at 11.3 x 7.54 x 0.9 = 77 Nm, and its continuous 7.5 Nm at 51 Nm: the gearhead, not the motor,
#     limits the stance peak. The summary of `legbench plant` checks both.
#   - The same linkage serves the ankle (plantar/dorsiflexion): ankle speeds in gait stay below ~5 rad/s
#     and its peak torques are of the same order as the knee's.
# ankle_ie: the motor lies along the foot; after the GP40 15:1 a fixed spur stage (15 : 60 teeth, 4:1)
# turns the inversion axis: N = 60, top speed 837.8 / 60 = 14 rad/s (inversion needs ~2 rad/s), stall
# 2.03 x 60 x 0.81 x 0.95 = 94 Nm, continuous 5.5 Nm (stance inversion torques are a few N m).
linkages:
  knee_ball_screw:
    type: ball_screw_lever
    lead_mm: 10                            # chosen: 10 mm lead (common ball-screw lead; sets the ratio together with the lever arm, reasoning above)
    lever_arm_mm: 12                       # chosen: effective arm at mid-range, for ~7 rad/s at the 8000 rpm input limit (reasoning above)
    efficiency: 0.9                        # chosen: typical ball-screw efficiency (0.85 to 0.95)
  ankle_pf_ball_screw:
    type: ball_screw_lever
    lead_mm: 10                            # chosen: same screw as the knee (reasoning above)
    lever_arm_mm: 12                       # chosen: same arm as the knee (reasoning above)
    efficiency: 0.9                        # chosen: typical ball-screw efficiency
  ankle_ie_spur:
    type: gear_stage
    ratio: 4                               # chosen: 15 : 60 teeth spur pair (reasoning above)
    efficiency: 0.95                       # chosen: one spur mesh, typically 0.95 to 0.98

# output_current_limit_A: the servo amplifier's output current limit (EPOS4 3001h:02), the most it ever
# drives; the master writes it when it configures the drive (an emulated drive starts at the factory
# value, as a real one ships). The EPOS4's factory value, 2 x the nominal current (8.52 A), is ~22 N m
# at knee and ankle_pf when driving: enough for a slow gait, not for walking at a natural cadence, where
# the swing (the leg and the drive's rotor, 0.167 kg m^2 reflected at the joint) needs 40-65 N m at the
# knee for tens of milliseconds. The motor takes such short peaks (its stall current is ~70 A); the
# bench's duty check (RMS motor torque over the run) and the drive's thermal protection keep the average
# at or below the rating.
#   knee, ankle_pf: 19 A (chosen): 0.557 N m at the motor. The gearhead's intermittent 11.3 N m bounds
#     it when the joint back-drives the motor (0.557 x 16 / 0.81 = 11.0 N m at its output: 3 % under);
#     driving it gives 7.2 N m there (0.557 x 16 x 0.81). At the joint: ~49 N m driving, ~92 N m
#     braking. Within the 30 A peak of an EPOS4 50/8 (recalled: 8 A continuous, 30 A peak).
#   ankle_ie: left at the factory 2 x nominal (not written): its gait torques are a few N m.
drives:
  knee:
    motor: dcx35l_gb_kl_24v
    gearhead: gp42c_16
    linkage: knee_ball_screw
    encoder: enx16_easy_1024
    output_current_limit_A: 19             # chosen: short swing peaks, within the gearhead (reasoning above)
  ankle_pf:
    motor: dcx35l_gb_kl_24v
    gearhead: gp42c_16
    linkage: ankle_pf_ball_screw
    encoder: enx16_easy_1024
    output_current_limit_A: 19             # chosen: as the knee (reasoning above)
  ankle_ie:
    motor: dcx35l_gb_kl_24v
    gearhead: gp40_15
    linkage: ankle_ie_spur
    encoder: enx16_easy_1024
