# The seed swing: one 2.5 s gait cycle of the paper's rest-to-rest cubic via-point trajectories, the
# socket fixed and the thigh vertical (no hip block), no ground (inverse dynamics of the free leg).
# Run: legbench plant scenarios/seed_swing.yaml --csv out/seed_swing.csv --plot out/seed_swing.png
name: seed_swing
cycle_s: 2.5
cycles: 1
sample_period_s: 0.001
trajectory:
  mode: cubic_rest            # the paper's equations 18-26: zero velocity at every via-point
  joints:                     # degrees; [t_s, angle_deg] via-points, t from 0 to cycle_s
    knee:     [[0, 0], [1.25, 60], [2.5, 0]]      # flexion positive
    ankle_pf: [[0, 0], [1.25, -20], [2.5, 0]]     # plantarflexion positive: 20 deg dorsiflexion
    ankle_ie: [[0, 0], [1.25, 5], [2.5, 0]]       # inversion positive
