description: BIT* (batch informed trees) refining for 20,000 validity checks; near-shortest paths
algorithm: bitstar
time_budget: 10.0
effort: 20000
stop_at_first: false
margin: 0.25
goal_tolerance: 0.05
simplify: true
params: {samples_per_batch: 100}
