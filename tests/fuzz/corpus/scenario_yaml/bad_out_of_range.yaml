# 130 deg of knee flexion is beyond the prosthesis' 120 deg.
cycle_s: 2.5
trajectory:
  joints:
    knee:     [[0, 0], [1.25, 130], [2.5, 0]]
    ankle_pf: [[0, 0], [1.25, -20], [2.5, 0]]
    ankle_ie: [[0, 0], [1.25, 5], [2.5, 0]]
