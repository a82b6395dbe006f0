# Liveness class "along the bounds" (quad-rotor): an 8 m x 3 m x 2 m room flown low along one
# of its floor edges, 0.4 m above the floor and 0.4 m from the side face, r = 0.25 m. The
# Monte Carlo spec places spheres on the plan, so going round one means going over it or away
# from the side face: the slide must not follow a sphere's surface out through the floor or
# the face (the map's bounds are barrier rows the robot's centre may not cross).
name: quad_edge
dimension: 3
bounds: {low: [0, 0, 0], high: [8, 3, 2]}
robot_radius: 0.25
start: {position: [0.4, 0.4, 0.4]}
goal: [7.6, 0.4, 0.4]
obstacles: []
