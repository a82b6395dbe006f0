description: RRT-Connect (two trees grown toward each other), stop at the first path, simplified; fast through narrow passages
algorithm: rrtconnect
range: 5.0            # m, longest tree edge
time_budget: 300.0    # s, wall-clock fail-safe
effort: 300000        # validity checks: the solve's real budget, repeatable
stop_at_first: true
margin: 0.25          # m, clearance kept beyond the avoidance radius r
goal_tolerance: 0.05  # m
simplify: true
