# Paper Fig. 5: sphere r = 3.2 cm, distant placement (Fig. 5a green)
name: sphere_r32_distant
description: "sphere r = 3.2 cm, distant placement (Fig. 5a green)"
paper:
  attractive: 27
  reconfigurations: 19
object:
  kind: sphere
  radius: 0.032
  position: [0.47, 0.0, 0.27]
