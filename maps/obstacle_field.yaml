# Thesis Fig 3.2: a field of obstacles between start (0, 0) and goal (30, -3).
# The thesis gives no obstacle coordinates; this field is designed to force several
# switches to avoidance: five obstacles (r1-r4 and crate-1) lie on the straight line from
# start to goal and crate-2 lies close to it. It is passable by a reactive controller without
# planning: all obstacles are convex, their surfaces are at least 2.5 m apart, and none is
# within 2 m of the start or the goal.
name: obstacle_field
dimension: 2
bounds: {low: [-3, -10], high: [33, 8]}    # m
robot_radius: 0.35                         # avoidance radius r, m
start: {position: [0, 0], heading_deg: 0}
goal: [30, -3]
obstacles:
  # on the straight line y = -x / 10
  - {id: r1, type: circle, center: [4.0, -0.3], radius: 1.0}
  - {id: r2, type: circle, center: [9.2, -1.3], radius: 1.2}
  - {id: r3, type: circle, center: [14.8, -1.2], radius: 1.5}
  - {id: crate-1, type: box, center: [19.6, -1.8], size: [1.2, 0.8], yaw_deg: 25}
  - {id: r4, type: circle, center: [24.0, -2.5], radius: 1.0}
  # close to the line, just before the goal
  - {id: crate-2, type: box, center: [27.8, -4.5], size: [0.8, 0.8]}
  # the rest of the field, 3.5-5 m off the line
  - {id: r5, type: circle, center: [6.5, 4.0], radius: 0.8}
  - {id: r6, type: circle, center: [10.5, -6.0], radius: 1.0}
  - {id: r7, type: circle, center: [16.5, 4.0], radius: 1.2}
  - {id: r8, type: circle, center: [21.0, -6.5], radius: 0.8}
  - {id: r9, type: circle, center: [26.0, 2.0], radius: 0.7}
  - {id: r10, type: circle, center: [4.0, -5.0], radius: 0.6}
  - {id: r11, type: circle, center: [30.5, -8.0], radius: 0.5}
  - {id: r12, type: circle, center: [11.5, 4.8], radius: 0.9}
