# Shape set (scripts/make_shape_set.py): 7 x 7 x 3 cm block, 3 cm through-hole along the approach
name: shape_holed_box
description: "7 x 7 x 3 cm block, 3 cm through-hole along the approach"
object:
  kind: mesh
  mesh: ../objects/shapes/holed_box.obj
  position: [0.38, 0, 0.27]
  rpy_deg: [0, 90, 0]
