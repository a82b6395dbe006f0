description: KPIECE1 (cell-based exploration on a projection), stop at the first path, simplified
algorithm: kpiece1
goal_bias: 0.05
range: 5.0
time_budget: 300.0
effort: 300000
stop_at_first: true
margin: 0.25
goal_tolerance: 0.05
simplify: true
