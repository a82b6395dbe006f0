description: SORRT* (sorted informed RRT*) refining for 1 s
algorithm: sorrtstar
goal_bias: 0.05
range: 5.0
time_budget: 1.0
stop_at_first: false
margin: 0.25
goal_tolerance: 0.05
simplify: true
