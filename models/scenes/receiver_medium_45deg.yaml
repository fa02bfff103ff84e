# Paper Fig. 5: telephone receiver, medium far placement, tilted 45 deg (Fig. 5e green)
name: receiver_medium_45deg
description: "telephone receiver, medium far placement, tilted 45 deg (Fig. 5e green)"
paper:
  attractive: 54
  reconfigurations: 25
object:
  kind: mesh
  mesh: ../objects/telephone_receiver.obj
  position: [0.42, 0.0, 0.28]
  rpy_deg: [0, -45, 90] # handset across the hand, raised 45 deg toward +y
