description: FMT* (fast marching tree over one batch of 2000 samples), simplified
algorithm: fmt
time_budget: 300.0
effort: 300000
stop_at_first: true
margin: 0.25
goal_tolerance: 0.05
simplify: true
params: {num_samples: 2000}
