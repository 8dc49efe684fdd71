camera:
  near_m: 2.0
  far_m: 1.0
