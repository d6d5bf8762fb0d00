# The seed swing with the socket moving as on a hip-motion robot: the hip bobs 4 cm twice per cycle and
# the thigh swings from 20 deg flexion to 10 deg extension and back. Prescribed hip: x, y and the thigh
# angle follow the paths exactly; no ground (inverse dynamics of the free leg, with the base's motion).
# Run: legbench plant scenarios/seed_swing_hip.yaml --csv out/seed_swing_hip.csv --plot out/seed_swing_hip.png
name: seed_swing_hip
cycle_s: 2.5
cycles: 1
sample_period_s: 0.001
trajectory:
  mode: cubic_rest
  joints:                     # degrees; [t_s, angle_deg] via-points, t from 0 to cycle_s
    knee:     [[0, 0], [1.25, 60], [2.5, 0]]
    ankle_pf: [[0, 0], [1.25, -20], [2.5, 0]]
    ankle_ie: [[0, 0], [1.25, 5], [2.5, 0]]
hip:
  mode: prescribed            # x_m, y_m and thigh_deg followed exactly
  x_m:       [[0, 0], [2.5, 0]]                                           # m, world X (anterior)
  y_m:       [[0, 0], [0.625, -0.04], [1.25, 0], [1.875, -0.04], [2.5, 0]] # m, world Y (up)
  thigh_deg: [[0, 20], [1.25, -10], [2.5, 20]]                            # hip flexion positive
