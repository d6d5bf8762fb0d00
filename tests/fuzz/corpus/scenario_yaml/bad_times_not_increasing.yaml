# The knee's third via-point comes before the second.
name: times_not_increasing
cycle_s: 2.5
cycles: 1
sample_period_s: 0.001
trajectory:
  mode: cubic_rest
  joints:
    ankle_pf: [[0, 0], [1.25, -20], [2.5, 0]]
    ankle_ie: [[0, 0], [1.25, 5], [2.5, 0]]
    knee:
      - [0, 0]
      - [1.3, 60]
      - [1.25, 30]
      - [2.5, 0]
