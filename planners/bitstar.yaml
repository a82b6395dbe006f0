description: BIT* (batch informed trees) refining for 4,000 validity checks (its batches cost more per check); near-shortest paths
algorithm: bitstar
time_budget: 10.0
effort: 4000
stop_at_first: false
margin: 0.25
goal_tolerance: 0.05
simplify: true
params: {samples_per_batch: 100}
