description: SORRT* (sorted informed RRT*) refining for 20,000 validity checks
algorithm: sorrtstar
goal_bias: 0.05
range: 5.0
time_budget: 10.0
effort: 20000
stop_at_first: false
margin: 0.25
goal_tolerance: 0.05
simplify: true
