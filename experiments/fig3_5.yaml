figure: "3.5/3.6"
title: "Bug Trap: the controller alone stays trapped; RRT + sequencer + shared control get out"
kind: unicycle
map: ../maps/bug_trap_on_plan.yaml
notes: >
  The main run is the thesis's Algorithm 1 as written: RRT (goal bias 5 %, first path) plans
  over the static walls only, and its raw tree path, not simplified, is followed waypoint by
  waypoint. The red obstacles are unplanned and seen only by the range sensor during the run:
  the Bug Trap's five plus five placed on that plan (maps/bug_trap_on_plan.yaml), so several
  are met on the way, as in the thesis's figure. The simplified plan (the package's default
  preset) is the third run: a shorter way out that passes fewer of them.
defaults: {law: saturation, seed: 0}
runs:
  - {label: controller alone, planner: none, duration: 400}
  - {label: rrt + shared control, planner: rrt_raw}
  - {label: rrt simplified + shared control, planner: rrt}
claims:
  - {run: controller alone, metric: status, op: "==", value: stalled,
     why: "the goal vector leads into the trap's pocket: a local minimum"}
  - {run: rrt + shared control, metric: status, op: "==", value: reached_goal}
  - {run: rrt simplified + shared control, metric: status, op: "==", value: reached_goal}
  - {run: rrt + shared control, metric: unplanned_met, op: ">=", value: 3,
     why: "several unplanned obstacles met on the way (robot within r + 0.5 m of their surface)"}
  - {run: rrt + shared control, metric: switches, op: ">=", value: 3,
     why: "each unplanned obstacle met on the plan is avoided"}
  - {run: all, metric: min_clearance_minus_r, op: ">=", value: -0.001,
     why: "never inside an avoidance region, unplanned obstacles included"}
thesis:
  - quote: >
      When possible the robot follows directly to each way point and when dynamic obstacles
      are encountered, the robot finds an efficient path around them
    why: >
      the driven path is at most 5 % longer than the plan it follows (Fig 3.6), with the
      unplanned obstacles met on the way
    run: rrt + shared control
    metric: path_over_plan
    op: "<="
    value: 1.05
