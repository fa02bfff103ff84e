# Paper Fig. 5: sphere r = 3.2 cm, close placement (Fig. 5a blue)
name: sphere_r32_close
description: "sphere r = 3.2 cm, close placement (Fig. 5a blue)"
paper:
  attractive: 27
  reconfigurations: 10
object:
  kind: sphere
  radius: 0.032
  position: [0.37, 0.0, 0.28]
