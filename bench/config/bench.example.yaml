# A bench PC's configuration for `legbench run --config` (schema: bench/config/bench_config.h).
# Copy to /etc/legbench/bench.yaml and adapt: the node-ids must be those set on the drives' DIP switches.
bench: lab-bench-1
bus: socketcan:can0          # bring it up first: ip link set can0 up type can bitrate 1000000
sync_period_ms: 2
nodes: {knee: 1, ankle_pf: 2, ankle_ie: 3}
hip_node: 4
limits:
  following_error_stop_deg: 3
  following_error_window_deg: 2
  hard_margin_deg: 3
  ramp_speed_deg_per_s: 30
  missing_tpdo_cycles: 3
  overruns_in_a_row: 5
realtime:
  priority: 80
  cpu: 1
  lock_memory: true
lead_in_s: 0.5
bring_up:                    # docs/bring-up.md
  foot_clearance_m: 0.03     # the sole's clearance from connect to the end of ramp (the hip robot lifts)
  hip_lift_max_m: 0.25       # the hip robot's vertical travel above the scenario's start
  load_s: 1.5                # lifted -> the scenario's state at t = 0 (minimum-jerk)
  treadmill_speed_max_mps: 2
