# trajectory has no joints.
cycle_s: 2.5
trajectory:
  mode: cubic_rest
