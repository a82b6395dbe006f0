# Thesis Fig 6.6 from a take-off: the Q-Drone starts on the ground below the circle's start
# (its body centre at half its 0.139 m height), climbs to 0.5 m, then follows the target on
# the circle of radius 1 m at height 0.5 m (0.4 rad/s, from (1, 0, 0.5)) past a sphere of
# radius 0.1 m at (0, 1, 0.5), which sits on the circle. The 3.5 x 3.5 x 2.0 m flight space of section 6.2; r = 0.25 m.
# `goal` is where the circle starts (the run follows the target, it does not stop).
name: fig6_6_takeoff
dimension: 3
bounds: {low: [-1.75, -1.75, 0.0], high: [1.75, 1.75, 2.0]}   # m
robot_radius: 0.25
start: {position: [1, 0, 0.0695]}
goal: [1, 0, 0.5]
obstacles:
  - {id: ball, type: sphere, center: [0, 1, 0.5], radius: 0.1}
