name: lateral_slip_toward
dimension: 2
bounds:
  low:
  - -3.0
  - -4.0
  high:
  - 7.0
  - 4.0
robot_radius: 0.5
start:
  position:
  - 0.0
  - 0.0
  heading_deg: 0.0
goal:
- 4.0
- 0.0
obstacles:
- id: o0
  type: circle
  center:
  - 2.0
  - 0.5
  radius: 0.75
- id: o1
  type: circle
  center:
  - 2.0
  - 0.0
  radius: 0.25
- id: o2
  type: circle
  center:
  - 1.5
  - 0.25
  radius: 0.75
