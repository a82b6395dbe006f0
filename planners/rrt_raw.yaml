description: RRT exactly as the thesis runs it, the raw tree path handed to the sequencer (no smoothing)
algorithm: rrt
goal_bias: 0.05
range: 5.0
time_budget: 300.0
effort: 300000
stop_at_first: true
margin: 0.25
goal_tolerance: 0.05
simplify: false
