# Paper Fig. 5: telephone receiver, close placement, horizontal (Fig. 5e red)
name: receiver_close_horizontal
description: "telephone receiver, close placement, horizontal (Fig. 5e red)"
paper:
  attractive: 54
  reconfigurations: 19
object:
  kind: mesh
  mesh: ../objects/telephone_receiver.obj
  position: [0.38, 0.0, 0.27]
  rpy_deg: [0, 0, 90]   # handset across the hand (world y), cups down
