bus: embedded
sync_period_ms: 1
nodes: {knee: 5, ankle_pf: 6, ankle_ie: 7}
drives: drives.yaml
