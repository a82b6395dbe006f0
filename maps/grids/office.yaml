# A ROS map_server map (as written by map_saver): a 20 m x 15 m office, 5 cm per cell.
# navstack run maps/grids/office.yaml --start 1.5,4.5 --goal 18,10   (or use maps/office.yaml)
image: office.pgm
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196                # map_saver writes unknown cells as 205 (p = 0.1961)
mode: trinary
