# Liveness class "L-shaped corridor" as narrow as 0.60 m (r = 0.25 m; 2 (r + hysteresis) = 0.70 m):
# the geometry of l_corridor.yaml (east, then north) with both walls inside the avoidance band.
name: l_corridor_060
dimension: 2
bounds: {low: [-1, -1], high: [13, 13]}
robot_radius: 0.25
start: {position: [0.5, 0.300], heading_deg: 0}
goal: [10.300, 10]
obstacles:
  - {id: south, type: box, center: [6, -0.1], size: [12, 0.2]}
  - {id: north, type: box, center: [5, 0.700], size: [10, 0.2]}
  - {id: east, type: box, center: [10.700, 6], size: [0.2, 12.4]}
  - {id: west, type: box, center: [9.9, 6.650], size: [0.2, 12.100]}
  - {id: back, type: box, center: [-0.1, 0.300], size: [0.2, 1.000]}
