# Shape set (scripts/make_shape_set.py): L-bracket, legs 9 and 7 cm, 1.5 cm thick, 5 cm wide
name: shape_l_bracket
description: "L-bracket, legs 9 and 7 cm, 1.5 cm thick, 5 cm wide"
object:
  kind: mesh
  mesh: ../objects/shapes/l_bracket.obj
  position: [0.38, 0, 0.27]
  rpy_deg: [0, 0, 0]
