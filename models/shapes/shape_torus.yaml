# Shape set (scripts/make_shape_set.py): torus R 4 cm, tube r 1.4 cm, ring upright across the hand
name: shape_torus
description: "torus R 4 cm, tube r 1.4 cm, ring upright across the hand"
object:
  kind: mesh
  mesh: ../objects/shapes/torus.obj
  position: [0.38, 0, 0.27]
  rpy_deg: [90, 0, 0]
