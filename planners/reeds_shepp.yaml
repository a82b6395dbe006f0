description: "RRT over OMPL's Reeds-Shepp curves (forward and reverse, the robot's turning radius), stop at the first path, simplified; replans are straight"
algorithm: rrt
state_space: reeds_shepp
turning_radius: null
goal_bias: 0.05
time_budget: 300.0
effort: 300000
stop_at_first: true
margin: 0.25
goal_tolerance: 0.05
simplify: true
