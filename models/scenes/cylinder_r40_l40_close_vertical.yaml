# Paper Fig. 5: cylinder r = 4 cm, l = 4 cm, close placement, vertical (Fig. 5c blue)
name: cylinder_r40_l40_close_vertical
description: "cylinder r = 4 cm, l = 4 cm, close placement, vertical (Fig. 5c blue)"
paper:
  attractive: 27
  reconfigurations: 22
object:
  kind: cylinder
  radius: 0.04
  length: 0.04
  position: [0.38, 0.0, 0.28]
  rpy_deg: [0, 0, 0]    # axis along world z
