# Paper Fig. 5: cylinder r = 3 cm, l = 9 cm, close placement, horizontal (Fig. 5c red)
name: cylinder_r30_l90_close_horizontal
description: "cylinder r = 3 cm, l = 9 cm, close placement, horizontal (Fig. 5c red)"
paper:
  attractive: 36
  reconfigurations: 13
object:
  kind: cylinder
  radius: 0.03
  length: 0.09
  position: [0.38, 0.0, 0.27]
  rpy_deg: [90, 0, 0]   # axis across the hand (world y)
