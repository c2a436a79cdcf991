# Tag layout of a SmallEmpty tabletop (1.0 m x 0.5 m inside its walls; origin at the centre of the
# floor, x along the length towards the receptacle's side, y towards the receptacle's wall; the
# receptacle is the 15 cm square in the +x +y corner). Print it with
#   sam_bridge_tool tags --layout tags.yaml --out tag_sheets --dpi 300 --format pdf
# Sizes are the black square's edge (measure them on the print; fix size_m if the printer scaled).
family: tag36h11
corners:                      # flat on the floor, 6 cm in from the walls; the +x +y one moved clear of the receptacle
  - {id: 0, size_m: 0.06, x_m: -0.44, y_m: -0.19, rotation_deg: 0}
  - {id: 1, size_m: 0.06, x_m: 0.44, y_m: -0.19, rotation_deg: 0}
  - {id: 2, size_m: 0.06, x_m: 0.29, y_m: 0.19, rotation_deg: 0}
  - {id: 3, size_m: 0.06, x_m: -0.44, y_m: 0.19, rotation_deg: 0}
# On the Vector's back, printed top towards its left (rotation 0: the tag's left-to-right axis
# along the robot's heading); its centre 1 cm behind the robot's origin, 6.5 cm above the floor.
robot: {id: 4, size_m: 0.03, height_m: 0.065, offset_x_m: -0.01, offset_y_m: 0.0, rotation_deg: 0}
# On top of 4.4 cm cubes, one id per cube.
cubes: {id_range: [5, 14], size_m: 0.032, height_m: 0.044}
