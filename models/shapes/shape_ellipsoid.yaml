# Shape set (scripts/make_shape_set.py): ellipsoid with semi-axes 6, 3.5, 3 cm, long axis across the hand
name: shape_ellipsoid
description: "ellipsoid with semi-axes 6, 3.5, 3 cm, long axis across the hand"
object:
  kind: mesh
  mesh: ../objects/shapes/ellipsoid.obj
  position: [0.38, 0, 0.27]
  rpy_deg: [0, 0, 90]
