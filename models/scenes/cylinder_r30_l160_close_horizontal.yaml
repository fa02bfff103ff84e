# Paper Fig. 5: cylinder r = 3 cm, l = 16 cm, close placement, horizontal (Fig. 5c green)
name: cylinder_r30_l160_close_horizontal
description: "cylinder r = 3 cm, l = 16 cm, close placement, horizontal (Fig. 5c green)"
paper:
  attractive: 45
  reconfigurations: 25
object:
  kind: cylinder
  radius: 0.03
  length: 0.16
  position: [0.38, 0.0, 0.27]
  rpy_deg: [90, 0, 0]   # axis across the hand (world y)
