description: BIT* (batch informed trees) refining for 1 s; near-shortest paths
algorithm: bitstar
time_budget: 1.0
stop_at_first: false
margin: 0.25
goal_tolerance: 0.05
simplify: true
params: {samples_per_batch: 100}
