# Test fixture: an unclosed flow sequence on line 5; PyYAML detects it on line 6.
dimension: 2
bounds: {low: [0, 0], high: [10, 10]}
robot_radius: 0.5
goal: [10, 10
start: {position: [0, 0]}
