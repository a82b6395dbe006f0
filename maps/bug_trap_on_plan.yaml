# Thesis Fig 3.5/3.6 with several unplanned obstacles met: the Bug Trap (maps/bug_trap.yaml,
# the same walls, start, goal and its five unplanned obstacles) plus five more unplanned
# circles placed on the path the thesis's RRT (planners/rrt_raw.yaml, no simplification,
# planner seed 0) plans over the walls, one at the midpoint of each of five of its segments
# from the trap's south-east corner round to the goal. The planner sees only the walls, so the
# plan is the same as on maps/bug_trap.yaml; the robot meets the new circles on the way.
name: bug_trap_on_plan
dimension: 2
bounds: {low: [20, 20], high: [90, 80]}    # m
robot_radius: 0.35                         # avoidance radius r, m
start: {position: [60, 50], heading_deg: 180}
goal: [40, 50]
obstacles:
  - {id: back-wall, type: box, center: [52, 50], size: [1, 26]}
  - {id: top-wall, type: box, center: [62, 62.5], size: [21, 1]}
  - {id: bottom-wall, type: box, center: [62, 37.5], size: [21, 1]}
  - {id: top-lip, type: box, center: [72, 59], size: [1, 8]}
  - {id: bottom-lip, type: box, center: [72, 41], size: [1, 8]}
unplanned:
  - {id: crate-mouth-top, type: circle, center: [74.5, 58], radius: 0.6}
  - {id: crate-mouth-bottom, type: circle, center: [74.5, 42], radius: 0.6}
  - {id: rock-top, type: circle, center: [62, 64.8], radius: 0.8}
  - {id: rock-bottom, type: circle, center: [62, 35.2], radius: 0.8}
  - {id: rock-goal, type: circle, center: [46, 54], radius: 0.7}
  # on the plan of Fig 3.5's main run (RRT as the thesis runs it, raw tree path, seed 0):
  # each at the midpoint of one of its segments, so the robot must go round it
  - {id: on-plan-south-east, type: circle, center: [67.45, 27.31], radius: 0.6}
  - {id: on-plan-south, type: circle, center: [52.9, 24.75], radius: 0.6}
  - {id: on-plan-south-west, type: circle, center: [39.2, 27.2], radius: 0.6}
  - {id: on-plan-west, type: circle, center: [30.3, 38.77], radius: 0.6}
  - {id: on-plan-goal, type: circle, center: [37.57, 43.76], radius: 0.6}
