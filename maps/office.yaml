# An office floor plan from SLAM (the ROS map_server grid maps/grids/office.yaml, 5 cm cells)
# as the static layer, with unplanned obstacles the map never saw: a chair in the corridor
# and a box left in the doorway's approach. From the lower-left room to the upper-right one.
name: office
dimension: 2
bounds: {low: [0, 0], high: [20, 15]}
robot_radius: 0.25
start: {position: [1.5, 4.5], heading_deg: 0}
goal: [18, 10]
grid: grids/office.yaml            # occupied and unknown cells become static boxes
unplanned:
  - {id: chair, type: circle, center: [8.5, 7.4], radius: 0.3}
  - {id: parcel, type: box, center: [13.2, 7.6], size: [0.4, 0.4], yaw_deg: 20}
