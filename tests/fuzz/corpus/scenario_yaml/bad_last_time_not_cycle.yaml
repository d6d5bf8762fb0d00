cycle_s: 2.5
trajectory:
  joints:
    knee:     [[0, 0], [1.25, 60], [2.5, 0]]
    ankle_pf: [[0, 0], [1.25, -20], [2.5, 0]]
    ankle_ie: [[0, 0], [1.25, 5], [2.4, 0]]
