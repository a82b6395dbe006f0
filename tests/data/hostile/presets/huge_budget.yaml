description: tiny test preset
algorithm: rrt
goal_bias: 0.05
range: 5.0
time_budget: 1.0e+300
stop_at_first: true
margin: 0.25
goal_tolerance: 0.05
simplify: true
