# Shape set (scripts/make_shape_set.py): mug r 4 cm, 9 cm tall, open top, C handle toward +y
name: shape_mug
description: "mug r 4 cm, 9 cm tall, open top, C handle toward +y"
object:
  kind: mesh
  mesh: ../objects/shapes/mug.obj
  position: [0.38, 0, 0.27]
  rpy_deg: [0, 0, 90]
