field:
  warp: 1
