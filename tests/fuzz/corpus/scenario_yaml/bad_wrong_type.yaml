# cycle_s must be a number.
cycle_s: fast
trajectory:
  joints:
    knee:     [[0, 0], [1.25, 60], [2.5, 0]]
    ankle_pf: [[0, 0], [1.25, -20], [2.5, 0]]
    ankle_ie: [[0, 0], [1.25, 5], [2.5, 0]]
