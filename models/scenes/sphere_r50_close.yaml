# Paper Fig. 5: sphere r = 5 cm, close placement (Fig. 5a red)
name: sphere_r50_close
description: "sphere r = 5 cm, close placement (Fig. 5a red)"
paper:
  attractive: 64
  reconfigurations: 12
object:
  kind: sphere
  radius: 0.05
  position: [0.38, 0.0, 0.27]
