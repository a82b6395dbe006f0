name: quad_toward_single_sphere_thesis
dimension: 3
bounds:
  low:
  - -4.0
  - -6.0
  - -3.0
  high:
  - 12.0
  - 6.0
  - 6.0
robot_radius: 0.25
start:
  position:
  - 0.0
  - 0.0
  - 1.5
goal:
- 7.608452130361228
- -2.472135954999579
- 1.5
obstacles:
- id: o0
  type: sphere
  center:
  - 3.804226065180614
  - -1.9860679774997896
  - 1.5
  radius: 0.5
