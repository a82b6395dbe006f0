description: Informed RRT* (samples the ellipse that can improve the path) refining for 20,000 validity checks
algorithm: informed_rrtstar
goal_bias: 0.05
range: 5.0
time_budget: 10.0
effort: 20000
stop_at_first: false
margin: 0.25
goal_tolerance: 0.05
simplify: true
