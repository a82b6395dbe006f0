description: tiny test preset
algorithm: rrt
goal_bias: 0.05
range: 5.0
time_budget: 0.5
stop_at_first: true
margin: 0.25
goal_tolerance: 0.05
simplify: true
time_budget: 100
