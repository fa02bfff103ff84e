# Paper Fig. 5: telephone receiver, distant placement, vertical (Fig. 5e blue)
name: receiver_distant_vertical
description: "telephone receiver, distant placement, vertical (Fig. 5e blue)"
paper:
  attractive: 54
  reconfigurations: 35
object:
  kind: mesh
  mesh: ../objects/telephone_receiver.obj
  position: [0.47, 0.0, 0.28]
  rpy_deg: [0, -90, 0]  # handset upright (long axis along world z), ear cup down
