# Shape set (scripts/make_shape_set.py): a 10 x 6 x 3 cm box with a cylinder and a sphere on top
name: shape_composite
description: "a 10 x 6 x 3 cm box with a cylinder and a sphere on top"
object:
  kind: mesh
  mesh: ../objects/shapes/composite.obj
  position: [0.38, 0, 0.27]
  rpy_deg: [0, 0, 90]
