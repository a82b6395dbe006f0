# Liveness class "blocked corridor": two corridors east; an unplanned plug (which only the
# sensor sees) closes the southern one, which the plan takes; r = 0.25 m.
name: blocked_corridor
dimension: 2
bounds: {low: [-1, -1], high: [13, 7]}
robot_radius: 0.25
start: {position: [0.5, 1.0], heading_deg: 0}
goal: [11.5, 1.0]
obstacles:
  - {id: divider, type: box, center: [6, 2.5], size: [9, 0.3]}
  - {id: south, type: box, center: [6, -0.2], size: [14, 0.2]}
  - {id: north, type: box, center: [6, 6.2], size: [14, 0.2]}
unplanned:
  - {id: plug, type: box, center: [6, 1.1], size: [0.4, 2.2]}
