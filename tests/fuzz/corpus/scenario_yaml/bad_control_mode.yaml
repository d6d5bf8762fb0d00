# A control mode that is none of the drives' cyclic synchronous modes: the mode's name in words.
cycle_s: 2.5
trajectory:
  joints:
    knee:     [[0, 0], [1.25, 60], [2.5, 0]]
    ankle_pf: [[0, 0], [1.25, -20], [2.5, 0]]
    ankle_ie: [[0, 0], [1.25, 5], [2.5, 0]]
control:
  mode: {knee: csp, ankle_pf: velocity, ankle_ie: cst}
