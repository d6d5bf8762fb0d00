bench: ci
bus: virtual:/tmp/legbench.sock
realtime: {priority: 0, cpu: -1, lock_memory: false}
limits: {following_error_stop_deg: 5}
