name: quad_field_406
dimension: 3
bounds:
  low:
  - -1.75
  - -1.75
  - 0.0
  high:
  - 1.75
  - 1.75
  - 2.0
robot_radius: 0.25
start:
  position:
  - -1.5
  - -1.5
  - 0.5
goal:
- 1.5
- 1.5
- 0.5
obstacles:
- id: wall_a
  type: box
  center:
  - -0.75
  - -0.35
  - 0.75
  size:
  - 0.3
  - 0.9
  - 1.5
  yaw_deg: 75.0
  pitch_deg: 0.0
  roll_deg: 0.0
- id: wall_b
  type: box
  center:
  - 0.75
  - 0.35
  - 0.75
  size:
  - 0.3
  - 0.9
  - 1.5
  yaw_deg: 14.999999999999998
  pitch_deg: 0.0
  roll_deg: 0.0
- id: random-0
  type: sphere
  center:
  - 0.9987826459805449
  - -1.396542501583444
  - 0.7753801521078609
  radius: 0.19455938987930782
- id: random-1
  type: sphere
  center:
  - -0.17666892931726852
  - -1.4232590424550489
  - 1.4410117468294896
  radius: 0.11943388432635574
- id: random-2
  type: sphere
  center:
  - 0.24950700133673864
  - -0.6883117803763202
  - 0.5275330819875914
  radius: 0.08501346057278264
