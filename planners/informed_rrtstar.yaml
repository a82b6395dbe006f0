description: Informed RRT* (samples the ellipse that can improve the path) refining for 1 s
algorithm: informed_rrtstar
goal_bias: 0.05
range: 5.0
time_budget: 1.0
stop_at_first: false
margin: 0.25
goal_tolerance: 0.05
simplify: true
