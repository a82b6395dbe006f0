name: l_corridor_060_trial19
dimension: 2
bounds:
  low:
  - -1.0
  - -1.0
  high:
  - 13.0
  - 13.0
robot_radius: 0.25
start:
  position:
  - 0.5
  - 0.3
  heading_deg: 0.0
goal:
- 10.3
- 10.0
obstacles:
- id: south
  type: box
  center:
  - 6.0
  - -0.1
  size:
  - 12.0
  - 0.2
  yaw_deg: 0.0
- id: north
  type: box
  center:
  - 5.0
  - 0.7
  size:
  - 10.0
  - 0.2
  yaw_deg: 0.0
- id: east
  type: box
  center:
  - 10.7
  - 6.0
  size:
  - 0.2
  - 12.4
  yaw_deg: 0.0
- id: west
  type: box
  center:
  - 9.9
  - 6.65
  size:
  - 0.2
  - 12.1
  yaw_deg: 0.0
- id: back
  type: box
  center:
  - -0.1
  - 0.3
  size:
  - 0.2
  - 1.0
  yaw_deg: 0.0
