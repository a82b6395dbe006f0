# Thesis Fig 6.7: Q-Drone from (-1.5, -1.5, 0.5) to (1.5, 1.5, 0.5) past two rectangular
# structures in the 3.5 x 3.5 x 2.0 m flight space; r = 0.25 m. The thesis gives no
# coordinates: two 0.3 x 0.9 x 1.5 m walls stand across the straight path, a slalom. Yaw
# turns a wall's long (0.9 m, local y) side to 90 + yaw deg from the x axis: wall_a (yaw 75)
# to 165 deg, wall_b (yaw 15) to 105 deg, so each long side meets the straight path (45 deg)
# at 60 deg, not square to it. The straight line crosses each wall's mid-line 0.33 m from its
# centre (0.12 m from one end), wall_a's centre above the diagonal (y > x) and wall_b's below
# it, so the robot must divert round each in turn.
name: fig6_7
dimension: 3
bounds: {low: [-1.75, -1.75, 0.0], high: [1.75, 1.75, 2.0]}   # m
robot_radius: 0.25
start: {position: [-1.5, -1.5, 0.5]}
goal: [1.5, 1.5, 0.5]
obstacles:
  - {id: wall_a, type: box, center: [-0.75, -0.35, 0.75], size: [0.3, 0.9, 1.5], yaw_deg: 75}
  - {id: wall_b, type: box, center: [0.75, 0.35, 0.75], size: [0.3, 0.9, 1.5], yaw_deg: 15}
