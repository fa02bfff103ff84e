# Shape set (scripts/make_shape_set.py): cone r 4.5 cm at the base, 9 cm tall, apex up
name: shape_cone
description: "cone r 4.5 cm at the base, 9 cm tall, apex up"
object:
  kind: mesh
  mesh: ../objects/shapes/cone.obj
  position: [0.38, 0, 0.28]
  rpy_deg: [0, 0, 0]
